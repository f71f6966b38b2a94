#pragma once

// The subcommands of the halfdr command line. Each Add*Command registers its options on
// the parent app; the callback runs the command and throws halfdr::InputError on bad
// input, which main turns into one message and a non-zero exit.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "gate_output.h"
#include "live_input.h"
#include "pipeline_options.h"

namespace halfdr::cli {

// A file shipped with halfdr (robots/, scenes/), found from HALFDR_DATA_DIR when set, else
// from the source tree this binary was built from.
std::filesystem::path DataPath(const std::string& relative);

// What `halfdr run` does, for the commands that build on it (demo).
struct RunOptions {
  std::string input;  // a dataset directory, or
  std::string scene;  // a scene file simulated in-process
  std::string frames; // with scene: the orbit frames, as --frames takes them
  std::string out;
  PipelineOptions pipeline;  // --params, --mode, --alpha, --margin-px, ...
  std::vector<std::string> past;  // --past COLOR[,DEPTH]
  bool use_masks = false;
  std::string video;
  LiveInputOptions live;  // --driver: sensors through OpenNI2 instead of --input or --scene
  bool view = false;      // show the half-DR image in a window
};
void RunHalfDr(const RunOptions& options);

// What `halfdr eval` does, for the demo and the sweep.
struct EvalOptions {
  std::string scene;
  std::string dataset;
  std::string frames;
  int every = 1;
  PipelineOptions pipeline;  // --mode: paper, zero-crossing or all (the default)
  std::string json;
  std::string report;
  int report_frames = 4;
  // With --scene: replace the scene's sensor model by a preset, scale its noise, or seed it.
  std::string sensor;
  std::optional<double> noise_level;
  std::optional<std::uint64_t> seed;
  // With --scene: simulate with this rig instead of the scene's. And for any truth: the
  // pipeline runs with this rig (a calibration to test) while the images come from the true one.
  std::string rig;
  std::string pipeline_rig;
  // With --dataset: the dataset's arm masks for the pipeline; ignore its truth classes and
  // recompute them by reprojection, within this many pixels of disparity.
  bool use_masks = false;
  bool recompute_classes = false;
  double truth_tolerance_px = 1.0;
  bool baselines = true;  // off with --no-baselines
  GateOptions gates;      // --gate, --baseline, --junit, --summary
  bool progress = true;  // the progress line on stderr
};
// Evaluate, then the summary table, the JSON file and the report.
void RunEval(const EvalOptions& options);

void AddRobotCommand(CLI::App& app);
void AddRigCommand(CLI::App& app);
void AddOrbitCommand(CLI::App& app);
void AddDemoCommand(CLI::App& app);
void AddRenderCommand(CLI::App& app);
void AddRunCommand(CLI::App& app);
void AddServeCommand(CLI::App& app);
void AddViewCommand(CLI::App& app);
void AddGateCommand(CLI::App& app);
void AddRecordCommand(CLI::App& app);
void AddEvalCommand(CLI::App& app);
void AddBenchCommand(CLI::App& app);
void AddSceneCommand(CLI::App& app);
void AddTextureCommand(CLI::App& app);
void AddSensorCommand(CLI::App& app);
void AddSweepCommand(CLI::App& app);
void AddReportCommand(CLI::App& app);
void AddImportCommand(CLI::App& app);
void AddCalibrateCommand(CLI::App& app);

}  // namespace halfdr::cli
