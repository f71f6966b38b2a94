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

// Registers --past COLOR[,DEPTH] on `command` (`what` ends its help text).
void AddPastOption(CLI::App* command, std::vector<std::string>* files, const std::string& what);
// Reads the past view given with --past: the color (BGR) and, when a second file is given,
// the depth (a 16-bit PNG in millimetres of the color's size). Empty for no files. Throws
// InputError naming the file when it cannot be read or does not fit.
RgbdView ReadPastViewOption(const std::vector<std::string>& files);

// Opens the sensors or recordings. `robot` is needed for --joints; `past` may be empty.
// Throws InputError for bad options, with the option and value named.
std::unique_ptr<LiveFrameSource> OpenLiveInput(const LiveInputOptions& options, const RobotModel* robot,
                                               const RgbdView& past);

}  // namespace halfdr::cli
