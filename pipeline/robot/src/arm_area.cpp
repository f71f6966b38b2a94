#include "halfdr/robot/arm_area.h"

#include <opencv2/imgproc.hpp>

#include "halfdr/common/error.h"

namespace halfdr {

#ifndef HALFDR_HAVE_OSMESA
std::unique_ptr<ArmRasterizer> MakeOsMesaRasterizer() {
  throw InputError(
      "the arm area needs OSMesa, and this halfdr was built without it: install libosmesa6-dev and "
      "configure with -DHALFDR_WITH_OSMESA=ON (or give arm masks with the frames)");
}
#endif

cv::Rect ArmBox(const ArmArea& area) {
  if (!area.box.empty() || area.mask.empty()) return area.box;
  return cv::boundingRect(area.mask);
}

cv::Mat NearestArmInverseDepth(const cv::Mat& depth_m, const cv::Mat& kernel) {
  // Dilate 1/z, where no arm is 0.
  cv::Mat inverse;
  cv::divide(1.0, depth_m, inverse, CV_32F);
  inverse.setTo(0.0f, depth_m <= 0.0f);
  cv::dilate(inverse, inverse, kernel);
  return inverse;
}

void DilateArmArea(int margin_px, ArmArea* area) {
  HALFDR_CHECK(area != nullptr);
  if (margin_px <= 0) return;
  const cv::Mat disc = cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * margin_px + 1, 2 * margin_px + 1});
  cv::dilate(area->mask, area->mask, disc);
  if (!area->box.empty()) {
    area->box = (area->box + cv::Size(2 * margin_px, 2 * margin_px) - cv::Point(margin_px, margin_px)) &
                cv::Rect(0, 0, area->mask.cols, area->mask.rows);
  }
  const cv::Mat inverse = NearestArmInverseDepth(area->depth_m, disc);
  cv::Mat depth;
  cv::divide(1.0, inverse, depth, CV_32F);
  depth.setTo(0.0f, inverse <= 0.0f);
  area->depth_m = depth;
}

}  // namespace halfdr
