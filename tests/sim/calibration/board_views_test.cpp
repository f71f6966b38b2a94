#include "halfdr/sim/calibration/board_views.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "halfdr/common/error.h"
#include "halfdr/geometry/pose.h"
#include "test_support.h"

namespace halfdr::sim {
namespace {

// The board's inner corners where the camera projects them, in OpenCV's order.
std::vector<cv::Point2f> TrueCorners(const PinholeCamera& camera, const Checkerboard& board,
                                     const Eigen::Isometry3d& X_WBoard) {
  std::vector<cv::Point2f> out;
  for (int r = 0; r < board.inner_rows; ++r) {
    for (int c = 0; c < board.inner_cols; ++c) {
      const Eigen::Vector2d uv = camera.ProjectToImage(X_WBoard * Eigen::Vector3d(c * board.square_m, r * board.square_m, 0));
      out.emplace_back(static_cast<float>(uv.x()), static_cast<float>(uv.y()));
    }
  }
  return out;
}

TEST(BoardRendererTest, TheDetectedCornersAreWhereTheCameraProjectsThem) {
  const Rig rig = Rig::Load(halfdr::testing::SourcePath("scenes/rigs/distorted_rig.yaml"));
  const Checkerboard board;
  BoardPoseOptions options;
  options.views = 4;
  const std::vector<Eigen::Isometry3d> poses = CalibrationBoardPoses(rig, board, options);
  ASSERT_EQ(poses.size(), 4u);
  const BoardRenderer renderer(rig.center());
  for (const Eigen::Isometry3d& X_WBoard : poses) {
    const cv::Mat image = renderer.Render(board, X_WBoard);
    cv::Mat gray;
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
    std::vector<cv::Point2f> corners;
    ASSERT_TRUE(cv::findChessboardCornersSB(gray, {board.inner_cols, board.inner_rows}, corners,
                                            cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_ACCURACY));
    cv::cornerSubPix(gray, corners, {7, 7}, {-1, -1}, cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-4));
    const std::vector<cv::Point2f> truth = TrueCorners(rig.center(), board, X_WBoard);
    // Found from either end.
    if (cv::norm(corners.front() - truth.front()) > cv::norm(corners.back() - truth.front())) {
      std::reverse(corners.begin(), corners.end());
    }
    double dx = 0, dy = 0, worst = 0;
    for (std::size_t i = 0; i < truth.size(); ++i) {
      dx += corners[i].x - truth[i].x;
      dy += corners[i].y - truth[i].y;
      worst = std::max(worst, static_cast<double>(cv::norm(corners[i] - truth[i])));
    }
    const double n = static_cast<double>(truth.size());
    // Measured: mean offsets within 0.02 px, the worst corner 0.13 to 0.19 px off.
    EXPECT_LT(std::abs(dx / n), 0.05);
    EXPECT_LT(std::abs(dy / n), 0.05);
    EXPECT_LT(worst, 0.25);
  }
}

}  // namespace
}  // namespace halfdr::sim

namespace halfdr::sim {
namespace {


// A calibration set of `views` views of the paper rig in dir.
std::filesystem::path WriteSet(const std::filesystem::path& dir, int views) {
  const Rig rig = Rig::Load(halfdr::testing::SourcePath("scenes/rigs/paper_rig.yaml"));
  const Checkerboard board;
  BoardPoseOptions options;
  options.views = views;
  const std::vector<Eigen::Isometry3d> poses = CalibrationBoardPoses(rig, board, options);
  for (CameraRole role : kCameraRoles) {
    const BoardRenderer renderer(rig.camera(role));
    for (int i = 0; i < views; ++i) {
      const std::filesystem::path view = dir / ("view_" + std::to_string(i));
      std::filesystem::create_directories(view);
      cv::imwrite((view / (std::string(ToString(role)) + ".png")).string(), renderer.Render(board, poses[static_cast<std::size_t>(i)]));
    }
  }
  return dir;
}

TEST(CalibrateRigTest, TooFewViewsSayHowManyMore) {
  const halfdr::testing::ScratchDir scratch;
  const std::filesystem::path dir = WriteSet(scratch.path(), 2);
  CalibrationOptions options;
  EXPECT_THAT(halfdr::testing::InputErrorOf([&] { CalibrateRig(FindCalibrationViews(dir), options); }),
              ::testing::HasSubstr("camera found the board in 2 views; calibration needs at least 4 (2 more)"));
}

TEST(CalibrateRigTest, ImagesOfMixedSizesAreNamed) {
  const halfdr::testing::ScratchDir scratch;
  const std::filesystem::path dir = WriteSet(scratch.path(), 2);
  const std::filesystem::path odd = dir / "view_1" / "left.png";
  cv::Mat image = cv::imread(odd.string());
  cv::resize(image, image, {320, 240});
  cv::imwrite(odd.string(), image);
  CalibrationOptions options;
  const std::string message = halfdr::testing::InputErrorOf([&] { CalibrateRig(FindCalibrationViews(dir), options); });
  EXPECT_THAT(message, ::testing::HasSubstr("view_1/left.png: 320x240 pixels, but"));
  EXPECT_THAT(message, ::testing::HasSubstr("view_0/left.png is 640x480; one camera's images must have one size"));
}

TEST(CalibrateRigTest, ABoardNotFoundIsSkippedAndCounted) {
  const halfdr::testing::ScratchDir scratch;
  const std::filesystem::path dir = WriteSet(scratch.path(), 9);
  cv::imwrite((dir / "view_0" / "right.png").string(), cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 90, 90)));
  CalibrationOptions options;
  const CalibrationReport report = CalibrateRig(FindCalibrationViews(dir), options);
  ASSERT_FALSE(report.skipped.empty());
  EXPECT_THAT(report.skipped[0], ::testing::HasSubstr("view_0/right.png: the 9x6 board was not found"));
  EXPECT_EQ(report.views_used.center(), 9);
  EXPECT_LE(report.views_used.right(), 8);
}

TEST(CalibrateRigTest, BadBoardSizesAreRefused) {
  Checkerboard board;
  EXPECT_THAT(halfdr::testing::InputErrorOf([&] { ParseBoardSize("9", &board); }), ::testing::HasSubstr("--board \"9\": expected the inner corners as COLSxROWS"));
  board.inner_cols = 6;
  board.inner_rows = 6;
  ASSERT_FALSE(board.Problems().empty());
  EXPECT_THAT(board.Problems()[0], ::testing::HasSubstr("a square board's orientation is ambiguous"));
}

}  // namespace
}  // namespace halfdr::sim
