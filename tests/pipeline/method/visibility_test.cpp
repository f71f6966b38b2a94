#include "halfdr/method/visibility.h"

#include "test_support.h"

namespace halfdr {
namespace {

// A parallel rig by hand: the center at the origin looking along z, the left camera b to
// its left (x = -b in the center's optical frame), the right camera b to its right. A
// center pixel (u, v) at depth z appears in the left camera at u + f b / z.
constexpr int kWidth = 256;  // the remembered point at 1 m lands 100 px right in the left camera
constexpr int kHeight = 8;
constexpr double kFocal = 500;
constexpr double kBaseline = 0.2;
constexpr double kFb = kFocal * kBaseline;  // px m
constexpr int kU = 128, kV = 4;             // the center pixel under test

PinholeCamera Camera(double x_m) {
  const CameraIntrinsics k{kWidth, kHeight, kFocal, kFocal, 0, 0.5 * (kHeight - 1), {}};
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.translation().x() = x_m;
  return PinholeCamera(k, X_WC);
}

struct Rig {
  PinholeCamera center = Camera(0), left = Camera(-kBaseline), right = Camera(kBaseline);
  VisibilityInput input;
  HiddenArea hidden;

  // The memory holds `memory_m` at the pixel under test; the left camera matched it at
  // `match_m`; each side camera sees `left_m` and `right_m` everywhere (0: no depth).
  Rig(double memory_m, double match_m, double left_m, double right_m) {
    const cv::Size size(kWidth, kHeight);
    input.center = &center;
    input.center_rays = center.ImageRays();
    input.memory_depth_mm = cv::Mat::zeros(size, CV_16UC1);
    input.memory_depth_mm.at<std::uint16_t>(kV, kU) = static_cast<std::uint16_t>(memory_m * 1e3);
    input.sides[0] = {&left, cv::Mat(size, CV_16UC1, cv::Scalar(left_m * 1e3)), cv::Mat::zeros(size, CV_8UC1), kFb};
    input.sides[1] = {&right, cv::Mat(size, CV_16UC1, cv::Scalar(right_m * 1e3)), cv::Mat::zeros(size, CV_8UC1), kFb};
    hidden.cover_class = cv::Mat::zeros(size, CV_8UC1);
    hidden.cover_bgr = cv::Mat::zeros(size, CV_8UC3);
    hidden.source = cv::Mat::zeros(size, CV_8UC1);
    hidden.match_u = cv::Mat::zeros(size, CV_32FC1);
    hidden.depth_m = cv::Mat::zeros(size, CV_32FC1);
    hidden.box = cv::Rect(0, 0, kWidth, kHeight);
    hidden.cover_class.at<std::uint8_t>(kV, kU) = static_cast<std::uint8_t>(CoverClass::kOwnSide);
    hidden.cover_bgr.at<cv::Vec3b>(kV, kU) = cv::Vec3b(10, 20, 30);
    hidden.source.at<std::uint8_t>(kV, kU) = 1;
    hidden.match_u.at<float>(kV, kU) = static_cast<float>(kU + kFb / match_m);
    hidden.depth_m.at<float>(kV, kU) = static_cast<float>(match_m);
  }
  int Reject(VisibilityParams params = {}) { return RejectMatchesBehindMemory(input, params, &hidden); }
  bool kept() const { return hidden.source.at<std::uint8_t>(kV, kU) == 1; }
  // Where the remembered point (the center ray at memory_m) appears in the left camera.
  static int LeftColumn(double memory_m) { return kU + static_cast<int>(std::lround(kFb / memory_m)); }
};

TEST(VisibilityTest, AMatchBehindASurfaceStillThereIsRejectedAndFilled) {
  // The memory: a surface at 1 m; the left camera matched the board at 2 m behind it, and
  // sees the surface at 1 m where the remembered point is.
  Rig rig(1.0, 2.0, 1.0, 1.0);
  EXPECT_EQ(rig.Reject(), 1);
  EXPECT_FALSE(rig.kept());
  EXPECT_EQ(rig.hidden.cover_class.at<std::uint8_t>(kV, kU), static_cast<std::uint8_t>(CoverClass::kPast));
  EXPECT_EQ(rig.hidden.cover_bgr.at<cv::Vec3b>(kV, kU), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(rig.hidden.depth_m.at<float>(kV, kU), 0.0f);
  EXPECT_EQ(rig.hidden.match_u.at<float>(kV, kU), 0.0f);
}

TEST(VisibilityTest, AMatchBehindARemovedSurfaceIsKeptWhenEitherSideSeesFreeSpace) {
  // Both side cameras see the board at 2 m through where the surface was: it has gone.
  Rig both(1.0, 2.0, 2.0, 2.0);
  EXPECT_EQ(both.Reject(), 0);
  EXPECT_TRUE(both.kept());
  // Only the right camera sees through; the left one sees something as near as the point.
  Rig right(1.0, 2.0, 1.0, 2.0);
  EXPECT_EQ(right.Reject(), 0);
  EXPECT_TRUE(right.kept());
}

TEST(VisibilityTest, NoEvidenceOfFreeSpaceRejects) {
  // Neither side camera has a depth there.
  Rig no_depth(1.0, 2.0, 0.0, 0.0);
  EXPECT_EQ(no_depth.Reject(), 1);
  // An occluder nearer than the remembered point hides it from both.
  Rig hidden(1.0, 2.0, 0.6, 0.6);
  EXPECT_EQ(hidden.Reject(), 1);
  // The left camera would see through, but its arm covers the whole window: no evidence.
  Rig arm(1.0, 2.0, 2.0, 0.0);
  arm.input.sides[0].arm_mask.setTo(255);
  EXPECT_EQ(arm.Reject(), 1);
  // Its arm covers the projection's own pixel only: the window's other pixels see through.
  Rig arm_at_point(1.0, 2.0, 2.0, 0.0);
  arm_at_point.input.sides[0].arm_mask.at<std::uint8_t>(kV, Rig::LeftColumn(1.0)) = 255;
  EXPECT_EQ(arm_at_point.Reject(), 0);
  // One pixel of the window still shows the surface: it has not gone.
  Rig edge(1.0, 2.0, 2.0, 0.0);
  edge.input.sides[0].depth_mm.at<std::uint16_t>(kV + 1, Rig::LeftColumn(1.0) - 1) = 1000;
  EXPECT_EQ(edge.Reject(), 1);
}

TEST(VisibilityTest, MatchesInFrontOfTheMemoryWithinAPixelOrWithoutAMemoryAreNotTested) {
  // Nearer than the memory: something came in front of it.
  EXPECT_EQ(Rig(1.0, 0.8, 1.0, 1.0).Reject(), 0);
  // Behind by less than behind_px of disparity: f b (1/1 - 1/1.004) = 0.4 px.
  EXPECT_EQ(Rig(1.0, 1.004, 1.0, 1.0).Reject(), 0);
  // Behind by 1.25 px (1/1 - 1/1.0127): rejected; with a 2 px threshold, kept.
  EXPECT_EQ(Rig(1.0, 1.0127, 1.0, 1.0).Reject(), 1);
  VisibilityParams lax;
  lax.behind_px = 2;
  EXPECT_EQ(Rig(1.0, 1.0127, 1.0, 1.0).Reject(lax), 0);
  // No depth in the memory, or the rule off.
  Rig unknown(1.0, 2.0, 1.0, 1.0);
  unknown.input.memory_depth_mm.setTo(0);
  EXPECT_EQ(unknown.Reject(), 0);
  VisibilityParams off;
  off.enabled = false;
  EXPECT_EQ(Rig(1.0, 2.0, 1.0, 1.0).Reject(off), 0);
}

TEST(VisibilityTest, ALineOfSightThroughTheRememberedSurfaceShowsItGone) {
  // No side camera shows anything, but the memory holds a plane at 1 m along the whole row:
  // the left camera's line of sight to the match at 2 m comes out in front of that plane
  // where it is one surface (50 px left of the pixel): the left camera sees the match
  // through it, so the plane has gone there.
  Rig plane(1.0, 2.0, 0.0, 0.0);
  plane.input.memory_depth_mm.row(kV).setTo(1000);
  EXPECT_EQ(plane.Reject(), 0);
  // The plane ends 20 px left of the pixel, the board at 2 m beyond: the line of sight comes
  // out at that depth edge, past the plane's end, as a line of sight past an edge does.
  Rig edge(1.0, 2.0, 0.0, 0.0);
  edge.input.memory_depth_mm.row(kV).setTo(1000);
  edge.input.memory_depth_mm(cv::Rect(0, kV, kU - 20, 1)).setTo(2000);
  EXPECT_EQ(edge.Reject(), 1);
  // Memory unknown on the way: no evidence.
  Rig unknown(1.0, 2.0, 0.0, 0.0);
  unknown.input.memory_depth_mm.row(kV).setTo(1000);
  unknown.input.memory_depth_mm.at<std::uint16_t>(kV, kU - 10) = 0;
  EXPECT_EQ(unknown.Reject(), 1);
}

TEST(VisibilityTest, NearAChangeTheCenterSawTheMatchIsKeptAndSeenGoneIsMarked) {
  Rig changed(1.0, 2.0, 1.0, 1.0);
  changed.input.near_change = cv::Mat::zeros(kHeight, kWidth, CV_8UC1);
  changed.input.near_change.at<std::uint8_t>(kV, kU) = 255;
  EXPECT_EQ(changed.Reject(), 0);
  // Seen gone by a side camera: marked, so that the memory forgets its depth there.
  Rig gone(1.0, 2.0, 2.0, 2.0);
  cv::Mat seen_gone;
  EXPECT_EQ(RejectMatchesBehindMemory(gone.input, {}, &gone.hidden, &seen_gone), 0);
  EXPECT_EQ(seen_gone.at<std::uint8_t>(kV, kU), 255);
  EXPECT_EQ(cv::countNonZero(seen_gone), 1);
}

TEST(VisibilityTest, AMissingSideCameraGivesNoEvidence) {
  Rig rig(1.0, 2.0, 1.0, 2.0);
  rig.input.sides[1] = {};
  EXPECT_EQ(rig.Reject(), 1);
}

}  // namespace
}  // namespace halfdr
