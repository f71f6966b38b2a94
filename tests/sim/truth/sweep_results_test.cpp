#include "halfdr/sim/truth/sweep_results.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "halfdr/common/error.h"
#include "halfdr/eval/metrics.h"
#include "test_support.h"

namespace halfdr::sim {
namespace {

using testing::ScratchDir;

// The axes' indices in kAxes.
constexpr std::size_t kScene = 0, kSensor = 1, kNoiseLevel = 2, kMode = 3, kSeed = 4;

// A result made by hand, as ReadResults would make it of a line with these axes.
Result Made(const std::string& sensor, double noise_level, std::uint64_t seed, nlohmann::json figures) {
  Result r;
  r.axis = {"s.yaml", sensor, FormatNumber(noise_level), "paper", std::to_string(seed)};
  r.axis_number[kNoiseLevel] = noise_level;
  r.axis_number[kSeed] = static_cast<double>(seed);
  r.run = r.axis[kScene] + "|" + sensor + "|" + r.axis[kNoiseLevel] + "|paper|" + r.axis[kSeed];
  r.where = "made:" + r.run;
  r.figures = std::move(figures);
  return r;
}

// A result line as halfdr sweep writes it.
std::string Line(const std::string& run, const std::string& sensor, const std::string& noise_level,
                 const std::string& figures) {
  return "{\"run\":\"" + run + "\",\"scene\":\"s.yaml\",\"sensor\":\"" + sensor + "\",\"noise_level\":" + noise_level +
         ",\"mode\":\"paper\",\"seed\":1,\"frames\":\"0:10\",\"every\":1,\"figures\":" + figures + "}\n";
}

// Two of the fixed figures, one of them undefined in some runs.
Figure Precision() { return {"precision", "precision", {"precision"}}; }
Figure PastOnly() { return {"psnr_past_only_db", "cover PSNR, past only (dB)", {"psnr_db", "past_only"}}; }

TEST(SweepResultsTest, MeansAreOverTheRunsWithTheValueAndSkipUndefinedFigures) {
  const std::vector<Result> results = {
      Made("xtion", 2, 1, {{"precision", 0.8}, {"psnr_db", {{"past_only", 15}}}}),
      Made("perfect", 0.5, 1, {{"precision", 1.0}, {"psnr_db", {{"past_only", nullptr}}}}),
      Made("xtion", 0.5, 1, {{"precision", 0.9}, {"psnr_db", {{"past_only", 25}}}}),
      Made("xtion", 0.5, 2, {{"precision", 0.7}, {"psnr_db", {}}})};
  const Mean xtion = MeanOf(results, Precision(), kSensor, "xtion");
  EXPECT_EQ(xtion.runs, 3);
  EXPECT_EQ(xtion.defined, 3);
  EXPECT_DOUBLE_EQ(xtion.value(), (0.8 + 0.9 + 0.7) / 3);
  // Null in one run, absent in another: left out of the mean, not counted as zero.
  const Mean half = MeanOf(results, PastOnly(), kNoiseLevel, "0.5");
  EXPECT_EQ(half.runs, 3);
  EXPECT_EQ(half.defined, 1);
  EXPECT_DOUBLE_EQ(half.value(), 25);
  EXPECT_TRUE(std::isnan(MeanOf(results, PastOnly(), kSensor, "perfect").value()));
  EXPECT_FALSE(MeanOf(results, PastOnly(), kSensor, "perfect").figure().exact);  // null without a reason
  // Exact in every run: the mean is exact; in some runs only: the mean of the others.
  std::vector<Result> exact = results;
  exact[1].figures["absent"]["psnr_db.past_only"] = kExact;
  EXPECT_TRUE(MeanOf(exact, PastOnly(), kSensor, "perfect").figure().exact);
  EXPECT_EQ(TableText(MeanOf(exact, PastOnly(), kSensor, "perfect").figure(), 1), "exact");
  EXPECT_FALSE(MeanOf(exact, PastOnly(), kNoiseLevel, "0.5").figure().exact);
  // Within a group of another axis.
  const Mean grouped = MeanOf(results, Precision(), kNoiseLevel, "0.5", kSensor, "xtion");
  EXPECT_EQ(grouped.runs, 2);
  EXPECT_DOUBLE_EQ(grouped.value(), 0.8);
  EXPECT_EQ(MeanOf(results, Precision(), kSensor, "kinect").runs, 0);
}

TEST(SweepResultsTest, AtIsNanWhereAFigureIsAbsentNullOrNotANumber) {
  const nlohmann::json figures = {{"psnr_db", {{"pipeline", 30}, {"past_only", nullptr}}}, {"name", "x"}};
  EXPECT_EQ(At(figures, {"psnr_db", "pipeline"}), 30);
  EXPECT_TRUE(std::isnan(At(figures, {"psnr_db", "past_only"})));
  EXPECT_TRUE(std::isnan(At(figures, {"psnr_db", "inpaint"})));
  EXPECT_TRUE(std::isnan(At(figures, {"name"})));
  EXPECT_TRUE(std::isnan(At(figures, {"name", "deeper"})));
}

TEST(SweepResultsTest, NumericAxesSortByValueAndTheOthersKeepTheirOrder) {
  const std::vector<Result> results = {Made("xtion", 10, 2, {}), Made("perfect", 2, 10, {}), Made("xtion", 0.5, 1, {})};
  EXPECT_EQ(AxisValues(results, kNoiseLevel), (std::vector<std::string>{"0.5", "2", "10"}));
  EXPECT_EQ(AxisValues(results, kSeed), (std::vector<std::string>{"1", "2", "10"}));
  EXPECT_EQ(AxisValues(results, kSensor), (std::vector<std::string>{"xtion", "perfect"}));
  EXPECT_EQ(AxisValues(results, kMode), (std::vector<std::string>{"paper"}));
}

TEST(SweepResultsTest, TheReportsFiguresAreTheFixedOnesThenTheChangedOnes) {
  const std::vector<Result> results = {
      Made("perfect", 1, 1, {{"precision", 1}}),
      Made("xtion", 1, 1, {{"changed", {{"pixels", 300}, {"psnr_db", {{"pipeline", 18}}}, {"name", "x"}}}}),
      Made("xtion", 2, 1, {{"changed", {{"pixels", 100}, {"past", nullptr}}}})};
  const std::vector<Figure> figures = ReportFigures(results);
  const std::size_t fixed = FixedFigures().size();
  ASSERT_EQ(figures.size(), fixed + 3);
  EXPECT_EQ(figures[0].column, "precision");
  EXPECT_EQ(figures[fixed].column, "changed_pixels");
  EXPECT_EQ(figures[fixed + 1].column, "changed_psnr_db_pipeline");
  EXPECT_EQ(figures[fixed + 1].label, "changed.psnr_db.pipeline");
  EXPECT_EQ(figures[fixed + 1].path, (std::vector<std::string>{"changed", "psnr_db", "pipeline"}));
  EXPECT_EQ(figures[fixed + 2].column, "changed_past");  // undefined in its run, still a column
}

TEST(SweepResultsTest, ResultsCsvHasARowPerRun) {
  // An undefined figure is n/a, an exact PSNR (null with the reason kExact) inf.
  std::vector<Result> results = {Made("xtion", 0.5, 1, {{"precision", 0.25}, {"psnr_db", {{"past_only", nullptr}}}}),
                                 Made("xtion", 1, 1,
                                      {{"precision", nullptr},
                                       {"psnr_db", {{"past_only", nullptr}}},
                                       {"absent", {{"psnr_db.past_only", kExact}}}})};
  results[0].axis[kScene] = "a,\"b\".yaml";  // quoted as CSV
  results[0].frames = "0:10";
  results[0].every = "2";
  EXPECT_EQ(ResultsCsv(results, {Precision(), PastOnly()}),
            "run,scene,sensor,noise_level,mode,seed,frames,every,precision,psnr_past_only_db\n"
            "s.yaml|xtion|0.5|paper|1,\"a,\"\"b\"\".yaml\",xtion,0.5,paper,1,0:10,2,0.25,n/a\n"
            "s.yaml|xtion|1|paper|1,s.yaml,xtion,1,paper,1,,,n/a,inf\n");
}

TEST(SweepResultsTest, ReadResultsReadsTheAxesAndSkipsACutLastLine) {
  const ScratchDir dir;
  const std::filesystem::path file =
      dir.Write("r.jsonl", Line("a", "xtion", "0.5", "{\"precision\":0.9}") + Line("b", "perfect", "2", "{}") +
                               "{\"run\":");
  std::vector<Result> results;
  ProblemList problems;
  std::vector<std::string> told;
  ReadResults(file.string(), &results, &problems, [&](const std::string& m) { told.push_back(m); });
  EXPECT_TRUE(problems.empty());
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0].where, file.string() + ":1");
  EXPECT_EQ(results[0].axis, (std::array<std::string, kNumAxes>{"s.yaml", "xtion", "0.5", "paper", "1"}));
  EXPECT_EQ(results[0].axis_number[kNoiseLevel], 0.5);
  EXPECT_EQ(results[0].axis_number[kSeed], 1);
  EXPECT_EQ(results[0].frames, "0:10");
  EXPECT_EQ(results[0].every, "1");
  EXPECT_EQ(At(results[0].figures, {"precision"}), 0.9);
  EXPECT_EQ(results[1].run, "b");
  EXPECT_EQ(told, (std::vector<std::string>{file.string() +
                                            ":3: skipped a cut last line (a sweep still running or interrupted)"}));
}

TEST(SweepResultsTest, ReadResultsNamesEachBadLine) {
  const ScratchDir dir;
  const std::filesystem::path file =
      dir.Write("bad.jsonl", Line("a", "xtion", "1", "{}") + "not json\n{\"run\":\"b\"}\n[1]\n" +
                                 Line("c", "xtion", "\"1\"", "{}"));
  std::vector<Result> results;
  ProblemList problems;
  ReadResults(file.string(), &results, &problems, nullptr);
  EXPECT_EQ(results.size(), 1u);
  ASSERT_EQ(problems.problems().size(), 4u);
  EXPECT_EQ(problems.problems()[0], file.string() + ":2: not valid JSON; expected one halfdr sweep result per line");
  EXPECT_EQ(problems.problems()[1], file.string() + ":3: not a halfdr sweep result: missing \"scene\" (a string), "
                                    "missing \"sensor\" (a string), missing \"noise_level\" (a number), missing "
                                    "\"mode\" (a string), missing \"seed\" (an integer >= 0), missing \"figures\" "
                                    "(an object)");
  EXPECT_THAT(problems.problems()[2], ::testing::HasSubstr(":4: expected a JSON object"));
  EXPECT_EQ(problems.problems()[3],
            file.string() + ":5: not a halfdr sweep result: \"noise_level\" (\"1\") should be a number");
}

TEST(SweepResultsTest, ReadAllResultsRejectsAFileOrARunGivenTwice) {
  const ScratchDir dir;
  const std::string a = dir.Write("a.jsonl", Line("r1", "xtion", "1", "{}")).string();
  const std::string b = dir.Write("b.jsonl", Line("r2", "xtion", "2", "{}") + Line("r1", "xtion", "1", "{}")).string();
  const std::string c = dir.Write("c.jsonl", Line("r2", "xtion", "2", "{}")).string();
  EXPECT_EQ(ReadAllResults({a, c}, nullptr).size(), 2u);
  EXPECT_INPUT_ERROR(ReadAllResults({a, c, a}, nullptr), a + ": given twice; give each results file once");
  EXPECT_INPUT_ERROR(ReadAllResults({a, b}, nullptr), b + ":2: run \"r1\" is also at " + a + ":1; give each run once");
  const std::string absent = (dir.path() / "absent.jsonl").string();
  EXPECT_INPUT_ERROR(ReadAllResults({absent}, nullptr), absent + ": cannot open the file (does it exist?)");
  const std::string empty = dir.Write("empty.jsonl", "").string();
  EXPECT_INPUT_ERROR(ReadAllResults({empty}, nullptr), "report: no runs in " + empty + "; nothing to report");
}

TEST(SweepResultsTest, PooledFiguresAddTheRunsPixelCounts) {
  // 990 of 1000 and 95 of 100 recovered pixels correct: pooled 1085 of 1100, not the mean
  // of 0.99 and 0.95. The second run has no class-c pixel (its detection undefined).
  const Result a = Made("perfect", 1, 1, {{"precision", 0.99}, {"recovered_pixels", 1000},
                                          {"recall", 0.9}, {"recoverable_pixels", 1100},
                                          {"class_c_detection", 0.5}, {"class_c_pixels", 10}});
  const Result b = Made("perfect", 1, 2, {{"precision", 0.95}, {"recovered_pixels", 100},
                                          {"recall", 0.95}, {"recoverable_pixels", 100},
                                          {"class_c_detection", nullptr}, {"class_c_pixels", 0}});
  const nlohmann::json pooled = PooledEval({&a, &b}, "tower", "perfect", "paper");
  EXPECT_EQ(pooled["pool"], "tower");
  EXPECT_EQ(pooled["sensor"], "perfect");
  EXPECT_EQ(pooled["runs"], 2);
  const nlohmann::json& f = pooled["modes"]["paper"];
  EXPECT_EQ(f["recovered_pixels"], 1100);
  EXPECT_DOUBLE_EQ(f["precision"].get<double>(), 1085.0 / 1100.0);
  EXPECT_DOUBLE_EQ(f["recall"].get<double>(), (990.0 + 95.0) / 1200.0);
  EXPECT_DOUBLE_EQ(f["class_c_detection"].get<double>(), 0.5);
  // Nothing to count in every run: undefined, with the reason.
  const Result none = Made("perfect", 1, 3, {{"precision", nullptr}, {"recovered_pixels", 0},
                                             {"recall", nullptr}, {"recoverable_pixels", 0},
                                             {"class_c_detection", nullptr}, {"class_c_pixels", 0}});
  const nlohmann::json empty = PooledEval({&none}, "all", "perfect", "paper");
  EXPECT_TRUE(empty["modes"]["paper"]["precision"].is_null());
  EXPECT_THAT(empty["modes"]["paper"]["absent"]["precision"].get<std::string>(), ::testing::HasSubstr("no recovered_pixels"));
  // A line without the counts cannot be pooled, and says which.
  const Result old = Made("perfect", 1, 4, {{"precision", 0.99}});
  EXPECT_INPUT_ERROR(PooledEval({&old}, "all", "perfect", "paper"), "has no recovered_pixels");
}

}  // namespace
}  // namespace halfdr::sim
