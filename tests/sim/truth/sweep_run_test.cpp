#include "halfdr/sim/truth/sweep_run.h"

#include <string>
#include <vector>

#include "halfdr/common/error.h"
#include "test_support.h"

namespace halfdr::sim {
namespace {

using testing::ScratchDir;

// A grid of the paper scene's frame 100 alone, perfect sensors, both modes; `extra` lines
// go under sweep: too.
Grid OneFrameGrid(const ScratchDir& dir, const std::string& extra = "") {
  const std::string scene = testing::SourcePath("scenes/paper_debris.yaml").string();
  return LoadGrid(dir.Write("grid.yaml", "sweep:\n  scenes: [" + scene +
                                             "]\n  sensors: [perfect]\n  modes: [zero-crossing, paper]\n  frames: "
                                             "\"100:101\"\n" + extra));
}

TEST(EvaluateRunTest, EachRunIsScoredInItsOwnModeOverTheGridsFrames) {
  SKIP_WITHOUT_OSMESA();  // the arm area
  const ScratchDir dir;
  const Grid grid = OneFrameGrid(dir);
  const std::vector<sim::Run> runs = ListRuns(grid);
  ASSERT_EQ(runs.size(), 2u);
  std::vector<int> progress;
  std::vector<std::string> warnings;
  const nlohmann::json zc = EvaluateRun(runs[0], grid, [&](int done) { progress.push_back(done); }, &warnings);
  const nlohmann::json paper = EvaluateRun(runs[1], grid, {}, &warnings);
  EXPECT_EQ(progress, std::vector<int>{1});
  EXPECT_EQ(zc["mode"], "zero-crossing");
  EXPECT_EQ(paper["mode"], "paper");
  EXPECT_EQ(zc["frames"], 1);
  // The figures a result line holds: the run's mode's, without per-frame figures or times.
  EXPECT_GT(zc["precision"].get<double>(), 0.99);
  EXPECT_FALSE(zc.contains("modes"));
  EXPECT_FALSE(zc.contains("per_frame"));
  EXPECT_NE(zc["precision"], paper["precision"]);
}

TEST(EvaluateRunTest, TheGridsParametersFileIsEveryRunsPipeline) {
  SKIP_WITHOUT_OSMESA();  // the arm area
  const ScratchDir dir;
  dir.Write("off.yaml", "params:\n  margin_px: 40\n");
  const Grid grid = OneFrameGrid(dir);
  const Grid off = OneFrameGrid(dir, "  parameters: off.yaml\n");
  std::vector<std::string> warnings;
  const nlohmann::json with_side = EvaluateRun(ListRuns(grid)[0], grid, {}, &warnings);
  const nlohmann::json without = EvaluateRun(ListRuns(off)[0], off, {}, &warnings);
  EXPECT_NE(with_side["recall"], without["recall"]);
}

TEST(EvaluateRunTest, AProgressCallbackThatThrowsStopsTheRun) {
  SKIP_WITHOUT_OSMESA();  // the arm area
  const ScratchDir dir;
  const Grid grid = OneFrameGrid(dir);
  std::vector<std::string> warnings;
  EXPECT_INPUT_ERROR(EvaluateRun(ListRuns(grid)[0], grid, [](int) { throw InputError("stopped"); }, &warnings),
                     "stopped");
}

}  // namespace
}  // namespace halfdr::sim
