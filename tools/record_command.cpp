// halfdr record: the rig's sensors read through OpenNI2 (live, or .oni recordings) written as
// a dataset directory, the format `halfdr render` writes, optionally with one .oni file
// per sensor. Ctrl-C or SIGTERM ends the recording after the frame being written: every
// frame written is complete and the dataset stays readable.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>


#include "cli_checks.h"
#include "commands.h"
#include "halfdr/input/dataset.h"
#include "halfdr/input/openni2_recorder.h"
#include "halfdr/common/error.h"
#include "live_input.h"
#include "stop_signals.h"

namespace halfdr::cli {

namespace {

struct RecordOptions {
  LiveInputOptions input;
  std::string out;
  bool oni = false;
  std::vector<std::string> past;
  int count = 0;
  bool overwrite = false;
};

// The dataset.yaml facts of a recording: the driver, 30 Hz, the joints when given, every
// rig camera's color and depth.
DatasetInfo RecordedInfo(const LiveInputOptions& in, const RobotModel& robot, const Rig& rig) {
  DatasetInfo info;
  info.scene = "recorded with --driver " + in.driver;
  info.rate_hz = 30;
  if (!in.joints.empty()) info.joint_names = robot.position_names();
  for (CameraRole role : kCameraRoles) {
    if (!rig.has(role)) continue;
    info.images.push_back(std::string(ToString(role)) + "_color");
    info.images.push_back(std::string(ToString(role)) + "_depth");
  }
  return info;
}

void RunRecord(const RecordOptions& options) {
  // From the start, so that a signal while the sensors open stops the recording too.
  const StopOnSignals stop_early;
  const LiveInputOptions& in = options.input;
  if (options.oni && in.driver != "openni2") throw InputError("--oni: only with --driver openni2 (the input is already .oni)");
  const RgbdView past = ReadPastViewOption(options.past);
  std::unique_ptr<RobotModel> robot = std::make_unique<RobotModel>(RobotModel::Load(LiveRobotPath(in)));

  if (in.rig.empty()) throw InputError("--driver " + in.driver + ": give the sensors' rig file with --rig FILE");
  const Rig rig = Rig::Load(in.rig);
  DatasetWriter writer(options.out, rig, robot->urdf_path(), RecordedInfo(in, *robot, rig), options.overwrite);
  if (past.present()) writer.WritePastView(past);

  std::unique_ptr<LiveFrameSource> source = OpenLiveInput(in, robot.get(), past);
  // A signal stops the recording after the frame being written (the source hands out
  // no more, not even what waits in its queue).
  std::optional<StopOnSignals> stop_on_signals;
  stop_on_signals.emplace(source.get());
  const auto print_messages = [&] {
    for (const std::string& m : source->TakeMessages()) std::fprintf(stderr, "halfdr: %s\n", m.c_str());
  };
  Triplet triplet;
  std::string lost;
  while ((options.count == 0 || writer.frames_written() < options.count) && !StopOnSignals::stopped() &&
         source->Next(&triplet)) {
    print_messages();
    for (CameraRole role : kCameraRoles) {
      if (rig.has(role) && !triplet.views[role].present()) lost = ToString(role);
    }
    if (!lost.empty()) break;
    std::vector<std::pair<std::string, const cv::Mat*>> images;
    for (CameraRole role : kCameraRoles) {
      if (!rig.has(role)) continue;
      const RgbdView& view = triplet.views[role];
      images.emplace_back(std::string(ToString(role)) + "_color", &view.color_bgr);
      images.emplace_back(std::string(ToString(role)) + "_depth", &view.depth_mm);
    }
    writer.WriteFrame(FrameRecord{triplet.index, triplet.timestamp_us, triplet.q}, images);
  }
  print_messages();
  std::fprintf(stderr, "%s", source->Report().c_str());
  const std::string summary = std::to_string(writer.frames_written()) + " complete frames in " + options.out;
  if (!lost.empty()) {
    throw InputError("record: the " + lost + " sensor has gone; the recording stopped with " + summary);
  }
  std::printf("%s%s\n", StopOnSignals::stopped() ? "stopped: " : "", summary.c_str());
  if (options.oni && writer.frames_written() > 0) {
    // In the same OpenNI2 session: shutting OpenNI2 down and starting it again in one
    // process is not reliable.
    stop_on_signals.reset();
    WriteOniRecordings(options.out, options.out);
    std::string files;
    for (CameraRole role : kCameraRoles) {
      if (rig.has(role)) files += std::string(files.empty() ? "" : ", ") + ToString(role) + ".oni";
    }
    std::printf("wrote %s in %s\n", files.c_str(), options.out.c_str());
  }
}

}  // namespace

void AddRecordCommand(CLI::App& app) {
  auto options = std::make_shared<RecordOptions>();
  CLI::App* record = app.add_subcommand(
      "record", "Record the rig's sensors read through OpenNI2 (or play .oni recordings back) into a dataset directory");
  AddLiveInputOptions(record, &options->input);
  record->get_option("--driver")->required();
  record->add_option("--out", options->out, "Output dataset directory")->required();
  record->add_flag("--oni", options->oni, "Also write one .oni file per sensor into --out, through OpenNI2's recorder, once the frames are in");
  AddPastOption(record, &options->past, "kept with the dataset");
  record->add_option("--count", options->count, "Stop after this many frames (default: until the input ends or Ctrl-C)")
      ->check(AtLeast(0, true));
  record->add_flag("--overwrite", options->overwrite, "Replace a dataset already in --out");
  record->callback([options] { RunRecord(*options); });
}

}  // namespace halfdr::cli
