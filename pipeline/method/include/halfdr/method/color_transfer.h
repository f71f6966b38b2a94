#pragma once

// Colors that match across sensors (docs/method.md#color-transfer): each side sensor's
// colors differ from the center's (gain, white balance), and the cover it recovers would
// show that inside the center's picture. Every frame, per side camera and channel, a gain
// is fitted on surface points both see outside the arm, robustly (then again without the
// residuals beyond 2.5 robust
// sigmas, twice), smoothed over frames, and applied to the colors that camera recovers.
// The map is a gain, c_center = gain c_side (no offset): the ratio of the sums over the
// pairs kept, which the images' noise does not bias.
//
// A pair is a center pixel on a stride grid, away from the center's arm area, with depth:
// its point, projected into the side camera, lands on a pixel outside that camera's arm
// mask whose depth agrees with the point's (max(10 mm, 2 %)), so both see the same
// surface.

#include <array>

#include <opencv2/core.hpp>

#include "halfdr/geometry/rig.h"

namespace halfdr {

struct HiddenArea;

struct ColorTransferParams {
  // On by default: the cover is drawn inside the center sensor's picture, and scored
  // against the arm-free view in the center's colors (docs/method.md#color-transfer).
  bool enabled = true;
  int stride_px = 8;    // the center grid of candidate pairs
  int min_pairs = 200;  // fewer: the frame's fit is not used
  // Weight of the frame's fit against the running map (1: this frame only).
  double smoothing = 0.3;
};

struct ChannelMap {
  double gain = 1.0;  // c_center = gain c_side
};

struct ColorMap {
  std::array<ChannelMap, 3> channels{};  // B, G, R
  int pairs = 0;                         // of the last frame's fit
  bool fitted = false;                   // some frame had enough pairs
  cv::Vec3b Apply(const cv::Vec3b& bgr) const;
};

// Fits one channel's gain on (side, center) values: the ratio of the sums, then twice
// again without the pairs whose residual exceeds 2.5 robust sigmas (1.4826 x the median
// absolute residual). Exposed for tests.
ChannelMap FitChannel(const std::vector<float>& side, const std::vector<float>& center);

class ColorTransfer {
 public:
  ColorTransfer(const Rig& rig, ColorTransferParams params);

  // Fits each present side camera's map on this frame's images. Arm masks are CV_8UC1
  // (255 = arm; empty: none); depths CV_16UC1 mm.
  void Fit(const cv::Mat& center_bgr, const cv::Mat& center_depth_mm, const cv::Mat& center_arm_mask,
           const std::array<const cv::Mat*, 2>& side_bgr, const std::array<const cv::Mat*, 2>& side_depth_mm,
           const std::array<const cv::Mat*, 2>& side_arm_mask);
  // Maps the colors of the pixels each side camera recovered (hidden->source 1, 2) inside
  // `roi` (empty: everywhere).
  void Apply(HiddenArea* hidden, cv::Rect roi = {}) const;
  // Left (0) and right (1).
  const std::array<ColorMap, 2>& maps() const { return maps_; }

 private:
  ColorTransferParams params_;
  PinholeCamera center_;
  std::array<PinholeCamera, 2> sides_;
  std::array<bool, 2> has_side_{};
  std::array<Eigen::Isometry3d, 2> X_SC_;  // center optical frame in each side's
  cv::Mat center_rays_;                    // CV_32FC2, the center's ImageRays()
  std::array<ColorMap, 2> maps_{};
};

}  // namespace halfdr
