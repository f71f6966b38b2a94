#include "halfdr/geometry/camera.h"


#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

#include "halfdr/common/random.h"
#include "halfdr/common/error.h"
#include "halfdr/geometry/pose.h"
#include "halfdr/geometry/rig.h"
#include "test_support.h"

namespace halfdr {
namespace {

CameraIntrinsics XtionLens() { return {640, 480, 570.3, 570.3, 319.5, 239.5, {}}; }

TEST(CameraTest, OpticalFrameFollowsTheConventions) {
  // A sensor at the world origin looking along world +x (the body frame is the world).
  const PinholeCamera camera(XtionLens(), OpticalPose(Eigen::Isometry3d::Identity()));
  double depth_m = 0;
  const Eigen::Vector2d ahead = camera.Project({2.0, 0, 0}, &depth_m);
  EXPECT_DOUBLE_EQ(depth_m, 2.0);
  EXPECT_NEAR(ahead.x(), 319.5, 1e-12);
  EXPECT_NEAR(ahead.y(), 239.5, 1e-12);
  // World +y is left, so it appears left of the principal point; world +z is up.
  EXPECT_LT(camera.Project({2.0, 0.1, 0}).x(), 319.5);
  EXPECT_LT(camera.Project({2.0, 0, 0.1}).y(), 239.5);
  // 0.1 m off axis at 2 m is fx * 0.05 pixels.
  EXPECT_NEAR(camera.Project({2.0, -0.1, 0}).x(), 319.5 + 570.3 * 0.05, 1e-9);
}

TEST(CameraTest, ProjectUnprojectRoundTrip) {
  Random random(20261214);
  const auto angle = [&] { return random.Uniform(-kPi, kPi); };
  const auto position = [&] { return random.Uniform(-2.0, 2.0); };
  for (int trial = 0; trial < 1000; ++trial) {
    // One draw per statement, so that the draws come in a fixed order.
    const double x = position(), y = position(), z_m = position();
    const double roll = angle(), pitch = angle() / 2, yaw = angle();
    const Eigen::Isometry3d X_WB = PoseFromXyzRpy({x, y, z_m}, {roll, pitch, yaw});
    const PinholeCamera camera(XtionLens(), OpticalPose(X_WB));
    const double u = random.Uniform(-0.5, 639.5);
    const Eigen::Vector2d uv(u, random.Uniform(-0.5, 479.5));
    const double z = random.Uniform(0.3, 6.0);
    const Eigen::Vector3d p_W = camera.Unproject(uv, z);
    double z_back = 0;
    const Eigen::Vector2d uv_back = camera.Project(p_W, &z_back);
    // Tolerances: double rounding through a pose product and a division, far below a pixel.
    EXPECT_NEAR(uv_back.x(), uv.x(), 1e-9);
    EXPECT_NEAR(uv_back.y(), uv.y(), 1e-9);
    EXPECT_NEAR(z_back, z, 1e-12);
    EXPECT_TRUE(camera.Contains(uv_back));
    // The ray through the pixel passes through the point.
    const Eigen::Vector3d along = camera.p_WCo() + camera.RayDirection(uv) * (p_W - camera.p_WCo()).norm();
    EXPECT_NEAR((along - p_W).norm(), 0.0, 1e-9);
  }
}

TEST(CameraTest, ProjectionMatrixIsKTimesWorldToCamera) {
  const PinholeCamera camera(XtionLens(), OpticalPose(PoseFromXyzRpy({-0.55, 0.2, 1.05}, {0, DegToRad(40), 0})));
  const Eigen::Matrix<double, 3, 4> P = camera.ProjectionMatrix();
  Random random(7);
  for (int trial = 0; trial < 100; ++trial) {
    const double x = random.Uniform(-1.0, 1.0), y = random.Uniform(-1.0, 1.0);
    const Eigen::Vector3d p_W(0.5 + x, y, random.Uniform(-1.0, 1.0));
    const Eigen::Vector3d m = P * p_W.homogeneous();
    const Eigen::Vector2d expected = camera.Project(p_W);
    EXPECT_NEAR(m.x() / m.z(), expected.x(), 1e-9);
    EXPECT_NEAR(m.y() / m.z(), expected.y(), 1e-9);
  }
}

TEST(CameraTest, ContainsUsesHalfPixelBorders) {
  const PinholeCamera camera(XtionLens(), Eigen::Isometry3d::Identity());
  EXPECT_TRUE(camera.Contains({-0.5, -0.5}));
  EXPECT_TRUE(camera.Contains({639.49, 479.49}));
  EXPECT_FALSE(camera.Contains({639.5, 100}));
  EXPECT_FALSE(camera.Contains({100, -0.51}));
}

TEST(CameraTest, DepthConversions) {
  EXPECT_EQ(DepthMToMm(1.2344), 1234);
  EXPECT_EQ(DepthMToMm(1.2346), 1235);
  EXPECT_EQ(DepthMToMm(0.0), kNoDepth);
  EXPECT_EQ(DepthMToMm(-1.0), kNoDepth);
  EXPECT_EQ(DepthMToMm(70.0), kNoDepth);
  EXPECT_EQ(DepthMToMm(std::nan("")), kNoDepth);
  EXPECT_DOUBLE_EQ(DepthMmToM(1500), 1.5);
}

TEST(CameraTest, BadIntrinsicsListEveryProblem) {
  CameraIntrinsics bad{-13, 0, 570, -1, 319.5, std::nan(""), {0.1, 0.2, 0.3}};
  EXPECT_INPUT_ERROR(PinholeCamera(bad, Eigen::Isometry3d::Identity()), "width (-13) should be a whole number of pixels in [1, 8192]");
  try {
    PinholeCamera(bad, Eigen::Isometry3d::Identity());
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_THAT(message, ::testing::HasSubstr("height (0) should be a whole number of pixels in [1, 8192]"));
    EXPECT_THAT(message, ::testing::HasSubstr("fy (-1) should be a positive number of pixels"));
    EXPECT_THAT(message, ::testing::HasSubstr("cy (nan) should be a finite number"));
    EXPECT_THAT(message, ::testing::HasSubstr("distortion has 3 coefficients; expected 0, 4, 5 or 8"));
  }
}

TEST(CameraTest, UndistortImageMovesADotToItsIdealPixel) {
  CameraIntrinsics k = XtionLens();
  k.distortion = {0.12, -0.25, 0.001, -0.002, 0.05};
  const PinholeCamera camera(k, Eigen::Isometry3d::Identity());
  // Where lens distortion puts the ideal pixel (500, 400).
  const cv::Point2d ideal(500, 400);
  cv::Mat K;
  cv::eigen2cv(k.K(), K);
  std::vector<cv::Point3d> ray = {{(ideal.x - k.cx) / k.fx, (ideal.y - k.cy) / k.fy, 1.0}};
  std::vector<cv::Point2d> distorted_point;
  cv::projectPoints(ray, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, k.distortion, distorted_point);
  cv::Mat distorted(480, 640, CV_8UC1, cv::Scalar(0));
  cv::circle(distorted, cv::Point(cvRound(distorted_point[0].x), cvRound(distorted_point[0].y)), 3,
             cv::Scalar(255), cv::FILLED);
  cv::Mat undistorted;
  camera.UndistortImage(distorted, &undistorted);
  const cv::Moments m = cv::moments(undistorted, /*binaryImage=*/true);
  ASSERT_GT(m.m00, 0);
  // Within a pixel: the dot was drawn at the distorted position rounded to a pixel.
  EXPECT_NEAR(m.m10 / m.m00, ideal.x, 1.0);
  EXPECT_NEAR(m.m01 / m.m00, ideal.y, 1.0);
}

TEST(CameraTest, UndistortImageRejectsTheWrongSize) {
  const PinholeCamera camera(XtionLens(), Eigen::Isometry3d::Identity());
  cv::Mat small(240, 320, CV_8UC3), out;
  EXPECT_INPUT_ERROR(camera.UndistortImage(small, &out), "image of 320x240 pixels given to a camera of 640x480");
}

}  // namespace
}  // namespace halfdr
