#pragma once

// Accuracy gates for a user's CI: a YAML file of thresholds on the evaluation's figures,
// checked on eval's JSON, optionally against a baseline run; the results as lines, JUnit
// XML and a Markdown table. docs/commands.md, "halfdr gate".
//
//   gates:
//     - {figure: precision, mode: zero-crossing, min: 0.995}
//     - {figure: psnr_db_by_true_class.pipeline.a_left_only, min: 27.5}
//     - {figure: psnr_db, beats: inpaint, by: 10}        # dB above the baseline method
//     - {figure: recall, max_drop: 0.005}                # with a baseline run
//     - {figure: flicker.levels, max: 1.0, scene: paper_debris}
//     - {figure: class_c_detection, min: 0.95, undefined_ok: "no class c in this scene"}
//     - {figure: changed.psnr_db, beats: past_only, scene: block_falls, sensor: xtion}
//     - {figure: precision, min: 0.9944, margin: 0.0011}  # the threshold's stated distance
//                                                         # below the value it was set from
//     - {figure: precision, min: 0.99, pool: tower}       # a sweep's runs pooled: every
//                                                         # frame's pixels of one kind (all: every run)

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "halfdr/eval/figure_text.h"

namespace halfdr {

struct Gate {
  std::string where;   // "gates.yaml:4", for messages
  std::string figure;  // a dotted path into a mode's figures; "psnr_db" is "psnr_db.pipeline"
  std::string mode;    // empty: every mode evaluated
  std::string scene;   // empty: any scene
  std::string sensor;  // empty: any sensor (the eval JSON's "sensor": perfect, xtion)
  std::optional<double> min, max;
  std::string beats;  // a baseline method (past_only, homography, inpaint): the figure, a PSNR,
  double by = 0;      // at least `by` above that method's
  std::optional<double> max_drop, max_drop_relative;  // against the baseline run
  std::string undefined_ok;  // why the figure may be undefined; empty: an undefined figure fails
  // The margin the threshold (min, max or by) was set to keep from the measured value, in
  // the figure's units; the results say how much of it the run leaves, and "thin" where the
  // run comes nearer the threshold than this. Not a threshold itself.
  std::optional<double> margin;
  // In a sweep: the gate is on the figures pooled over the runs of this group (a generated
  // scene's kind, or a scene's name; "all": every run), not on each run. Only figures made
  // of pixel counts pool (kPoolableFigures).
  std::string pool;
};

// The figures a pooled gate takes: ratios of pixel counts, which pool by adding the counts.
inline constexpr const char* kPoolableFigures[] = {"precision", "recall", "class_c_detection"};

struct GateFile {
  std::string file;
  std::vector<Gate> gates;
  // Throws InputError listing every problem with file and line: an unknown key, figure,
  // mode or baseline method, a gate with nothing to check, max_drop without a baseline.
  static GateFile Load(const std::filesystem::path& path);
};

// Whether the gate applies to a run of this scene and sensor (its mode aside). A pooled
// gate applies to no single run.
bool GateApplies(const Gate& gate, const std::string& scene, const std::string& sensor);

// What a run is, for the checks before it starts.
struct RunFacts {
  std::string id;  // the run's name in messages (a sweep's run id); empty for a lone eval
  std::string scene;
  std::vector<std::string> modes;  // the modes that will run
  bool changes = true;             // whether a changed region can exist (false: a static scene)
  std::string sensor;              // "" when unknown
  int frames = 0;                  // 0 when unknown
  const nlohmann::json* baseline = nullptr;  // the run's baseline (an eval JSON); null: none
  // false: a run another job does (a sweep's other shards), which counts only for the
  // modes its gates are about.
  bool checked = true;
};

// The problems before the runs start: a gate whose mode none of the runs it is about (its
// scene and sensor) evaluates; a gate on the changed region of a run of a static scene;
// no gate about any run; a baseline from another scene, sensor or frame count; a max_drop
// gate on a run without a baseline (`baseline_file`, as given, is empty when none was).
// A gate about none of the runs (another scene or sensor) is not a problem here: a gate
// file may serve several scenes. Throws InputError listing them.
void CheckGatesFit(const GateFile& gates, const std::vector<RunFacts>& runs, const std::string& baseline_file);

struct GateResult {
  std::string name;         // "zero-crossing precision >= 0.995"
  std::string where;        // the gate's file and line
  FigureValue value;
  std::optional<FigureValue> reference;  // the baseline's value or the beaten method's
  bool passed = false;
  std::string message;      // one line: figure, value, threshold, margin (or why it failed)
};

// Checks every gate that applies to the evaluation's scene (eval's JSON, with its "modes");
// on a sweep's pooled figures (with "pool": the group), the pooled gates of that group.
std::vector<GateResult> CheckGates(const GateFile& gates, const nlohmann::json& eval, const nlohmann::json* baseline);

// The gates' results of one run.
struct GateSuite {
  std::string name;  // "halfdr gates: paper_debris", or a sweep's run id
  std::vector<GateResult> results;
};

// JUnit XML: a test suite per run, a test case per gate, a <failure> for each failed one.
std::string GatesJUnitXml(const std::vector<GateSuite>& suites);
// A Markdown table: gate, value, result, detail (threshold, margin); with a run column when
// there are several runs.
std::string GatesMarkdown(const std::vector<GateSuite>& suites, const std::string& title);

// The exit status of `halfdr eval --gate` (and sweep, gate) when a gate fails (1 is bad input, 2 a usage error).
inline constexpr int kGateFailedStatus = 3;

}  // namespace halfdr
