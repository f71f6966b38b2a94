#include "live_input.h"

#include <cctype>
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
  command->add_option("--uris", options->uris,
                      "openni2: the devices' URIs, one per rig camera left to right (a one-sided rig: two); default the "
                      "rig file's uri or serial")
      ->delimiter(',')->expected(1, 3)->type_name("L,C,R");
  command->add_option("--files", options->files,
                      "oni: the recordings, one .oni per rig camera left to right (a one-sided rig: C,R or L,C)")
      ->delimiter(',')->expected(1, 3)->type_name("L,C,R");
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

namespace {

// The rig's cameras, left to right: "left, center, right" or "center, right".
std::vector<CameraRole> RigRoles(const Rig& rig) {
  std::vector<CameraRole> roles;
  for (CameraRole role : kCameraRoles) {
    if (rig.has(role)) roles.push_back(role);
  }
  return roles;
}

// `given` (one per rig camera, left to right) by camera; throws naming the option when
// their number is not the rig's. A one-sided rig takes two: the sensors are its cameras.
PerCamera<std::string> PerRigCamera(const std::vector<std::string>& given, const Rig& rig, const std::string& rig_file,
                                    const std::string& option) {
  const std::vector<CameraRole> roles = RigRoles(rig);
  if (given.size() != roles.size()) {
    std::string names, example;
    for (CameraRole role : roles) {
      names += std::string(names.empty() ? "" : ", ") + ToString(role);
      std::string upper = ToString(role);
      for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      example += (example.empty() ? "" : ",") + upper + (option == "--files" ? ".oni" : "");
    }
    throw InputError(option + ": " + std::to_string(given.size()) + " given; the rig (" + rig_file +
                     ") has " + std::to_string(roles.size()) + " cameras (" + names + "): give " + option + " " + example);
  }
  PerCamera<std::string> out;
  for (std::size_t i = 0; i < roles.size(); ++i) out[roles[i]] = given[i];
  return out;
}

}  // namespace

std::unique_ptr<LiveFrameSource> OpenLiveInput(const LiveInputOptions& options, const RobotModel* robot,
                                               const RgbdView& past) {
  OpenNi2Options o;
  if (options.rig.empty()) throw InputError("--driver " + options.driver + ": give the sensors' rig file with --rig FILE");
  // A one-sided rig (the center and one side) opens two sensors; a rig without a side is
  // refused by Rig::Load.
  o.rig = Rig::Load(options.rig);
  o.urdf = LiveRobotPath(options);
  o.past = past;
  o.max_skew_us = static_cast<std::int64_t>(options.max_skew_ms * 1000.0);
  if (options.driver == "oni") {
    if (options.files.empty()) throw InputError("--driver oni: give the recordings with --files, one .oni per rig camera");
    if (!options.uris.empty()) throw InputError("--uris: only with --driver openni2 (recordings are given with --files)");
    o.input = OpenNi2Options::Input::kFiles;
    o.files = PerRigCamera(options.files, o.rig, options.rig, "--files");
  } else {
    if (!options.files.empty()) throw InputError("--files: only with --driver oni (live devices are given with --uris)");
    if (!options.uris.empty()) o.uris = PerRigCamera(options.uris, o.rig, options.rig, "--uris");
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
