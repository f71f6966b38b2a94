#pragma once

// One camera's RGB-D view (camera.h's conventions): color CV_8UC3 BGR, depth CV_16UC1
// millimetres (0 = no return), arm_mask CV_8UC1 (255 = arm) when the source gives the arm
// area itself. A missing camera, or a part a source does not have, is an empty image.

#include <opencv2/core.hpp>

namespace halfdr {

struct RgbdView {
  cv::Mat color_bgr;
  cv::Mat depth_mm;
  cv::Mat arm_mask;
  bool present() const { return !color_bgr.empty(); }
};

}  // namespace halfdr
