// CalibrateLens (calibration.h), the lens-model selection of CalibrateRig's lens step:
// which coefficients a fit sets to zero, on board corners projected by OpenCV from a
// known camera (no images, no corner detection), with a fixed seed's noise.
#include "halfdr/geometry/calibration.h"

#include <opencv2/calib3d.hpp>

#include "halfdr/common/error.h"
#include "test_support.h"

namespace halfdr {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kNoisePx = 0.1;  // a corner detector's typical error, per coordinate

// A view of the board: its center at (x z, y z, z) in the camera frame (x and y in units of
// the depth), turned by ax about the camera's x axis and ay about its y axis.
struct BoardView {
  double ax_deg, ay_deg, x, y, z_m;
};

// Twelve views that reach the image's corners and edges, tilted up to 35 degrees, 0.55 to
// 1 m away.
const std::vector<BoardView> kViews = {
    {0, 0, 0, 0, 0.7},           {20, -15, 0, 0, 0.55},        {-25, 10, 0, 0, 0.85},        {0, 35, 0, 0, 1.0},
    {-25, 25, -0.4, -0.27, 0.75}, {-25, -25, 0.4, -0.27, 0.75}, {25, 25, -0.4, 0.27, 0.75},   {25, -25, 0.4, 0.27, 0.75},
    {0, 30, -0.43, 0, 0.75},      {0, -30, 0.43, 0, 0.75},      {-30, 0, 0, -0.28, 0.75},     {30, 0, 0, 0.28, 0.75}};

const cv::Matx33d kK(525, 0, 321.3, 0, 523, 238.7, 0, 0, 1);  // 640 x 480

// The 9x6 board's corners (40 mm squares) in every view, as a camera of kK with lens
// coefficients D (k1 k2 p1 p2 k3) sees them, each coordinate off by Gaussian noise of
// kNoisePx (cv::RNG: the same numbers everywhere).
std::vector<std::vector<Eigen::Vector2d>> Corners(const Checkerboard& board, const std::vector<double>& D) {
  std::vector<cv::Point3d> points;
  for (int r = 0; r < board.inner_rows; ++r) {
    for (int c = 0; c < board.inner_cols; ++c) points.emplace_back(c * board.square_m, r * board.square_m, 0.0);
  }
  const cv::Vec3d middle((board.inner_cols - 1) * board.square_m / 2, (board.inner_rows - 1) * board.square_m / 2, 0);
  cv::RNG noise(1);
  std::vector<std::vector<Eigen::Vector2d>> views;
  for (const BoardView& view : kViews) {
    cv::Matx33d R_x, R_y;
    cv::Rodrigues(cv::Vec3d(view.ax_deg * kDeg, 0, 0), R_x);
    cv::Rodrigues(cv::Vec3d(0, view.ay_deg * kDeg, 0), R_y);
    const cv::Matx33d R_CBoard = R_x * R_y;
    const cv::Vec3d p_C_middle(view.x * view.z_m, view.y * view.z_m, view.z_m);
    cv::Vec3d rvec;
    cv::Rodrigues(R_CBoard, rvec);
    std::vector<cv::Point2d> uv;
    cv::projectPoints(points, rvec, p_C_middle - R_CBoard * middle, kK, D, uv);
    std::vector<Eigen::Vector2d>& corners = views.emplace_back();
    for (const cv::Point2d& q : uv) {
      EXPECT_TRUE(q.x >= 0 && q.x < 640 && q.y >= 0 && q.y < 480) << q;
      const double du = noise.gaussian(kNoisePx), dv = noise.gaussian(kNoisePx);
      corners.emplace_back(q.x + du, q.y + dv);
    }
  }
  return views;
}

// The focal lengths and principal point: the noise moves them by up to 0.94 px here (fx
// of the lens without distortion, all coefficients held at zero); 2 px is 0.4 % of f.
void ExpectK(const CameraIntrinsics& k) {
  EXPECT_NEAR(k.fx, kK(0, 0), 2.0);
  EXPECT_NEAR(k.fy, kK(1, 1), 2.0);
  EXPECT_NEAR(k.cx, kK(0, 2), 2.0);
  EXPECT_NEAR(k.cy, kK(1, 2), 2.0);
}

// Each coefficient's tolerance is about three of its standard deviations under this noise
// (k1 0.002 to 0.004, k2 0.006).
constexpr double kK1Tolerance = 0.01;
constexpr double kK2Tolerance = 0.02;

// The lens fitted to the corners a camera of kK with coefficients D sees, its K checked.
LensCalibration FitTo(const std::vector<double>& D) {
  const Checkerboard board;
  LensCalibration lens = CalibrateLens(board, Corners(board, D), 640, 480);
  EXPECT_EQ(lens.intrinsics.width, 640);
  EXPECT_EQ(lens.intrinsics.height, 480);
  ExpectK(lens.intrinsics);
  EXPECT_EQ(lens.intrinsics.distortion.size(), 5u);
  lens.intrinsics.distortion.resize(5);  // so that the tests may index it after a failure
  return lens;
}

// Coefficients first to 4 (of k1 k2 p1 p2 k3) set to zero: exactly zero.
void ExpectZeroFrom(const LensCalibration& lens, std::size_t first) {
  for (std::size_t i = first; i < 5; ++i) EXPECT_EQ(lens.intrinsics.distortion[i], 0.0) << "coefficient " << i;
}

TEST(CalibrateLensTest, ALensWithOnlyK1KeepsOnlyK1) {
  const LensCalibration lens = FitTo({-0.2, 0, 0, 0, 0});
  EXPECT_EQ(lens.zeroed, "k3, p1 p2, k2");
  EXPECT_NEAR(lens.intrinsics.distortion[0], -0.2, kK1Tolerance);
  ExpectZeroFrom(lens, 1);
  // The noise's RMS over two coordinates, sqrt(2) kNoisePx, less what the fit absorbs.
  EXPECT_NEAR(lens.rms_px, std::sqrt(2.0) * kNoisePx, 0.02);
}

TEST(CalibrateLensTest, ALensWithK1AndK2KeepsBoth) {
  const LensCalibration lens = FitTo({-0.2, 0.08, 0, 0, 0});
  EXPECT_EQ(lens.zeroed, "k3, p1 p2");
  EXPECT_NEAR(lens.intrinsics.distortion[0], -0.2, kK1Tolerance);
  EXPECT_NEAR(lens.intrinsics.distortion[1], 0.08, kK2Tolerance);
  ExpectZeroFrom(lens, 2);
}

TEST(CalibrateLensTest, TheSelectionStopsAtTheFirstSignificantCoefficient) {
  // Only k2: k1 is insignificant, but below the significant k2 it stays fitted (near 0,
  // not set to it).
  const LensCalibration lens = FitTo({0, 0.1, 0, 0, 0});
  EXPECT_EQ(lens.zeroed, "k3, p1 p2");
  EXPECT_NE(lens.intrinsics.distortion[0], 0.0);
  EXPECT_NEAR(lens.intrinsics.distortion[0], 0.0, kK1Tolerance);
  EXPECT_NEAR(lens.intrinsics.distortion[1], 0.1, kK2Tolerance);
  ExpectZeroFrom(lens, 2);
}

TEST(CalibrateLensTest, ALensWithoutDistortionHasEveryCoefficientZeroed) {
  const LensCalibration lens = FitTo({0, 0, 0, 0, 0});
  EXPECT_EQ(lens.zeroed, "k3, p1 p2, k2, k1");
  ExpectZeroFrom(lens, 0);
  EXPECT_FALSE(lens.intrinsics.distorted());
}

TEST(CalibrateLensTest, TooFewViewsAndMissingCornersAreNamed) {
  const Checkerboard board;
  std::vector<std::vector<Eigen::Vector2d>> corners = Corners(board, {-0.2, 0, 0, 0, 0});
  corners.resize(3);
  corners[1].pop_back();
  const std::string message = halfdr::testing::InputErrorOf([&] { CalibrateLens(board, corners, 640, 480); });
  EXPECT_THAT(message, ::testing::HasSubstr("calibrate lens: 3 views; calibration needs at least 4"));
  EXPECT_THAT(message, ::testing::HasSubstr("calibrate lens: view 1 has 53 corners; the 9x6 board has 54"));
}

}  // namespace
}  // namespace halfdr
