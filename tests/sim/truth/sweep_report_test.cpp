#include "halfdr/sim/truth/sweep_report.h"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "halfdr/common/files.h"
#include "halfdr/common/format.h"
#include "test_support.h"

namespace halfdr::sim {
namespace {

using testing::ScratchDir;

// A result as ReadResults makes it of a line of the paper mode on s.yaml.
Result Made(const std::string& sensor, double noise_level, std::uint64_t seed, nlohmann::json figures) {
  Result r;
  r.axis = {"s.yaml", sensor, FormatNumber(noise_level), "paper", std::to_string(seed)};
  r.axis_number[2] = noise_level;
  r.axis_number[4] = static_cast<double>(seed);
  r.run = r.axis[0] + "|" + sensor + "|" + r.axis[2] + "|paper|" + r.axis[4];
  r.figures = std::move(figures);
  return r;
}

TEST(SweepReportTest, ThePageTheRunsAndTheMeansPerAxis) {
  const ScratchDir dir;
  const std::vector<Result> results = {Made("xtion", 0.5, 1, {{"precision", 0.9}}),
                                       Made("xtion", 2, 1, {{"precision", 0.7}}),
                                       Made("perfect", 0.5, 1, {{"precision", 1.0}})};
  const std::filesystem::path out = dir.path() / "made" / "here";  // made when absent
  WriteSweepReport(results, {"a.jsonl", "b<1>.jsonl"}, out);
  const std::string by_sensor = ReadTextFile(out / "by_sensor.csv");
  EXPECT_EQ(by_sensor.substr(0, by_sensor.find('\n')).rfind("sensor,runs,precision,", 0), 0u) << by_sensor;
  EXPECT_NE(by_sensor.find("\nxtion,2,0.8,"), std::string::npos) << by_sensor;
  EXPECT_NE(by_sensor.find("\nperfect,1,1,"), std::string::npos) << by_sensor;
  EXPECT_NE(ReadTextFile(out / "results.csv").find("s.yaml|xtion|2|paper|1,s.yaml,xtion,2,paper,1,"), std::string::npos);
  const std::string html = ReadTextFile(out / "index.html");
  EXPECT_NE(html.find("3 runs from a.jsonl b&lt;1&gt;.jsonl"), std::string::npos);
  // Plots against the axes with more than one value (sensor, noise level), none against one.
  EXPECT_NE(html.find("precision by noise_level</text>"), std::string::npos);
  EXPECT_NE(html.find("precision by sensor</text>"), std::string::npos);
  EXPECT_EQ(html.find("precision by seed</text>"), std::string::npos);
  for (const char* axis : {"scene", "noise_level", "mode", "seed"}) {
    EXPECT_TRUE(std::filesystem::exists(out / ("by_" + std::string(axis) + ".csv"))) << axis;
  }
}

TEST(SweepReportTest, ADirectoryThatCannotBeMadeIsNamed) {
  const ScratchDir dir;
  const std::filesystem::path file = dir.Write("file", "");
  EXPECT_INPUT_ERROR(WriteSweepReport({Made("xtion", 1, 1, {{"precision", 0.9}})}, {"a.jsonl"}, file / "sub"),
                     (file / "sub").string() + ": cannot create the report directory");
}

}  // namespace
}  // namespace halfdr::sim
