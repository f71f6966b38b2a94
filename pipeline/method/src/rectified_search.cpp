// The hidden-area search on a rig served rectified (rectification.h;
// docs/method.md#calibrated-rigs).

#include <algorithm>
#include <array>
#include <utility>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "halfdr/common/error.h"
#include "halfdr/common/rounding.h"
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

// The four side pixels around the point (x, y) of the side image, and which of them show
// the surface at depth z_mm.
struct SidePixels {
  int u0 = 0;
  int v0 = 0;
  double a = 0;  // x - u0
  double c = 0;  // y - v0
  std::array<bool, 4> shows{};  // pixel (u0 + i % 2, v0 + i / 2)
  int nearest = 0;              // which of the four is nearest to (x, y)
  bool all() const { return shows[0] && shows[1] && shows[2] && shows[3]; }
};

SidePixels Around(const SideImages& images, double x, double y, double z_mm, double fb_mm_px, double max_step_px) {
  SidePixels p;
  p.u0 = FloorToInt(x);
  p.v0 = FloorToInt(y);
  p.a = x - p.u0;
  p.c = y - p.v0;
  for (int i = 0; i < 4; ++i) {
    p.shows[static_cast<std::size_t>(i)] = ShowsSurface(images, p.u0 + i % 2, p.v0 + i / 2, z_mm, fb_mm_px, max_step_px);
  }
  // The nearest pixel rounds halves up.
  p.nearest = (p.a >= 0.5 ? 1 : 0) + (p.c >= 0.5 ? 2 : 0);
  return p;
}

// The side camera's real color at the point, bilinear among those of the four pixels
// around it that show the surface; false when none does.
bool SampleSurfaceColor(const SideImages& images, const SidePixels& p, cv::Vec3b* color) {
  double sum[3] = {0, 0, 0};
  double weight = 0;
  for (int i = 0; i < 4; ++i) {
    if (!p.shows[static_cast<std::size_t>(i)]) continue;
    const int du = i % 2;
    const int dv = i / 2;
    const double wt = (du == 1 ? p.a : 1 - p.a) * (dv == 1 ? p.c : 1 - p.c);
    const cv::Vec3b& pixel = images.color_bgr.at<cv::Vec3b>(p.v0 + dv, p.u0 + du);
    for (int ch = 0; ch < 3; ++ch) sum[ch] += wt * pixel[ch];
    weight += wt;
  }
  if (!(weight > 1e-6)) return false;
  for (int ch = 0; ch < 3; ++ch) (*color)[ch] = cv::saturate_cast<std::uint8_t>(sum[ch] / weight);
  return true;
}

// The resampled images of one side's search. They live on from frame to frame (one set per
// side and thread): fresh ones each frame cost more in page faults than the resampling itself.
struct Scratch {
  CenterGrid grid;
  ArmArea arm;
  SideImages rectified;
  SideMatches found;
  cv::Mat measured_depth_mm;
  cv::Mat side_arm_mask;  // all 0: the side's arm is in its rectified depth
  cv::Rect written;  // the center images are 0 outside this region
};

// Where the center's arm pixels (all inside arm_box) land in the rectified grid: within the
// bounds of where the box's border lands (the map is continuous and one to one), grown by 3
// to 4 pixels, inside the grid. Empty: no arm.
cv::Rect RectifiedArmRoi(const SideRectification& pair, const cv::Rect& arm_box, const cv::Rect& grid_rect) {
  float lo_u = 1e9f, lo_v = 1e9f, hi_u = -1e9f, hi_v = -1e9f;
  const auto extend = [&](int u, int v) {
    const cv::Vec2f q = pair.center_to_rectified.at<cv::Vec2f>(v, u);
    lo_u = std::min(lo_u, q[0]);
    hi_u = std::max(hi_u, q[0]);
    lo_v = std::min(lo_v, q[1]);
    hi_v = std::max(hi_v, q[1]);
  };
  if (!arm_box.empty()) {
    for (int u = arm_box.x; u < arm_box.x + arm_box.width; ++u) {
      extend(u, arm_box.y);
      extend(u, arm_box.y + arm_box.height - 1);
    }
    for (int v = arm_box.y; v < arm_box.y + arm_box.height; ++v) {
      extend(arm_box.x, v);
      extend(arm_box.x + arm_box.width - 1, v);
    }
  }
  if (hi_u < lo_u) return cv::Rect();  // no arm
  return cv::Rect(cv::Point(FloorToInt(lo_u) - 3, FloorToInt(lo_v) - 3), cv::Point(CeilToInt(hi_u) + 4, CeilToInt(hi_v) + 4)) &
         grid_rect;
}

// The center in the rectified grid inside center_roi (scratch.grid), its arm grown by a pixel
// so that the rectified pixel nearest to every center arm pixel is searched.
void RectifyCenter(const HiddenAreaInput& input, const SideRectification& pair, double fb_mm_px, const cv::Rect& grid_rect,
                   const cv::Rect& center_roi, Scratch* scratch) {
  CenterGrid& grid = scratch->grid;
  ArmArea& arm = scratch->arm;
  // Only the last frame's region is cleared: the rest is 0 already.
  for (cv::Mat* image : {&arm.mask, &arm.depth_m, &scratch->measured_depth_mm}) {
    if (image->size() == grid_rect.size()) (*image)(scratch->written & grid_rect).setTo(0);
  }
  scratch->written = center_roi;
  RectifyImage(input.center_arm_mask, pair.center_map, &arm.mask, center_roi, true);
  if (input.center_arm_depth_m.empty()) arm.depth_m = cv::Mat();
  if (!input.center_arm_depth_m.empty()) {
    RectifyDepth(input.center_arm_depth_m, pair.center_map, fb_mm_px, 0.0, &arm.depth_m, center_roi, true);
    ArmArea inside{arm.mask(center_roi).clone(), arm.depth_m(center_roi).clone(), cv::Mat(), cv::Rect()};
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
    RectifyDepth(input.center_depth_mm, pair.center_map, fb_mm_px, 0.0, &scratch->measured_depth_mm, center_roi, true);
    grid.measured_depth_mm = scratch->measured_depth_mm;
  }
}

// The side pixels the row search reads (MatchSide): in each row with arm, from the arm's
// first pixel to its last and on out to the row's largest arm disparity (the whole row
// when some arm pixel's depth is unknown).
std::vector<RowBand> SideBands(const std::vector<RowArm>& rows, int width, double fb_mm_px, int sign) {
  std::vector<RowBand> bands;
  for (int v = 0; v < static_cast<int>(rows.size()); ++v) {
    const RowArm& row = rows[static_cast<std::size_t>(v)];
    if (row.last < 0) continue;
    const double max_disparity = row.unknown_arm_depth || row.nearest_arm_mm <= 0 ? width : fb_mm_px / row.nearest_arm_mm;
    const int reach = static_cast<int>(std::ceil(max_disparity)) + 1;
    bands.push_back(sign > 0 ? RowBand{v, row.first, row.last + reach} : RowBand{v, row.first - reach, row.last});
  }
  return bands;
}

// The rectified search's matches taken back to the center's own pixels.
class TakeBack {
 public:
  TakeBack(const SideImages& images, const SideRectification& pair, const CenterGrid& grid, const SideMatches& found,
           const HiddenAreaParams& params, SideCover* out)
      : images_(images), pair_(pair), grid_(grid), found_(found), params_(params), out_(out),
        k_(pair.center.intrinsics()),
        fb_mm_px_(k_.fx * pair.baseline_m * 1e3),
        side_fb_(pair.real_side.intrinsics().fx * pair.baseline_m * 1e3),
        X_CcR_(pair.real_center.X_CW() * pair.center.X_WC()),
        X_SR_(pair.real_side.X_CW() * pair.center.X_WC()) {}

  // Center arm pixel (u, v), which lands at q in the rectified grid: the match of the
  // rectified pixel nearest to q, with the disparity interpolated among the four around it
  // when they lie on one surface; failing that, the other three, nearest first, where the
  // real side camera sees the point they give clearly.
  void Pixel(int u, int v, const cv::Vec2f& q) const {
    const int un = RoundToInt(q[0]);
    const int vn = RoundToInt(q[1]);
    const int u0 = FloorToInt(q[0]);
    const int v0 = FloorToInt(q[1]);
    const double dn = DisparityAt(un, vn);
    if (dn > 0) {
      double d = dn;
      const double d00 = DisparityAt(u0, v0), d01 = DisparityAt(u0 + 1, v0);
      const double d10 = DisparityAt(u0, v0 + 1), d11 = DisparityAt(u0 + 1, v0 + 1);
      if (d00 > 0 && d01 > 0 && d10 > 0 && d11 > 0 &&
          std::max({d00, d01, d10, d11}) - std::min({d00, d01, d10, d11}) <= params_.max_step_px) {
        const double a = static_cast<double>(q[0]) - u0;
        const double c = static_cast<double>(q[1]) - v0;
        d = (1 - c) * ((1 - a) * d00 + a * d01) + c * ((1 - a) * d10 + a * d11);
      }
      if (Take(u, v, q, d, false)) return;
    }
    std::array<std::pair<double, std::array<int, 2>>, 4> around;
    for (int i = 0; i < 4; ++i) {
      const int ru = u0 + i % 2;
      const int rv = v0 + i / 2;
      const double du = ru - static_cast<double>(q[0]);
      const double dv = rv - static_cast<double>(q[1]);
      around[static_cast<std::size_t>(i)] = {du * du + dv * dv, {ru, rv}};
    }
    std::sort(around.begin(), around.end());
    for (const auto& [distance, at] : around) {
      if (at[0] == un && at[1] == vn) continue;
      const double d = DisparityAt(at[0], at[1]);
      if (d > 0 && Take(u, v, q, d, true)) break;
    }
  }

 private:
  float DisparityAt(int u, int v) const {
    if (u < 0 || v < 0 || u >= grid_.mask.cols || v >= grid_.mask.rows || grid_.mask.at<std::uint8_t>(v, u) == 0) return 0.0f;
    return found_.disparity.at<float>(v, u);
  }

  // The match at disparity d, if the real side camera sees that point (its pixel there
  // shows that surface; with strict, all four around it do); its color comes from there too.
  bool Take(int u, int v, const cv::Vec2f& q, double d, bool strict) const {
    const double z_R = fb_mm_px_ / d * 1e-3;
    const Eigen::Vector3d p_R(z_R * (q[0] - k_.cx) / k_.fx, z_R * (q[1] - k_.cy) / k_.fy, z_R);
    const Eigen::Vector3d p_S = X_SR_ * p_R;
    if (!(p_S.z() > 0)) return false;
    const Eigen::Vector2d s = pair_.real_side.ImagePointFromCamera(p_S);
    const SidePixels around = Around(images_, s.x(), s.y(), p_S.z() * 1e3, side_fb_, params_.max_step_px);
    if (!around.shows[static_cast<std::size_t>(around.nearest)]) return false;
    if (strict && !around.all()) return false;
    // The nearest pixel shows the surface: the color is found.
    cv::Vec3b color;
    HALFDR_CHECK(SampleSurfaceColor(images_, around, &color));
    out_->matches.disparity.at<float>(v, u) = static_cast<float>(d);
    out_->matches.match_u.at<float>(v, u) = static_cast<float>(s.x());
    out_->matches.color.at<cv::Vec3b>(v, u) = color;
    out_->depth_m.at<float>(v, u) = static_cast<float>((X_CcR_ * p_R).z());
    return true;
  }

  const SideImages& images_;
  const SideRectification& pair_;
  const CenterGrid& grid_;
  const SideMatches& found_;
  const HiddenAreaParams& params_;
  SideCover* out_;
  const CameraIntrinsics& k_;
  const double fb_mm_px_;
  const double side_fb_;
  const Eigen::Isometry3d X_CcR_;
  const Eigen::Isometry3d X_SR_;
};

}  // namespace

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
  const cv::Rect arm_box = cv::boundingRect(input.center_arm_mask);
  const cv::Rect center_roi = RectifiedArmRoi(pair, arm_box, grid_rect);
  if (arm_box.empty()) return;  // no arm
  thread_local std::array<Scratch, 2> scratches;
  Scratch& scratch = scratches[sign > 0 ? 0 : 1];
  RectifyCenter(input, pair, fb_mm_px, grid_rect, center_roi, &scratch);
  const CenterGrid& grid = scratch.grid;
  const std::vector<RowArm> rows = RowArms(grid, center_roi);
  const std::vector<RowBand> bands = SideBands(rows, grid.mask.cols, fb_mm_px, sign);
  SideImages& rectified = scratch.rectified;
  // The search's colors are not kept: every match taken back reads its color from the
  // real side image, so the rectified side's colors stay black.
  if (rectified.color_bgr.size() != grid_rect.size()) rectified.color_bgr = cv::Mat::zeros(grid_rect.size(), CV_8UC3);
  // The side camera's arm goes into its depth (no depth there), which the row search
  // treats alike, so that no mask needs resampling.
  RectifyDepthBands(images.depth_mm, pair.side_map, fb_mm_px, params.max_step_px, bands, &rectified.depth_mm,
                    images.arm_mask);
  if (scratch.side_arm_mask.size() != grid_rect.size()) scratch.side_arm_mask = cv::Mat::zeros(grid_rect.size(), CV_8UC1);
  rectified.arm_mask = scratch.side_arm_mask;
  rectified.baseline_m = pair.baseline_m;
  MatchSide(grid, rows, rectified, k.fx, sign, params, &scratch.found);

  const TakeBack take_back(images, pair, grid, scratch.found, params, out);
  for (int v = arm_box.y; v < arm_box.y + arm_box.height; ++v) {
    const auto* mask = input.center_arm_mask.ptr<std::uint8_t>(v);
    const auto* q = pair.center_to_rectified.ptr<cv::Vec2f>(v);
    for (int u = arm_box.x; u < arm_box.x + arm_box.width; ++u) {
      if (mask[u] != 0) take_back.Pixel(u, v, q[u]);
    }
  }
}

}  // namespace halfdr
