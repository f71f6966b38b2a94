// The pictures and their keys.

#include "halfdr/display/colorize.h"

#include <limits>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "test_support.h"

namespace halfdr {
namespace {

using ::halfdr::testing::InputErrorOf;

// The color map's color of a level.
cv::Vec3b MapColor(int colormap, int level) {
  cv::Mat one(1, 1, CV_8UC1, cv::Scalar(level)), out;
  cv::applyColorMap(one, out, colormap);
  return out.at<cv::Vec3b>(0, 0);
}

TEST(ColorizeTest, DepthRunsOverARoundedRangeWithNoReturnBlack) {
  cv::Mat depth(2, 2, CV_16UC1);
  depth.at<std::uint16_t>(0, 0) = 0;
  depth.at<std::uint16_t>(0, 1) = 1200;
  depth.at<std::uint16_t>(1, 0) = 1800;
  depth.at<std::uint16_t>(1, 1) = 2800;
  const ColoredMap map = ColorizeDepth(depth);
  EXPECT_EQ(map.bgr.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 0));
  EXPECT_DOUBLE_EQ(map.key.lo, 1000);  // 1200 to 2800 in steps of 500
  EXPECT_DOUBLE_EQ(map.key.hi, 3000);
  EXPECT_EQ(map.bgr.at<cv::Vec3b>(1, 0), MapColor(cv::COLORMAP_TURBO, 102));  // 0.4 of the way
  EXPECT_EQ(map.key.colormap, cv::COLORMAP_TURBO);
  // A range given is kept; what lies outside it saturates.
  const ColoredMap fixed = ColorizeDepth(depth, 0, 2000);
  EXPECT_DOUBLE_EQ(fixed.key.hi, 2000);
  EXPECT_EQ(fixed.bgr.at<cv::Vec3b>(1, 1), MapColor(cv::COLORMAP_TURBO, 255));
}

TEST(ColorizeTest, ClassesTakeThePalettesColorsOverTheDimmedImage) {
  cv::Mat codes = cv::Mat::zeros(1, 3, CV_8UC1);
  codes.at<std::uint8_t>(0, 1) = static_cast<std::uint8_t>(CoverClass::kLeftFromRight);
  codes.at<std::uint8_t>(0, 2) = static_cast<std::uint8_t>(OcclusionClass::kNeither);
  const cv::Mat back(1, 3, CV_8UC3, cv::Scalar(90, 60, 30));
  const ColoredMap cover = ColorizeCoverClasses(codes, back);
  EXPECT_EQ(cover.bgr.at<cv::Vec3b>(0, 0), cv::Vec3b(30, 20, 10));
  EXPECT_EQ(cover.bgr.at<cv::Vec3b>(0, 1), DisplayColor(CoverClass::kLeftFromRight));
  EXPECT_EQ(cover.key.swatches.size(), 6u);
  const ColoredMap truth = ColorizeTruthClasses(codes);
  EXPECT_EQ(truth.bgr.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(truth.bgr.at<cv::Vec3b>(0, 2), DisplayColor(OcclusionClass::kNeither));
  EXPECT_EQ(truth.key.swatches.size(), 5u);
  EXPECT_NE(InputErrorOf([&] { ColorizeCoverClasses(cv::Mat(1, 1, CV_16UC1)); }), "");
  EXPECT_NE(InputErrorOf([&] { ColorizeCoverClasses(codes, cv::Mat(2, 2, CV_8UC3)); }), "");
}

TEST(ColorizeTest, AgeReadsRunsImageAndDrawsThePastImageAsTheOldest) {
  cv::Mat image(1, 4, CV_16UC1);
  image.at<std::uint16_t>(0, 0) = 0;      // nothing filled
  image.at<std::uint16_t>(0, 1) = 1;      // 0 ms
  image.at<std::uint16_t>(0, 2) = 2501;   // 2.5 s
  image.at<std::uint16_t>(0, 3) = 65535;  // the past image
  const cv::Mat age_s = AgeSecondsFromImage(image);
  EXPECT_LT(age_s.at<float>(0, 0), 0);
  EXPECT_FLOAT_EQ(age_s.at<float>(0, 1), 0);
  EXPECT_FLOAT_EQ(age_s.at<float>(0, 2), 2.5f);
  EXPECT_EQ(age_s.at<float>(0, 3), std::numeric_limits<float>::infinity());
  const ColoredMap map = ColorizeAge(age_s, 5);
  EXPECT_EQ(map.bgr.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(map.bgr.at<cv::Vec3b>(0, 1), MapColor(cv::COLORMAP_VIRIDIS, 0));
  EXPECT_EQ(map.bgr.at<cv::Vec3b>(0, 2), MapColor(cv::COLORMAP_VIRIDIS, 128));
  EXPECT_EQ(map.bgr.at<cv::Vec3b>(0, 3), MapColor(cv::COLORMAP_VIRIDIS, 255));
}

TEST(ColorizeTest, ErrorIsTheChannelMeanInsideTheMask) {
  const cv::Mat a(1, 2, CV_8UC3, cv::Scalar(100, 100, 100));
  cv::Mat b(1, 2, CV_8UC3, cv::Scalar(100, 100, 100));
  b.at<cv::Vec3b>(0, 0) = {132, 132, 132};  // 32 levels: half the default scale
  b.at<cv::Vec3b>(0, 1) = {0, 0, 0};
  cv::Mat mask(1, 2, CV_8UC1, cv::Scalar(255));
  mask.at<std::uint8_t>(0, 1) = 0;
  const ColoredMap map = ColorizeError(a, b, mask);
  EXPECT_EQ(map.bgr.at<cv::Vec3b>(0, 0), MapColor(cv::COLORMAP_INFERNO, 128));
  EXPECT_EQ(map.bgr.at<cv::Vec3b>(0, 1), cv::Vec3b(0, 0, 0));
  EXPECT_NE(InputErrorOf([&] { ColorizeError(a, cv::Mat(2, 2, CV_8UC3)); }), "");
}

TEST(ColorizeTest, LabelsNameTheValuesPresent) {
  cv::Mat label = cv::Mat::zeros(1, 3, CV_16UC1);
  label.at<std::uint16_t>(0, 1) = 1;
  label.at<std::uint16_t>(0, 2) = 1000;
  const ColoredMap map = ColorizeLabels(label, {{1, "floor"}, {1000, "base_link"}, {7, "absent"}});
  ASSERT_EQ(map.key.swatches.size(), 3u);
  EXPECT_EQ(map.key.swatches[0].name, "0 nothing");
  EXPECT_EQ(map.key.swatches[1].name, "1 floor");
  EXPECT_EQ(map.key.swatches[2].name, "1000 base_link");
  EXPECT_NE(map.bgr.at<cv::Vec3b>(0, 1), map.bgr.at<cv::Vec3b>(0, 2));
  // Many values: at most 12 lines, the last saying how many more.
  cv::Mat many(1, 40, CV_16UC1);
  for (int u = 0; u < 40; ++u) many.at<std::uint16_t>(0, u) = static_cast<std::uint16_t>(u + 1);
  const ColoredMap crowded = ColorizeLabels(many);
  ASSERT_EQ(crowded.key.swatches.size(), 12u);
  EXPECT_EQ(crowded.key.swatches.back().name, "+29 more");
}

TEST(ColorizeTest, TheKeyIsDrawnBesideTheMapNotOverIt) {
  cv::Mat depth(240, 320, CV_16UC1, cv::Scalar(1500));
  const ColoredMap map = ColorizeDepth(depth, 1000, 2000);
  const cv::Mat keyed = WithKey(map);
  EXPECT_EQ(keyed.rows, 240);
  ASSERT_GT(keyed.cols, 320 + 40);
  EXPECT_EQ(cv::norm(keyed(cv::Rect(0, 0, 320, 240)), map.bgr, cv::NORM_INF), 0);
  // The bar runs from the top color down to the bottom one.
  const cv::Vec3b hi = MapColor(cv::COLORMAP_TURBO, 255), lo = MapColor(cv::COLORMAP_TURBO, 0);
  bool top = false, bottom = false;
  for (int v = 0; v < keyed.rows; ++v) {
    for (int u = 320; u < keyed.cols; ++u) {
      top = top || keyed.at<cv::Vec3b>(v, u) == hi;
      bottom = bottom || keyed.at<cv::Vec3b>(v, u) == lo;
    }
  }
  EXPECT_TRUE(top && bottom);
  // A legend taller than its map makes the sheet taller.
  const ColoredMap small = ColorizeTruthClasses(cv::Mat::zeros(20, 20, CV_8UC1));
  EXPECT_GT(WithKey(small).rows, 20 + 5 * 14);
  const cv::Mat sheet = SideBySide({{"a", keyed}, {"b", WithKey(small)}});
  EXPECT_EQ(sheet.cols, keyed.cols + 8 + WithKey(small).cols);
}

}  // namespace
}  // namespace halfdr
