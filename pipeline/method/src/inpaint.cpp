#include "halfdr/method/inpaint.h"

#include <cmath>

#include <opencv2/photo.hpp>

#include "halfdr/common/error.h"

namespace halfdr {

cv::Mat InpaintTelea(const cv::Mat& bgr, const cv::Mat& mask, double radius_px) {
  HALFDR_CHECK(mask.type() == CV_8UC1 && mask.size() == bgr.size() && radius_px > 0);
  // Telea's method reads and writes only the mask and a band of the radius around it (the
  // distances outside it are marched that far); its gradients look one pixel further. A
  // margin of twice the radius and a few pixels holds all of that.
  const int margin = 2 * static_cast<int>(std::ceil(radius_px)) + 4;
  cv::Mat out = bgr.clone();
  const cv::Rect arm = cv::boundingRect(mask);
  if (arm.empty()) return out;
  const cv::Rect box = cv::Rect(arm.x - margin, arm.y - margin, arm.width + 2 * margin, arm.height + 2 * margin) &
                       cv::Rect(0, 0, bgr.cols, bgr.rows);
  cv::Mat filled;
  cv::inpaint(bgr(box), mask(box), filled, radius_px, cv::INPAINT_TELEA);
  filled.copyTo(out(box));
  return out;
}

}  // namespace halfdr
