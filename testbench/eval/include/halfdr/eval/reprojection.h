#pragma once

// True classes computed from depth (docs/method.md#classes-by-reprojection), for data
// whose classes nobody wrote down: a recording or an imported stereo pair that has the
// arm-free center depth. The background point X_gt of a center arm pixel is the center
// ray at the arm-free depth; side camera K sees it when X_gt projects into K's image, the
// pixel it lands on is not in K's arm mask, and K's depth there is X_gt's own depth in K
// within tolerance_px pixels of K's disparity (otherwise something nearer, the arm or
// another surface, hides it). Pixels without an arm-free depth are kNoBackground.

#include <opencv2/core.hpp>

#include "halfdr/eval/truth.h"
#include "halfdr/geometry/rig.h"
#include "halfdr/input/frame_source.h"

namespace halfdr {

// views: the frame's views with the arm (side views absent for a one-sided rig);
// arm_masks: the true arm masks (a side's may be empty: no arm seen there).
// Returns CV_8UC1 OcclusionClass codes, kNotArm outside center_arm_mask.
cv::Mat ClassesByReprojection(const Rig& rig, const cv::Mat& center_arm_mask, const cv::Mat& arm_free_depth_mm,
                              const PerCamera<RgbdView>& views, const PerCamera<cv::Mat>& arm_masks,
                              double tolerance_px);

}  // namespace halfdr
