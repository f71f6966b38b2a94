#include "halfdr/report/speed_targets.h"

#include <string>

#include "test_support.h"

namespace halfdr {
namespace {

using testing::ScratchDir;

// The row of the target whose name starts with `start`.
const TargetResult& Row(const std::vector<TargetResult>& rows, const std::string& start) {
  for (const TargetResult& r : rows) {
    if (r.target.rfind(start, 0) == 0) return r;
  }
  throw std::runtime_error("no target " + start);
}

TEST(SpeedTargetsTest, TimesAreReadInMillisecondsAndRepetitionsByTheirMedian) {
  const ScratchDir dir;
  const std::string json = dir.Write("b.json", R"({"benchmarks": [
    {"name": "BM_ArmArea/frame:135", "run_type": "iteration", "real_time": 4000, "time_unit": "us", "cv": NaN},
    {"name": "BM_RawPacketTracing/real_time", "real_time": 0.006, "time_unit": "s"},
    {"name": "BM_X_mean", "run_name": "BM_X", "run_type": "aggregate", "aggregate_name": "mean", "real_time": 9},
    {"name": "BM_X_median", "run_name": "BM_X", "run_type": "aggregate", "aggregate_name": "median", "real_time": 7e6},
    {"name": "BM_X", "run_type": "iteration", "real_time": 1e6}
  ]})").string();
  BenchmarkTimes times;
  ReadBenchmarkTimes(json, &times);
  EXPECT_DOUBLE_EQ(times.at("BM_ArmArea/frame:135"), 4.0);
  EXPECT_DOUBLE_EQ(times.at("BM_RawPacketTracing/real_time"), 6.0);
  EXPECT_DOUBLE_EQ(times.at("BM_X"), 7.0);  // the median of the repetitions, not one of them
}

TEST(SpeedTargetsTest, EachTargetIsMetMissedOrNotRun) {
  BenchmarkTimes times;
  times["BM_ArmArea/frame:135"] = 4.0;  // goal <= 5 ms
  times["BM_HiddenAreaFillBlend/paper_mode:0/frame:135"] = 2.0;  // goal <= 1.5 ms
  const std::vector<TargetResult> rows = EvaluateTargets(times);
  EXPECT_EQ(Row(rows, "arm area").measured, "4.00 ms");
  EXPECT_EQ(Row(rows, "arm area").goal, "<= 5.00 ms");
  EXPECT_EQ(Row(rows, "arm area").met, "yes");
  EXPECT_EQ(Row(rows, "hidden area + fill, zero-crossing").met, "no");
  EXPECT_EQ(Row(rows, "render from scratch: sets per second").measured, "not run");
  EXPECT_EQ(Row(rows, "render from scratch: sets per second").met, "-");
  const std::string table = FormatTargets(rows);
  EXPECT_NE(table.find("target"), std::string::npos);
  EXPECT_NE(table.find("4.00 ms"), std::string::npos);
}

TEST(SpeedTargetsTest, AFileThatIsNotBenchmarkOutputIsNamed) {
  const ScratchDir dir;
  BenchmarkTimes times;
  EXPECT_INPUT_ERROR(ReadBenchmarkTimes(dir.Write("x.json", "{\"a\": 1}").string(), &times),
                     "x.json: not Google Benchmark's JSON output (no \"benchmarks\" list)");
  EXPECT_INPUT_ERROR(ReadBenchmarkTimes(dir.Write("y.json", "not json").string(), &times),
                     "y.json: not Google Benchmark's JSON output");
}

}  // namespace
}  // namespace halfdr
