#pragma once

// The rig's RGB-D sensors through OpenNI2 as a frame source: live devices (ASUS Xtion Pro
// Live, or any device an OpenNI2 driver offers, halfdr's simulated sensors among them) or
// .oni recordings played back frame by frame. Three sensors, or two for a one-sided rig
// (the center and one side, rig.h): the camera the rig lacks has no sensor and its views
// stay empty, as after a side sensor's disconnection.
//
// Live: each sensor's device is found by the URI given, else the rig file's `uri`, else
// by the rig file's `serial` among the enumerated devices. Depth is 1 mm and color RGB888,
// both at the rig camera's size and 30 Hz, depth registered to color. Frames are read on a
// thread of their own and assembled by timestamp (triplet_assembler.h); a side sensor
// that disconnects leaves the other two running (one-side mode), the center sensor's
// disconnection ends the input.
//
// Playback: each recording's record headers are read first (oni_file.h), which refuses a
// damaged file before OpenNI2 opens it. OpenNI2's manual speed (-1) hands out one frame
// per read, so every recorded frame is read; the end is found by counting the frames the
// records hold, since the player does not signal it. The player numbers the frames 1..N;
// each frame gets the number its record holds instead. OpenNI2's recorder starts every
// stream's timestamps and frame numbers afresh, so a recording made by halfdr
// (openni2_recorder.h) keeps the sensor's clock and frame numbers in a file beside each
// .oni (NAME.oni.clock.yaml); playback puts them back from it. Report() begins with a line
// per recording and stream: its frames, their timestamps, and the frames missing in the
// recording as its records show them.
//
// Everything OpenNI2 is behind OpenOpenNi2Source: built without OpenNI2 it throws an
// InputError saying how to enable it.

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "halfdr/input/frame_source.h"
#include "halfdr/robot/joint_state.h"
#include "halfdr/geometry/rig.h"

namespace halfdr {

struct OpenNi2Options {
  enum class Input { kDevices, kFiles };
  Input input = Input::kDevices;
  PerCamera<std::string> uris;   // kDevices: one for each rig camera, or none
  PerCamera<std::string> files;  // kFiles: a .oni recording for each rig camera
  Rig rig;                       // its cameras are the sensors read
  std::filesystem::path urdf;
  Eigen::Isometry3d X_WBase = Eigen::Isometry3d::Identity();
  RgbdView past;  // the past view (color and depth), each may be empty
  // Frames farther apart than this from the center depth frame are not one triplet. Half
  // the 30 Hz frame period: unsynchronized sensors always have a frame that close.
  std::int64_t max_skew_us = 17000;
  // This many center frames in a row without a triplet end the input with an error.
  int unmatched_limit = 30;
  // kDevices: no frame from any sensor for this long ends the input with an error.
  double stall_s = 3.0;
  // kDevices: triplets waiting for the consumer beyond this are dropped (oldest first)
  // and counted, so that a slow consumer stays live.
  std::size_t max_waiting_triplets = 90;
};

class LiveFrameSource : public FrameSource {
 public:
  // Makes Next() return false soon; safe to call from a signal handler.
  virtual void RequestStop() = 0;
  // What happened since the last call: sensors that disconnected, frames dropped.
  virtual std::vector<std::string> TakeMessages() = 0;
  // Frame statistics, for the end of a run: triplets, frames dropped per stream and why.
  virtual std::string Report() const = 0;
  // The sensors still delivering frames, by CameraRole.
  virtual PerCamera<bool> active() const = 0;
};

// Opens the sensors (or recordings). `joints` gives each triplet its joint angles; without
// it, triplets carry none. Throws InputError for missing devices or files, wrong video
// modes and OpenNI2 failures, each naming the sensor and what was expected.
std::unique_ptr<LiveFrameSource> OpenOpenNi2Source(const OpenNi2Options& options,
                                                   std::unique_ptr<JointStateSource> joints);

// Whether this build has OpenNI2.
bool OpenNi2Available();

}  // namespace halfdr
