#include "run_input.h"

#include <cstdio>

#include "halfdr/common/error.h"
#include "halfdr/sim/render/simulator_frame_source.h"
#include "frame_range.h"
#include "live_input.h"
#include "pipeline_options.h"

namespace halfdr::cli {

void AddRunInputOptions(CLI::App* command, RunOptions* options) {
  auto* input = command->add_option("--input", options->input, "Dataset directory (written by halfdr render)");
  auto* scene = command->add_option("--scene", options->scene, "Scene file, simulated in-process instead of --input");
  input->excludes(scene);
  AddLiveInputOptions(command, &options->live);
  command->get_option("--driver")->excludes(input)->excludes(scene);
  command->add_option("--frames", options->frames, "With --scene: frames A:B (A to B-1), A: or A; default all");
  AddPipelineOptions(command, &options->pipeline, "Hidden-area mode: paper or zero-crossing (default zero-crossing)");
  AddPastOption(command, &options->past, "default the dataset's");
  command->add_flag("--use-masks", options->use_masks, "Take the arm masks from the dataset instead of the robot model");
}

void CheckRunInputOptions(const RunOptions& options, const std::string& command) {
  const bool live = options.live.live();
  if (!live && options.input.empty() == options.scene.empty()) {
    throw InputError(command + ": give --input DATASET, --scene FILE or --driver openni2|oni");
  }
  if (!live && (!options.live.rig.empty() || !options.live.joints.empty() || !options.live.robot.empty() ||
                !options.live.uris.empty() || !options.live.files.empty())) {
    throw InputError("--rig, --robot, --joints, --uris and --files go with --driver openni2|oni");
  }
  if (live && options.live.joints.empty()) {
    throw InputError("--driver " + options.live.driver +
                     ": give the arm's joint states with --joints ORBIT_FILE, or --joints - for lines on standard input");
  }
  if (!options.frames.empty() && options.scene.empty()) throw InputError("--frames: only with --scene");
  if (live && options.use_masks) throw InputError("--use-masks: only with --input (live sensors bring no arm masks)");
  if (options.pipeline.mode == "all") throw InputError(command + ": --mode all: expected paper or zero-crossing (all is for eval)");
}

RunInput OpenRunInput(const RunOptions& options) {
  RunInput in;
  in.past = ReadPastViewOption(options.past);
  if (options.live.live()) {
    in.robot = std::make_unique<RobotModel>(RobotModel::Load(LiveRobotPath(options.live)));
    auto opened = OpenLiveInput(options.live, in.robot.get(), in.past);
    in.live = opened.get();
    in.source = std::move(opened);
  } else if (!options.input.empty()) {
    auto dataset = std::make_unique<DatasetFrameSource>(options.input, options.use_masks);
    for (const std::string& warning : dataset->reader().warnings()) std::fprintf(stderr, "halfdr: warning: %s\n", warning.c_str());
    in.source = std::move(dataset);
  } else {
    in.scene = std::make_unique<sim::Scene>(sim::Scene::Load(options.scene));
    const FrameRange range = ParseFrames(options.frames, in.scene->orbit.num_frames());
    in.source = std::make_unique<sim::SimulatorFrameSource>(*in.scene, range.begin, range.end);
  }
  if (!in.robot) in.robot = LoadSourceRobot(in.source->urdf_path(), options.use_masks, options.input, "run");
  // Without a past image the pixels no side camera sees stay black (the pipeline notes it).
  if (!in.past.present() && in.live == nullptr) in.past = in.source->PastView();
  return in;
}

}  // namespace halfdr::cli
