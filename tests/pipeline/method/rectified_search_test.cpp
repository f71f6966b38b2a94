// The hidden-area search on a rig served rectified (rectified_search.cpp, through
// EstimateHiddenArea): a toed-in rig in front of a textured wall, each side's pair
// recovering the wall behind a bar at the depth and color the geometry gives.
#include "halfdr/method/hidden_area.h"

#include <cmath>

#include "halfdr/geometry/pose.h"
#include "halfdr/geometry/rectification.h"
#include "test_support.h"

namespace halfdr {
namespace {

constexpr int kWidth = 160;
constexpr int kHeight = 120;
constexpr double kWallX_m = 3.0;   // the wall: the plane x = 3 m of the world, facing the rig
constexpr double kCameraZ_m = 1.0;
const cv::Rect kBar(70, 20, 20, 80);  // the arm in the center image, 1 m away

// Three cameras 0.2 m apart at 1 m height looking along world x, the sides toed in by 3
// degrees (toward the center): not parallel, so served rectified.
Rig ToedInRig() {
  const PerCamera<CameraIntrinsics> k = PerCamera<CameraIntrinsics>::Filled({kWidth, kHeight, 150, 150, 79.5, 59.5, {}});
  return Rig(k, {PoseFromXyzRpy({0, 0.2, kCameraZ_m}, {0, 0, DegToRad(-3.0)}), PoseFromXyzRpy({0, 0, kCameraZ_m}, {0, 0, 0}),
                 PoseFromXyzRpy({0, -0.2, kCameraZ_m}, {0, 0, DegToRad(3.0)})});
}

// The wall's color at world point p: smooth in y and z, so that bilinear sampling is close.
cv::Vec3b WallColor(const Eigen::Vector3d& p_W) {
  cv::Vec3b c;
  for (int ch = 0; ch < 3; ++ch) {
    c[ch] = static_cast<std::uint8_t>(std::lround(128 + 90 * std::sin(4 * p_W.y() + 2 * ch) * std::cos(3 * p_W.z() - ch)));
  }
  return c;
}

// Where the ray of camera pixel (u, v) meets the wall, and its depth along the optical axis.
Eigen::Vector3d WallPoint(const PinholeCamera& camera, double u, double v, double* depth_m) {
  const Eigen::Vector3d p_C1 = camera.UnprojectToCamera(Eigen::Vector2d(u, v), 1.0);  // at depth 1 m
  const Eigen::Vector3d p_W1 = camera.X_WC() * p_C1;
  const Eigen::Vector3d o = camera.p_WCo();
  *depth_m = (kWallX_m - o.x()) / (p_W1.x() - o.x());  // the depth scales the ray from o
  return o + *depth_m * (p_W1 - o);
}

// A side camera's view of the wall (the bar is only in the center's mask: every arm
// pixel's wall is seen by both sides).
SideImages SideView(const PinholeCamera& camera) {
  SideImages side;
  side.color_bgr = cv::Mat(kHeight, kWidth, CV_8UC3);
  side.depth_mm = cv::Mat(kHeight, kWidth, CV_16UC1);
  side.arm_mask = cv::Mat::zeros(kHeight, kWidth, CV_8UC1);
  side.baseline_m = 0.2;
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      double z_m = 0;
      side.color_bgr.at<cv::Vec3b>(v, u) = WallColor(WallPoint(camera, u, v, &z_m));
      side.depth_mm.at<std::uint16_t>(v, u) = DepthMToMm(z_m);
    }
  }
  return side;
}

HiddenAreaInput BarInput(const Rig& rig, const RigRectification& plan) {
  HiddenAreaInput input;
  input.center_arm_mask = cv::Mat::zeros(kHeight, kWidth, CV_8UC1);
  input.center_arm_mask(kBar).setTo(255);
  input.center_arm_depth_m = cv::Mat::zeros(kHeight, kWidth, CV_32FC1);
  input.center_arm_depth_m(kBar).setTo(1.0);
  input.focal_px = 150;
  input.left = SideView(rig.left());
  input.right = SideView(rig.right());
  input.rectification = &plan;
  return input;
}

// What a side found, over the bar.
struct Found {
  int pixels = 0;
  int from_left = 0, from_right = 0;
  double worst_depth_m = 0;  // |recovered - true| depth
  int worst_color = 0;       // levels, in any channel
};

Found Check(const Rig& rig, const HiddenArea& out) {
  Found f;
  for (int v = kBar.y; v < kBar.y + kBar.height; ++v) {
    for (int u = kBar.x; u < kBar.x + kBar.width; ++u) {
      const int source = out.source.at<std::uint8_t>(v, u);
      if (source == 0) continue;
      ++f.pixels;
      f.from_left += source == 1;
      f.from_right += source == 2;
      double z_m = 0;
      const cv::Vec3b want = WallColor(WallPoint(rig.center(), u, v, &z_m));
      f.worst_depth_m = std::max(f.worst_depth_m, std::abs(out.depth_m.at<float>(v, u) - z_m));
      const cv::Vec3b got = out.cover_bgr.at<cv::Vec3b>(v, u);
      for (int ch = 0; ch < 3; ++ch) f.worst_color = std::max(f.worst_color, std::abs(got[ch] - want[ch]));
    }
  }
  return f;
}

// Half a pixel of disparity at the wall (3 m, f b = 150 px * 0.2 m) is z^2 / (2 f b) = 0.15 m;
// the side depths are whole millimetres of a plane, which the interpolated disparity
// follows to a few of them (measured: under 0.1 mm).
constexpr double kDepthTolerance_m = 0.005;
// The side's bilinear sample of the smooth wall, rounded to 8 bits (measured: 1 level).
constexpr int kColorTolerance = 2;

TEST(RectifiedSearchTest, EachSidesPairRecoversTheWallBehindTheBarAtItsDepth) {
  const Rig rig = ToedInRig();
  const RigRectification plan = PlanRectification(rig);
  ASSERT_EQ(plan.service, RigService::kRectified);
  const HiddenAreaInput input = BarInput(rig, plan);
  HiddenArea out;
  EstimateHiddenArea(input, HiddenAreaParams{}, &out);
  // Each row of the bar (u = 70..89) splits at its middle, 79: the left half (10 px) is the
  // left camera's, the right half the right's, every pixel its own side's.
  const Found both = Check(rig, out);
  EXPECT_EQ(both.pixels, kBar.area());
  EXPECT_EQ(both.from_left, 10 * kBar.height);
  EXPECT_EQ(both.from_right, 10 * kBar.height);
  EXPECT_EQ(cv::countNonZero(out.cover_class == static_cast<int>(CoverClass::kOwnSide)), kBar.area());
  EXPECT_LT(both.worst_depth_m, kDepthTolerance_m);
  EXPECT_LE(both.worst_color, kColorTolerance);
  // Each pair alone: the whole bar from that side, the other half as the other's stand-in.
  for (const CameraRole alone : kSideRoles) {
    HiddenAreaInput one = input;
    (alone == CameraRole::kLeft ? one.right : one.left) = SideImages{};
    HiddenArea single;
    EstimateHiddenArea(one, HiddenAreaParams{}, &single);
    const Found f = Check(rig, single);
    EXPECT_EQ(f.pixels, kBar.area()) << ToString(alone);
    EXPECT_EQ(alone == CameraRole::kLeft ? f.from_left : f.from_right, kBar.area()) << ToString(alone);
    EXPECT_LT(f.worst_depth_m, kDepthTolerance_m) << ToString(alone);
    EXPECT_LE(f.worst_color, kColorTolerance) << ToString(alone);
  }
}

}  // namespace
}  // namespace halfdr
