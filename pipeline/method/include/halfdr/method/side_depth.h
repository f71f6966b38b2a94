#pragma once

// A side camera's depth made ready for the hidden-area search (docs/method.md#side-depth):
// smoothed on its surfaces, and its short gaps closed. The search judges a match to half a
// pixel of disparity, and a structured-light sensor's depth is noisier than that on its
// own (axial noise, 1/8-pixel steps of its 75 mm base, lateral jitter); it also returns no
// depth in its projector's shadow beside the arm and in holes where projectors overlap or
// an edge frays, while its color image is whole there. One missing pixel breaks the
// neighbouring-pair test of both modes. In order:
//   1. Smoothing: a bilateral filter on the disparity (OpenCV's bilateralFilter: a 5 x 5
//      window, spatial sigma 2 px, range sigma `smooth` times the depth's own noise,
//      measured in the image as the robust sigma of second differences along rows on one
//      surface), so that pixels of one surface are averaged and an edge well above the
//      noise is kept. Without noise it does nothing. Pixels without depth stay without.
//   2. Along each row, a gap between two pixels on one surface (disparities within
//      max_step_px of each other), at most gap_px long, is filled linearly in disparity.
//   3. Along each row, a gap between the camera's own arm (its arm mask) and a surface, at
//      most shadow_px long, continues the surface: a line fitted to the disparities of the
//      surface's next pixels, when they are one surface, extended across the gap; the
//      one pixel next to the arm stays without depth (it mixes the arm and the background).
// Pixels of the arm mask are never filled, and never count as a surface end.

#include <cstdint>

#include <opencv2/core.hpp>

namespace halfdr {

struct SideDepthParams {
  double smooth = 0;     // the range sigma in multiples of the measured noise; 0: none
  int gap_px = 0;        // 0: gaps between two surface pixels stay open
  int shadow_px = 0;     // 0: gaps beside the arm stay open
  double max_step_px = 1.0;
  bool enabled() const { return smooth > 0 || gap_px > 0 || shadow_px > 0; }
};

// How many rows beyond [rows.start, rows.end) PrepareSideDepth reads: the smoothing
// window's reach. A band of rows and this many around it give the band's rows as the whole
// image does.
inline constexpr int kSideDepthReach = 2;

struct SideDepthCounts {
  std::int64_t gap_pixels = 0;     // filled between two ends
  std::int64_t shadow_pixels = 0;  // filled beside the arm
};

// `depth_mm` CV_16UC1 (0 = no depth), `arm_mask` CV_8UC1 of its size or empty (no arm),
// fb_mm_px the camera's f b to the center (disparity = fb / z). Only the rows
// [rows.start, rows.end) are prepared (cv::Range::all(): every row); the others are copied.
// Writes to *out, which must not be depth_mm.
SideDepthCounts PrepareSideDepth(const cv::Mat& depth_mm, const cv::Mat& arm_mask, double fb_mm_px,
                                 const SideDepthParams& params, const cv::Range& rows, cv::Mat* out);

}  // namespace halfdr
