#include "halfdr/eval/reprojection.h"

#include <cmath>

#include "halfdr/common/error.h"
#include "halfdr/eval/evaluation.h"

namespace halfdr {

namespace {

// Whether `side` sees the world point p_W at X_gt (see the header).
bool Sees(const PinholeCamera& side, const cv::Mat& depth_mm, const cv::Mat& arm_mask, double fb_mm_px,
          const Eigen::Vector3d& p_W, double tolerance_px) {
  double z_m = 0;
  const Eigen::Vector2d uv = side.Project(p_W, &z_m);
  if (!(z_m > 0) || !side.Contains(uv)) return false;
  const int u = std::clamp(static_cast<int>(std::lround(uv.x())), 0, side.width() - 1);
  const int v = std::clamp(static_cast<int>(std::lround(uv.y())), 0, side.height() - 1);
  if (!arm_mask.empty() && arm_mask.at<std::uint8_t>(v, u) != 0) return false;
  const std::uint16_t measured = depth_mm.at<std::uint16_t>(v, u);
  if (measured == kNoDepth) return false;
  // Disparities f b / z of the measured surface and of X_gt.
  return std::abs(fb_mm_px / measured - fb_mm_px / (1e3 * z_m)) <= tolerance_px;
}

}  // namespace

cv::Mat ClassesByReprojection(const Rig& rig, const cv::Mat& center_arm_mask, const cv::Mat& arm_free_depth_mm,
                              const PerCamera<RgbdView>& views, const PerCamera<cv::Mat>& arm_masks,
                              double tolerance_px) {
  HALFDR_CHECK(center_arm_mask.type() == CV_8UC1 && arm_free_depth_mm.type() == CV_16UC1 &&
               arm_free_depth_mm.size() == center_arm_mask.size());
  const PinholeCamera& center = rig.center();
  const std::array<double, 2> side_fb = SideFocalBaselines(rig);
  PerCamera<bool> usable = PerCamera<bool>::Filled(false);
  PerCamera<double> fb_mm_px = PerCamera<double>::Filled(0.0);
  for (CameraRole side : kSideRoles) {
    usable[side] = rig.has(side) && views[side].present() && !views[side].depth_mm.empty();
    fb_mm_px[side] = side_fb[side == CameraRole::kLeft ? 0 : 1];
  }
  cv::Mat classes = cv::Mat::zeros(center_arm_mask.size(), CV_8UC1);
  for (int v = 0; v < classes.rows; ++v) {
    for (int u = 0; u < classes.cols; ++u) {
      if (center_arm_mask.at<std::uint8_t>(v, u) == 0) continue;
      const std::uint16_t z_mm = arm_free_depth_mm.at<std::uint16_t>(v, u);
      if (z_mm == kNoDepth) {
        classes.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(OcclusionClass::kNoBackground);
        continue;
      }
      const Eigen::Vector3d p_W = center.Unproject(Eigen::Vector2d(u, v), 1e-3 * z_mm);
      PerCamera<bool> sees = PerCamera<bool>::Filled(false);
      for (CameraRole side : kSideRoles) {
        sees[side] = usable[side] && Sees(rig.camera(side), views[side].depth_mm, arm_masks[side], fb_mm_px[side],
                                          p_W, tolerance_px);
      }
      OcclusionClass cls = OcclusionClass::kNeither;
      if (sees.left() && sees.right()) {
        cls = OcclusionClass::kBoth;
      } else if (sees.left()) {
        cls = OcclusionClass::kLeftOnly;
      } else if (sees.right()) {
        cls = OcclusionClass::kRightOnly;
      }
      classes.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(cls);
    }
  }
  return classes;
}

}  // namespace halfdr
