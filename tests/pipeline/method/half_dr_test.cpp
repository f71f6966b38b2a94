#include "halfdr/method/half_dr.h"

#include <cmath>

#include "halfdr/common/error.h"
#include "halfdr/geometry/pose.h"
#include "test_support.h"

namespace halfdr {
namespace {

// A frame source of hand-made frames: no renderer, no hardware.
class FakeFrameSource final : public FrameSource {
 public:
  FakeFrameSource(Rig rig, std::vector<Triplet> frames) : rig_(std::move(rig)), frames_(std::move(frames)) {}
  const Rig& rig() const override { return rig_; }
  std::filesystem::path urdf_path() const override { return {}; }
  RgbdView PastView() const override { return {cv::Mat(48, 64, CV_8UC3, cv::Scalar(10, 20, 30)), cv::Mat(), cv::Mat()}; }
  int num_frames() const override { return static_cast<int>(frames_.size()); }
  bool Next(Triplet* triplet) override {
    if (next_ >= frames_.size()) return false;
    *triplet = frames_[next_++];
    return true;
  }

 private:
  Rig rig_;
  std::vector<Triplet> frames_;
  std::size_t next_ = 0;
};

Rig SmallRig(double right_yaw_deg = 0) {
  PerCamera<CameraIntrinsics> k;
  k = PerCamera<CameraIntrinsics>::Filled({64, 48, 60, 60, 31.5, 23.5, {}});
  return Rig(k, {PoseFromXyzRpy({0, 0.2, 1}, {0, 0, 0}), PoseFromXyzRpy({0, 0, 1}, {0, 0, 0}),
                 PoseFromXyzRpy({0, -0.2, 1}, {0, 0, DegToRad(right_yaw_deg)})});
}

// A flat wall at 2 m in every view, and a bar (the arm) given as masks.
Triplet WallFrame() {
  Triplet t;
  t.index = 7;
  for (RgbdView& view : t.views) {
    view.color_bgr = cv::Mat(48, 64, CV_8UC3, cv::Scalar(60, 90, 120));
    view.depth_mm = cv::Mat(48, 64, CV_16UC1, cv::Scalar(2000));
    view.arm_mask = cv::Mat::zeros(48, 64, CV_8UC1);
  }
  t.views.center().arm_mask(cv::Rect(28, 0, 8, 48)).setTo(255);
  t.views.center().depth_mm(cv::Rect(28, 0, 8, 48)).setTo(1000);
  return t;
}

TEST(HalfDrPipelineTest, RunsOnAFakeSourceWithGivenMasks) {
  FakeFrameSource source(SmallRig(), {WallFrame()});
  HalfDrPipeline pipeline(source.rig(), nullptr, Eigen::Isometry3d::Identity(), HalfDrParams{});
  EXPECT_TRUE(pipeline.warnings().empty());
  Triplet frame;
  ASSERT_TRUE(source.Next(&frame));
  HalfDrResult result;
  pipeline.Process(frame, source.PastView(), &result);
  // The wall is seen by both side cameras behind the bar (the center's own depth stands in
  // for the arm's): every arm pixel is found, at 2 m, with the wall's color.
  EXPECT_EQ(cv::countNonZero(result.class_map == static_cast<int>(CoverClass::kOwnSide)), 8 * 48);
  EXPECT_NEAR(result.hidden.depth_m.at<float>(10, 30), 2.0f, 0.01f);
  EXPECT_EQ(result.cover_bgr.at<cv::Vec3b>(10, 30), cv::Vec3b(60, 90, 120));
  // Blended half and half with the arm's own pixels (the same color here).
  EXPECT_EQ(result.half_dr_bgr.at<cv::Vec3b>(10, 30), cv::Vec3b(60, 90, 120));
  EXPECT_TRUE(result.notes.empty());
}

TEST(HalfDrPipelineTest, AlphaWeightsTheArmAndOneMinusAlphaTheBackground) {
  // Eq. 7 on an arm that is not the wall's color: I_out = alpha I_arm + (1 - alpha) I_cover.
  Triplet frame = WallFrame();
  const cv::Vec3b arm(200, 40, 10), wall(60, 90, 120);
  frame.views.center().color_bgr(cv::Rect(28, 0, 8, 48)).setTo(cv::Scalar(arm[0], arm[1], arm[2]));
  const struct {
    double alpha;
    cv::Vec3b expected;
  } cases[] = {{0.0, wall},
               {0.3, {102, 75, 87}},  // 0.3 * 200 + 0.7 * 60 = 102, 12 + 63 = 75, 3 + 84 = 87
               {1.0, arm}};
  for (const auto& c : cases) {
    HalfDrParams params;
    params.alpha = c.alpha;
    HalfDrPipeline pipeline(SmallRig(), nullptr, Eigen::Isometry3d::Identity(), params);
    HalfDrResult result;
    pipeline.Process(frame, {cv::Mat(48, 64, CV_8UC3, cv::Scalar(10, 20, 30)), cv::Mat(), cv::Mat()}, &result);
    ASSERT_EQ(result.cover_bgr.at<cv::Vec3b>(10, 31), wall) << c.alpha;
    EXPECT_EQ(result.half_dr_bgr.at<cv::Vec3b>(10, 31), c.expected) << "alpha " << c.alpha;
    // Outside the arm area the center image, whatever alpha.
    EXPECT_EQ(result.half_dr_bgr.at<cv::Vec3b>(10, 5), wall) << c.alpha;
    // set_alpha between frames gives the same blend.
    HalfDrPipeline other(SmallRig(), nullptr, Eigen::Isometry3d::Identity(), HalfDrParams{});
    other.set_alpha(c.alpha);
    HalfDrResult again;
    other.Process(frame, {cv::Mat(48, 64, CV_8UC3, cv::Scalar(10, 20, 30)), cv::Mat(), cv::Mat()}, &again);
    EXPECT_EQ(again.half_dr_bgr.at<cv::Vec3b>(10, 31), c.expected) << "set_alpha " << c.alpha;
  }
}

TEST(HalfDrPipelineTest, AMissingCameraAPastImageAndEmptyDepthAreSaid) {
  HalfDrPipeline pipeline(SmallRig(), nullptr, Eigen::Isometry3d::Identity(), HalfDrParams{});
  Triplet frame = WallFrame();
  frame.views.left() = RgbdView{};
  frame.views.right().depth_mm.setTo(0);
  HalfDrResult result;
  pipeline.Process(frame, RgbdView{}, &result);
  ASSERT_EQ(result.notes.size(), 3u);
  EXPECT_THAT(result.notes[0], ::testing::HasSubstr("left camera missing"));
  EXPECT_THAT(result.notes[1], ::testing::HasSubstr("right camera: its depth image is all zero"));
  EXPECT_THAT(result.notes[2], ::testing::HasSubstr("no past image"));
  EXPECT_EQ(cv::countNonZero(result.class_map == static_cast<int>(CoverClass::kPast)), 8 * 48);
}

// What the center saw before the arm moved over it fills what no side camera sees, with
// its age; off, the past image does.
TEST(HalfDrPipelineTest, TheMemoryFillsWhatTheCenterSawBeforeTheArmCameOverIt) {
  const cv::Rect bar(28, 0, 8, 48);
  Triplet before = WallFrame();
  before.timestamp_us = 1'000'000;
  before.views.center().arm_mask.setTo(0);
  before.views.center().arm_mask(cv::Rect(0, 0, 8, 48)).setTo(255);
  before.views.center().depth_mm.setTo(2000);
  before.views.center().color_bgr(bar).setTo(cv::Scalar(200, 0, 0));  // a red patch
  Triplet after = WallFrame();
  after.timestamp_us = 1'250'000;
  after.views.left().depth_mm.setTo(0);  // no side camera sees behind the bar
  after.views.right().depth_mm.setTo(0);
  const RgbdView past{cv::Mat(48, 64, CV_8UC3, cv::Scalar(10, 20, 30)), cv::Mat(), cv::Mat()};
  for (const bool remember : {true, false}) {
    HalfDrParams params;
    params.memory.enabled = remember;
    params.memory.max_age_s = 0;
    HalfDrPipeline pipeline(SmallRig(), nullptr, Eigen::Isometry3d::Identity(), params);
    HalfDrResult result;
    pipeline.Process(before, past, &result);
    pipeline.Process(after, past, &result);
    EXPECT_EQ(cv::countNonZero(result.class_map == static_cast<int>(CoverClass::kPast)), 8 * 48);
    EXPECT_EQ(result.cover_bgr.at<cv::Vec3b>(10, 31), remember ? cv::Vec3b(200, 0, 0) : cv::Vec3b(10, 20, 30));
    if (remember) {
      EXPECT_FLOAT_EQ(result.age_s.at<float>(10, 31), 0.25f);
    } else {
      EXPECT_TRUE(std::isinf(result.age_s.at<float>(10, 31)));
    }
    EXPECT_EQ(result.age_s.at<float>(10, 5), -1.0f);  // not arm
  }
  // With a limit of 0.2 s the fill is stale, and still the memory's.
  HalfDrParams params;
  params.memory.max_age_s = 0.2;
  HalfDrPipeline pipeline(SmallRig(), nullptr, Eigen::Isometry3d::Identity(), params);
  HalfDrResult result;
  pipeline.Process(before, past, &result);
  pipeline.Process(after, past, &result);
  EXPECT_EQ(cv::countNonZero(result.class_map == static_cast<int>(CoverClass::kStale)), 8 * 48);
  EXPECT_EQ(result.cover_bgr.at<cv::Vec3b>(10, 31), cv::Vec3b(200, 0, 0));
  // A timestamp before the last one starts a new sequence: the memory starts again from
  // the past image.
  after.timestamp_us = 0;
  pipeline.Process(after, past, &result);
  EXPECT_EQ(result.cover_bgr.at<cv::Vec3b>(10, 31), cv::Vec3b(10, 20, 30));
  EXPECT_TRUE(std::isinf(result.age_s.at<float>(10, 31)));
}

TEST(HalfDrPipelineTest, BadFramesAreNamed) {
  HalfDrPipeline pipeline(SmallRig(), nullptr, Eigen::Isometry3d::Identity(), HalfDrParams{});
  HalfDrResult result;
  Triplet frame = WallFrame();
  frame.views.right().color_bgr = cv::Mat(40, 64, CV_8UC3);
  frame.views.left().depth_mm = cv::Mat(48, 64, CV_32FC1);
  try {
    pipeline.Process(frame, RgbdView{}, &result);
    ADD_FAILURE() << "bad images passed";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("right camera: color image of 64x40 pixels; the rig says 64x48"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("left camera: depth image should be 16-bit millimetres"));
  }
  frame = WallFrame();
  frame.views.center() = RgbdView{};
  EXPECT_INPUT_ERROR(pipeline.Process(frame, RgbdView{}, &result), "frame 7: the center camera's view is missing");
  frame = WallFrame();
  EXPECT_INPUT_ERROR(pipeline.Process(frame, {cv::Mat(10, 10, CV_8UC3), cv::Mat(), cv::Mat()}, &result),
                     "past image: should be 8-bit BGR of the center camera's size");
  frame.views.center().arm_mask = cv::Mat();
  EXPECT_INPUT_ERROR(pipeline.Process(frame, RgbdView{}, &result), "no arm mask given and no robot model");
  HalfDrParams opaque_beyond_one;
  opaque_beyond_one.alpha = 1.5;
  EXPECT_INPUT_ERROR(HalfDrPipeline(SmallRig(), nullptr, Eigen::Isometry3d::Identity(), opaque_beyond_one),
                     "alpha (1.5): expected a number in [0, 1]");
}

TEST(HalfDrPipelineTest, JointAnglesThatDoNotFitTheRobotAreNamed) {
  SKIP_WITHOUT_OSMESA();
  const RobotModel& robot = testing::Hp3j();
  HalfDrPipeline pipeline(SmallRig(), &robot, Eigen::Isometry3d::Identity(), HalfDrParams{});
  Triplet frame = WallFrame();
  for (RgbdView& view : frame.views) view.arm_mask = cv::Mat();
  frame.q = Eigen::VectorXd::Zero(3);
  HalfDrResult result;
  EXPECT_INPUT_ERROR(pipeline.Process(frame, RgbdView{}, &result), "frame 7: 3 joint positions given; robot \"motoman_hp3j\" has 6");
}

// Each image of the 2 m wall colored by where on the wall each pixel looks (blue rising 100
// levels a metre across it); returns the arm pixels whose cover is not the color of the
// wall point behind them, and checks that each half's arm pixels whose wall point its own
// side camera sees were recovered by that camera.
int CoversOffTheWall(const Rig& rig) {
  const auto wall_color = [](const Eigen::Vector3d& p_W) {
    return cv::Vec3b(static_cast<std::uint8_t>(std::lround(std::clamp(110.0 + 100.0 * p_W.y(), 0.0, 255.0))), 90, 120);
  };
  Triplet frame = WallFrame();
  for (const CameraRole role : kCameraRoles) {
    cv::Mat& color = frame.views[role].color_bgr;
    for (int v = 0; v < color.rows; ++v) {
      for (int u = 0; u < color.cols; ++u) color.at<cv::Vec3b>(v, u) = wall_color(rig.camera(role).Unproject({u, v}, 2.0));
    }
  }
  HalfDrParams params;
  params.colors.enabled = false;  // the sides' colors are the center's already
  HalfDrPipeline pipeline(rig, nullptr, Eigen::Isometry3d::Identity(), params);
  HalfDrResult result;
  pipeline.Process(frame, {cv::Mat(48, 64, CV_8UC3, cv::Scalar(10, 20, 30)), cv::Mat(), cv::Mat()}, &result);
  // Each half's arm pixels whose wall point lies in its own side's image are found by it.
  int off = 0;
  std::array<int, 2> seen{}, found{};
  for (int v = 0; v < 48; ++v) {
    for (int u = 28; u < 36; ++u) {
      const Eigen::Vector3d p_W = rig.center().Unproject({u, v}, 2.0);
      const int half = u < 32 ? 0 : 1;
      const PinholeCamera& side = rig.camera(half == 0 ? CameraRole::kLeft : CameraRole::kRight);
      if (!side.Contains(side.Project(p_W))) continue;
      ++seen[half];
      found[half] += result.hidden.source.at<std::uint8_t>(v, u) == half + 1;
      off += std::abs(result.cover_bgr.at<cv::Vec3b>(v, u)[0] - wall_color(p_W)[0]) > 2;
    }
  }
  EXPECT_EQ(found[0], seen[0]) << "left half";
  EXPECT_EQ(found[1], seen[1]) << "right half";
  EXPECT_GE(seen[0] + seen[1], 8 * 40);
  return off;
}

// Sides 0.12 m and 0.3 m from the center. At 2 m one center pixel is 33 mm of wall, 3.3
// levels; the right side's disparity is 9 px, 5.4 px more than the left baseline would
// give it.
TEST(HalfDrPipelineTest, EachSideIsSearchedAtItsOwnBaseline) {
  const PerCamera<CameraIntrinsics> k = PerCamera<CameraIntrinsics>::Filled({64, 48, 60, 60, 31.5, 23.5, {}});
  const Rig rig(k, {PoseFromXyzRpy({0, 0.12, 1}, {0, 0, 0}), PoseFromXyzRpy({0, 0, 1}, {0, 0, 0}),
                    PoseFromXyzRpy({0, -0.3, 1}, {0, 0, 0})});
  EXPECT_EQ(CoversOffTheWall(rig), 0) << "arm pixels whose cover is not the wall point behind them";
}

// Each camera with a focal length of its own (54, 60 and 66 px) and its own principal
// point: the sides' rows no longer meet the center's, the rig is served rectified, and
// each side is still searched in its own pixels.
TEST(HalfDrPipelineTest, SidesWithFocalLengthsOfTheirOwnAreSearchedInTheirOwnPixels) {
  PerCamera<CameraIntrinsics> k = PerCamera<CameraIntrinsics>::Filled({64, 48, 60, 60, 31.5, 23.5, {}});
  k.left() = {64, 48, 54, 54, 30.0, 22.0, {}};
  k.right() = {64, 48, 66, 66, 33.0, 25.0, {}};
  const Rig rig(k, {PoseFromXyzRpy({0, 0.2, 1}, {0, 0, 0}), PoseFromXyzRpy({0, 0, 1}, {0, 0, 0}),
                    PoseFromXyzRpy({0, -0.2, 1}, {0, 0, 0})});
  EXPECT_EQ(HalfDrPipeline(rig, nullptr, Eigen::Isometry3d::Identity(), HalfDrParams{}).rectification().service,
            RigService::kRectified);
  EXPECT_EQ(CoversOffTheWall(rig), 0) << "arm pixels whose cover is not the wall point behind them";
}

TEST(HalfDrPipelineTest, ARigFarFromParallelIsServedRectifiedAndSaysWhy) {
  HalfDrPipeline pipeline(SmallRig(3.0), nullptr, Eigen::Isometry3d::Identity(), HalfDrParams{});
  EXPECT_EQ(pipeline.rectification().service, RigService::kRectified);
  ASSERT_FALSE(pipeline.warnings().empty());
  EXPECT_THAT(pipeline.warnings()[0], ::testing::HasSubstr("the rig is served rectified"));
  EXPECT_THAT(pipeline.warnings()[0], ::testing::HasSubstr("right camera: rows are off by up to"));
  EXPECT_THAT(pipeline.warnings()[0], ::testing::HasSubstr("side turned 3.00 deg"));
}

TEST(HalfDrPipelineTest, AParallelRigIsServedAsItIs) {
  HalfDrPipeline pipeline(SmallRig(0.0), nullptr, Eigen::Isometry3d::Identity(), HalfDrParams{});
  EXPECT_EQ(pipeline.rectification().service, RigService::kAsIs);
  EXPECT_TRUE(pipeline.warnings().empty());
}

}  // namespace
}  // namespace halfdr

namespace halfdr {
namespace {

// An arm model 1.5 m away over a 6 x 4 image; the camera measures the arm itself there,
// except where a box 0.9 m away stands in front (columns 0-1) and one pixel 30 mm nearer
// than the arm (noise, not a body).
TEST(KeepForegroundTest, PixelsNearerThanTheArmByTheMarginAreKeptLive) {
  ArmArea area{cv::Mat(4, 6, CV_8UC1, cv::Scalar(255)), cv::Mat(4, 6, CV_32FC1, cv::Scalar(1.5f)), cv::Mat(), cv::Rect()};
  cv::Mat depth(4, 6, CV_16UC1, cv::Scalar(1500));
  depth.colRange(0, 2).setTo(900);
  depth.at<std::uint16_t>(3, 5) = 1470;
  depth.at<std::uint16_t>(0, 0) = kNoDepth;  // no depth: cannot tell, stays arm
  EXPECT_EQ(KeepForeground(depth, 50.0, &area), 7);
  EXPECT_EQ(cv::countNonZero(area.mask), 24 - 7);
  EXPECT_EQ(cv::countNonZero(area.foreground), 7);
  EXPECT_EQ(area.mask.at<std::uint8_t>(0, 0), 255);
  EXPECT_EQ(area.mask.at<std::uint8_t>(1, 1), 0);
  EXPECT_EQ(area.depth_m.at<float>(1, 1), 0.0f);
  EXPECT_EQ(area.mask.at<std::uint8_t>(3, 5), 255);
  // A margin of 0 is off; so is an area without the arm's depth.
  ArmArea off{cv::Mat(4, 6, CV_8UC1, cv::Scalar(255)), cv::Mat(4, 6, CV_32FC1, cv::Scalar(1.5f)), cv::Mat(), cv::Rect()};
  EXPECT_EQ(KeepForeground(depth, 0.0, &off), 0);
  EXPECT_EQ(cv::countNonZero(off.mask), 24);
  ArmArea given{cv::Mat(4, 6, CV_8UC1, cv::Scalar(255)), cv::Mat(), cv::Mat(), cv::Rect()};
  EXPECT_EQ(KeepForeground(depth, 50.0, &given), 0);
}

TEST(KeepForegroundTest, APixelExactlyTheMarginNearerStaysArm) {
  // An arm 2 m away (1 / 2 m is exact in float: the nearest arm depth is 2000 mm exactly),
  // a margin of 50 mm: 1950 mm is nearer by exactly the margin, not by more, and stays arm;
  // 1949 mm is nearer by more and is kept live.
  ArmArea area{cv::Mat(2, 3, CV_8UC1, cv::Scalar(255)), cv::Mat(2, 3, CV_32FC1, cv::Scalar(2.0f)), cv::Mat(), cv::Rect()};
  cv::Mat depth(2, 3, CV_16UC1, cv::Scalar(2000));
  depth.at<std::uint16_t>(0, 0) = 1950;
  depth.at<std::uint16_t>(1, 2) = 1949;
  EXPECT_EQ(KeepForeground(depth, 50.0, &area), 1);
  EXPECT_EQ(area.mask.at<std::uint8_t>(0, 0), 255);
  EXPECT_EQ(area.foreground.at<std::uint8_t>(0, 0), 0);
  EXPECT_EQ(area.mask.at<std::uint8_t>(1, 2), 0);
  EXPECT_EQ(area.foreground.at<std::uint8_t>(1, 2), 255);
  EXPECT_EQ(area.depth_m.at<float>(1, 2), 0.0f);
}

}  // namespace
}  // namespace halfdr
