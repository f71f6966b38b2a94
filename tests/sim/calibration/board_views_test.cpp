#include "halfdr/sim/calibration/board_views.h"

#include <fstream>
#include <iterator>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "halfdr/common/error.h"
#include "halfdr/geometry/pose.h"
#include "halfdr/sim/render/simulator.h"
#include "halfdr/sim/scene/scene.h"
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

namespace halfdr {
namespace {

// A rig with the right camera turned by `angle_deg` about its optical axis, moved by
// `offset_m` along x, and the center's fx scaled.
Rig Perturbed(const Rig& rig, double angle_deg, double offset_m, double fx_scale) {
  PerCamera<CameraIntrinsics> intrinsics;
  PerCamera<Eigen::Isometry3d> X_WB;
  for (CameraRole role : kCameraRoles) {
    intrinsics[role] = rig.camera(role).intrinsics();
    X_WB[role] = rig.camera(role).X_WC();
    X_WB[role].linear() = X_WB[role].linear() * OpticalInBody().transpose();
  }
  intrinsics.center().fx *= fx_scale;
  Eigen::Isometry3d X_WC = rig.right().X_WC();
  X_WC.linear() = X_WC.linear() * Eigen::AngleAxisd(angle_deg * 3.14159265358979323846 / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_WC.translation() += X_WC.linear() * Eigen::Vector3d(offset_m, 0, 0);
  X_WB.right() = X_WC;
  X_WB.right().linear() = X_WC.linear() * OpticalInBody().transpose();
  return Rig(intrinsics, X_WB);
}

TEST(CompareRigsTest, MeasuresWhatDiffers) {
  const Rig truth = Rig::Load(halfdr::testing::SourcePath("scenes/rigs/paper_rig.yaml"));
  const RigErrors same = CompareRigs(truth, truth);
  EXPECT_NEAR(same.rotation_deg[1], 0, 1e-9);
  EXPECT_NEAR(same.focal_rel.center(), 0, 1e-12);
  const RigErrors errors = CompareRigs(Perturbed(truth, 0.1, 0.002, 1.003), truth);
  EXPECT_NEAR(errors.rotation_deg[1], 0.1, 1e-6);
  EXPECT_NEAR(errors.translation_mm[1], 2.0, 1e-6);
  EXPECT_NEAR(errors.rotation_deg[0], 0, 1e-9);
  EXPECT_NEAR(errors.focal_rel.center(), 0.003, 1e-9);
  EXPECT_NEAR(errors.principal_px.right(), 0, 1e-12);
  EXPECT_NEAR(errors.world_translation_mm, 0, 1e-9);
  EXPECT_THAT(halfdr::testing::InputErrorOf([&] { CompareRigs(truth.WithoutSide(CameraRole::kLeft), truth); }),
              ::testing::HasSubstr("the left camera is in one rig but not the other"));
}

}  // namespace
}  // namespace halfdr

namespace halfdr::sim {
namespace {

constexpr double kHalfPi = 3.14159265358979323846 / 2;

// scenes/board_in_view.yaml: the checkerboard body lies where its pose says; the center
// sensor sees its corners where the camera projects them, and the board's pose from them
// (what `halfdr calibrate --world-view` does) is the scene's.
TEST(CheckerboardBodyTest, TheCenterSensorSeesTheBoardAtItsPose) {
  const Scene scene = Scene::Load(halfdr::testing::SourcePath("scenes/board_in_view.yaml"));
  Simulator simulator(scene);
  const SimulatedFrame frame = simulator.Render(0);
  cv::Mat gray;
  cv::cvtColor(frame.arm_free.center().color_bgr, gray, cv::COLOR_BGR2GRAY);
  const Checkerboard board;  // 9x6, 40 mm, as in the scene file
  std::vector<cv::Point2f> found;
  ASSERT_TRUE(cv::findChessboardCornersSB(gray, {board.inner_cols, board.inner_rows}, found,
                                          cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_ACCURACY));
  if (found.front().x + found.front().y > found.back().x + found.back().y) std::reverse(found.begin(), found.end());
  const Eigen::Isometry3d X_WBoard = PoseFromXyzRpy({0.60, 0.16, 0.65}, {-kHalfPi, 0, -kHalfPi});
  const PinholeCamera& center = scene.rig.center();
  const std::vector<cv::Point2f> truth = TrueCorners(center, board, X_WBoard);
  double worst = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) worst = std::max(worst, static_cast<double>(cv::norm(found[i] - truth[i])));
  EXPECT_LT(worst, 0.5);
  RecordProperty("worst_corner_error_px", std::to_string(worst));
  // The board's pose from its corners.
  std::vector<cv::Point3f> object;
  for (int r = 0; r < board.inner_rows; ++r) {
    for (int c = 0; c < board.inner_cols; ++c) {
      object.emplace_back(static_cast<float>(c * board.square_m), static_cast<float>(r * board.square_m), 0.0f);
    }
  }
  const CameraIntrinsics& k = center.intrinsics();
  const cv::Mat K = (cv::Mat_<double>(3, 3) << k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  cv::Mat rvec, tvec;
  ASSERT_TRUE(cv::solvePnP(object, found, K, cv::Mat(), rvec, tvec));
  const Eigen::Vector3d p_CBoard(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  EXPECT_LT((center.X_WC() * p_CBoard - X_WBoard.translation()).norm(), 0.002);
}

TEST(CheckerboardBodyTest, BadBoardsAreNamed) {
  const halfdr::testing::ScratchDir scratch;
  std::ifstream in(halfdr::testing::SourcePath("scenes/board_in_view.yaml"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string good = "checkerboard: {corners: 9x6, square_mm: 40, thickness_mm: 5}";
  ASSERT_NE(text.find(good), std::string::npos);
  const std::string dir = halfdr::testing::SourcePath("scenes").string() + "/";
  for (const std::string relative : {"rigs/", "../robots/", "textures/"}) {
    for (std::size_t at = text.find(": " + relative); at != std::string::npos; at = text.find(": " + relative, at + 2)) {
      text.insert(at + 2, dir);
    }
  }
  const auto error_of = [&](const std::string& board) {
    std::string bad = text;
    bad.replace(bad.find(good), good.size(), board);
    const std::filesystem::path file = scratch.Write("bad.yaml", bad);
    return halfdr::testing::InputErrorOf([&] { Scene::Load(file); });
  };
  EXPECT_THAT(error_of("checkerboard: {corners: 6x6}"), ::testing::HasSubstr("a square board's orientation is ambiguous"));
  EXPECT_THAT(error_of("checkerboard: {corners: nine}"), ::testing::HasSubstr("expected the inner corners as COLSxROWS"));
  EXPECT_THAT(error_of("checkerboard: {corners: 9x6, thickness_mm: 0}"), ::testing::HasSubstr("thickness_mm (0) should be positive"));
  EXPECT_THAT(error_of("checkerboard: {corners: 9x6}\n      box_m: [1, 1, 1]"), ::testing::HasSubstr("a body needs exactly one shape"));
  EXPECT_THAT(error_of("checkerboard: {corners: 9x6}\n      material: debris"), ::testing::HasSubstr("a checkerboard body has its own material"));
}

}  // namespace
}  // namespace halfdr::sim
