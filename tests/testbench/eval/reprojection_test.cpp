// Pins ClassesByReprojection (reprojection.h) on a small parallel rig: a wall both sides
// see is class both; something nearer in one side's depth where X_gt projects takes that
// side away (b, a, c); no arm-free depth is no_background; pixels outside the center arm
// mask stay not_arm; a side's own arm mask, a missing depth return and a projection off the
// side image hide X_gt; a one-sided rig never gives the missing side; tolerance_px decides
// a depth mismatch just inside vs just outside.
#include "halfdr/eval/reprojection.h"

#include "test_support.h"

namespace halfdr {
namespace {

using OC = OcclusionClass;

// 40 x 8 px, f = 100 px, baseline b = 0.1 m: f b = 10000 mm px. The wall at 2 m has a
// disparity of f b / z = 5 px: center pixel u lands at u + 5 in the left view (the left
// camera sits at -b along the center's optical x) and at u - 5 in the right one.
constexpr int kWidth = 40;
constexpr int kHeight = 8;
constexpr double kFocal = 100.0;
constexpr double kBaseline = 0.1;
constexpr std::uint16_t kWall = 2000;
constexpr int kRow = 3;
constexpr int kU = 20;  // the arm pixel the tests look at: left sees it at 25, right at 15
constexpr double kTolerance = 0.5;

Rig MakeRig() {
  CameraIntrinsics k;
  k.width = kWidth;
  k.height = kHeight;
  k.fx = k.fy = kFocal;
  k.cx = (kWidth - 1) / 2.0;
  k.cy = (kHeight - 1) / 2.0;
  // Sensor bodies: x forward, y left, z up; the left camera at +b along y, the right at -b.
  PerCamera<Eigen::Isometry3d> X_WB = PerCamera<Eigen::Isometry3d>::Filled(Eigen::Isometry3d::Identity());
  X_WB.left().translation() = Eigen::Vector3d(0, kBaseline, 1.0);
  X_WB.center().translation() = Eigen::Vector3d(0, 0, 1.0);
  X_WB.right().translation() = Eigen::Vector3d(0, -kBaseline, 1.0);
  return Rig(PerCamera<CameraIntrinsics>::Filled(k), X_WB);
}

struct Scene {
  Rig rig = MakeRig();
  cv::Mat center_arm = cv::Mat::zeros(kHeight, kWidth, CV_8UC1);
  cv::Mat arm_free_depth = cv::Mat(kHeight, kWidth, CV_16UC1, cv::Scalar(kWall));
  PerCamera<RgbdView> views;
  PerCamera<cv::Mat> arm_masks;

  Scene() {
    for (CameraRole role : kCameraRoles) {
      views[role].color_bgr = cv::Mat(kHeight, kWidth, CV_8UC3, cv::Scalar(50, 60, 70));
      views[role].depth_mm = cv::Mat(kHeight, kWidth, CV_16UC1, cv::Scalar(kWall));
    }
    center_arm.at<std::uint8_t>(kRow, kU) = 255;
  }
  std::uint16_t& Depth(CameraRole side, int u) { return views[side].depth_mm.at<std::uint16_t>(kRow, u); }
  // A nearer bar (an arm, another surface) over a side view's column u.
  void Bar(CameraRole side, int u) { views[side].depth_mm.col(u).setTo(cv::Scalar(1000)); }
  cv::Mat Classes(double tolerance_px = kTolerance) const {
    return ClassesByReprojection(rig, center_arm, arm_free_depth, views, arm_masks, tolerance_px);
  }
  OC At(double tolerance_px = kTolerance) const {
    return static_cast<OC>(Classes(tolerance_px).at<std::uint8_t>(kRow, kU));
  }
};

TEST(ReprojectionTest, AWallBothSidesSeeIsClassBothAndTheRestNotArm) {
  const Scene s;
  const cv::Mat classes = s.Classes();
  ASSERT_EQ(classes.type(), CV_8UC1);
  ASSERT_EQ(classes.size(), cv::Size(kWidth, kHeight));
  EXPECT_EQ(static_cast<OC>(classes.at<std::uint8_t>(kRow, kU)), OC::kBoth);
  // Every other pixel is outside the center arm mask: not_arm (0).
  EXPECT_EQ(cv::countNonZero(classes), 1);
}

TEST(ReprojectionTest, SomethingNearerInOneSideTakesThatSideAway) {
  Scene left_hidden;
  left_hidden.Bar(CameraRole::kLeft, kU + 5);
  EXPECT_EQ(left_hidden.At(), OC::kRightOnly);
  Scene right_hidden;
  right_hidden.Bar(CameraRole::kRight, kU - 5);
  EXPECT_EQ(right_hidden.At(), OC::kLeftOnly);
  Scene both_hidden;
  both_hidden.Bar(CameraRole::kLeft, kU + 5);
  both_hidden.Bar(CameraRole::kRight, kU - 5);
  EXPECT_EQ(both_hidden.At(), OC::kNeither);
  // A bar beside where X_gt lands changes nothing.
  Scene beside;
  beside.Bar(CameraRole::kLeft, kU + 4);
  beside.Bar(CameraRole::kRight, kU - 6);
  EXPECT_EQ(beside.At(), OC::kBoth);
}

TEST(ReprojectionTest, ClassesPerPixelAlongARow) {
  // Arm pixels 10, 20 and 30 in the row; the left bar at 25 hides only pixel 20 from the left.
  Scene s;
  s.center_arm.at<std::uint8_t>(kRow, 10) = 255;
  s.center_arm.at<std::uint8_t>(kRow, 30) = 255;
  s.Bar(CameraRole::kLeft, 25);
  const cv::Mat classes = s.Classes();
  EXPECT_EQ(static_cast<OC>(classes.at<std::uint8_t>(kRow, 10)), OC::kBoth);
  EXPECT_EQ(static_cast<OC>(classes.at<std::uint8_t>(kRow, 20)), OC::kRightOnly);
  EXPECT_EQ(static_cast<OC>(classes.at<std::uint8_t>(kRow, 30)), OC::kBoth);
  EXPECT_EQ(static_cast<OC>(classes.at<std::uint8_t>(kRow, 29)), OC::kNotArm);
}

TEST(ReprojectionTest, NoArmFreeDepthIsNoBackground) {
  Scene s;
  s.arm_free_depth.at<std::uint16_t>(kRow, kU) = kNoDepth;
  EXPECT_EQ(s.At(), OC::kNoBackground);
}

TEST(ReprojectionTest, ASidePixelInsideThatSidesArmMaskDoesNotSee) {
  Scene s;
  s.arm_masks.left() = cv::Mat::zeros(kHeight, kWidth, CV_8UC1);
  s.arm_masks.left().at<std::uint8_t>(kRow, kU + 5) = 255;  // depth there still the wall's
  EXPECT_EQ(s.At(), OC::kRightOnly);
  s.arm_masks.right() = cv::Mat::zeros(kHeight, kWidth, CV_8UC1);
  s.arm_masks.right().at<std::uint8_t>(kRow, kU - 4) = 255;  // not where X_gt lands
  EXPECT_EQ(s.At(), OC::kRightOnly);
  s.arm_masks.right().at<std::uint8_t>(kRow, kU - 5) = 255;
  EXPECT_EQ(s.At(), OC::kNeither);
}

TEST(ReprojectionTest, NoDepthReturnOrOffTheSideImageDoesNotSee) {
  Scene no_return;
  no_return.Depth(CameraRole::kRight, kU - 5) = kNoDepth;
  EXPECT_EQ(no_return.At(), OC::kLeftOnly);
  // Center pixel 2 lands at 7 in the left view and at -3, off the image, in the right.
  Scene edge;
  edge.center_arm.at<std::uint8_t>(kRow, 2) = 255;
  EXPECT_EQ(static_cast<OC>(edge.Classes().at<std::uint8_t>(kRow, 2)), OC::kLeftOnly);
  edge.center_arm.at<std::uint8_t>(kRow, 37) = 255;  // lands at 42 in the left view, off it
  EXPECT_EQ(static_cast<OC>(edge.Classes().at<std::uint8_t>(kRow, 37)), OC::kRightOnly);
}

TEST(ReprojectionTest, AOneSidedRigNeverYieldsTheMissingSide) {
  // Without the right camera: the wall is left only; hidden from the left it is class c,
  // even while a right view with a clear wall is handed in.
  Scene s;
  s.rig = MakeRig().WithoutSide(CameraRole::kRight);
  EXPECT_EQ(s.At(), OC::kLeftOnly);
  s.views.right() = RgbdView{};
  EXPECT_EQ(s.At(), OC::kLeftOnly);
  s.Bar(CameraRole::kLeft, kU + 5);
  EXPECT_EQ(s.At(), OC::kNeither);

  Scene t;
  t.rig = MakeRig().WithoutSide(CameraRole::kLeft);
  t.views.left() = RgbdView{};
  EXPECT_EQ(t.At(), OC::kRightOnly);
  t.Bar(CameraRole::kRight, kU - 5);
  EXPECT_EQ(t.At(), OC::kNeither);
}

TEST(ReprojectionTest, ToleranceDecidesADepthMismatch) {
  // X_gt at 2000 mm has disparity 10000 / 2000 = 5 px. The left view's depth d there has
  // disparity 10000 / d; it sees X_gt when |10000 / d - 5| <= 0.5, d in [1818.2, 2222.2]:
  //   1819: 5.4975 (inside)   1818: 5.50055 (outside)
  //   2222: 4.50045 (inside)  2223: 4.49843 (outside)
  const std::pair<std::uint16_t, OC> cases[] = {
      {1819, OC::kBoth}, {1818, OC::kRightOnly}, {2222, OC::kBoth}, {2223, OC::kRightOnly}};
  for (const auto& [depth, want] : cases) {
    Scene s;
    s.Depth(CameraRole::kLeft, kU + 5) = depth;
    EXPECT_EQ(s.At(), want) << depth << " mm";
  }
  // A wider tolerance accepts 1818 (0.50055 px off); a narrower one rejects 1819.
  Scene s;
  s.Depth(CameraRole::kLeft, kU + 5) = 1818;
  EXPECT_EQ(s.At(0.501), OC::kBoth);
  s.Depth(CameraRole::kLeft, kU + 5) = 1819;
  EXPECT_EQ(s.At(0.497), OC::kRightOnly);
}

}  // namespace
}  // namespace halfdr
