// Accuracy gates: what a gate file says, how each check reads a figure, and the reports.

#include "halfdr/eval/gates.h"

#include <fstream>

#include <gtest/gtest.h>

#include "halfdr/eval/metrics.h"
#include "test_support.h"

namespace halfdr {
namespace {

using ::halfdr::testing::InputErrorOf;
using ::halfdr::testing::ScratchDir;

GateFile Parse(const ScratchDir& dir, const std::string& text) {
  const auto path = dir.path() / "gates.yaml";
  std::ofstream(path) << text;
  return GateFile::Load(path);
}

nlohmann::json Eval(double recall, const nlohmann::json& past_only) {
  nlohmann::json figures = {{"precision", 0.996},
                            {"recall", recall},
                            {"class_c_detection", nullptr},
                            {"psnr_db", {{"pipeline", 40.0}, {"past_only", past_only}, {"inpaint", 19.0}}},
                            {"psnr_db_by_true_class", {{"pipeline", {{"a_left_only", 28.5}}}, {"inpaint", {{"a_left_only", 16.0}}}}},
                            {"absent", {{"class_c_detection", "no class-c pixels"}}}};
  if (past_only.is_null()) figures["absent"]["psnr_db.past_only"] = kExact;
  return {{"scene", "probe"}, {"frames", 10}, {"sensor", "xtion"}, {"modes", {{"zero-crossing", figures}}}};
}

TEST(GatesTest, EachCheckReadsItsFigure) {
  const ScratchDir dir;
  const GateFile file = Parse(dir, R"(gates:
  - {figure: precision, min: 0.995}
  - {figure: recall, min: 0.99, max_drop: 0.002}
  - {figure: psnr_db, beats: inpaint, by: 20}
  - {figure: psnr_db_by_true_class.pipeline.a_left_only, beats: inpaint, by: 12}
  - {figure: psnr_db.past_only, min: 30}
  - {figure: class_c_detection, min: 0.95}
  - {figure: class_c_detection, min: 0.95, undefined_ok: "no class c here"}
  - {figure: precision, max: 0.99, scene: probe}
  - {figure: precision, min: 2, scene: elsewhere}
)");
  const nlohmann::json baseline = Eval(0.993, nullptr);
  const std::vector<GateResult> r = CheckGates(file, Eval(0.990, nullptr), &baseline);
  ASSERT_EQ(r.size(), 9u);  // the gate on another scene does not apply; recall has two checks
  EXPECT_TRUE(r[0].passed) << r[0].message;
  EXPECT_EQ(r[0].message, "zero-crossing precision = 0.996 (gate >= 0.995, margin 0.001): passed");
  EXPECT_TRUE(r[1].passed) << r[1].message;   // 0.990 >= 0.99
  EXPECT_FALSE(r[2].passed) << r[2].message;  // dropped 0.003 from 0.993, more than 0.002
  EXPECT_TRUE(r[3].passed) << r[3].message;   // 40 - 19 = 21 >= 20
  EXPECT_TRUE(r[4].passed) << r[4].message;   // 28.5 - 16 = 12.5 >= 12
  EXPECT_TRUE(r[5].passed) << r[5].message;   // exact: infinite
  EXPECT_FALSE(r[6].passed) << r[6].message;  // undefined, and the gate does not allow it
  EXPECT_NE(r[6].message.find("undefined: no class-c pixels"), std::string::npos) << r[6].message;
  EXPECT_TRUE(r[7].passed) << r[7].message;   // the gate says why it may be undefined
  EXPECT_FALSE(r[8].passed) << r[8].message;  // 0.996 > 0.99
  // Relative drops, and a beaten method that is exact.
  const GateFile relative = Parse(dir, "gates:\n  - {figure: recall, max_drop_relative: 0.005}\n"
                                       "  - {figure: psnr_db, beats: past_only}\n");
  const std::vector<GateResult> r2 = CheckGates(relative, Eval(0.990, nullptr), &baseline);
  ASSERT_EQ(r2.size(), 2u);
  EXPECT_TRUE(r2[0].passed) << r2[0].message;  // 0.003 / 0.993 = 0.3 %
  EXPECT_FALSE(r2[1].passed) << r2[1].message;  // nothing beats an exact cover
}

TEST(GatesTest, AFigureExactlyAtItsBoundPasses) {
  // Each bound holds with equality, and fails just past it (values a double holds exactly).
  const ScratchDir dir;
  const GateFile file = Parse(dir, R"(gates:
  - {figure: recall, min: 0.25}
  - {figure: recall, max: 0.25}
  - {figure: recall, max_drop: 0.25}
  - {figure: psnr_db, beats: inpaint, by: 21}
  - {figure: recall, min: 0.2500001}
  - {figure: recall, max: 0.2499999}
  - {figure: recall, max_drop: 0.2499999}
  - {figure: psnr_db, beats: inpaint, by: 21.0000001}
)");
  const nlohmann::json baseline = Eval(0.5, nullptr);
  const std::vector<GateResult> r = CheckGates(file, Eval(0.25, nullptr), &baseline);
  ASSERT_EQ(r.size(), 8u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_TRUE(r[i].passed) << r[i].message;
  for (std::size_t i = 4; i < 8; ++i) EXPECT_FALSE(r[i].passed) << r[i].message;
}

TEST(GatesTest, ABadGateFileNamesEveryProblem) {
  const ScratchDir dir;
  const std::string message = InputErrorOf([&] {
    Parse(dir, "gates:\n  - {figure: precission, min: 1}\n  - {figure: recall, mode: fast, min: 1}\n"
               "  - {figure: recall, beats: inpaint}\n  - {figure: psnr_db, beats: magic}\n  - {figure: recall}\n"
               "  - {figure: recall, min: 1, minimum: 2}\n");
  });
  for (const char* text : {"gates.yaml:2", "figure \"precission\": expected precision", "mode \"fast\": expected paper or zero-crossing",
                           "beats goes with a PSNR of the pipeline", "beats \"magic\": expected past_only, homography or inpaint",
                           "gate 5 checks nothing", "unknown key \"minimum\""}) {
    EXPECT_NE(message.find(text), std::string::npos) << text << " in\n" << message;
  }
  EXPECT_NE(InputErrorOf([&] { Parse(dir, "gates: []\n"); }).find("gates should be a list of gates"), std::string::npos);
}

// A stated margin is reported beside the margin the run leaves, in pixels for a proportion
// (its denominator in the eval JSON), and "thin" where the run comes nearer the threshold.
TEST(GatesTest, AStatedMarginIsReportedAndAThinOneSaysSo) {
  const ScratchDir dir;
  const GateFile file = Parse(dir, R"(gates:
  - {figure: precision, min: 0.995, margin: 0.0005}
  - {figure: precision, min: 0.995, margin: 0.002}
  - {figure: psnr_db, min: 39.5, margin: 0.5}
  - {figure: psnr_db, beats: inpaint, by: 20, margin: 0.5}
  - {figure: recall, max: 0.999, margin: 0.001}
)");
  ASSERT_TRUE(file.gates[0].margin.has_value());
  EXPECT_EQ(*file.gates[0].margin, 0.0005);
  nlohmann::json eval = Eval(0.990, 30.0);
  eval["modes"]["zero-crossing"]["recovered_pixels"] = 200000;  // 0.001 of them: 200 pixels
  const std::vector<GateResult> r = CheckGates(file, eval, nullptr);
  ASSERT_EQ(r.size(), 5u);
  EXPECT_EQ(r[0].message, "zero-crossing precision = 0.996 (gate >= 0.995, margin 0.001 (200 of 200000 pixels), "
                          "stated 0.0005): passed");
  EXPECT_EQ(r[1].message, "zero-crossing precision = 0.996 (gate >= 0.995, margin 0.001 (200 of 200000 pixels), "
                          "stated 0.002 (thin: 0.001 short of it)): passed");
  EXPECT_EQ(r[2].message, "zero-crossing psnr_db.pipeline = 40 (gate >= 39.5, margin 0.5, stated 0.5): passed");
  EXPECT_NE(r[3].message.find("margin 1, stated 0.5): passed"), std::string::npos) << r[3].message;  // 40 - 19 - 20
  EXPECT_NE(r[4].message.find("margin 0.009, stated 0.001): passed"), std::string::npos) << r[4].message;
  // A margin alone, or one that is not positive, is an error with the gate's line.
  const std::string message = InputErrorOf([&] {
    Parse(dir, "gates:\n  - {figure: recall, min: 0.9, margin: 0}\n  - {figure: recall, max_drop: 0.1, margin: 0.1}\n");
  });
  EXPECT_NE(message.find("gates.yaml:2"), std::string::npos) << message;
  EXPECT_NE(message.find("margin 0: expected a positive number"), std::string::npos) << message;
  EXPECT_NE(message.find("margin goes with min, max or beats"), std::string::npos) << message;
}

TEST(GatesTest, AGateThatCannotFitTheRunIsAnErrorBeforeIt) {
  const ScratchDir dir;
  const GateFile file = Parse(dir, "gates:\n  - {figure: changed.psnr_db, mode: paper, beats: past_only}\n"
                                   "  - {figure: recall, max_drop: 0.01}\n  - {figure: changed.psnr_db, beats: past_only}\n");
  RunFacts run{"", "probe", {"zero-crossing"}, false, "xtion", 10, nullptr};
  const std::string message = InputErrorOf([&] { CheckGatesFit(file, {run}, ""); });
  EXPECT_NE(message.find("mode paper, which this run does not evaluate"), std::string::npos) << message;
  EXPECT_NE(message.find("changed.psnr_db.pipeline can never be evaluated in this run: scene \"probe\" does not change"),
            std::string::npos) << message;
  EXPECT_NE(message.find("max_drop compares with a baseline run; give --baseline"), std::string::npos) << message;
  nlohmann::json other = Eval(0.99, nullptr);
  other["scene"] = "elsewhere";
  other["sensor"] = "perfect";
  other["frames"] = 20;
  const GateFile drop = Parse(dir, "gates:\n  - {figure: recall, max_drop: 0.01}\n");
  run.baseline = &other;
  const std::string baseline = InputErrorOf([&] { CheckGatesFit(drop, {run}, "base.json"); });
  for (const char* text : {"--baseline: a run of scene \"elsewhere\"", "made with the perfect sensor; this run uses xtion",
                           "--baseline: 20 frames; this run evaluates 10"}) {
    EXPECT_NE(baseline.find(text), std::string::npos) << text << " in\n" << baseline;
  }
  const nlohmann::json same = Eval(0.99, nullptr);
  run.baseline = &same;
  EXPECT_EQ(InputErrorOf([&] { CheckGatesFit(drop, {run}, "base.json"); }), "");
}

TEST(GatesTest, AGateIsAboutTheRunsOfItsSceneAndSensor) {
  const ScratchDir dir;
  // Two runs of a sweep: the scene probe with the xtion sensor in zero-crossing mode, and
  // with the perfect sensor in paper mode; the second has no baseline line.
  const nlohmann::json base = Eval(0.99, nullptr);
  std::vector<RunFacts> runs = {{"probe|xtion|1|zero-crossing|1", "probe", {"zero-crossing"}, true, "xtion", 10, &base},
                                {"probe|perfect|1|paper|1", "probe", {"paper"}, true, "perfect", 10, nullptr}};
  const GateFile good = Parse(dir, "gates:\n  - {figure: recall, min: 0.9, sensor: xtion, mode: zero-crossing}\n"
                                   "  - {figure: recall, min: 0.9, mode: paper, scene: probe}\n"
                                   "  - {figure: recall, max_drop: 0.01, sensor: xtion}\n"
                                   "  - {figure: recall, min: 0.9, scene: elsewhere}\n");
  EXPECT_EQ(InputErrorOf([&] { CheckGatesFit(good, runs, "base.jsonl"); }), "");
  const GateFile bad = Parse(dir, "gates:\n  - {figure: recall, min: 0.9, sensor: perfect, mode: zero-crossing}\n"
                                  "  - {figure: recall, max_drop: 0.01, mode: paper}\n");
  const std::string message = InputErrorOf([&] { CheckGatesFit(bad, runs, "base.jsonl"); });
  for (const char* text : {"gates.yaml:2: the gate is on mode zero-crossing, which no run of its scene and sensor evaluates",
                           "gates.yaml:3: max_drop compares with a baseline run; run \"probe|perfect|1|paper|1\" is not in "
                           "base.jsonl"}) {
    EXPECT_NE(message.find(text), std::string::npos) << text << " in\n" << message;
  }
  // A run another shard does counts for the modes, but its baseline is that shard's business.
  runs[1].checked = false;
  const std::string other_shard = InputErrorOf([&] { CheckGatesFit(bad, runs, "base.jsonl"); });
  EXPECT_EQ(other_shard.find("is not in base.jsonl"), std::string::npos) << other_shard;
  EXPECT_NE(other_shard.find("which no run of its scene and sensor evaluates"), std::string::npos) << other_shard;
  // A file with no gate about the run is an error before it.
  const GateFile elsewhere = Parse(dir, "gates:\n  - {figure: recall, min: 0.9, scene: elsewhere}\n"
                                        "  - {figure: recall, min: 0.9, sensor: perfect}\n");
  EXPECT_NE(InputErrorOf([&] { CheckGatesFit(elsewhere, {runs[0]}, ""); })
                .find("no gate is about this run's scene and sensor: \"probe\" (xtion)"),
            std::string::npos);
  // After the run, a gate on another sensor, or on a mode the run did not evaluate (a
  // sweep's run of another mode), does not apply.
  const GateFile on_perfect = Parse(dir, "gates:\n  - {figure: recall, min: 2, sensor: perfect}\n"
                                         "  - {figure: recall, min: 0.9, sensor: xtion}\n"
                                         "  - {figure: recall, min: 2, mode: paper}\n");
  const std::vector<GateResult> r = CheckGates(on_perfect, Eval(0.99, nullptr), nullptr);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_TRUE(r[0].passed) << r[0].message;
}

TEST(GatesTest, JUnitAndMarkdownHaveACaseAndARowPerGate) {
  const ScratchDir dir;
  const GateFile file = Parse(dir, "gates:\n  - {figure: precision, min: 0.995}\n  - {figure: recall, min: 0.999}\n");
  const std::vector<GateResult> r = CheckGates(file, Eval(0.99, 25.0), nullptr);
  const std::string xml = GatesJUnitXml({{"probe <gates>", r}});
  EXPECT_EQ(xml.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>", 0), 0u);
  EXPECT_NE(xml.find("<testsuite name=\"probe &lt;gates&gt;\" tests=\"2\" failures=\"1\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("<testcase classname=\"halfdr.gates\" name=\"zero-crossing precision &gt;= 0.995\""), std::string::npos);
  EXPECT_NE(xml.find("<failure message=\"zero-crossing recall = 0.99 (gate &gt;= 0.999, margin -0.009): FAILED\">"),
            std::string::npos) << xml;
  const std::string md = GatesMarkdown({{"probe", r}}, "probe");
  EXPECT_NE(md.find("### probe: 1 of 2 gates failed"), std::string::npos) << md;
  EXPECT_NE(md.find("| zero-crossing recall >= 0.999 | 0.99 | **FAILED** | gate >= 0.999, margin -0.009 |"), std::string::npos)
      << md;
  // Several runs (a sweep): a suite per run, and a run column whose "|" does not end the cell.
  const std::string sweep_xml = GatesJUnitXml({{"probe|xtion", r}, {"probe|perfect", {r[0]}}});
  EXPECT_NE(sweep_xml.find("<testsuite name=\"probe|perfect\" tests=\"1\" failures=\"0\""), std::string::npos) << sweep_xml;
  const std::string sweep_md = GatesMarkdown({{"probe|xtion", r}, {"probe|perfect", {r[0]}}}, "sweep");
  EXPECT_NE(sweep_md.find("### sweep: 1 of 3 gates failed\n\n| run | gate | value | result | detail |\n|---|---|---|---|---|\n"),
            std::string::npos) << sweep_md;
  EXPECT_NE(sweep_md.find("| probe\\|perfect | zero-crossing precision >= 0.995 | 0.996 | passed |"), std::string::npos)
      << sweep_md;
}

}  // namespace
}  // namespace halfdr
