#pragma once

// Visibility reasoning (docs/method.md#visibility): a recovered point must not contradict
// what the sensors have seen.
//
// The background memory holds, per center pixel, the surface the center saw there before
// the arm covered it, at depth z_m. A side camera's match on that pixel's ray at depth
// z > z_m lies behind the remembered surface: the center could not see it unless that
// surface has gone. So the match is believed only where a sensor sees the remembered
// surface gone this frame: the remembered point X_m (the center ray at z_m) is projected
// into each side camera, and that camera sees free space there when its depth around the
// projection is farther than X_m's own depth in it. Otherwise the match is rejected and the
// pixel is filled from the memory (CoverClass::kPast), which shows the remembered surface.
//
// Where the center has seen the background change nearby (within the memory's
// change_radius_px), the memory may be out of date where the arm hides it: something moved
// there, and a side camera seeing behind the remembered surface shows it gone. There the
// match is kept untested, as the memory lets a recovered pixel replace what it holds.
//
// Both comparisons are in pixels of disparity (f b / z) of the camera concerned, so that one
// threshold fits every depth and baseline. Matches nearer than the memory never contradict
// it (something came in front), and pixels the memory holds no depth for are not tested.

#include <array>

#include <opencv2/core.hpp>

#include "halfdr/geometry/camera.h"
#include "halfdr/method/hidden_area.h"

namespace halfdr {

struct VisibilityParams {
  bool enabled = true;
  // A match is behind the remembered surface when its disparity is below the memory's by
  // more than this; a side camera sees free space at the remembered point when every
  // surface it sees around the point's projection has a disparity below the point's by
  // more than this.
  double behind_px = 1.0;
  // The free-space test looks at the projection's pixel and those within this many pixels
  // of it: a point's projection is off by a sensor's lateral error, and a surface still
  // there shows beside it.
  int window_px = 1;
};

// One side camera as the test sees it; camera null: missing.
struct VisibilitySide {
  const PinholeCamera* camera = nullptr;
  cv::Mat depth_mm;   // CV_16UC1, the camera's depth this frame
  cv::Mat arm_mask;   // CV_8UC1, its arm area (255): no evidence there
  double fb_px_m = 0; // its focal length times its baseline to the center, px m
};

struct VisibilityInput {
  const PinholeCamera* center = nullptr;
  cv::Mat center_rays;       // CV_32FC2, center.ImageRays()
  cv::Mat memory_depth_mm;   // CV_16UC1, the memory's depth per center pixel (0 unknown)
  // CV_8UC1, 255 near where the center has seen the background change
  // (BackgroundMemory::NearChange): there the memory may be out of date, and a match behind
  // it is kept. Empty: nowhere.
  cv::Mat near_change;
  std::array<VisibilitySide, 2> sides;  // left, right
};

// Rejects, inside hidden->box, the recovered pixels behind the remembered surface that no
// side camera sees gone: their source, match and depth become 0 and their class kPast.
// Returns how many were rejected. *seen_gone (may be null; CV_8UC1, made of the images'
// size when it is not) is 255 inside the box where a side camera saw the remembered
// surface gone, 0 elsewhere in the box: the memory forgets its depth there
// (BackgroundMemory::ForgetDepth), so that it stops contradicting what is behind.
int RejectMatchesBehindMemory(const VisibilityInput& input, const VisibilityParams& params, HiddenArea* hidden,
                              cv::Mat* seen_gone = nullptr);

}  // namespace halfdr
