#include "halfdr/sim/render/simulator.h"

#include <cmath>

#include "halfdr/common/error.h"
#include "halfdr/geometry/pose.h"
#include "test_support.h"

namespace halfdr::sim {
namespace {

using testing::ScratchDir;
using testing::SourcePath;

// A small rig looking along world +x from x = 0, z = 0: left at y = +b, right at y = -b.
constexpr int kWidth = 320;
constexpr int kHeight = 240;
constexpr double kFocal = 400.0;  // pixels
constexpr double kBaseline = 0.2;  // metres
constexpr double kWallX = 2.0;     // front face of the wall
constexpr double kBarX = 1.6;      // center of the bar (the "arm")
constexpr double kBarThickness = 0.02;
constexpr double kBarWidth = 0.2;  // along y

Rig ParallelRig() {
  PerCamera<CameraIntrinsics> k;
  k = PerCamera<CameraIntrinsics>::Filled({kWidth, kHeight, kFocal, kFocal, (kWidth - 1) / 2.0, (kHeight - 1) / 2.0, {}});
  return Rig(k, {PoseFromXyzRpy({0, kBaseline, 0}, {0, 0, 0}), PoseFromXyzRpy({0, 0, 0}, {0, 0, 0}),
                 PoseFromXyzRpy({0, -kBaseline, 0}, {0, 0, 0})});
}

// A "robot" whose only visible link is a thin vertical bar standing between the rig and
// the wall; a hinge with no visual makes it a robot.
std::filesystem::path BarRobot(const ScratchDir& dir) {
  return dir.Write("bar/bar.urdf", R"(<?xml version="1.0"?>
<robot name="bar">
  <link name="bar">
    <visual><origin xyz=")" + std::to_string(kBarX) + R"( 0 0"/><geometry><box size=")" +
                                       std::to_string(kBarThickness) + " " + std::to_string(kBarWidth) + R"( 2.0"/></geometry></visual>
  </link>
  <link name="tip"/>
  <joint name="hinge" type="revolute">
    <parent link="bar"/><child link="tip"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>
)");
}

Scene BarScene(const ScratchDir& dir) {
  Scene scene;
  scene.name = "bar";
  scene.rig = ParallelRig();
  scene.robot = RobotModel::Load(BarRobot(dir));
  JointTrajectory::Keyframe key;
  key.t_s = 0;
  key.q = Eigen::VectorXd::Zero(1);
  scene.orbit = JointTrajectory({"hinge"}, {key}, 30);
  Material wall;
  wall.name = "wall";
  wall.albedo_rgb = {0.8f, 0.5f, 0.3f};
  Material arm;
  arm.name = "arm";
  arm.albedo_rgb = {0.1f, 0.2f, 0.7f};
  scene.materials = {wall, arm};
  scene.arm_material = 1;
  StaticBody body;
  body.name = "wall";
  body.box_size_m = Eigen::Vector3d(0.02, 6.0, 6.0);
  body.X_WO = PoseFromXyzRpy({kWallX + 0.01, 0, 0}, {0, 0, 0});
  body.material = 0;
  scene.bodies = {body};
  scene.lights = {Light{std::nullopt, Eigen::Vector3d(1, 0, 0), 0.7f}};
  return scene;
}

TEST(SimulatorTest, FrontoParallelWallDepthIsExactToTheMillimetre) {
  const ScratchDir dir;
  const Scene scene = BarScene(dir);
  Simulator simulator(scene);
  const SimulatedFrame frame = simulator.Render(0);
  for (CameraRole role : kCameraRoles) {
    const cv::Mat& depth = frame.arm_free[role].depth_mm;
    double lo = 0, hi = 0;
    cv::minMaxLoc(depth, &lo, &hi);
    EXPECT_EQ(lo, 2000.0) << ToString(role);
    EXPECT_EQ(hi, 2000.0) << ToString(role);
  }
  // With the arm, the bar's front face at 1.59 m replaces the wall where it is seen.
  const cv::Mat& depth = frame.views.center().depth_mm;
  EXPECT_EQ(depth.at<std::uint16_t>(120, 159), 1590);
  EXPECT_EQ(depth.at<std::uint16_t>(120, 10), 2000);
}

TEST(SimulatorTest, BarEdgesFallOnThePredictedPixels) {
  const ScratchDir dir;
  const Scene scene = BarScene(dir);
  Simulator simulator(scene);
  const SimulatedFrame frame = simulator.Render(0);
  // The bar's front face (x = 1.59 m) spans y = +-0.1 m: pixel centers u with
  // |u - cx| * 1.59 / f < 0.1, that is u in [135, 184] for cx = 159.5, f = 400.
  const cv::Mat& mask = frame.arm_mask.center();
  for (int v : {0, 60, 120, 239}) {
    for (int u = 0; u < kWidth; ++u) {
      const bool expected = u >= 135 && u <= 184;
      EXPECT_EQ(mask.at<std::uint8_t>(v, u) == 255, expected) << "u " << u << " v " << v;
    }
  }
  // In the left camera (at y = +0.2, so the bar appears shifted right by f b / z).
  const double shift = kFocal * kBaseline / (kBarX - kBarThickness / 2);
  const cv::Mat& left = frame.arm_mask.left();
  int first = -1, last = -1;
  for (int u = 0; u < kWidth; ++u) {
    if (left.at<std::uint8_t>(120, u) == 255) {
      if (first < 0) first = u;
      last = u;
    }
  }
  EXPECT_EQ(first, static_cast<int>(std::ceil(159.5 + shift - 25.157)));
  EXPECT_EQ(last, static_cast<int>(std::floor(159.5 + shift + 25.157)));
}

TEST(SimulatorTest, LabelsNameBodiesAndArmLinks) {
  const ScratchDir dir;
  const Scene scene = BarScene(dir);
  Simulator simulator(scene);
  const SimulatedFrame frame = simulator.Render(0);
  const auto& labels = simulator.labels();
  const std::uint16_t wall = frame.views.center().label.at<std::uint16_t>(120, 10);
  const std::uint16_t bar = frame.views.center().label.at<std::uint16_t>(120, 159);
  EXPECT_EQ(labels.at(wall), "wall");
  EXPECT_EQ(labels.at(bar), "bar");
  EXPECT_EQ(bar, kArmLabelBase + scene.robot.LinkIndex("bar"));
  // Arm-free labels never show the arm.
  EXPECT_EQ(frame.arm_free.center().label.at<std::uint16_t>(120, 159), wall);
  // The colors: the wall's albedo (BGR) lit head-on, the arm's elsewhere.
  const cv::Vec3b wall_color = frame.views.center().color_bgr.at<cv::Vec3b>(120, 10);
  EXPECT_GT(wall_color[2], wall_color[0]);  // reddish wall: R above B
  const cv::Vec3b bar_color = frame.views.center().color_bgr.at<cv::Vec3b>(120, 159);
  EXPECT_GT(bar_color[0], bar_color[2]);  // blue arm
}

TEST(SimulatorTest, OcclusionClassesBehindABarFollowTheFormula) {
  const ScratchDir dir;
  const Scene scene = BarScene(dir);
  Simulator simulator(scene);
  const SimulatedFrame frame = simulator.Render(0);
  // The background point behind center pixel u is Y = -(u - cx) / f * D on the wall. The
  // segment from a side camera at y = s to it crosses the bar's plane (its front face at
  // x = d) at y_d = s + (Y - s) d / D; the bar hides it when |y_d| < w / 2. (The bar's
  // 2 cm thickness can only hide more: the back face is checked too.)
  const double D = kWallX;
  const double cx = (kWidth - 1) / 2.0;
  int counts[6] = {};
  int checked = 0;
  for (int u = 0; u < kWidth; ++u) {
    const auto cls = static_cast<OcclusionClass>(frame.truth_class.at<std::uint8_t>(120, u));
    ++counts[static_cast<int>(cls)];
    if (cls == OcclusionClass::kNotArm) continue;
    const double Y = -(u - cx) / kFocal * D;
    const auto hidden_from = [&](double s) {
      const double front = s + (Y - s) * (kBarX - kBarThickness / 2) / D;
      const double back = s + (Y - s) * (kBarX + kBarThickness / 2) / D;
      return std::abs(front) < kBarWidth / 2 || std::abs(back) < kBarWidth / 2;
    };
    const bool left = !hidden_from(kBaseline);
    const bool right = !hidden_from(-kBaseline);
    const OcclusionClass expected = left && right  ? OcclusionClass::kBoth
                                    : left         ? OcclusionClass::kLeftOnly
                                    : right        ? OcclusionClass::kRightOnly
                                                   : OcclusionClass::kNeither;
    EXPECT_EQ(cls, expected) << "u " << u << " Y " << Y;
    ++checked;
  }
  EXPECT_EQ(checked, 50);  // the bar's 50 columns
  // Widths in pixels: hidden from the left for -0.175 < Y < 0.075 (front face), so left-
  // only columns are those with Y >= 0.075 (u - cx <= -15), about 10 columns each side and
  // 30 in the middle that neither camera sees.
  EXPECT_NEAR(counts[static_cast<int>(OcclusionClass::kLeftOnly)], 10, 1);
  EXPECT_NEAR(counts[static_cast<int>(OcclusionClass::kRightOnly)], 10, 1);
  EXPECT_NEAR(counts[static_cast<int>(OcclusionClass::kNeither)], 30, 2);
  EXPECT_EQ(counts[static_cast<int>(OcclusionClass::kBoth)], 0);
}

// Every image of two renders of a frame is the same, byte for byte.
void ExpectSameImages(const SimulatedFrame& a, const SimulatedFrame& b) {
  const auto same = [](const cv::Mat& x, const cv::Mat& y) {
    return x.size() == y.size() && x.type() == y.type() && cv::norm(x, y, cv::NORM_INF) == 0;
  };
  for (CameraRole c : kCameraRoles) {
    EXPECT_TRUE(same(a.views[c].color_bgr, b.views[c].color_bgr)) << a.index << " camera " << ToString(c);
    EXPECT_TRUE(same(a.views[c].depth_mm, b.views[c].depth_mm)) << a.index << " camera " << ToString(c);
    EXPECT_TRUE(same(a.views[c].label, b.views[c].label)) << a.index << " camera " << ToString(c);
    EXPECT_TRUE(same(a.arm_free[c].color_bgr, b.arm_free[c].color_bgr)) << a.index << " camera " << ToString(c);
    EXPECT_TRUE(same(a.arm_free[c].depth_mm, b.arm_free[c].depth_mm)) << a.index << " camera " << ToString(c);
    EXPECT_TRUE(same(a.arm_mask[c], b.arm_mask[c])) << a.index << " camera " << ToString(c);
  }
  EXPECT_TRUE(same(a.truth_class, b.truth_class)) << a.index;
}

TEST(SimulatorTest, SameSceneSameBytes) {
  const ScratchDir dir;
  const Scene scene = BarScene(dir);
  Simulator first(scene);
  Simulator second(scene);
  ExpectSameImages(first.Render(0), second.Render(0));
}

TEST(SimulatorTest, ThePaperSceneHidesDebrisBehindTheArm) {
  const Scene scene = Scene::Load(SourcePath("scenes/paper_debris.yaml"));
  Simulator simulator(scene);
  // The past image shows the debris; at the bottom of the orbit (t = 4.5 s) the arm hides
  // part of it in the center view.
  const int bottom = static_cast<int>(std::lround(4.5 * scene.orbit.rate_hz()));
  const SimulatedFrame frame = simulator.Render(bottom);
  const cv::Mat& free_label = frame.arm_free.center().label;
  const cv::Mat& mask = frame.arm_mask.center();
  int hidden_debris = 0;
  for (int v = 0; v < mask.rows; ++v) {
    for (int u = 0; u < mask.cols; ++u) {
      if (mask.at<std::uint8_t>(v, u) == 0) continue;
      const std::string& what = simulator.labels().at(free_label.at<std::uint16_t>(v, u));
      if (what.rfind("debris", 0) == 0) ++hidden_debris;
    }
  }
  EXPECT_GT(hidden_debris, 1000);
  // Every arm pixel has a class; no arm pixel is labelled not-arm.
  for (int v = 0; v < mask.rows; ++v) {
    for (int u = 0; u < mask.cols; ++u) {
      const bool arm = mask.at<std::uint8_t>(v, u) == 255;
      const bool classified = frame.truth_class.at<std::uint8_t>(v, u) != 0;
      ASSERT_EQ(arm, classified) << u << "," << v;
    }
  }
}

TEST(SimulatorTest, ReusedStaticViewsGiveTheSameBytesAsAFullRender) {
  const Scene scene = Scene::Load(testing::SourcePath("scenes/paper_debris.yaml"));
  Simulator reusing(scene, SimulatorOptions{true});
  Simulator full(scene, SimulatorOptions{false});
  for (int index : {100, 135}) ExpectSameImages(reusing.Render(index), full.Render(index));
}

TEST(SimulatorTest, InPushModeTheArmMovesDebrisAndTheArmFreeViewFollows) {
  const testing::ScratchDir dir;
  const std::string root = testing::SourcePath("").string();
  // The gripper comes down from above onto a block standing on its side (0.2 m tall).
  const auto path = dir.Write("push.yaml", "scene:\n"
                                           "  rig: " + root + "/scenes/rigs/paper_rig.yaml\n"
                                           "  robot:\n"
                                           "    urdf: " + root + "/robots/hp3j/hp3j.urdf\n"
                                           "    orbit:\n"
                                           "      rate_hz: 30\n"
                                           "      joints: [joint_s, joint_l, joint_u, joint_r, joint_b, joint_t]\n"
                                           "      keyframes:\n"
                                           "        - {t_s: 0.0, q_deg: [0, 10, 5, 0, -45, 0]}\n"
                                           "        - {t_s: 1.0, q_deg: [0, 50, 0, 0, -45, 0]}\n"
                                           "  materials: {grey: {rgb: [0.5, 0.5, 0.5]}}\n"
                                           "  floor: {material: grey}\n"
                                           "  debris:\n"
                                           "    size_m: [0.2, 0.2, 0.1]\n"
                                           "    poses: [{xyz_m: [0.40, 0.02, 0.1], rpy_deg: [90, 0, 0]}]\n"
                                           "  physics: {arm: push}\n");
  const Scene scene = Scene::Load(path);
  Simulator simulator(scene);
  const SimulatedFrame last = simulator.Render(simulator.num_frames() - 1);
  ASSERT_EQ(last.debris.size(), 1u);
  const Eigen::Isometry3d& before = scene.debris[0].X_WO;
  const Eigen::Isometry3d& after = last.debris[0].X_WO;
  const double moved_m = (after.translation() - before.translation()).norm();
  const double turned_deg = RadToDeg(Eigen::AngleAxisd(before.linear().transpose() * after.linear()).angle());
  // The gripper reaches 0.1 m into the block's 0.2 m height: it must have moved it.
  EXPECT_TRUE(moved_m > 0.005 || turned_deg > 2.0) << moved_m << " m, " << turned_deg << " deg";
  // The arm-free view shows the block where it is now, not where the past image has it.
  EXPECT_GT(cv::norm(last.arm_free.center().depth_mm, simulator.past_view().depth_mm, cv::NORM_L1), 0);
  // Going back restarts the physics: frame 0 is the scene as it was.
  const SimulatedFrame first = simulator.Render(0);
  EXPECT_TRUE(first.debris[0].X_WO.isApprox(before, 1e-6));
  EXPECT_EQ(cv::norm(first.arm_free.center().depth_mm, simulator.past_view().depth_mm, cv::NORM_INF), 0);
}

TEST(SimulatorTest, ShadowsDarkenOnlyTheViewWithTheArm) {
  const testing::ScratchDir dir;
  Scene scene = BarScene(dir);
  // A light behind the cameras, from the right: the bar casts its shadow onto the wall to
  // its left, where the left camera sees it.
  scene.lights = {Light{std::nullopt, Eigen::Vector3d(1, 0.3, 0).normalized(), 0.8f}};
  scene.shadows = true;
  Simulator simulator(scene);
  const SimulatedFrame frame = simulator.Render(0);
  // Compare the left camera's wall pixels with and without the arm: some are darker with
  // it (the shadow), none brighter, and the arm-free view has no shadow at all.
  const cv::Mat& with_arm = frame.views.left().color_bgr;
  const cv::Mat& free = frame.arm_free.left().color_bgr;
  const cv::Mat& mask = frame.arm_mask.left();
  int darker = 0;
  for (int u = 0; u < kWidth; ++u) {
    if (mask.at<std::uint8_t>(120, u) != 0) continue;
    const int a = with_arm.at<cv::Vec3b>(120, u)[2];
    const int b = free.at<cv::Vec3b>(120, u)[2];
    EXPECT_LE(a, b) << u;
    if (a < b) ++darker;
  }
  EXPECT_GT(darker, 10);
  const cv::Vec3b first = free.at<cv::Vec3b>(120, 0);
  for (int u = 0; u < kWidth; ++u) EXPECT_EQ(free.at<cv::Vec3b>(120, u), first) << u;
}

TEST(SimulatorTest, XtionSensorsGiveTheSameBytesForTheSameSeedAndOthersForAnother) {
  Scene scene = Scene::Load(SourcePath("scenes/paper_debris.yaml"));
  scene.sensor = SensorPreset("xtion");
  const int bottom = static_cast<int>(std::lround(4.5 * scene.orbit.rate_hz()));
  Simulator first(scene), second(scene);
  const SimulatedFrame a = first.Render(bottom);
  ExpectSameImages(a, second.Render(bottom));
  EXPECT_EQ(cv::norm(first.past_view().depth_mm, second.past_view().depth_mm, cv::NORM_INF), 0);
  scene.seed += 1;
  Simulator other(scene);
  const SimulatedFrame b = other.Render(bottom);
  EXPECT_GT(cv::countNonZero(a.views.center().depth_mm != b.views.center().depth_mm), 10000);
  // The truth stays exact: the arm-free views and the classes do not depend on the noise.
  EXPECT_EQ(cv::norm(a.arm_free.center().depth_mm, b.arm_free.center().depth_mm, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(a.truth_class, b.truth_class, cv::NORM_INF), 0);
}

TEST(SimulatorTest, UnsynchronizedSideSensorsSeeTheArmElsewhere) {
  Scene scene = Scene::Load(SourcePath("scenes/paper_debris.yaml"));
  const int frame = static_cast<int>(std::lround(3.5 * scene.orbit.rate_hz()));  // the arm moving down
  Simulator synchronized(scene);
  const SimulatedFrame a = synchronized.Render(frame);
  scene.sensor.frame_offset_s = {-0.016, 0, 0.016};
  Simulator offset(scene);
  const SimulatedFrame b = offset.Render(frame);
  EXPECT_EQ(cv::norm(a.arm_mask.center(), b.arm_mask.center(), cv::NORM_INF), 0);  // the center is the reference
  EXPECT_EQ(cv::norm(a.truth_class, b.truth_class, cv::NORM_INF), 0);
  // Half a frame period apart, the arm's outline moves by a pixel or two.
  for (CameraRole side : kSideRoles) EXPECT_GT(cv::countNonZero(a.arm_mask[side] != b.arm_mask[side]), 50) << ToString(side);
  EXPECT_EQ(cv::norm(a.arm_free.left().depth_mm, b.arm_free.left().depth_mm, cv::NORM_INF), 0);
}

TEST(SimulatorTest, ALightingChangeMarksTheWholeViewChangedFromThenOn) {
  const Scene scene = Scene::Load(SourcePath("scenes/changing/lights_dim.yaml"));
  ASSERT_TRUE(scene.lighting_change.has_value());
  Simulator simulator(scene);
  const int before = static_cast<int>(std::lround(2.9 * scene.orbit.rate_hz()));
  const int after = static_cast<int>(std::lround(3.1 * scene.orbit.rate_hz()));
  EXPECT_TRUE(simulator.Render(before).changed.empty());
  const SimulatedFrame dim = simulator.Render(after);
  ASSERT_FALSE(dim.changed.empty());
  // Everything lit is darker by 40 % in linear light (about 20 % in sRGB levels): more
  // than 6 levels except in the darkest places.
  EXPECT_GT(cv::countNonZero(dim.changed), 0.8 * static_cast<double>(dim.changed.total()));
  EXPECT_LT(cv::mean(dim.arm_free.center().color_bgr)[1], 0.9 * cv::mean(simulator.past_truth().color_bgr)[1]);
  // Back before the change: the same light as the past image again.
  EXPECT_TRUE(simulator.Render(before).changed.empty());
}

TEST(SimulatorTest, AFallingBlockIsAChangedRegionWhereItWasAndWhereItLies) {
  const Scene scene = Scene::Load(SourcePath("scenes/changing/block_falls.yaml"));
  Simulator simulator(scene);
  const SimulatedFrame later = simulator.Render(static_cast<int>(std::lround(2.0 * scene.orbit.rate_hz())));
  ASSERT_FALSE(later.changed.empty());
  const Eigen::Vector3d fell = later.debris[3].X_WO.translation() - scene.debris[3].X_WO.translation();
  EXPECT_LT(fell.z(), -0.04);  // it came down from the pile
  EXPECT_GT(cv::countNonZero(later.changed), 2000);
  EXPECT_LT(cv::countNonZero(later.changed), 0.2 * static_cast<double>(later.changed.total()));
}

}  // namespace
}  // namespace halfdr::sim
