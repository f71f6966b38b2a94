// The hidden-area search on a rig served rectified (rectification.h;
// docs/method.md#calibrated-rigs).

#include <algorithm>
#include <array>
#include <utility>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "halfdr/robot/arm_area.h"
#include "side_search.h"

namespace halfdr {

namespace {

// Whether side pixel (u, v) shows the surface at depth z_mm: inside the image, not the
// arm, with depth, within max_step_px of disparity of it.
bool ShowsSurface(const SideImages& images, int u, int v, double z_mm, double fb_mm_px, double max_step_px) {
  if (u < 0 || v < 0 || u >= images.depth_mm.cols || v >= images.depth_mm.rows) return false;
  const std::uint16_t z = images.depth_mm.at<std::uint16_t>(v, u);
  if (z == kNoDepth || (!images.arm_mask.empty() && images.arm_mask.at<std::uint8_t>(v, u) != 0)) return false;
  return std::abs(fb_mm_px / z - fb_mm_px / z_mm) <= max_step_px;
}

// The side camera's real color at pixel (x, y) of its image, bilinear among the four
// nearest pixels that show the surface at depth z_mm (not the arm, with depth, within
// max_step_px of disparity); false when none does.
bool SampleSurfaceColor(const SideImages& images, double x, double y, double z_mm, double fb_mm_px,
                        double max_step_px, cv::Vec3b* color) {
  const int u0 = static_cast<int>(std::floor(x));
  const int v0 = static_cast<int>(std::floor(y));
  const double a = x - u0;
  const double c = y - v0;
  double sum[3] = {0, 0, 0};
  double weight = 0;
  for (int dv = 0; dv < 2; ++dv) {
    for (int du = 0; du < 2; ++du) {
      const int u = u0 + du;
      const int v = v0 + dv;
      if (!ShowsSurface(images, u, v, z_mm, fb_mm_px, max_step_px)) continue;
      const double wt = (du == 1 ? a : 1 - a) * (dv == 1 ? c : 1 - c);
      const cv::Vec3b& p = images.color_bgr.at<cv::Vec3b>(v, u);
      for (int ch = 0; ch < 3; ++ch) sum[ch] += wt * p[ch];
      weight += wt;
    }
  }
  if (!(weight > 1e-6)) return false;
  for (int ch = 0; ch < 3; ++ch) (*color)[ch] = cv::saturate_cast<std::uint8_t>(sum[ch] / weight);
  return true;
}

}  // namespace

// Whether the side camera's pixel nearest to (x, y) shows the surface at depth z_mm.
bool SeenAt(const SideImages& images, double x, double y, double z_mm, double fb_mm_px, double max_step_px) {
  return ShowsSurface(images, static_cast<int>(std::lround(x)), static_cast<int>(std::lround(y)), z_mm, fb_mm_px,
                      max_step_px);
}

// A side camera searched in its rectified pair with the center (rectification.h), and what
// it found taken back to the center's own pixels (docs/method.md#calibrated-rigs): each
// center arm pixel takes the match of the rectified pixel nearest to where it lands,
// with the disparity interpolated among the four around it when they lie on one surface;
// its depth is that point's, and its color is read from the side camera's real image
// where that point appears.
void MatchRectified(const HiddenAreaInput& input, const SideImages& images, const SideRectification& pair, int sign,
                    const HiddenAreaParams& params, SideCover* out) {
  const CameraIntrinsics& k = pair.center.intrinsics();
  const double fb_mm_px = k.fx * pair.baseline_m * 1e3;
  const cv::Size size = input.center_arm_mask.size();
  out->present = true;
  out->fb_m_px = fb_mm_px * 1e-3;
  out->matches.disparity.create(size, CV_32FC1);
  out->matches.disparity.setTo(0);
  out->matches.match_u.create(size, CV_32FC1);
  out->matches.color.create(size, CV_8UC3);
  out->depth_m.create(size, CV_32FC1);
  // Only what the search reads is resampled: the rectified center around where the arm
  // lands, and the side rows beside it out to the arm's disparity.
  const cv::Rect grid_rect(0, 0, k.width, k.height);
  float lo_u = 1e9f, lo_v = 1e9f, hi_u = -1e9f, hi_v = -1e9f;
  for (int v = 0; v < size.height; ++v) {
    const auto* mask = input.center_arm_mask.ptr<std::uint8_t>(v);
    const auto* q = pair.center_to_rectified.ptr<cv::Vec2f>(v);
    for (int u = 0; u < size.width; ++u) {
      if (mask[u] == 0) continue;
      lo_u = std::min(lo_u, q[u][0]);
      hi_u = std::max(hi_u, q[u][0]);
      lo_v = std::min(lo_v, q[u][1]);
      hi_v = std::max(hi_v, q[u][1]);
    }
  }
  if (hi_u < lo_u) return;  // no arm
  const cv::Rect center_roi =
      cv::Rect(cv::Point(static_cast<int>(std::floor(lo_u)) - 3, static_cast<int>(std::floor(lo_v)) - 3),
               cv::Point(static_cast<int>(std::ceil(hi_u)) + 4, static_cast<int>(std::ceil(hi_v)) + 4)) &
      grid_rect;
  // The center in the rectified grid, its arm grown by a pixel so that the rectified pixel
  // nearest to every center arm pixel is searched.
  // The resampled images live on from frame to frame (one set per side and thread): fresh
  // ones each frame cost more in page faults than the resampling itself.
  struct Scratch {
    CenterGrid grid;
    ArmArea arm;
    SideImages rectified;
    SideMatches found;
    cv::Mat measured_depth_mm;
    cv::Mat side_arm_mask;
  };
  thread_local std::array<Scratch, 2> scratches;
  Scratch& scratch = scratches[sign > 0 ? 0 : 1];
  CenterGrid& grid = scratch.grid;
  ArmArea& arm = scratch.arm;
  RectifyImage(input.center_arm_mask, pair.center_map, &arm.mask, center_roi);
  if (input.center_arm_depth_m.empty()) arm.depth_m = cv::Mat();
  if (!input.center_arm_depth_m.empty()) {
    RectifyDepth(input.center_arm_depth_m, pair.center_map, fb_mm_px, 0.0, &arm.depth_m, center_roi);
    ArmArea inside{arm.mask(center_roi).clone(), arm.depth_m(center_roi).clone(), cv::Mat()};
    DilateArmArea(1, &inside);
    inside.mask.copyTo(arm.mask(center_roi));
    inside.depth_m.copyTo(arm.depth_m(center_roi));
  } else {
    cv::Mat inside = arm.mask(center_roi);
    cv::dilate(inside, inside, cv::Mat::ones(3, 3, CV_8UC1));
  }
  grid.mask = arm.mask;
  grid.arm_depth_m = arm.depth_m;
  grid.measured_depth_mm = cv::Mat();
  if (!input.center_depth_mm.empty()) {
    RectifyDepth(input.center_depth_mm, pair.center_map, fb_mm_px, 0.0, &scratch.measured_depth_mm, center_roi);
    grid.measured_depth_mm = scratch.measured_depth_mm;
  }
  // The side columns the row search reads: out to the largest arm disparity beside the arm
  // (the whole row when some arm pixel's depth is unknown).
  double nearest_arm_m = 0;
  if (!arm.depth_m.empty() && cv::countNonZero(arm.mask(center_roi)) == cv::countNonZero(arm.depth_m(center_roi))) {
    double hi = 0;
    const cv::Mat inside = arm.depth_m(center_roi);
    cv::minMaxLoc(inside, &nearest_arm_m, &hi, nullptr, nullptr, inside > 0);
  }
  const int reach = nearest_arm_m > 0 ? static_cast<int>(std::ceil(fb_mm_px / (1e3 * nearest_arm_m))) + 3 : k.width;
  cv::Rect side_roi = center_roi;
  if (sign > 0) {
    side_roi.width += reach;
  } else {
    side_roi.x -= reach;
    side_roi.width += reach;
  }
  side_roi &= grid_rect;
  SideImages& rectified = scratch.rectified;
  RectifyImage(images.color_bgr, pair.side_map, &rectified.color_bgr, side_roi);
  RectifyDepth(images.depth_mm, pair.side_map, fb_mm_px, params.max_step_px, &rectified.depth_mm, side_roi);
  rectified.arm_mask = cv::Mat();
  if (!images.arm_mask.empty()) {
    RectifyImage(images.arm_mask, pair.side_map, &scratch.side_arm_mask, side_roi);
    rectified.arm_mask = scratch.side_arm_mask;
  }
  rectified.baseline_m = pair.baseline_m;
  SideMatches& found = scratch.found;
  MatchSide(grid, RowArms(grid), rectified, k.fx, sign, params, &found);

  const int rw = grid.mask.cols;
  const int rh = grid.mask.rows;
  const auto disparity_at = [&](int u, int v) -> float {
    if (u < 0 || v < 0 || u >= rw || v >= rh || grid.mask.at<std::uint8_t>(v, u) == 0) return 0.0f;
    return found.disparity.at<float>(v, u);
  };
  const Eigen::Isometry3d X_CcR = pair.real_center.X_CW() * pair.center.X_WC();
  const Eigen::Isometry3d X_WR = pair.center.X_WC();
  const double side_fb = pair.real_side.intrinsics().fx * pair.baseline_m * 1e3;
  for (int v = 0; v < size.height; ++v) {
    const auto* mask = input.center_arm_mask.ptr<std::uint8_t>(v);
    const auto* q = pair.center_to_rectified.ptr<cv::Vec2f>(v);
    for (int u = 0; u < size.width; ++u) {
      if (mask[u] == 0) continue;
      const int un = static_cast<int>(std::lround(q[u][0]));
      const int vn = static_cast<int>(std::lround(q[u][1]));
      const int u0 = static_cast<int>(std::floor(q[u][0]));
      const int v0 = static_cast<int>(std::floor(q[u][1]));
      // The match at disparity d, if the real side camera sees that point (its pixel there
      // shows that surface); its color comes from there too.
      const auto take = [&](double d, int ru, int rv, bool strict) {
        const double z_R = fb_mm_px / d * 1e-3;
        const Eigen::Vector3d p_R(z_R * (q[u][0] - k.cx) / k.fx, z_R * (q[u][1] - k.cy) / k.fy, z_R);
        const Eigen::Vector3d p_W = X_WR * p_R;
        double z_side = 0;
        const Eigen::Vector2d s = pair.real_side.ProjectToImage(p_W, &z_side);
        if (!(z_side > 0 && SeenAt(images, s.x(), s.y(), z_side * 1e3, side_fb, params.max_step_px))) return false;
        if (strict) {
          const int su = static_cast<int>(std::floor(s.x()));
          const int sv = static_cast<int>(std::floor(s.y()));
          for (int i = 0; i < 4; ++i) {
            if (!ShowsSurface(images, su + i % 2, sv + i / 2, z_side * 1e3, side_fb, params.max_step_px)) return false;
          }
        }
        cv::Vec3b color = found.color.at<cv::Vec3b>(rv, ru);
        SampleSurfaceColor(images, s.x(), s.y(), z_side * 1e3, side_fb, params.max_step_px, &color);
        out->matches.disparity.at<float>(v, u) = static_cast<float>(d);
        out->matches.match_u.at<float>(v, u) = static_cast<float>(s.x());
        out->matches.color.at<cv::Vec3b>(v, u) = color;
        out->depth_m.at<float>(v, u) = static_cast<float>((X_CcR * p_R).z());
        return true;
      };
      const double dn = disparity_at(un, vn);
      if (dn > 0) {
        double d = dn;
        const double d00 = disparity_at(u0, v0), d01 = disparity_at(u0 + 1, v0);
        const double d10 = disparity_at(u0, v0 + 1), d11 = disparity_at(u0 + 1, v0 + 1);
        if (d00 > 0 && d01 > 0 && d10 > 0 && d11 > 0 &&
            std::max({d00, d01, d10, d11}) - std::min({d00, d01, d10, d11}) <= params.max_step_px) {
          const double a = static_cast<double>(q[u][0]) - u0;
          const double c = static_cast<double>(q[u][1]) - v0;
          d = (1 - c) * ((1 - a) * d00 + a * d01) + c * ((1 - a) * d10 + a * d11);
        }
        if (take(d, un, vn, false)) continue;
      }
      // Failing that, the other rectified pixels around, nearest first, when the real side
      // camera sees the point they give clearly (the four pixels around it show it).
      std::array<std::pair<double, std::array<int, 2>>, 4> around;
      for (int i = 0; i < 4; ++i) {
        const int ru = u0 + i % 2;
        const int rv = v0 + i / 2;
        const double du = ru - static_cast<double>(q[u][0]);
        const double dv = rv - static_cast<double>(q[u][1]);
        around[static_cast<std::size_t>(i)] = {du * du + dv * dv, {ru, rv}};
      }
      std::sort(around.begin(), around.end());
      for (const auto& [distance, at] : around) {
        if (at[0] == un && at[1] == vn) continue;
        const double d = disparity_at(at[0], at[1]);
        if (d > 0 && take(d, at[0], at[1], true)) break;
      }
    }
  }
}

}  // namespace halfdr
