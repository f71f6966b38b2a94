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

// The comparison row of the target whose name starts with `start`.
const DispatchComparison& Row(const std::vector<DispatchComparison>& rows, const std::string& start) {
  for (const DispatchComparison& r : rows) {
    if (r.target.rfind(start, 0) == 0) return r;
  }
  throw std::runtime_error("no target " + start);
}

TEST(SpeedTargetsTest, TheFreeDispatchIsComparedWithAvx2InEachTargetsOwnSense) {
  BenchmarkTimes free_times, avx2_times;
  // A time: 4.1 ms against 4.0 is 2.5 % slower, within 5 %.
  free_times["BM_ArmArea/frame:135"] = 4.1;
  avx2_times["BM_ArmArea/frame:135"] = 4.0;
  // A rate, from a time: 20 ms a set against 18 is 50 sets/s against 55.6, 11.1 % slower.
  free_times["BM_RenderSet/reuse_static_views:0/xtion_noise:0/real_time"] = 20.0;
  avx2_times["BM_RenderSet/reuse_static_views:0/xtion_noise:0/real_time"] = 18.0;
  // A ratio: raw Embree's time over the renderer's, 0.5 against 0.4, is compared by the
  // renderer's own time (11.1 % slower), not by the ratio that raw Embree's gain moves.
  free_times["BM_RawPacketTracing/real_time"] = 10.0;
  avx2_times["BM_RawPacketTracing/real_time"] = 7.2;
  // Measured in one run only: not compared.
  free_times["BM_HiddenAreaFillBlend/paper_mode:0/frame:135"] = 1.0;
  const std::vector<DispatchComparison> rows = CompareDispatch(free_times, avx2_times);
  EXPECT_EQ(Row(rows, "arm area").slower, "+2.5 %");
  EXPECT_TRUE(Row(rows, "arm area").within);
  EXPECT_EQ(Row(rows, "render from scratch: sets per second").slower, "+11.1 %");
  EXPECT_FALSE(Row(rows, "render from scratch: sets per second").within);
  EXPECT_EQ(Row(rows, "render from scratch: raw Embree's").free, "0.50x");
  EXPECT_EQ(Row(rows, "render from scratch: raw Embree's").avx2, "0.40x");
  EXPECT_EQ(Row(rows, "render from scratch: raw Embree's").slower, "+11.1 %");
  EXPECT_EQ(Row(rows, "hidden area + fill").slower, "-");
  EXPECT_TRUE(Row(rows, "hidden area + fill").within);
  const std::string table = FormatDispatchComparison(rows);
  EXPECT_NE(table.find("2 target(s) slower under the free dispatch than under AVX2 by more than 5 %"), std::string::npos)
      << table;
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
