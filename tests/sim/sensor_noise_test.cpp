#include "halfdr/sim/sensor_noise.h"

#include <cmath>

#include "test_support.h"

namespace halfdr::sim {
namespace {

PinholeCamera PaperCamera() {
  return PinholeCamera(CameraIntrinsics{640, 480, 570.3, 570.3, 319.5, 239.5, {}}, Eigen::Isometry3d::Identity());
}

struct Moments {
  double mean = 0;
  double sd = 0;
};

Moments Of(const cv::Mat& depth_mm) {
  cv::Scalar mean, sd;
  cv::Mat as_double;
  depth_mm.convertTo(as_double, CV_64F);
  cv::meanStdDev(as_double, mean, sd);
  return {mean[0], sd[0]};
}

TEST(SensorNoiseTest, NormalFromKeyIsStandardNormal) {
  double sum = 0, sum2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = NormalFromKey(static_cast<std::uint64_t>(i));
    sum += x;
    sum2 += x * x;
  }
  EXPECT_NEAR(sum / n, 0, 0.01);
  EXPECT_NEAR(std::sqrt(sum2 / n), 1, 0.01);
  EXPECT_EQ(NormalFromKey(42), NormalFromKey(42));
}

TEST(SensorNoiseTest, AxialNoiseGrowsWithTheSquareOfDepth) {
  // Khoshelham & Oude Elberink: sigma_z = 1.425e-3 z^2 m.
  SensorNoise noise;
  noise.axial_noise = true;
  for (double z : {1.0, 2.0, 3.0}) {
    cv::Mat depth(480, 640, CV_16UC1, cv::Scalar(z * 1000));
    cv::Mat color(480, 640, CV_8UC3, cv::Scalar(100, 100, 100));
    ApplySensorNoise(noise, 7, 0, CameraRole::kCenter, PaperCamera(), &depth, &color);
    const Moments m = Of(depth);
    const double sigma_mm = 1.425 * z * z;
    EXPECT_NEAR(m.mean, z * 1000, 0.05) << z;
    // Rounding to whole millimetres adds 1/12 mm^2 of variance.
    EXPECT_NEAR(m.sd, std::sqrt(sigma_mm * sigma_mm + 1.0 / 12), 0.02 * sigma_mm) << z;
    EXPECT_EQ(cv::norm(color, cv::Mat(480, 640, CV_8UC3, cv::Scalar(100, 100, 100)), cv::NORM_INF), 0);  // color untouched
  }
}

TEST(SensorNoiseTest, DisparityIsQuantizedToAnEighthPixel) {
  SensorNoise noise;
  noise.disparity_step_px = 1.0 / 8;
  const double fb = 570.3 * 0.075;
  cv::Mat depth(1, 400, CV_16UC1);
  for (int u = 0; u < 400; ++u) depth.at<std::uint16_t>(0, u) = static_cast<std::uint16_t>(1200 + u);
  cv::Mat color(1, 400, CV_8UC3, cv::Scalar::all(0));
  ApplySensorNoise(noise, 7, 0, CameraRole::kLeft, PaperCamera(), &depth, &color);
  for (int u = 0; u < 400; ++u) {
    const double z = 1.2 + u * 1e-3;
    const double level = std::round(fb / z * 8) / 8;
    EXPECT_EQ(depth.at<std::uint16_t>(0, u), DepthMToMm(fb / level)) << u;
  }
  // At 1.5 m one step of 1/8 px is fb / d^2 / 8 = 6.6 mm: few distinct depths remain.
  EXPECT_LT(cv::countNonZero(depth != depth.at<std::uint16_t>(0, 0)), 400);
}

TEST(SensorNoiseTest, NoReturnStaysNoReturnAndTheSameSeedGivesTheSameBytes) {
  const SensorNoise noise = XtionNoise();
  cv::Mat depth(480, 640, CV_16UC1, cv::Scalar(1500));
  depth(cv::Rect(0, 0, 100, 100)).setTo(0);
  cv::Mat color(480, 640, CV_8UC3, cv::Scalar(60, 120, 200));
  cv::Mat d1 = depth.clone(), c1 = color.clone(), d2 = depth.clone(), c2 = color.clone();
  cv::Mat d3 = depth.clone(), c3 = color.clone();
  ApplySensorNoise(noise, 7, 5, CameraRole::kRight, PaperCamera(), &d1, &c1);
  ApplySensorNoise(noise, 7, 5, CameraRole::kRight, PaperCamera(), &d2, &c2);
  ApplySensorNoise(noise, 7, 6, CameraRole::kRight, PaperCamera(), &d3, &c3);
  EXPECT_EQ(cv::countNonZero(d1(cv::Rect(0, 0, 100, 100))), 0);
  EXPECT_EQ(cv::countNonZero(d1 != d2), 0);
  EXPECT_EQ(cv::norm(c1, c2, cv::NORM_INF), 0);
  EXPECT_GT(cv::countNonZero(d1 != d3), 1000);  // another frame, other noise
}

TEST(SensorNoiseTest, ColorGainIsOnePerSensorAndChannel) {
  SensorNoise noise;
  noise.color_gain_sigma = 0.03;
  cv::Mat depth(10, 10, CV_16UC1, cv::Scalar(0));
  cv::Mat left(10, 10, CV_8UC3, cv::Scalar(100, 100, 100)), right = left.clone(), left_later = left.clone();
  ApplySensorNoise(noise, 7, 0, CameraRole::kLeft, PaperCamera(), &depth, &left);
  ApplySensorNoise(noise, 7, 9, CameraRole::kLeft, PaperCamera(), &depth, &left_later);
  ApplySensorNoise(noise, 7, 0, CameraRole::kRight, PaperCamera(), &depth, &right);
  EXPECT_EQ(cv::norm(left, left_later, cv::NORM_INF), 0);  // the same sensor: the same gains
  EXPECT_GT(cv::norm(left, right, cv::NORM_INF), 0);        // another sensor: other gains
  const cv::Vec3b pixel = left.at<cv::Vec3b>(3, 3);
  for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(pixel[ch], 100, 15);
  EXPECT_EQ(cv::norm(left.row(0), left.row(9), cv::NORM_INF), 0);  // uniform over the image
}

}  // namespace
}  // namespace halfdr::sim
