#include "halfdr/sim/render/simulator_frame_source.h"

#include "halfdr/common/error.h"

namespace halfdr::sim {

SimulatorFrameSource::SimulatorFrameSource(const Scene& scene, int begin, int end, int every)
    : scene_(scene), simulator_(scene), next_(begin), end_(end < 0 ? simulator_.num_frames() : end), every_(every) {
  HALFDR_CHECK(begin >= 0 && end_ <= simulator_.num_frames() && every_ > 0);
}

int SimulatorFrameSource::num_frames() const {
  return end_ > next_ ? (end_ - next_ + every_ - 1) / every_ : 0;
}

bool SimulatorFrameSource::Next(Triplet* triplet) {
  HALFDR_CHECK(triplet != nullptr);
  if (next_ >= end_) return false;
  simulator_.Render(next_, &last_);
  triplet->index = last_.index;
  triplet->timestamp_us = last_.timestamp_us;
  triplet->q = last_.q;
  for (CameraRole role : kCameraRoles) {
    triplet->views[role].color_bgr = last_.views[role].color_bgr;
    triplet->views[role].depth_mm = last_.views[role].depth_mm;
    triplet->views[role].arm_mask = cv::Mat();
  }
  next_ += every_;
  return true;
}

}  // namespace halfdr::sim
