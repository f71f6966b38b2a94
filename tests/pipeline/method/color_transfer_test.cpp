#include "halfdr/method/color_transfer.h"

#include <cmath>
#include <random>

#include "halfdr/geometry/pose.h"
#include "halfdr/method/hidden_area.h"
#include "test_support.h"

namespace halfdr {
namespace {

TEST(ColorTransferTest, TheChannelFitIgnoresOutliers) {
  std::vector<float> side, center;
  std::mt19937 random(3);
  std::uniform_real_distribution<float> level(20, 230);
  for (int i = 0; i < 1000; ++i) {
    const float s = level(random);
    side.push_back(s);
    // One pair in five is another surface (a wrong pair): far off the line.
    center.push_back(i % 5 == 0 ? level(random) : 0.9f * s);
  }
  const ChannelMap map = FitChannel(side, center);
  EXPECT_NEAR(map.gain, 0.9, 0.002);
}

// Three cameras 0.2 m apart facing a textured wall 2 m away; each side sensor has its
// own gains.
class ColorTransferRigTest : public ::testing::Test {
 protected:
  void SetUp() override {
    PerCamera<CameraIntrinsics> k = PerCamera<CameraIntrinsics>::Filled({160, 120, 150, 150, 79.5, 59.5, {}});
    rig_ = Rig(k, {PoseFromXyzRpy({0, 0.2, 1}, {0, 0, 0}), PoseFromXyzRpy({0, 0, 1}, {0, 0, 0}),
                   PoseFromXyzRpy({0, -0.2, 1}, {0, 0, 0})});
    for (CameraRole role : kCameraRoles) {
      const PinholeCamera& camera = rig_.camera(role);
      color_[role] = cv::Mat(120, 160, CV_8UC3);
      depth_[role] = cv::Mat(120, 160, CV_16UC1, cv::Scalar(2000));
      for (int v = 0; v < 120; ++v) {
        for (int u = 0; u < 160; ++u) {
          const Eigen::Vector3d p = camera.Unproject(Eigen::Vector2d(u, v), 2.0);
          cv::Vec3b c;
          for (int ch = 0; ch < 3; ++ch) {
            const double truth = 128 + 90 * std::sin(7 * p.y() + 2 * ch) * std::cos(5 * p.z() - ch);
            c[ch] = static_cast<std::uint8_t>(std::lround(Distort(role, ch, truth)));
          }
          color_[role].at<cv::Vec3b>(v, u) = c;
        }
      }
    }
    arm_ = cv::Mat::zeros(120, 160, CV_8UC1);
    arm_(cv::Rect(70, 0, 20, 120)).setTo(255);
  }

  // The left sensor is 8 % too bright in blue and red, the right one 6 % too dark in
  // green; the center is the reference.
  static double Distort(CameraRole role, int ch, double level) {
    if (role == CameraRole::kLeft) return ch != 1 ? 1.08 * level : level;
    if (role == CameraRole::kRight) return ch == 1 ? 0.94 * level : level;
    return level;
  }

  void Fit(ColorTransfer* transfer) const {
    transfer->Fit(color_.center(), depth_.center(), arm_, {&color_.left(), &color_.right()},
                  {&depth_.left(), &depth_.right()}, {nullptr, nullptr});
  }

  Rig rig_;
  PerCamera<cv::Mat> color_;
  PerCamera<cv::Mat> depth_;
  cv::Mat arm_;
};

TEST_F(ColorTransferRigTest, EachSideIsMappedToTheCentersColors) {
  ColorTransferParams params;
  params.enabled = true;
  params.stride_px = 4;  // a small image
  ColorTransfer transfer(rig_, params);
  Fit(&transfer);
  const ColorMap& left = transfer.maps()[0];
  const ColorMap& right = transfer.maps()[1];
  ASSERT_TRUE(left.fitted && right.fitted);
  EXPECT_GT(left.pairs, 200);
  EXPECT_NEAR(left.channels[0].gain, 1 / 1.08, 0.005);
  EXPECT_NEAR(left.channels[1].gain, 1.0, 0.005);
  EXPECT_NEAR(right.channels[1].gain, 1 / 0.94, 0.005);
  // Applied to what each side recovered.
  HiddenArea hidden;
  hidden.source = cv::Mat::zeros(120, 160, CV_8UC1);
  hidden.cover_bgr = cv::Mat::zeros(120, 160, CV_8UC3);
  hidden.source.at<std::uint8_t>(5, 75) = 1;
  hidden.cover_bgr.at<cv::Vec3b>(5, 75) = cv::Vec3b(108, 100, 216);
  hidden.source.at<std::uint8_t>(5, 80) = 2;
  hidden.cover_bgr.at<cv::Vec3b>(5, 80) = cv::Vec3b(100, 100, 100);
  transfer.Apply(&hidden);
  const cv::Vec3b l = hidden.cover_bgr.at<cv::Vec3b>(5, 75);
  EXPECT_NEAR(l[0], 100, 1);
  EXPECT_NEAR(l[1], 100, 1);
  EXPECT_NEAR(l[2], 200, 1);
  EXPECT_NEAR(hidden.cover_bgr.at<cv::Vec3b>(5, 80)[1], 106, 1);  // 100 / 0.94
  // Inside a box only: the pixel outside it keeps its color.
  hidden.cover_bgr.at<cv::Vec3b>(5, 75) = cv::Vec3b(108, 100, 216);
  hidden.cover_bgr.at<cv::Vec3b>(5, 80) = cv::Vec3b(100, 100, 100);
  transfer.Apply(&hidden, cv::Rect(78, 0, 10, 120));
  EXPECT_EQ(hidden.cover_bgr.at<cv::Vec3b>(5, 75), cv::Vec3b(108, 100, 216));
  EXPECT_EQ(hidden.cover_bgr.at<cv::Vec3b>(5, 80), right.Apply(cv::Vec3b(100, 100, 100)));
}

TEST_F(ColorTransferRigTest, OffNothingIsFittedNorApplied) {
  // The settings that fit both sides above (EachSideIsMappedToTheCentersColors), off.
  ColorTransferParams off;
  off.stride_px = 4;
  off.enabled = false;
  ColorTransfer disabled(rig_, off);
  Fit(&disabled);
  EXPECT_FALSE(disabled.maps()[0].fitted);
  EXPECT_FALSE(disabled.maps()[1].fitted);
  HiddenArea hidden;
  hidden.source = cv::Mat::zeros(120, 160, CV_8UC1);
  hidden.cover_bgr = cv::Mat::zeros(120, 160, CV_8UC3);
  hidden.source.at<std::uint8_t>(5, 75) = 1;
  hidden.cover_bgr.at<cv::Vec3b>(5, 75) = cv::Vec3b(108, 100, 216);
  disabled.Apply(&hidden);
  EXPECT_EQ(hidden.cover_bgr.at<cv::Vec3b>(5, 75), cv::Vec3b(108, 100, 216));
}

TEST_F(ColorTransferRigTest, TooFewPairsOrNoDepthNothingIsMapped) {
  // On by default; the default grid (8 px) finds fewer pairs than min_pairs in this small
  // image: counted, not used.
  ColorTransferParams defaults;
  ASSERT_TRUE(defaults.enabled);
  ColorTransfer sparse(rig_, defaults);
  Fit(&sparse);
  EXPECT_GT(sparse.maps()[0].pairs, 0);
  EXPECT_LT(sparse.maps()[0].pairs, defaults.min_pairs);
  EXPECT_FALSE(sparse.maps()[0].fitted);
  // Depth nowhere: no pairs, no map.
  ColorTransferParams on;
  on.stride_px = 4;
  ColorTransfer transfer(rig_, on);
  const cv::Mat no_depth = cv::Mat::zeros(120, 160, CV_16UC1);
  transfer.Fit(color_.center(), no_depth, arm_, {&color_.left(), &color_.right()}, {&depth_.left(), &depth_.right()},
               {nullptr, nullptr});
  EXPECT_FALSE(transfer.maps()[0].fitted);
  EXPECT_EQ(transfer.maps()[0].pairs, 0);
}

}  // namespace
}  // namespace halfdr
