#pragma once

// Telea's inpainting (OpenCV's cv::inpaint) where it does its work only: in the box of the
// pixels to fill and a band around it (docs/method.md#deficient-area).

#include <opencv2/core.hpp>

namespace halfdr {

// cv::inpaint(bgr, mask, out, radius_px, cv::INPAINT_TELEA) run over the mask's box and a
// band of twice the radius around it: the same pixels as over the whole image, in time that
// follows the mask's size. An empty mask gives a copy of bgr.
cv::Mat InpaintTelea(const cv::Mat& bgr, const cv::Mat& mask, double radius_px = 5.0);

}  // namespace halfdr
