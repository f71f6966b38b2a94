#include "halfdr/input/prefetch.h"

#include "halfdr/geometry/per_camera.h"

namespace halfdr {

void CopyTriplet(const Triplet& from, Triplet* to) {
  to->index = from.index;
  to->timestamp_us = from.timestamp_us;
  to->q = from.q;
  for (CameraRole role : kCameraRoles) {
    KeepImage(from.views[role].color_bgr, &to->views[role].color_bgr);
    KeepImage(from.views[role].depth_mm, &to->views[role].depth_mm);
    KeepImage(from.views[role].arm_mask, &to->views[role].arm_mask);
  }
}

PrefetchFrameSource::PrefetchFrameSource(FrameSource* source)
    : source_(source), ahead_([source](Triplet* t) { return source->Next(t); }, CopyTriplet) {
  HALFDR_CHECK(source_ != nullptr);
}

}  // namespace halfdr
