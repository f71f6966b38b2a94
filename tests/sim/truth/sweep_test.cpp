#include "halfdr/sim/truth/sweep.h"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "halfdr/common/error.h"
#include "test_support.h"

namespace halfdr::sim {
namespace {

using testing::ScratchDir;

// Two shipped scenes, as a grid names them (absolute paths).
std::string Paper() { return testing::SourcePath("scenes/paper_debris.yaml").string(); }
std::string Bin() { return testing::SourcePath("scenes/hard/bin.yaml").string(); }

// A grid file in dir: a sweep: mapping with these lines (each indented under it).
std::filesystem::path WriteGrid(const ScratchDir& dir, const std::vector<std::string>& lines) {
  std::string text = "sweep:\n";
  for (const std::string& line : lines) text += "  " + line + "\n";
  return dir.Write("grid.yaml", text);
}

// The ids of the runs, in order. (Run is spelled sim::Run in the tests: ::testing::Test
// has a Run too.)
std::vector<std::string> Ids(const std::vector<sim::Run>& runs) {
  std::vector<std::string> ids;
  for (const sim::Run& run : runs) ids.push_back(run.id);
  return ids;
}

std::string ReadText(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(SweepTest, RunsAreListedInTheGridsNestingOrder) {
  const ScratchDir dir;
  const Grid grid = LoadGrid(WriteGrid(dir, {"scenes: [" + Paper() + ", " + Bin() + "]", "sensors: [xtion]",
                                             "noise_levels: [0.5, 2]", "modes: [paper, zero-crossing]",
                                             "seeds: [7]", "frames: \"130:132\"", "every: 2"}));
  EXPECT_EQ(grid.every, 2);
  ASSERT_EQ(grid.scenes.size(), 2u);
  EXPECT_EQ(grid.scenes[1].as_written, Bin());
  EXPECT_EQ(grid.scenes[1].frames, "130:132");

  const std::vector<sim::Run> runs = ListRuns(grid);
  std::vector<std::string> expected;
  for (const std::string& scene : {Paper(), Bin()}) {
    for (const char* level : {"0.5", "2"}) {
      for (const char* mode : {"paper", "zero-crossing"}) {
        expected.push_back(scene + "|xtion|" + level + "|" + mode + "|7");
      }
    }
  }
  EXPECT_EQ(Ids(runs), expected);
  for (std::size_t i = 0; i < runs.size(); ++i) EXPECT_EQ(runs[i].index, static_cast<int>(i));
  EXPECT_EQ(runs[5].scene, &grid.scenes[1]);
  EXPECT_EQ(runs[5].noise_level, 0.5);
  EXPECT_EQ(runs[5].mode, "zero-crossing");
  EXPECT_EQ(runs[5].seed, 7u);
}

TEST(SweepTest, ANoiseFreeSensorRunsAtTheFirstLevelAndSeedOnly) {
  const ScratchDir dir;
  const Grid grid = LoadGrid(WriteGrid(dir, {"scenes: [" + Paper() + "]", "sensors: [perfect, xtion]",
                                             "noise_levels: [1, 3]", "seeds: [2, 1]"}));
  const std::string p = Paper() + "|";
  EXPECT_EQ(Ids(ListRuns(grid)),
            (std::vector<std::string>{p + "perfect|1|zero-crossing|2", p + "xtion|1|zero-crossing|2",
                                      p + "xtion|1|zero-crossing|1", p + "xtion|3|zero-crossing|2",
                                      p + "xtion|3|zero-crossing|1"}));
}

TEST(SweepTest, WithoutSeedsEachSceneRunsAtItsOwnSeedOverAllItsFrames) {
  const ScratchDir dir;
  const Grid grid = LoadGrid(WriteGrid(dir, {"scenes: [" + Paper() + ", " + Bin() + "]", "sensors: [xtion]"}));
  const std::vector<sim::Run> runs = ListRuns(grid);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].id, Paper() + "|xtion|1|zero-crossing|21");  // the paper scene's seed
  EXPECT_EQ(runs[1].id, Bin() + "|xtion|1|zero-crossing|1");
  EXPECT_EQ(grid.scenes[0].frames, "0:271");
}

TEST(SweepTest, ARelativeSceneIsFoundFromTheGridFilesDirectory) {
  const ScratchDir dir;
  const std::filesystem::path grid_file =
      dir.Write("sub/grid.yaml", "sweep:\n  scenes: [s.yaml]\n  sensors: [xtion]\n");
  EXPECT_INPUT_ERROR(LoadGrid(grid_file), (dir.path() / "sub" / "s.yaml").string() + ": cannot open the file");
}

TEST(SweepTest, TheGridsErrorsNameTheFileAndLine) {
  const ScratchDir dir;
  const std::string scenes = "scenes: [" + Paper() + "]";
  const std::filesystem::path twice =
      WriteGrid(dir, {scenes, "sensors: [xtion]", "modes: [paper, zero-crossing, paper]"});
  EXPECT_INPUT_ERROR(LoadGrid(twice),
                     twice.string() + ":4: sweep: modes[2] (\"paper\"): listed twice; give each value once");
  // Numbers are the same value whatever their form.
  const std::filesystem::path level = WriteGrid(dir, {scenes, "sensors: [xtion]", "noise_levels: [1, 0.5, 1.0]"});
  EXPECT_INPUT_ERROR(LoadGrid(level), level.string() + ":4: sweep: noise_levels[2] (\"1.0\"): listed twice");
  const std::filesystem::path seed = WriteGrid(dir, {scenes, "sensors: [xtion]", "seeds: [1, 01]"});
  EXPECT_INPUT_ERROR(LoadGrid(seed), seed.string() + ":4: sweep: seeds[1] (\"01\"): listed twice");
  const std::filesystem::path empty = WriteGrid(dir, {scenes, "sensors: []"});
  EXPECT_INPUT_ERROR(LoadGrid(empty),
                     empty.string() + ":3: sweep: sensors is empty; expected a sequence of at least one sensor preset");
  const std::filesystem::path unknown = WriteGrid(dir, {scenes, "sensors: [xtion]", "mode: [paper]"});
  EXPECT_INPUT_ERROR(LoadGrid(unknown), unknown.string() + ":4: sweep: unknown key \"mode\"; expected one of: every, "
                                                           "frames, generated, modes, noise_levels, parameters, scenes, seeds, "
                                                           "sensors");
  const std::filesystem::path every = WriteGrid(dir, {scenes, "sensors: [xtion]", "every: 0"});
  EXPECT_INPUT_ERROR(LoadGrid(every), every.string() + ":4: sweep: every (\"0\") should be a whole number in [1, 1000000]");
}

TEST(SweepTest, AParametersFileGoesToEveryRunAndItsLine) {
  const ScratchDir dir;
  dir.Write("off.yaml", "params:\n  memory: 0\n  color_transfer: 0\n");
  const Grid grid = LoadGrid(WriteGrid(dir, {"scenes: [" + Paper() + "]", "sensors: [perfect]", "parameters: off.yaml"}));
  EXPECT_EQ(grid.parameters, "off.yaml");
  EXPECT_EQ(grid.parameters_path, dir.path() / "off.yaml");  // found from the grid file's directory
  const std::vector<sim::Run> runs = ListRuns(grid);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].parameters, "off.yaml");
  const std::string line = ResultLine(runs[0], 1, {{"recall", 0.5}}).dump();
  EXPECT_NE(line.find("\"every\":1,\"parameters\":\"off.yaml\",\"figures\""), std::string::npos) << line;
  const std::map<std::string, DoneLine> done = ReadDone(dir.Write("out.jsonl", line + "\n"), nullptr);
  EXPECT_EQ(done.at(runs[0].id).parameters, "off.yaml");
  // Without the key, runs and lines say nothing of parameters (lines of earlier sweeps match).
  const Grid plain = LoadGrid(WriteGrid(dir, {"scenes: [" + Paper() + "]", "sensors: [perfect]"}));
  EXPECT_EQ(ResultLine(ListRuns(plain)[0], 1, {}).dump().find("parameters"), std::string::npos);
  // A parameters file that does not load is the grid's error, with the file's own.
  dir.Write("bad.yaml", "params:\n  memory: 2\n");
  const std::filesystem::path bad = WriteGrid(dir, {"scenes: [" + Paper() + "]", "sensors: [perfect]", "parameters: bad.yaml"});
  try {
    LoadGrid(bad);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(bad.string() + ":4: sweep: parameters file \"bad.yaml\": "), std::string::npos) << what;
    EXPECT_NE(what.find("memory"), std::string::npos) << what;
  }
}

TEST(SweepTest, AShardKeepsEveryNthRunFromK) {
  const Shard shard = ParseShard("1/3");
  EXPECT_EQ(shard.k, 1);
  EXPECT_EQ(shard.n, 3);
  std::vector<int> kept;
  for (int i = 0; i < 10; ++i) {
    sim::Run run;
    run.index = i;
    if (shard.Holds(run)) kept.push_back(i);
  }
  EXPECT_EQ(kept, (std::vector<int>{1, 4, 7}));
  EXPECT_TRUE(Shard{}.Holds(sim::Run{}));  // the whole grid
}

TEST(SweepTest, AShardOutsideItsCountOrNotANumberIsAnError) {
  EXPECT_INPUT_ERROR(ParseShard("3/3"), "--shard \"3/3\": expected K/N with 0 <= K < N");
  EXPECT_INPUT_ERROR(ParseShard("x"), "--shard \"x\": expected K/N");
  EXPECT_INPUT_ERROR(ParseShard("0/0"), "--shard \"0/0\"");
  EXPECT_INPUT_ERROR(ParseShard("-1/2"), "--shard \"-1/2\"");
  EXPECT_INPUT_ERROR(ParseShard("1/"), "--shard \"1/\"");
}

TEST(SweepTest, AResultLineReadsBackAsDone) {
  const ScratchDir dir;
  Grid::SceneEntry scene;
  scene.as_written = "s.yaml";
  scene.frames = "0:10";
  sim::Run run;
  run.id = "s.yaml|xtion|0.5|paper|3";
  run.scene = &scene;
  run.sensor = "xtion";
  run.noise_level = 0.5;
  run.mode = "paper";
  run.seed = 3;
  const std::string line = ResultLine(run, 2, {{"recall", 0.5}, {"precision", 1}}).dump();
  EXPECT_EQ(line,
            "{\"run\":\"s.yaml|xtion|0.5|paper|3\",\"scene\":\"s.yaml\",\"sensor\":\"xtion\",\"noise_level\":0.5,"
            "\"mode\":\"paper\",\"seed\":3,\"frames\":\"0:10\",\"every\":2,"
            "\"figures\":{\"precision\":1,\"recall\":0.5}}");
  const std::map<std::string, DoneLine> done = ReadDone(dir.Write("out.jsonl", line + "\n"), nullptr);
  ASSERT_EQ(done.count(run.id), 1u);
  EXPECT_EQ(done.at(run.id).line, 1);
  EXPECT_EQ(done.at(run.id).frames, "0:10");
  EXPECT_EQ(done.at(run.id).every, nlohmann::json(2));
}

TEST(SweepTest, ReadDoneTruncatesACutLastLine) {
  const ScratchDir dir;
  const std::string a = "{\"run\":\"a\",\"figures\":{},\"frames\":\"0:2\",\"every\":1}\n";
  const std::string b = "{\"run\":\"b\",\"figures\":{}}\n";
  const std::filesystem::path out = dir.Write("out.jsonl", a + b + "{\"run\":\"c\",\"fig");
  std::vector<std::string> told;
  const std::map<std::string, DoneLine> done = ReadDone(out, [&](const std::string& m) { told.push_back(m); });
  EXPECT_EQ(done.size(), 2u);
  EXPECT_EQ(done.at("a").frames, "0:2");
  EXPECT_EQ(done.at("b").line, 2);
  EXPECT_TRUE(done.at("b").every.is_null());
  EXPECT_EQ(ReadText(out), a + b);
  ASSERT_EQ(told.size(), 1u);
  EXPECT_EQ(told[0], out.string() + ":3: dropped a cut last line (an interrupted run); that run is done again");

  // A last line that ends but is not JSON was cut too; a whole last line is kept.
  dir.Write("out.jsonl", a + "{\"run\":\n");
  EXPECT_EQ(ReadDone(out, nullptr).size(), 1u);
  EXPECT_EQ(ReadText(out), a);
  told.clear();
  EXPECT_EQ(ReadDone(out, [&](const std::string& m) { told.push_back(m); }).size(), 1u);
  EXPECT_EQ(ReadText(out), a);
  EXPECT_TRUE(told.empty());
}

TEST(SweepTest, ReadDoneRejectsABadLineBeforeTheLastAndARunTwice) {
  const ScratchDir dir;
  const std::string a = "{\"run\":\"a\",\"figures\":{}}\n";
  const std::filesystem::path bad = dir.Write("bad.jsonl", a + "garbage\n" + a);
  EXPECT_INPUT_ERROR(ReadDone(bad, nullptr), bad.string() + ":2: not a sweep result line");
  EXPECT_EQ(ReadText(bad), a + "garbage\n" + a);  // left as it was
  const std::filesystem::path no_figures = dir.Write("no_figures.jsonl", "{\"run\":\"a\"}\n" + a);
  EXPECT_INPUT_ERROR(ReadDone(no_figures, nullptr), no_figures.string() + ":1: not a sweep result line");
  const std::filesystem::path twice = dir.Write("twice.jsonl", a + a);
  EXPECT_INPUT_ERROR(ReadDone(twice, nullptr), twice.string() + ":2: run \"a\" is also on line 1");
  EXPECT_TRUE(ReadDone(dir.path() / "absent.jsonl", nullptr).empty());
}

TEST(SweepTest, FiguresDropThePerFrameAndPerModeFiguresAndTheTimes) {
  const nlohmann::json eval = {{"precision", 0.9},
                               {"per_frame", nlohmann::json::array({1, 2})},
                               {"modes", {{"paper", {{"precision", 0.8}}}}},
                               {"ms_per_frame", 12.5},
                               {"psnr_db", {{"pipeline", 30}, {"total_ms", 4}}},
                               {"times", {{"total", 1}}},
                               {"changed", {{"pixels", 10}, {"elapsed_s", 2}}}};
  EXPECT_EQ(Figures(eval),
            (nlohmann::json{{"precision", 0.9}, {"psnr_db", {{"pipeline", 30}}}, {"changed", {{"pixels", 10}}}}));
  for (const char* key : {"times", "timing", "fps", "ms_total", "stage_ms", "wall_s", "seconds"}) {
    EXPECT_TRUE(IsTimingKey(key)) << key;
  }
  for (const char* key : {"precision", "psnr_db", "msg", "frames", "pixels"}) EXPECT_FALSE(IsTimingKey(key)) << key;
}

}  // namespace
}  // namespace halfdr::sim
