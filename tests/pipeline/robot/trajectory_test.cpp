#include "halfdr/robot/trajectory.h"

#include "halfdr/common/error.h"
#include "halfdr/geometry/pose.h"
#include "halfdr/robot/robot_model.h"
#include "test_support.h"

namespace halfdr {
namespace {

using testing::ScratchDir;
using testing::SourcePath;

JointTrajectory::Keyframe Key(double t, std::initializer_list<double> q) {
  JointTrajectory::Keyframe k;
  k.t_s = t;
  k.q = Eigen::Map<const Eigen::VectorXd>(q.begin(), static_cast<Eigen::Index>(q.size()));
  return k;
}

TEST(JointTrajectoryTest, PassesThroughKeyframesAndHoldsOutside) {
  const JointTrajectory trajectory({"a", "b"}, {Key(0, {0, 1}), Key(1, {1, 1}), Key(3, {0.5, -1})}, 30);
  for (const auto& key : trajectory.keyframes()) {
    EXPECT_TRUE(trajectory.Positions(key.t_s).isApprox(key.q, 1e-15));
  }
  EXPECT_TRUE(trajectory.Positions(-5).isApprox(trajectory.keyframes().front().q));
  EXPECT_TRUE(trajectory.Positions(99).isApprox(trajectory.keyframes().back().q));
}

TEST(JointTrajectoryTest, SmoothWithoutOvershoot) {
  const JointTrajectory trajectory({"a"}, {Key(0, {0}), Key(1, {1}), Key(1.5, {1.2}), Key(3, {-0.4}), Key(4, {-0.4})}, 30);
  const double h = 1e-6;  // seconds; central differences of a cubic, error O(h^2)
  double previous = trajectory.Positions(0)[0];
  for (double t = 0; t <= 4.0; t += 0.001) {
    const double q = trajectory.Positions(t)[0];
    // No overshoot: between keyframes the value stays within their range.
    EXPECT_GE(q, -0.4 - 1e-12);
    EXPECT_LE(q, 1.2 + 1e-12);
    // Monotone where the keyframes are: up until 1.5 s, down after.
    if (t > 0.0005 && t < 1.5) {
      EXPECT_GE(q, previous - 1e-12) << t;
    }
    if (t > 1.5005 && t < 3.0) {
      EXPECT_LE(q, previous + 1e-12) << t;
    }
    previous = q;
  }
  // C1 at the interior keyframes: the slope from both sides agrees.
  for (double knot : {1.0, 1.5, 3.0}) {
    const double left = (trajectory.Positions(knot)[0] - trajectory.Positions(knot - h)[0]) / h;
    const double right = (trajectory.Positions(knot + h)[0] - trajectory.Positions(knot)[0]) / h;
    EXPECT_NEAR(left, right, 1e-4) << knot;
  }
  // At rest at both ends, and at the turning point 1.5 s.
  EXPECT_NEAR((trajectory.Positions(h)[0] - trajectory.Positions(0)[0]) / h, 0.0, 1e-4);
  EXPECT_NEAR((trajectory.Positions(1.5 + h)[0] - trajectory.Positions(1.5 - h)[0]) / (2 * h), 0.0, 1e-4);
  EXPECT_NEAR((trajectory.Positions(4.0)[0] - trajectory.Positions(4.0 - h)[0]) / h, 0.0, 1e-4);
}

TEST(JointTrajectoryTest, SampledAtTheFrameRate) {
  const JointTrajectory trajectory({"a"}, {Key(0, {0}), Key(9, {1})}, 30);
  EXPECT_EQ(trajectory.num_frames(), 271);  // 9 s at 30 Hz, both ends included
  EXPECT_DOUBLE_EQ(trajectory.FrameTime(30), 1.0);
  const JointTrajectory offgrid({"a"}, {Key(0.5, {0}), Key(1.0, {1})}, 4);
  EXPECT_EQ(offgrid.num_frames(), 3);  // 0.5, 0.75, 1.0
}

TEST(JointTrajectoryTest, ConstructionErrors) {
  EXPECT_INPUT_ERROR(JointTrajectory({"a"}, {Key(0, {0}), Key(0, {1})}, 30),
                     "keyframe 1 (t_s 0): times should increase; the keyframe before is at t_s 0");
  EXPECT_INPUT_ERROR(JointTrajectory({"a", "b"}, {Key(0, {0})}, 30), "keyframe 0 (t_s 0): 1 joint values; expected 2");
  EXPECT_INPUT_ERROR(JointTrajectory({"a"}, {}, 30), "no keyframes");
  EXPECT_INPUT_ERROR(JointTrajectory({"a"}, {Key(0, {0})}, 0), "rate_hz (0) should be a positive number");
}

TEST(JointTrajectoryTest, TheShippedOrbitFitsTheHp3j) {
  const RobotModel robot = RobotModel::Load(SourcePath("robots/hp3j/hp3j.urdf"));
  const auto path = SourcePath("robots/hp3j/debris_removal_orbit.yaml");
  const JointTrajectory orbit = JointTrajectory::Load(path);
  orbit.CheckAgainst(robot, path.string());
  EXPECT_DOUBLE_EQ(orbit.rate_hz(), 30.0);
  EXPECT_GT(orbit.num_frames(), 100);
  const Eigen::VectorXd first = orbit.RobotPositions(robot, orbit.start_s());
  for (int frame = 0; frame < orbit.num_frames(); ++frame) {
    const Eigen::VectorXd q = orbit.RobotPositions(robot, orbit.FrameTime(frame));
    EXPECT_NO_THROW(robot.CheckPositions(q));
    // The paper moves theta1..theta3 (S, L, U) only; R, B and T stay where they start.
    EXPECT_EQ(q.tail(3), first.tail(3)) << "frame " << frame;
  }
  // It starts and ends at rest in the same pose.
  EXPECT_TRUE(orbit.RobotPositions(robot, orbit.end_s()).isApprox(first));
}

constexpr char kOrbit[] = R"(orbit:
  rate_hz: 30
  joints: [joint_s, joint_l, joint_u, joint_r, joint_b, joint_t]
  keyframes:
    - {t_s: 0.0, q_deg: [0, 0, 0, 0, 0, 0]}
    - {t_s: 1.0, q_deg: [10, 20, 30, 0, 0, 0]}
)";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  text.replace(text.find(from), from.size(), to);
  return text;
}

TEST(JointTrajectoryTest, FileErrorsNameFileLineAndValue) {
  const ScratchDir dir;
  const RobotModel robot = RobotModel::Load(SourcePath("robots/hp3j/hp3j.urdf"));
  EXPECT_INPUT_ERROR(JointTrajectory::Load(dir.path() / "none.yaml"), "none.yaml: cannot open the file");
  EXPECT_INPUT_ERROR(JointTrajectory::Load(dir.Write("count.yaml", Replace(kOrbit, "[10, 20, 30, 0, 0, 0]", "[10, 20, 30]"))),
                     "count.yaml:6: keyframe 1: q_deg has 3 values; expected 6");
  EXPECT_INPUT_ERROR(JointTrajectory::Load(dir.Write("nan.yaml", Replace(kOrbit, "[10, 20,", "[.nan, 20,"))),
                     "nan.yaml:6: keyframe 1: q_deg[0] (\".nan\") should be a finite number");
  EXPECT_INPUT_ERROR(JointTrajectory::Load(dir.Write("order.yaml", Replace(kOrbit, "t_s: 1.0", "t_s: -1.0"))),
                     "order.yaml:2: orbit: keyframe 1 (t_s -1): times should increase");
  EXPECT_INPUT_ERROR(JointTrajectory::Load(dir.Write("typo.yaml", Replace(kOrbit, "rate_hz", "rate"))),
                     "typo.yaml:2: orbit: unknown key \"rate\"");

  const auto unknown = dir.Write("unknown.yaml", Replace(kOrbit, "joint_t]", "joint_x]"));
  try {
    JointTrajectory::Load(unknown).CheckAgainst(robot, "unknown.yaml");
    ADD_FAILURE() << "an unknown joint passed";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("unknown.yaml: joint \"joint_x\" is not a movable joint of robot \"motoman_hp3j\""));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("joint \"joint_t\" of robot \"motoman_hp3j\" is missing"));
  }
  const auto limits = dir.Write("limits.yaml", Replace(kOrbit, "[10, 20, 30,", "[10, 120, 30,"));
  EXPECT_INPUT_ERROR(JointTrajectory::Load(limits).CheckAgainst(robot, "limits.yaml"),
                     "limits.yaml:6: keyframe at t_s 1: joint \"joint_l\" position 120 deg is outside its limits");
}

}  // namespace
}  // namespace halfdr
