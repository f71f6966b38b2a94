#pragma once

// What `halfdr run` and `halfdr serve` read frames from: a dataset, a scene simulated
// in-process, or sensors through OpenNI2; with the robot model and the past image.

#include <memory>

#include <CLI/CLI.hpp>

#include "commands.h"
#include "halfdr/input/frame_source.h"
#include "halfdr/input/openni2_source.h"
#include "halfdr/robot/robot_model.h"
#include "halfdr/sim/scene/scene.h"

namespace halfdr::cli {

// Registers --input, --scene, the live options (--driver ...), --frames, the pipeline's
// options, --past and --use-masks on `command`.
void AddRunInputOptions(CLI::App* command, RunOptions* options);

// Throws InputError for the combinations `run` and `serve` refuse (input given twice or
// not at all, live options without --driver, ...); `command` begins the first messages.
void CheckRunInputOptions(const RunOptions& options, const std::string& command);

struct RunInput {
  std::unique_ptr<sim::Scene> scene;     // with --scene
  std::unique_ptr<RobotModel> robot;     // null with --use-masks
  std::unique_ptr<FrameSource> source;
  LiveFrameSource* live = nullptr;       // the source, when it is live
  RgbdView past;                         // the past view; its images empty when none
};

// Opens what the options name. Throws InputError naming the file or option that is wrong.
RunInput OpenRunInput(const RunOptions& options);

}  // namespace halfdr::cli
