#include "halfdr/method/side_depth.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace halfdr {
namespace {

constexpr double kFb = 570.0 * 200.0;  // the paper rig's f b, mm px

std::uint16_t Mm(double disparity) { return static_cast<std::uint16_t>(std::lround(kFb / disparity)); }

// One row: a surface whose disparity falls by `slope` px per pixel from 90 px at u = 0.
cv::Mat SlantedRow(int width, double slope) {
  cv::Mat depth(1, width, CV_16UC1);
  for (int u = 0; u < width; ++u) depth.at<std::uint16_t>(0, u) = Mm(90.0 - slope * u);
  return depth;
}

TEST(SideDepthTest, AGapOnOneSurfaceIsClosedAlongIt) {
  cv::Mat depth = SlantedRow(40, 0.05);
  const cv::Mat truth = depth.clone();
  depth.colRange(10, 16).setTo(0);  // 6 pixels
  SideDepthParams params;
  params.gap_px = 8;
  cv::Mat out;
  const SideDepthCounts counts = PrepareSideDepth(depth, cv::Mat(), kFb, params, cv::Range::all(), &out);
  EXPECT_EQ(counts.gap_pixels, 6);
  for (int u = 10; u < 16; ++u) EXPECT_NEAR(out.at<std::uint16_t>(0, u), truth.at<std::uint16_t>(0, u), 1) << u;
  // Longer than gap_px: left open.
  depth.colRange(10, 20).setTo(0);
  EXPECT_EQ(PrepareSideDepth(depth, cv::Mat(), kFb, params, cv::Range::all(), &out).gap_pixels, 0);
  EXPECT_EQ(out.at<std::uint16_t>(0, 12), 0);
}

TEST(SideDepthTest, AGapIsClosedUpToGapPxAndOnlyBetweenEndsWithinTheStepBound) {
  SideDepthParams params;
  params.gap_px = 8;
  params.max_step_px = 1.0;
  cv::Mat out;
  // Exactly gap_px long: closed; one more: open.
  for (const int n : {8, 9}) {
    cv::Mat depth = SlantedRow(40, 0.05);
    depth.colRange(10, 10 + n).setTo(0);
    EXPECT_EQ(PrepareSideDepth(depth, cv::Mat(), kFb, params, cv::Range::all(), &out).gap_pixels, n == 8 ? 8 : 0) << n;
  }
  // Ends 0.9 px of disparity apart: one surface, closed; 1.5 px apart: a depth edge, open
  // (and still open with max_step_px twice as loose would close it: 1.5 < 2).
  for (const double step : {0.9, 1.5}) {
    cv::Mat depth(1, 30, CV_16UC1, cv::Scalar(Mm(90)));
    depth.colRange(15, 30).setTo(Mm(90 - step));
    depth.colRange(13, 15).setTo(0);
    const SideDepthCounts counts = PrepareSideDepth(depth, cv::Mat(), kFb, params, cv::Range::all(), &out);
    EXPECT_EQ(counts.gap_pixels, step < 1 ? 2 : 0) << step;
  }
}

TEST(SideDepthTest, AShadowOnTheArmsRightContinuesTheSurfaceFromTheRight) {
  // The mirror of the shadow test below: the arm on the gap's left, the surface on its right.
  cv::Mat depth = SlantedRow(60, 0.04);
  const cv::Mat truth = depth.clone();
  cv::Mat arm(1, 60, CV_8UC1, cv::Scalar(0));
  arm.colRange(10, 20).setTo(255);
  depth.colRange(10, 20).setTo(Mm(120));  // the arm, nearer
  depth.colRange(20, 30).setTo(0);        // its shadow, on its right
  SideDepthParams params;
  params.shadow_px = 16;
  cv::Mat out;
  const SideDepthCounts counts = PrepareSideDepth(depth, arm, kFb, params, cv::Range::all(), &out);
  EXPECT_EQ(counts.shadow_pixels, 9);
  for (int u = 21; u < 30; ++u) EXPECT_NEAR(out.at<std::uint16_t>(0, u), truth.at<std::uint16_t>(0, u), 2) << u;
  EXPECT_EQ(out.at<std::uint16_t>(0, 20), 0);  // next to the arm: left without depth
  for (int u = 10; u < 20; ++u) EXPECT_EQ(out.at<std::uint16_t>(0, u), Mm(120)) << u;  // the arm as it was
}

TEST(SideDepthTest, AGapAcrossADepthEdgeOrBesideTheImageStaysOpen) {
  cv::Mat depth(1, 30, CV_16UC1, cv::Scalar(Mm(90)));
  depth.colRange(15, 30).setTo(Mm(85));  // a 5 px step
  depth.colRange(13, 17).setTo(0);
  depth.colRange(0, 2).setTo(0);  // at the image's edge: one end only
  SideDepthParams params;
  params.gap_px = 8;
  params.shadow_px = 16;
  cv::Mat out;
  const SideDepthCounts counts = PrepareSideDepth(depth, cv::Mat(), kFb, params, cv::Range::all(), &out);
  EXPECT_EQ(counts.gap_pixels + counts.shadow_pixels, 0);
  EXPECT_EQ(cv::countNonZero(out != depth), 0);
}

TEST(SideDepthTest, AShadowBesideTheArmContinuesTheSurfaceAndTheArmIsNeverFilled) {
  cv::Mat depth = SlantedRow(60, 0.04);
  const cv::Mat truth = depth.clone();
  cv::Mat arm(1, 60, CV_8UC1, cv::Scalar(0));
  arm.colRange(40, 50).setTo(255);
  depth.colRange(40, 50).setTo(Mm(120));  // the arm, nearer
  depth.colRange(30, 40).setTo(0);        // its shadow, on its left
  depth.colRange(45, 47).setTo(0);        // a hole inside the arm
  SideDepthParams params;
  params.shadow_px = 16;
  cv::Mat out;
  const SideDepthCounts counts = PrepareSideDepth(depth, arm, kFb, params, cv::Range::all(), &out);
  EXPECT_EQ(counts.shadow_pixels, 9);
  for (int u = 30; u < 39; ++u) EXPECT_NEAR(out.at<std::uint16_t>(0, u), truth.at<std::uint16_t>(0, u), 2) << u;
  EXPECT_EQ(out.at<std::uint16_t>(0, 39), 0);  // next to the arm: mixed, left without depth
  EXPECT_EQ(out.at<std::uint16_t>(0, 45), 0);
  EXPECT_EQ(out.at<std::uint16_t>(0, 46), 0);
  // Not beside the arm (no mask): a gap with one end is left open.
  EXPECT_EQ(PrepareSideDepth(depth, cv::Mat(), kFb, params, cv::Range::all(), &out).shadow_pixels, 0);
  // Longer than shadow_px: left open.
  params.shadow_px = 9;
  EXPECT_EQ(PrepareSideDepth(depth, arm, kFb, params, cv::Range::all(), &out).shadow_pixels, 0);
}

TEST(SideDepthTest, SmoothingAveragesOneSurfaceAndKeepsEdgesAndHoles) {
  std::mt19937 random(5);
  std::normal_distribution<double> noise(0.0, 0.3);  // px of disparity
  cv::Mat depth(20, 40, CV_16UC1);
  for (int v = 0; v < 20; ++v) {
    for (int u = 0; u < 40; ++u) depth.at<std::uint16_t>(v, u) = Mm((u < 20 ? 90.0 : 80.0) + noise(random));
  }
  depth.at<std::uint16_t>(10, 5) = 0;
  SideDepthParams params;
  params.smooth = 5.0;
  cv::Mat out;
  PrepareSideDepth(depth, cv::Mat(), kFb, params, cv::Range::all(), &out);
  double error_before = 0, error_after = 0;
  int n = 0;
  for (int v = 2; v < 18; ++v) {
    for (int u = 2; u < 38; ++u) {
      if (u == 5 && v == 10) continue;
      const double truth = u < 20 ? 90.0 : 80.0;
      error_before += std::abs(kFb / depth.at<std::uint16_t>(v, u) - truth);
      error_after += std::abs(kFb / out.at<std::uint16_t>(v, u) - truth);
      ++n;
    }
  }
  EXPECT_LT(error_after, 0.6 * error_before);
  // The 10 px edge stays sharp: no pixel takes a disparity between the two surfaces.
  for (int v = 0; v < 20; ++v) {
    EXPECT_GT(kFb / out.at<std::uint16_t>(v, 19), 88.5) << v;
    EXPECT_LT(kFb / out.at<std::uint16_t>(v, 20), 81.5) << v;
  }
  EXPECT_EQ(out.at<std::uint16_t>(10, 5), 0);
  // Only the rows asked for: the rest is copied.
  PrepareSideDepth(depth, cv::Mat(), kFb, params, cv::Range(5, 8), &out);
  EXPECT_EQ(cv::countNonZero(out.rowRange(0, 5) != depth.rowRange(0, 5)), 0);
  EXPECT_EQ(cv::countNonZero(out.rowRange(8, 20) != depth.rowRange(8, 20)), 0);
  EXPECT_GT(cv::countNonZero(out.rowRange(5, 8) != depth.rowRange(5, 8)), 0);
}

TEST(SideDepthTest, DepthWithoutNoiseStaysWithinItsRounding) {
  // A slanted plane and a step, in whole millimetres: the rounding is all the noise, and
  // the smoothing is scaled to it.
  cv::Mat depth(20, 40, CV_16UC1);
  for (int v = 0; v < 20; ++v) {
    for (int u = 0; u < 40; ++u) depth.at<std::uint16_t>(v, u) = Mm((u < 20 ? 90.0 : 88.5) - 0.03 * u - 0.02 * v);
  }
  SideDepthParams params;
  params.smooth = 5.0;
  cv::Mat out;
  PrepareSideDepth(depth, cv::Mat(), kFb, params, cv::Range::all(), &out);
  cv::Mat difference;
  cv::absdiff(out, depth, difference);
  double largest = 0;
  cv::minMaxLoc(difference, nullptr, &largest);
  EXPECT_LE(largest, 1.0);
  // A flat surface in whole millimetres has no noise at all: nothing changes.
  const cv::Mat flat(20, 40, CV_16UC1, cv::Scalar(1300));
  PrepareSideDepth(flat, cv::Mat(), kFb, params, cv::Range::all(), &out);
  EXPECT_EQ(cv::countNonZero(out != flat), 0);
}

}  // namespace
}  // namespace halfdr
