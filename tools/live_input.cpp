#include "live_input.h"

#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "cli_checks.h"
#include "commands.h"
#include "halfdr/common/error.h"
#include "halfdr/robot/joint_state.h"
#include "halfdr/geometry/rig.h"
#include "halfdr/robot/trajectory.h"

namespace halfdr::cli {

void AddLiveInputOptions(CLI::App* command, LiveInputOptions* options) {
  command->add_option("--driver", options->driver, "Sensors through OpenNI2: openni2 (live devices) or oni (recordings)")
      ->check(CLI::IsMember({"openni2", "oni"}));
  command->add_option("--uris", options->uris, "openni2: the devices' URIs LEFT,CENTER,RIGHT (default: the rig file's uri or serial)")
      ->delimiter(',')->expected(3);
  command->add_option("--files", options->files, "oni: the recordings LEFT.oni,CENTER.oni,RIGHT.oni")->delimiter(',')->expected(3);
  command->add_option("--rig", options->rig, "Rig file of the sensors (with --driver)");
  command->add_option("--robot", options->robot, "The robot's URDF (with --driver; default the shipped HP3J)");
  command->add_option("--joints", options->joints,
                      "Joint states (with --driver): an orbit file, or - for lines \"t_s q1_deg ... qN_deg\" on standard input");
  command->add_option("--max-skew-ms", options->max_skew_ms, "Largest time between the frames of one triplet")
      ->capture_default_str()->check(AtLeast(0));
}

void AddPastOption(CLI::App* command, std::vector<std::string>* files, const std::string& what) {
  command->add_option("--past", *files, "The past view, center camera without the arm: a color image and, after a comma, its depth "
                                        "(16-bit PNG, millimetres); " + what)
      ->expected(1, 2)->delimiter(',')->type_name("COLOR[,DEPTH]");
}

RgbdView ReadPastViewOption(const std::vector<std::string>& files) {
  if (files.empty()) return RgbdView{};
  HALFDR_CHECK(files.size() <= 2);
  try {
    return ReadPastView(files[0], files.size() == 2 ? std::filesystem::path(files[1]) : std::filesystem::path());
  } catch (const InputError& e) {
    throw InputError(std::string("--past ") + e.what());
  }
}

std::filesystem::path LiveRobotPath(const LiveInputOptions& options) {
  return options.robot.empty() ? DataPath("robots/hp3j/hp3j.urdf") : std::filesystem::path(options.robot);
}

std::unique_ptr<LiveFrameSource> OpenLiveInput(const LiveInputOptions& options, const RobotModel* robot,
                                               const RgbdView& past) {
  OpenNi2Options o;
  if (options.rig.empty()) throw InputError("--driver " + options.driver + ": give the sensors' rig file with --rig FILE");
  o.rig = Rig::Load(options.rig);
  for (CameraRole side : kSideRoles) {
    if (!o.rig.has(side)) {
      throw InputError(options.rig + ": has no " + ToString(side) +
                       " camera; live input opens three sensors (a sensor that does not answer is left out at run time)");
    }
  }
  o.urdf = LiveRobotPath(options);
  o.past = past;
  o.max_skew_us = static_cast<std::int64_t>(options.max_skew_ms * 1000.0);
  if (options.driver == "oni") {
    if (options.files.size() != 3) throw InputError("--driver oni: give the three recordings with --files LEFT.oni,CENTER.oni,RIGHT.oni");
    if (!options.uris.empty()) throw InputError("--uris: only with --driver openni2 (recordings are given with --files)");
    o.input = OpenNi2Options::Input::kFiles;
    for (CameraRole role : kCameraRoles) o.files[role] = options.files[static_cast<std::size_t>(role)];
  } else {
    if (!options.files.empty()) throw InputError("--files: only with --driver oni (live devices are given with --uris)");
    if (!options.uris.empty()) {
      for (CameraRole role : kCameraRoles) o.uris[role] = options.uris[static_cast<std::size_t>(role)];
    }
  }
  std::unique_ptr<JointStateSource> joints;
  if (!options.joints.empty()) {
    HALFDR_CHECK(robot != nullptr);
    if (options.joints == "-") {
      joints = std::make_unique<StreamJointSource>(std::cin, "standard input", robot->position_names());
    } else {
      joints = std::make_unique<TrajectoryJointSource>(JointTrajectory::Load(options.joints), *robot, options.joints);
    }
  }
  return OpenOpenNi2Source(o, std::move(joints));
}

}  // namespace halfdr::cli
