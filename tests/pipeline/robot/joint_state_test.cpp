#include "halfdr/robot/joint_state.h"

#include <sstream>

#include "halfdr/common/error.h"
#include "halfdr/geometry/pose.h"
#include "test_support.h"

namespace halfdr {
namespace {

using testing::Hp3j;
using testing::SourcePath;

TEST(TrajectoryJointSourceTest, TakesTheSampleNearestTheTimestamp) {
  const std::filesystem::path orbit = SourcePath("robots/hp3j/debris_removal_orbit.yaml");
  const JointTrajectory trajectory = JointTrajectory::Load(orbit);
  TrajectoryJointSource source(trajectory, Hp3j(), orbit.string());
  const Eigen::VectorXd sample100 = trajectory.RobotPositions(Hp3j(), trajectory.FrameTime(100));
  // The simulator stamps frame 100 with llround(100 / 30 s); any timestamp within half a
  // frame of it takes the same sample, bit for bit.
  EXPECT_EQ(source.At(3333333), sample100);
  EXPECT_EQ(source.At(3333333 + 16000), sample100);
  EXPECT_NE(source.At(3333333 + 17000), sample100);
  // Before the start and after the end it holds.
  EXPECT_EQ(source.At(-1000000), trajectory.RobotPositions(Hp3j(), trajectory.start_s()));
  EXPECT_EQ(source.At(99000000), trajectory.RobotPositions(Hp3j(), trajectory.FrameTime(trajectory.num_frames() - 1)));
}

TEST(StreamJointSourceTest, HoldsTheLatestLineAtOrBeforeTheTimestamp) {
  std::istringstream in(
      "# t_s and six joints in degrees\n"
      "0.0  0 0 0 0 -45 0\n"
      "\n"
      "0.5  10 20 30 0 -45 0   # a comment\n"
      "1.0  20 20 30 0 -45 0\n");
  StreamJointSource source(in, "stdin", 6);
  EXPECT_NEAR(source.At(-5)[0], 0, 1e-12);  // before the first line: the first
  EXPECT_NEAR(source.At(499999)[0], 0, 1e-12);
  EXPECT_NEAR(source.At(500000)[0], DegToRad(10), 1e-12);
  EXPECT_NEAR(source.At(700000)[1], DegToRad(20), 1e-12);
  EXPECT_NEAR(source.At(5000000)[0], DegToRad(20), 1e-12);  // after the last: the last
}

TEST(StreamJointSourceTest, AHeaderNamesTheColumnsInAnyOrderAndUnit) {
  const std::vector<std::string> names = Hp3j().position_names();
  ASSERT_EQ(names.size(), 6u);
  // As `halfdr orbit --csv` writes it: frame, t_s, then each joint in degrees.
  std::string csv = "frame,t_s";
  for (const std::string& n : names) csv += "," + n + "_deg";
  csv += "\n0,0.5,10,20,30,0,-45,0\n";
  std::istringstream csv_in(csv);
  StreamJointSource from_csv(csv_in, "stdin", names);
  EXPECT_NEAR(from_csv.At(500000)[0], DegToRad(10), 1e-12);
  EXPECT_NEAR(from_csv.At(500000)[4], DegToRad(-45), 1e-12);
  // A ROS JointState's names and radians, the joints in another order.
  std::string ros = "t_s";
  for (auto n = names.rbegin(); n != names.rend(); ++n) ros += " " + *n + "_rad";
  ros += "\n1.0 0.6 0.5 0.4 0.3 0.2 0.1\n";
  std::istringstream ros_in(ros);
  StreamJointSource from_ros(ros_in, "stdin", names);
  const Eigen::VectorXd q = from_ros.At(1000000);
  EXPECT_DOUBLE_EQ(q[0], 0.1);
  EXPECT_DOUBLE_EQ(q[5], 0.6);
  // A column that is no joint, and a joint without a column.
  std::istringstream unknown("t_s elbow_rad\n");
  StreamJointSource bad(unknown, "stdin", names);
  EXPECT_INPUT_ERROR(bad.At(0), "stdin line 1: column \"elbow_rad\": expected frame, t_s, or a joint's name");
  std::istringstream partial("t_s " + names[0] + "_deg\n0 1\n");
  StreamJointSource missing(partial, "stdin", names);
  EXPECT_INPUT_ERROR(missing.At(0), "stdin line 1: no column for joint " + names[1]);
  // Lines after a header have its number of columns.
  std::istringstream short_line(csv + "1,0.6,10\n");
  StreamJointSource short_source(short_line, "stdin", names);
  EXPECT_INPUT_ERROR(short_source.At(600000), "stdin line 3: expected 8 numbers, one per column of the header");
}

TEST(StreamJointSourceTest, AMalformedLineIsAnErrorNamingIt) {
  std::istringstream in("0.0 0 0 0 0 -45 0\n0.1 1 2 three 0 -45 0\n");
  StreamJointSource source(in, "standard input", 6);
  EXPECT_INPUT_ERROR(source.At(200000), "standard input line 2: expected 7 numbers");
}

// Each field is read whole: a stream's >> read "2.5.5" as 2.5 and .5, and skipped a line
// "1e" as empty; 1e308 degrees became an infinite position (found by tests/fuzz).
TEST(StreamJointSourceTest, EveryFieldIsOneFiniteNumber) {
  const auto error_of = [](const std::string& text) {
    std::istringstream in(text);
    StreamJointSource source(in, "stdin", 6);
    return testing::InputErrorOf([&] { source.At(0); });
  };
  EXPECT_EQ(error_of("2.5.5 0 0 0 0 -45\n"),
            "stdin line 1: expected 7 numbers (t_s, then 6 joint positions in degrees), got \"2.5.5 0 0 0 0 -45\"");
  EXPECT_EQ(error_of("1e\n0 0 0 0 0 -45 0\n"),
            "stdin line 1: expected 7 numbers (t_s, then 6 joint positions in degrees), got \"1e\"");
  EXPECT_EQ(error_of("0 0 nan 0 0 -45 0\n"),
            "stdin line 1: expected 7 numbers (t_s, then 6 joint positions in degrees), got \"0 0 nan 0 0 -45 0\"");
  EXPECT_EQ(error_of("0 0 1e308 0 0 -45 0\n"),
            "stdin line 1: joint position 2 (1e+308 degrees) is too large: not a finite number of radians");
  EXPECT_EQ(error_of("1e300 0 0 0 0 -45 0\n"),
            "stdin line 1: t_s 1e+300 should be within -9.2e+12 and 9.2e+12 s (microseconds in 64 bits)");
}

TEST(StreamJointSourceTest, TimesMustIncrease) {
  std::istringstream in("0.5 0 0 0 0 -45 0\n0.2 0 0 0 0 -45 0\n");
  StreamJointSource source(in, "stdin", 6);
  EXPECT_INPUT_ERROR(source.At(900000), "stdin line 2: t_s 0.2 is not after the previous line's");
}

TEST(StreamJointSourceTest, NoLinesAtAll) {
  std::istringstream in("# nothing\n");
  StreamJointSource source(in, "stdin", 6);
  EXPECT_INPUT_ERROR(source.At(0), "stdin: no joint states before the end of the stream");
}

}  // namespace
}  // namespace halfdr
