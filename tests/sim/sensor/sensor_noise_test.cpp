#include "halfdr/sim/sensor/sensor_noise.h"

#include <algorithm>
#include <cmath>

#include "halfdr/geometry/pose.h"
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
  noise.axial = AxialNoise::kKhoshelham;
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

TEST(SensorNoiseTest, NguyenAxialNoiseOnAFrontalPlane) {
  // Nguyen, Izadi & Lovell: sigma_z = 0.0012 + 0.0019 (z - 0.4)^2 m; no angle term at 0 deg.
  SensorNoise noise;
  noise.axial = AxialNoise::kNguyen;
  cv::Mat depth(480, 640, CV_16UC1, cv::Scalar(1500));
  cv::Mat color(480, 640, CV_8UC3, cv::Scalar::all(0));
  ApplySensorNoise(noise, 3, 0, CameraRole::kCenter, PaperCamera(), &depth, &color);
  const double sigma_mm = 1.2 + 1.9 * 1.1 * 1.1;
  const Moments m = Of(depth(cv::Rect(200, 150, 240, 180)));  // near the axis: the ray is the normal
  EXPECT_NEAR(m.mean, 1500, 0.1);
  EXPECT_NEAR(m.sd, std::sqrt(sigma_mm * sigma_mm + 1.0 / 12), 0.03 * sigma_mm);
}

// A plane z = z0 + slope (u - 320) mm: tilted about the camera's y axis. A steep plane
// leaves the 16-bit range near the image's sides, away from what the tests measure; it is
// clamped there (converting a value out of range is undefined behaviour, which UBSan in
// the clang build reports).
cv::Mat TiltedPlane(double z0_mm, double slope_mm_per_px) {
  cv::Mat depth(480, 640, CV_16UC1);
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      depth.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(std::clamp(z0_mm + slope_mm_per_px * (u - 320), 0.0, 65535.0));
    }
  }
  return depth;
}

TEST(SensorNoiseTest, NguyenNoiseGrowsAtSteepAngles) {
  SensorNoise noise;
  noise.axial = AxialNoise::kNguyen;
  cv::Mat color(480, 640, CV_8UC3, cv::Scalar::all(0));
  // Residuals about the plane, at about 0 and about 75 degrees (slope 1500 / 570 * tan 75).
  const auto residual_sd = [&](double slope) {
    const cv::Mat plane = TiltedPlane(1500, slope);
    cv::Mat depth = plane.clone();
    ApplySensorNoise(noise, 3, 0, CameraRole::kCenter, PaperCamera(), &depth, &color);
    cv::Mat a, b;
    depth(cv::Rect(300, 200, 40, 80)).convertTo(a, CV_64F);
    plane(cv::Rect(300, 200, 40, 80)).convertTo(b, CV_64F);
    cv::Scalar mean, sd;
    cv::meanStdDev(a - b, mean, sd);
    return sd[0];
  };
  const double frontal = residual_sd(0);
  const double steep = residual_sd(1500.0 / 570.3 * std::tan(DegToRad(75)));
  // theta^2 / (pi/2 - theta)^2 = 25 at 75 deg: 0.0001 / sqrt(1.5) * 25 = 2.0 mm more.
  EXPECT_NEAR(frontal, 3.5, 0.2);
  EXPECT_NEAR(steep, 3.5 + 0.0001 / std::sqrt(1.5) * 25 * 1e3, 0.4);
}

TEST(SensorNoiseTest, ProjectorShadowsFallBesideNearObjectsOnTheFarSide) {
  // A box at 1 m before a wall at 2 m; the projector 75 mm to the camera's right (+x) does
  // not light a strip of the wall left of the box, f b (1/z_near - 1/z_far) = 21.4 px wide.
  SensorNoise noise;
  noise.projector_shadows = true;
  cv::Mat depth(480, 640, CV_16UC1, cv::Scalar(2000));
  depth(cv::Rect(300, 200, 100, 100)).setTo(1000);
  cv::Mat color(480, 640, CV_8UC3, cv::Scalar::all(0));
  ApplySensorNoise(noise, 3, 0, CameraRole::kCenter, PaperCamera(), &depth, &color);
  EXPECT_EQ(cv::countNonZero(depth(cv::Rect(0, 250, 640, 1)) == 0), 21);
  EXPECT_EQ(cv::countNonZero(depth(cv::Rect(279, 250, 21, 1)) == 0), 21);  // just left of the box
  EXPECT_EQ(cv::countNonZero(depth(cv::Rect(0, 100, 640, 1)) == 0), 0);   // above it: all lit
  // The projector on the other side: the shadow moves to the right.
  noise.projector_offset_m = -0.075;
  depth.setTo(2000);
  depth(cv::Rect(300, 200, 100, 100)).setTo(1000);
  ApplySensorNoise(noise, 3, 0, CameraRole::kCenter, PaperCamera(), &depth, &color);
  EXPECT_EQ(cv::countNonZero(depth(cv::Rect(400, 250, 21, 1)) == 0), 21);
}

TEST(SensorNoiseTest, EdgesAreRaggedAndInteriorsIntact) {
  SensorNoise noise;
  noise.edge_dropout = 0.5;
  cv::Mat depth(480, 640, CV_16UC1, cv::Scalar(2000));
  depth(cv::Rect(200, 100, 200, 200)).setTo(1500);
  cv::Mat color(480, 640, CV_8UC3, cv::Scalar::all(0));
  ApplySensorNoise(noise, 3, 0, CameraRole::kCenter, PaperCamera(), &depth, &color);
  // The box's left edge: 2 columns beside the jump (one each side), 200 rows.
  const int lost = cv::countNonZero(depth(cv::Rect(199, 100, 2, 200)) == 0);
  EXPECT_NEAR(lost, 200, 40);
  EXPECT_EQ(cv::countNonZero(depth(cv::Rect(210, 110, 180, 180)) == 0), 0);
  // Lateral jitter moves the edge by about a pixel (sigma_L 0.8 px): a column beside it
  // reads across with probability P(0.8 |N| > 0.5) / 2 = 0.27.
  SensorNoise jitter;
  jitter.lateral_jitter = true;
  cv::Mat step(480, 640, CV_16UC1, cv::Scalar(2000));
  step(cv::Rect(320, 0, 320, 480)).setTo(1500);
  ApplySensorNoise(jitter, 3, 0, CameraRole::kCenter, PaperCamera(), &step, &color);
  const int across = cv::countNonZero(step(cv::Rect(319, 0, 1, 480)) == 1500);
  EXPECT_NEAR(across / 480.0, 0.27, 0.06);
  EXPECT_EQ(cv::countNonZero(step(cv::Rect(0, 0, 310, 480)) != 2000), 0);
}

TEST(SensorNoiseTest, InterferenceHolesWhereTwoProjectorsLightTheSurface) {
  SensorNoise noise;
  noise.interference_dropout = 0.2;
  const PinholeCamera camera = PaperCamera();
  // Two sensors side by side before a wall at 1.5 m: they overlap in most of the image.
  Eigen::Isometry3d X_WR = Eigen::Isometry3d::Identity();
  X_WR.translation().x() = 0.2;
  const PinholeCamera right(camera.intrinsics(), X_WR);
  cv::Mat left_depth(480, 640, CV_16UC1, cv::Scalar(1500)), right_depth = left_depth.clone();
  cv::Mat color(480, 640, CV_8UC3, cv::Scalar::all(0)), color2 = color.clone();
  SensorImages images;
  images.camera = {&camera, nullptr, &right};
  images.depth_mm = {&left_depth, nullptr, &right_depth};
  images.color_bgr = {&color, nullptr, &color2};
  ApplySensorNoise(noise, 3, 0, images);
  // The left sensor's right part overlaps the right sensor's view: 20 % of its windows lost.
  const double lost_overlap = cv::countNonZero(left_depth(cv::Rect(200, 0, 440, 480)) == 0) / (440.0 * 480);
  EXPECT_NEAR(lost_overlap, 0.2, 0.02);
  // Its first 70 columns are outside the other sensor's view (f 0.2 / 1.5 = 76 px): none lost.
  EXPECT_EQ(cv::countNonZero(left_depth(cv::Rect(0, 0, 70, 480)) == 0), 0);
  // Holes come in 4 x 4 windows.
  const cv::Mat window = left_depth(cv::Rect(400, 200, 40, 40)) == 0;
  for (int v = 0; v < 40; v += 4) {
    for (int u = 0; u < 40; u += 4) {
      const int n = cv::countNonZero(window(cv::Rect(u, v, 4, 4)));
      EXPECT_TRUE(n == 0 || n == 16) << u << "," << v;
    }
  }
  // A sensor alone has none.
  cv::Mat alone(480, 640, CV_16UC1, cv::Scalar(1500));
  ApplySensorNoise(noise, 3, 0, CameraRole::kLeft, camera, &alone, &color);
  EXPECT_EQ(cv::countNonZero(alone == 0), 0);
}

TEST(SensorNoiseTest, NoiseLevelScalesTheRandomPartsOnly) {
  SensorNoise noise = XtionNoise();
  ScaleNoise(0, &noise);
  EXPECT_EQ(noise.axial, AxialNoise::kNone);
  EXPECT_FALSE(noise.lateral_jitter);
  EXPECT_EQ(noise.edge_dropout, 0);
  EXPECT_EQ(noise.color_noise_sigma, 0);
  EXPECT_EQ(noise.disparity_step_px, 0.125);
  EXPECT_TRUE(noise.projector_shadows);
  SensorNoise doubled = XtionNoise();
  ScaleNoise(2, &doubled);
  EXPECT_EQ(doubled.sigma_scale, 2);
  EXPECT_EQ(doubled.edge_dropout, 1.0);  // capped
  EXPECT_EQ(doubled.color_gain_sigma, 0.06);
}

}  // namespace
}  // namespace halfdr::sim
