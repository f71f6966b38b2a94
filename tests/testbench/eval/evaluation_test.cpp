#include "halfdr/eval/evaluation.h"

#include <cmath>

#include <gtest/gtest.h>

namespace halfdr {
namespace {

const cv::Size kSize(4, 3);

// A frame at t_s, the arm over column 1 (class c), `cls` at pixel (1, 1); when `changed`,
// (1, 1) is another color than in the past image.
TruthFrame Frame(double t_s, bool changed, OcclusionClass cls) {
  TruthFrame truth;
  truth.t_s = t_s;
  truth.arm_free_bgr = cv::Mat(kSize, CV_8UC3, cv::Scalar(100, 100, 100));
  truth.arm_free_depth_mm = cv::Mat(kSize, CV_16UC1, cv::Scalar(1500));
  truth.truth_class = cv::Mat::zeros(kSize, CV_8UC1);
  truth.truth_class.col(1).setTo(static_cast<int>(OcclusionClass::kNeither));
  truth.truth_class.at<std::uint8_t>(1, 1) = static_cast<std::uint8_t>(cls);
  if (changed) {
    truth.changed = cv::Mat::zeros(kSize, CV_8UC1);
    truth.changed.at<std::uint8_t>(1, 1) = 255;
    truth.arm_free_bgr.at<cv::Vec3b>(1, 1) = cv::Vec3b(20, 20, 20);
  }
  return truth;
}

TEST(ChangeClockTest, KeepsWhenEachPixelLastChangedAndWhenASensorLastSawIt) {
  ChangeClock clock;
  TruthFrame before = Frame(0.0, false, OcclusionClass::kNeither);
  clock.Update(&before);
  EXPECT_TRUE(before.last_change_s.empty());  // nothing has changed yet
  // It changes under the arm, where no camera sees it.
  TruthFrame hidden = Frame(1.0, true, OcclusionClass::kNeither);
  clock.Update(&hidden);
  EXPECT_EQ(hidden.last_change_s.at<double>(1, 1), 1.0);
  EXPECT_TRUE(std::isinf(hidden.last_seen_s.at<double>(1, 1)));
  EXPECT_LT(hidden.last_seen_s.at<double>(1, 1), hidden.last_change_s.at<double>(1, 1));
  EXPECT_EQ(hidden.last_seen_s.at<double>(1, 0), 1.0);  // the center sees beside the arm
  // Still hidden a frame later: unchanged, unseen.
  TruthFrame still = Frame(2.0, true, OcclusionClass::kNeither);
  clock.Update(&still);
  EXPECT_EQ(still.last_change_s.at<double>(1, 1), 1.0);
  EXPECT_TRUE(std::isinf(still.last_seen_s.at<double>(1, 1)));
  // The left camera sees it: seen since the change.
  TruthFrame seen = Frame(3.0, true, OcclusionClass::kLeftOnly);
  clock.Update(&seen);
  EXPECT_EQ(seen.last_change_s.at<double>(1, 1), 1.0);
  EXPECT_EQ(seen.last_seen_s.at<double>(1, 1), 3.0);
  EXPECT_TRUE(std::isinf(seen.last_seen_s.at<double>(0, 1)));  // class c there all along
}

// A frame's cover and the pipeline's arm: the arm over column 1, the cover grey with
// `bump` added to the blue of pixel (row 2, column 1).
HalfDrResult Result(int bump) {
  HalfDrResult result;
  result.arm.center().mask = cv::Mat::zeros(kSize, CV_8UC1);
  result.arm.center().mask.col(1).setTo(255);
  result.cover_bgr = cv::Mat(kSize, CV_8UC3, cv::Scalar(100, 100, 100));
  result.cover_bgr.at<cv::Vec3b>(2, 1)[0] = static_cast<std::uint8_t>(100 + bump);
  return result;
}

TEST(FlickerMeterTest, CountsTheCoversChangeWhereTheArmStaysAndTheBackgroundDoesNot) {
  FlickerMeter meter;
  Scores scores;
  // The first frame has no frame before it: nothing counted.
  meter.Add(Frame(0.0, false, OcclusionClass::kNeither), Result(0), &scores);
  EXPECT_EQ(scores.flicker_pixels, 0);
  // The arm's 3 pixels in both frames; the cover's blue changes by 10 at one of them.
  meter.Add(Frame(0.1, false, OcclusionClass::kNeither), Result(10), &scores);
  EXPECT_EQ(scores.flicker_pixels, 3);
  EXPECT_EQ(scores.flicker_absolute, 10);
  // The true background changes at (1, 1) (another color): that pixel is left out, and a
  // pixel the truth says has no background, (1, 1) again in the frame after, too.
  meter.Add(Frame(0.2, true, OcclusionClass::kNeither), Result(10), &scores);
  EXPECT_EQ(scores.flicker_pixels, 3 + 2);
  EXPECT_EQ(scores.flicker_absolute, 10);
  meter.Add(Frame(0.3, true, OcclusionClass::kNoBackground), Result(4), &scores);
  EXPECT_EQ(scores.flicker_pixels, 3 + 2 + 2);
  EXPECT_EQ(scores.flicker_absolute, 10 + 6);
}

}  // namespace
}  // namespace halfdr
