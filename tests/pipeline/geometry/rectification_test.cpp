#include "halfdr/geometry/rectification.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

#include "halfdr/common/error.h"
#include "halfdr/geometry/pose.h"
#include "test_support.h"

namespace halfdr {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

CameraIntrinsics Xtion(std::vector<double> distortion = {}) {
  return {640, 480, 570.3, 570.3, 319.5, 239.5, std::move(distortion)};
}

// A rig like the paper's: sensors at y = +0.2, 0, -0.2 m looking along world +x; the
// sides yawed (toward the center for positive toe) and raised.

Rig MakeRig(double toe_deg, double raise_m, std::vector<double> distortion = {}) {
  PerCamera<CameraIntrinsics> k = PerCamera<CameraIntrinsics>::Filled(Xtion(distortion));
  PerCamera<Eigen::Isometry3d> X_WB = PerCamera<Eigen::Isometry3d>::Filled(Eigen::Isometry3d::Identity());
  X_WB[CameraRole::kLeft] = PoseFromXyzRpy({0, 0.2, raise_m}, {0, 0, -toe_deg * kDeg});
  X_WB[CameraRole::kRight] = PoseFromXyzRpy({0, -0.2, raise_m}, {0, 0, toe_deg * kDeg});
  return Rig(k, X_WB);
}

TEST(CameraLensTest, ImageRayInvertsTheLens) {
  const PinholeCamera camera(Xtion({-0.1, 0.05, 0.001, -0.002, 0.01}), Eigen::Isometry3d::Identity());
  for (const Eigen::Vector3d& p_C : {Eigen::Vector3d(0.3, -0.2, 1.2), Eigen::Vector3d(-0.5, 0.35, 1.0),
                                    Eigen::Vector3d(0.0, 0.0, 2.0)}) {
    const Eigen::Vector2d uv = camera.ImagePointFromCamera(p_C);
    const Eigen::Vector2d ray = camera.ImageRay(uv);
    EXPECT_NEAR(ray.x(), p_C.x() / p_C.z(), 1e-9);
    EXPECT_NEAR(ray.y(), p_C.y() / p_C.z(), 1e-9);
  }
}

TEST(CameraLensTest, ImagePointAgreesWithOpenCv) {
  const CameraIntrinsics k = Xtion({-0.1, 0.05, 0.001, -0.002, 0.01});
  const PinholeCamera camera(k, Eigen::Isometry3d::Identity());
  cv::Mat K;
  cv::eigen2cv(k.K(), K);
  const std::vector<cv::Point3d> points = {{0.3, -0.2, 1.2}, {-0.5, 0.35, 1.0}};
  std::vector<cv::Point2d> expected;
  cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, k.distortion, expected);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2d uv = camera.ImagePointFromCamera({points[i].x, points[i].y, points[i].z});
    EXPECT_NEAR(uv.x(), expected[i].x, 1e-9);
    EXPECT_NEAR(uv.y(), expected[i].y, 1e-9);
  }
}

TEST(RectificationTest, AParallelRigWithoutLensIsServedAsItIs) {
  const RigRectification plan = PlanRectification(MakeRig(0, 0));
  EXPECT_EQ(plan.service, RigService::kAsIs);
  EXPECT_TRUE(plan.reasons.empty());
}

TEST(RectificationTest, LensDistortionAloneIsServedRectified) {
  const RigRectification plan = PlanRectification(MakeRig(0, 0, {-0.1, 0.05, 0, 0, 0}));
  ASSERT_EQ(plan.service, RigService::kRectified);
  EXPECT_NEAR(plan.right.center_rotation_deg, 0.0, 1e-9);
  EXPECT_NEAR(plan.right.side_rotation_deg, 0.0, 1e-9);
}

// A world point seen by the center and the right camera lands on one row of the rectified
// pair, at the disparity f b / z, and the maps lead back to where the real cameras see it.
TEST(RectificationTest, TheRectifiedPairIsParallelViewAndItsMapsLeadBack) {
  const Rig rig = MakeRig(10, 0.03, {-0.1, 0.05, 0, 0, 0});
  const RigRectification plan = PlanRectification(rig);
  ASSERT_EQ(plan.service, RigService::kRectified);
  const SideRectification& pair = plan.right;
  ASSERT_TRUE(pair.present);
  EXPECT_NEAR(pair.baseline_m, std::hypot(0.2, 0.03), 1e-12);
  for (const Eigen::Vector3d& p_W : {Eigen::Vector3d(1.3, -0.1, 0.05), Eigen::Vector3d(1.6, 0.2, -0.15)}) {
    double z_c = 0, z_s = 0;
    const Eigen::Vector2d c = pair.center.Project(p_W, &z_c);
    const Eigen::Vector2d s = pair.side.Project(p_W, &z_s);
    EXPECT_NEAR(z_c, z_s, 1e-9);
    EXPECT_NEAR(c.y(), s.y(), 1e-9);
    EXPECT_NEAR(c.x() - s.x(), pair.center.intrinsics().fx * pair.baseline_m / z_c, 1e-9);
    // The maps at the rectified pixels read the real images where the real cameras see p.
    const Eigen::Vector2d real_s = rig.right().ProjectToImage(p_W);
    const cv::Point2f at(static_cast<float>(s.x()), static_cast<float>(s.y()));
    cv::Mat x, y;
    cv::getRectSubPix(pair.side_map.map_x, {1, 1}, at, x);
    cv::getRectSubPix(pair.side_map.map_y, {1, 1}, at, y);
    EXPECT_NEAR(x.at<float>(0), real_s.x(), 0.02);
    EXPECT_NEAR(y.at<float>(0), real_s.y(), 0.02);
    // And the real center pixel nearest p goes to its rectified position.
    const Eigen::Vector2d real_c = rig.center().ProjectToImage(p_W);
    const int u = static_cast<int>(std::lround(real_c.x()));
    const int v = static_cast<int>(std::lround(real_c.y()));
    const cv::Vec2f q = pair.center_to_rectified.at<cv::Vec2f>(v, u);
    const Eigen::Vector3d ray_W = rig.center().X_WC().linear() *
                                  Eigen::Vector3d(rig.center().ImageRay({u, v}).x(), rig.center().ImageRay({u, v}).y(), 1);
    const Eigen::Vector2d expected = pair.center.Project(rig.center().p_WCo() + ray_W);
    EXPECT_NEAR(q[0], expected.x(), 1e-3);
    EXPECT_NEAR(q[1], expected.y(), 1e-3);
  }
}

TEST(RectificationTest, DepthIsRescaledToTheRectifiedFrame) {
  // A wall 1.5 m ahead of the right camera, seen by it toed in 10 degrees.
  const Rig rig = MakeRig(10, 0);
  const RigRectification plan = PlanRectification(rig);
  const SideRectification& pair = plan.right;
  const PinholeCamera& real = rig.right();
  cv::Mat depth(480, 640, CV_16UC1, cv::Scalar(1500));
  cv::Mat rectified;
  RectifyDepth(depth, pair.side_map, pair.center.intrinsics().fx * pair.baseline_m * 1e3, 1.0, &rectified);
  const Eigen::Vector2d uv(320, 240);
  const std::uint16_t z_rect = rectified.at<std::uint16_t>(240, 320);
  ASSERT_NE(z_rect, kNoDepth);
  // The point the rectified ray meets on the wall z_S = 1.5 m, and its z in the pair's frame.
  const Eigen::Vector3d ray_R((uv.x() - pair.side.intrinsics().cx) / pair.side.intrinsics().fx,
                              (uv.y() - pair.side.intrinsics().cy) / pair.side.intrinsics().fy, 1.0);
  const Eigen::Vector3d ray_S = real.X_CW().linear() * pair.side.X_WC().linear() * ray_R;
  EXPECT_NEAR(z_rect, 1500.0 / ray_S.z(), 1.0);
}

// Resampling row bands gives, inside the bands, what resampling the whole image gives,
// leaves the rest alone, and a mask takes its pixels' depth away.
TEST(RectificationTest, BandsResampleOnlyTheirPixels) {
  const Rig rig = MakeRig(10, 0.03, {-0.1, 0.05, 0, 0, 0});
  const SideRectification& pair = PlanRectification(rig).right;
  const double fb = pair.center.intrinsics().fx * pair.baseline_m * 1e3;
  cv::Mat depth(480, 640, CV_16UC1), color(480, 640, CV_8UC3);
  cv::randu(depth, 1000, 1100);  // one surface, rough within a step of 1 px of disparity
  cv::randu(color, 0, 255);
  depth(cv::Rect(300, 200, 40, 30)).setTo(0);  // a hole
  cv::Mat whole_depth, whole_color;
  RectifyDepth(depth, pair.side_map, fb, 1.0, &whole_depth);
  RectifyImage(color, pair.side_map, &whole_color);
  const std::vector<RowBand> bands = {{100, 50, 400}, {240, 0, 10000}, {241, -20, 300}, {-3, 0, 5}, {5000, 0, 5}};
  cv::Mat band_depth(whole_depth.size(), CV_16UC1, cv::Scalar(7)), band_color(whole_color.size(), CV_8UC3, cv::Scalar::all(7));
  RectifyDepthBands(depth, pair.side_map, fb, 1.0, bands, &band_depth);
  RectifyImageBands(color, pair.side_map, bands, &band_color);
  const auto in_band = [&](int u, int v) {
    for (const RowBand& b : bands) {
      if (b.v == v && u >= b.first && u <= b.last) return true;
    }
    return false;
  };
  int inside = 0;
  for (int v = 0; v < whole_depth.rows; ++v) {
    for (int u = 0; u < whole_depth.cols; ++u) {
      if (in_band(u, v)) {
        ++inside;
        ASSERT_EQ(band_depth.at<std::uint16_t>(v, u), whole_depth.at<std::uint16_t>(v, u)) << u << ", " << v;
        ASSERT_EQ(band_color.at<cv::Vec3b>(v, u), whole_color.at<cv::Vec3b>(v, u)) << u << ", " << v;
      } else {
        ASSERT_EQ(band_depth.at<std::uint16_t>(v, u), 7) << u << ", " << v;
        ASSERT_EQ(band_color.at<cv::Vec3b>(v, u), cv::Vec3b(7, 7, 7)) << u << ", " << v;
      }
    }
  }
  EXPECT_GT(inside, 600);
  // Masked: no depth where the nearest real pixel is masked, the rest unchanged.
  const cv::Mat mask = cv::Mat::zeros(480, 640, CV_8UC1);
  mask(cv::Rect(0, 0, 640, 160)).setTo(255);
  cv::Mat masked = band_depth.clone();
  RectifyDepthBands(depth, pair.side_map, fb, 1.0, bands, &masked, mask);
  int zeroed = 0, kept = 0;
  for (const RowBand& b : bands) {
    if (b.v < 0 || b.v >= masked.rows) continue;
    for (int u = std::max(b.first, 0); u <= std::min(b.last, masked.cols - 1); ++u) {
      const float y = pair.side_map.map_y.at<float>(b.v, u);
      const float x = pair.side_map.map_x.at<float>(b.v, u);
      if (!(x >= -0.5f && x < 639.5f && y >= -0.5f && y < 479.5f)) continue;
      if (static_cast<int>(y + 0.5f) < 160) {
        EXPECT_EQ(masked.at<std::uint16_t>(b.v, u), 0);
        ++zeroed;
      } else {
        EXPECT_EQ(masked.at<std::uint16_t>(b.v, u), whole_depth.at<std::uint16_t>(b.v, u));
        ++kept;
      }
    }
  }
  EXPECT_GT(zeroed, 100);
  EXPECT_GT(kept, 100);
}

TEST(RectificationTest, ARigNoRectificationServesIsRefusedSayingWhy) {
  const Rig away = MakeRig(80, 0);
  EXPECT_THAT(halfdr::testing::InputErrorOf([&] { PlanRectification(away); }),
              ::testing::HasSubstr("left camera looks 80.0 degrees away from the center camera's view"));
  PerCamera<Eigen::Isometry3d> X_WB = PerCamera<Eigen::Isometry3d>::Filled(Eigen::Isometry3d::Identity());
  X_WB[CameraRole::kLeft] = PoseFromXyzRpy({0, 0.2, 0}, {0, 0, 0});
  X_WB[CameraRole::kRight] = PoseFromXyzRpy({0.4, -0.1, 0}, {0, 0, 0});
  const Rig forward(PerCamera<CameraIntrinsics>::Filled(Xtion()), X_WB);
  EXPECT_THAT(halfdr::testing::InputErrorOf([&] { PlanRectification(forward); }),
              ::testing::HasSubstr("right camera is 400.0 mm in front of the center camera"));
}

}  // namespace
}  // namespace halfdr
