#pragma once

// Assembles synchronized triplets from the six streams of three RGB-D sensors (a depth
// and a color stream each) by timestamp. The reference is the center depth stream: a
// triplet is one frame of every active stream, each within max_skew of the reference
// frame's timestamp (the nearest of those that have come when several are). Frames that cannot be matched are
// dropped and counted, never mixed into a triplet: a reference frame for which some
// active stream has only frames outside the window, and frames of the other streams that
// fall behind every reference frame still to come. A frame whose timestamp is not after
// its stream's previous one is dropped as out of order.
//
// Streams of a sensor that has gone (SetActive false) are no longer waited for; their
// views stay empty, so the pipeline runs in one-side mode.

#include <array>
#include <cstdint>
#include <deque>
#include <string>

#include <opencv2/core.hpp>

#include "halfdr/common/enum_names.h"
#include "halfdr/geometry/rig.h"

namespace halfdr {

enum class StreamKind { kDepth = 0, kColor = 1 };
// "depth", "color".
// The names of the values (enum_names.h).
inline constexpr std::array<EnumName<StreamKind>, 2> kStreamKindNames{{
    {StreamKind::kDepth, "depth"},
    {StreamKind::kColor, "color"},
}};
const char* ToString(StreamKind kind);
inline constexpr int kNumStreams = 6;
inline int StreamId(CameraRole role, StreamKind kind) { return 2 * static_cast<int>(role) + static_cast<int>(kind); }
// The camera a stream comes from.
inline CameraRole StreamRole(int stream) { return static_cast<CameraRole>(stream / 2); }
// "center depth", "left color", ...
std::string StreamName(int stream);

struct StreamFrame {
  int stream = 0;              // StreamId
  std::int64_t timestamp_us = 0;
  int frame_index = 0;         // the sensor's frame number
  cv::Mat image;               // depth CV_16UC1 mm, color CV_8UC3 BGR
};

struct AssembledTriplet {
  std::int64_t timestamp_us = 0;  // the center depth frame's
  int frame_index = 0;            // the center depth frame's
  std::array<cv::Mat, kNumStreams> images;  // empty for inactive streams
  std::int64_t max_skew_us = 0;   // the largest |t - t_ref| among its frames
};

struct AssemblerStats {
  std::int64_t triplets = 0;
  std::array<std::int64_t, kNumStreams> received{};
  std::array<std::int64_t, kNumStreams> unmatched{};     // dropped: no partner within the skew
  std::array<std::int64_t, kNumStreams> out_of_order{};  // dropped: timestamp not increasing
  // One line per stream with drops, or "no frames dropped".
  std::string ToString() const;
};

class TripletAssembler {
 public:
  explicit TripletAssembler(std::int64_t max_skew_us);

  std::int64_t max_skew_us() const { return max_skew_us_; }
  void SetActive(CameraRole role, bool active);
  bool active(CameraRole role) const { return active_[role]; }

  void Push(StreamFrame frame);
  // Takes the next complete triplet; false when none is ready yet. With `flush` (no more
  // frames will come), a reference frame is decided on the frames that are there.
  bool Pop(AssembledTriplet* triplet, bool flush = false);

  const AssemblerStats& stats() const { return stats_; }
  // Reference frames dropped since the last triplet, and what kept the last one from
  // matching ("right depth is 50.0 ms from center depth").
  int consecutive_unmatched() const { return consecutive_unmatched_; }
  const std::string& last_mismatch() const { return last_mismatch_; }
  // The frames waiting in the queues.
  std::size_t queued() const;

 private:
  std::int64_t max_skew_us_;
  PerCamera<bool> active_ = PerCamera<bool>::Filled(true);
  std::array<std::deque<StreamFrame>, kNumStreams> queues_;
  std::array<std::int64_t, kNumStreams> last_timestamp_;
  AssemblerStats stats_;
  int consecutive_unmatched_ = 0;
  std::string last_mismatch_;
};

}  // namespace halfdr
