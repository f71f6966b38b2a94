#pragma once

// The simulator's ground truth (private to sim/src/render; docs/method.md#ground-truth):
// which side cameras see the background point X_gt behind a center arm pixel.

#include <array>
#include <cstdint>

#include "camera_rays.h"
#include "embree_scene.h"
#include "halfdr/geometry/rig.h"

namespace halfdr::sim {

// The center arm pixels of one tile whose arm-free ray hit a measurable surface: their
// lanes in `hits` (X_gt = origin + tfar * dir of the lane's ray).
struct PendingPixels {
  std::array<int, kPacketSize> lane{};
  int count = 0;
};

// For every pending pixel, a side camera sees X_gt when it projects into that camera's
// image within [min_depth_m, max_depth_m] and the segment from the camera to X_gt meets
// nothing, arm included, up to kVisibilityTolerance_m before X_gt. `truth` points at the
// tile's first pixel of the center's truth_class image (row stride `stride`); each pixel
// there holds kNeither and becomes kLeftOnly, kRightOnly or kBoth as sides see it.
void ClassifyHiddenPoints(const RayScene& statics, const RayScene& arm, const Rig& rig, double min_depth_m,
                          double max_depth_m, const RayHitPacket& hits, const PendingPixels& pending,
                          std::uint8_t* truth, int stride);

}  // namespace halfdr::sim
