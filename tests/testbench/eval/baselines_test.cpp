// Pins the baselines the pipeline is compared with (baselines.h): past_only is the past
// image (empty without one); inpaint changes only the arm area and fills a flat image's
// arm area with its color; homography warps side views that are a pure translation of the
// center back onto the center's arm-free content, leaves a side's own arm area out, and
// is all black when no side view is there.
#include "halfdr/eval/baselines.h"

#include <opencv2/imgproc.hpp>

#include "test_support.h"

namespace halfdr {
namespace {

constexpr int kWidth = 320;
constexpr int kHeight = 240;
constexpr int kShift = 6;     // how far the side views are shifted against the center, px
constexpr int kMargin = 16;   // of the texture beyond the center view on each side
const cv::Rect kArm(120, 80, 80, 80);  // the center's arm area

// A well-textured random image (fixed seed), lightly blurred so that ORB finds corners
// that survive the warp's interpolation.
cv::Mat Texture() {
  cv::Mat big(kHeight, kWidth + 2 * kMargin, CV_8UC3);
  cv::RNG rng(12345);
  rng.fill(big, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(big, big, cv::Size(5, 5), 1.0);
  return big;
}

// The view of a camera whose center pixel u sees texture column u + kMargin + dx.
cv::Mat View(const cv::Mat& texture, int dx) { return texture(cv::Rect(kMargin + dx, 0, kWidth, kHeight)).clone(); }

struct Scene {
  Triplet frame;
  TruthFrame truth;
  cv::Mat arm_free;  // the center view without the arm
};

// The center view with a flat gray arm over kArm; the left view sees center column u at
// u + kShift, the right at u - kShift (a pure translation each, which is a homography).
Scene MakeScene(bool left, bool right) {
  const cv::Mat texture = Texture();
  Scene s;
  s.arm_free = View(texture, 0);
  cv::Mat center = s.arm_free.clone();
  center(kArm).setTo(cv::Scalar(128, 128, 128));
  s.frame.views.center().color_bgr = center;
  if (left) s.frame.views.left().color_bgr = View(texture, -kShift);
  if (right) s.frame.views.right().color_bgr = View(texture, kShift);
  s.truth.arm_mask.center() = cv::Mat::zeros(kHeight, kWidth, CV_8UC1);
  s.truth.arm_mask.center()(kArm).setTo(255);
  s.truth.arm_free_bgr = s.arm_free;
  return s;
}

double MeanAbs(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  const cv::Scalar m = cv::mean(diff);
  return (m[0] + m[1] + m[2]) / 3.0;
}

TEST(BaselinesTest, PastOnlyIsThePastImage) {
  const Scene s = MakeScene(false, false);
  const cv::Mat past = s.arm_free.clone();
  const Baselines b = ComputeBaselines(s.frame, s.truth, past);
  ASSERT_EQ(b.past_only.size(), past.size());
  ASSERT_EQ(b.past_only.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(b.past_only, past, cv::NORM_INF), 0.0);
  EXPECT_NE(b.past_only.data, past.data);  // a copy, not the caller's buffer
  EXPECT_TRUE(ComputeBaselines(s.frame, s.truth, cv::Mat()).past_only.empty());
}

TEST(BaselinesTest, InpaintChangesOnlyTheArmArea) {
  const Scene s = MakeScene(false, false);
  const Baselines b = ComputeBaselines(s.frame, s.truth, cv::Mat());
  const cv::Mat& center = s.frame.views.center().color_bgr;
  ASSERT_EQ(b.inpaint.size(), center.size());
  ASSERT_EQ(b.inpaint.type(), CV_8UC3);
  cv::Mat outside = s.truth.arm_mask.center() == 0;
  EXPECT_EQ(cv::norm(b.inpaint, center, cv::NORM_INF, outside), 0.0);
  // Inside, the flat gray arm is replaced by something else.
  EXPECT_GT(cv::norm(b.inpaint(kArm), center(kArm), cv::NORM_L1), 0.0);
}

TEST(BaselinesTest, InpaintFillsAFlatImagesArmAreaWithItsColor) {
  // Telea's fill of a flat image drifts by rounding towards the middle of a large hole: on
  // this 80 x 80 arm area it averages about 1.6 levels off, at most 6.
  Scene s = MakeScene(false, false);
  cv::Mat flat(kHeight, kWidth, CV_8UC3, cv::Scalar(60, 120, 180));
  flat(kArm).setTo(cv::Scalar(255, 0, 255));  // the arm
  s.frame.views.center().color_bgr = flat;
  const Baselines b = ComputeBaselines(s.frame, s.truth, cv::Mat());
  const cv::Mat want(kArm.size(), CV_8UC3, cv::Scalar(60, 120, 180));
  EXPECT_LE(MeanAbs(b.inpaint(kArm), want), 2.0);
  EXPECT_LE(cv::norm(b.inpaint(kArm), want, cv::NORM_INF), 8.0);
  // The arm's own color does not leak into the fill.
  flat(kArm).setTo(cv::Scalar(0, 0, 0));
  EXPECT_EQ(cv::norm(ComputeBaselines(s.frame, s.truth, cv::Mat()).inpaint, b.inpaint, cv::NORM_INF), 0.0);
  // A small arm area is filled within a level or two everywhere.
  const cv::Rect small(150, 110, 10, 10);
  flat.setTo(cv::Scalar(60, 120, 180));
  flat(small).setTo(cv::Scalar(255, 0, 255));
  s.truth.arm_mask.center().setTo(0);
  s.truth.arm_mask.center()(small).setTo(255);
  const cv::Mat small_fill = ComputeBaselines(s.frame, s.truth, cv::Mat()).inpaint;
  EXPECT_LE(cv::norm(small_fill(small), want(cv::Rect(0, 0, 10, 10)), cv::NORM_INF), 2.0);
}

TEST(BaselinesTest, HomographyOfTranslatedSideViewsRecoversTheArmArea) {
  const Scene s = MakeScene(true, true);
  const Baselines b = ComputeBaselines(s.frame, s.truth, cv::Mat());
  ASSERT_EQ(b.homography.size(), cv::Size(kWidth, kHeight));
  ASSERT_EQ(b.homography.type(), CV_8UC3);
  // Inside the arm area the gray arm is gone: the cover is the arm-free center.
  const double error = MeanAbs(b.homography(kArm), s.arm_free(kArm));
  EXPECT_LT(error, 3.0);
  // The arm itself is far off (about 17 levels): the test can tell.
  EXPECT_GT(MeanAbs(s.frame.views.center().color_bgr(kArm), s.arm_free(kArm)), 10.0);
}

TEST(BaselinesTest, HomographyFromOneSideAlone) {
  for (const bool left : {true, false}) {
    const Scene s = MakeScene(left, !left);
    const Baselines b = ComputeBaselines(s.frame, s.truth, cv::Mat());
    EXPECT_LT(MeanAbs(b.homography(kArm), s.arm_free(kArm)), 3.0) << (left ? "left" : "right");
  }
}

TEST(BaselinesTest, HomographyLeavesTheSideViewsOwnArmAreaBlack) {
  // Left view only, with an arm mask over what the center sees at (130..150, 90..110):
  // those side pixels are not used, so nothing lands there.
  Scene s = MakeScene(true, false);
  s.truth.arm_mask.left() = cv::Mat::zeros(kHeight, kWidth, CV_8UC1);
  s.truth.arm_mask.left()(cv::Rect(130 + kShift, 90, 20, 20)).setTo(255);
  const Baselines b = ComputeBaselines(s.frame, s.truth, cv::Mat());
  const cv::Rect hidden(133, 93, 14, 14);  // inside, one warp-rounding pixel in from the edge
  EXPECT_EQ(cv::norm(b.homography(hidden), cv::NORM_INF), 0.0);
  const cv::Rect seen(160, 120, 30, 30);
  EXPECT_LT(MeanAbs(b.homography(seen), s.arm_free(seen)), 3.0);
  // With the right view too, the right alone covers that area (not the mean of both).
  s.frame.views.right().color_bgr = View(Texture(), kShift);
  const Baselines both = ComputeBaselines(s.frame, s.truth, cv::Mat());
  EXPECT_LT(MeanAbs(both.homography(hidden), s.arm_free(hidden)), 3.0);
  EXPECT_LT(MeanAbs(both.homography(seen), s.arm_free(seen)), 3.0);
}

TEST(BaselinesTest, WithoutSideViewsTheHomographyImageIsBlack) {
  const Scene s = MakeScene(false, false);
  const Baselines b = ComputeBaselines(s.frame, s.truth, cv::Mat());
  ASSERT_EQ(b.homography.size(), cv::Size(kWidth, kHeight));
  ASSERT_EQ(b.homography.type(), CV_8UC3);
  EXPECT_EQ(cv::countNonZero(b.homography.reshape(1)), 0);
}

}  // namespace
}  // namespace halfdr
