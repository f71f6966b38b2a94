#pragma once

// The options `halfdr run` and `halfdr record` share for sensors read through OpenNI2:
// --driver openni2 (live devices) or oni (three recordings), the rig, the robot, the
// joint-state source and the skew.

#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "halfdr/input/openni2_source.h"
#include "halfdr/robot/robot_model.h"

namespace halfdr::cli {

struct LiveInputOptions {
  std::string driver;             // "", "openni2" or "oni"
  std::vector<std::string> uris;  // openni2: L,C,R
  std::vector<std::string> files; // oni: L,C,R
  std::string rig;
  std::string robot;              // URDF; default the shipped HP3J
  std::string joints;             // an orbit file, or "-" for lines on standard input
  double max_skew_ms = 17;
  bool live() const { return !driver.empty(); }
};

// Registers --driver, --uris, --files, --rig, --robot, --joints and --max-skew-ms.
void AddLiveInputOptions(CLI::App* command, LiveInputOptions* options);

// The robot the options name (the shipped HP3J by default).
std::filesystem::path LiveRobotPath(const LiveInputOptions& options);

// Reads a past image given with --past (BGR); empty for an empty path. Throws InputError
// naming the file when it cannot be read.
cv::Mat ReadPastImageOption(const std::string& path);

// Opens the sensors or recordings. `robot` is needed for --joints; `past` may be empty.
// Throws InputError for bad options, with the option and value named.
std::unique_ptr<LiveFrameSource> OpenLiveInput(const LiveInputOptions& options, const RobotModel* robot,
                                               const cv::Mat& past_bgr);

}  // namespace halfdr::cli
