#pragma once

// Where a live frame's joint angles come from: a joint-state source answers "the arm's
// joint positions at this sensor timestamp". Two sources exist; a robot controller's
// interface can be a third.
//
//   TrajectoryJointSource  a timed file (an orbit file, trajectory.h), read as a
//                          controller log sampled at the file's rate_hz: a timestamp t
//                          takes the sample nearest to t (t_s = timestamp_us / 1e6 on the
//                          file's clock)
//   StreamJointSource      lines on a stream (standard input): "t_s q1 ... qN", seconds on
//                          the sensors' clock and degrees (metres for prismatic joints) in
//                          the robot's joint order; '#' starts a comment. A timestamp takes
//                          the latest line at or before it (the first line before any).
//                          Fields may be separated by commas. A first line of names
//                          instead (t_s, an optional frame, and NAME_deg, NAME_rad or
//                          NAME_m for every joint, in any order: what `halfdr orbit --csv`
//                          writes, or a ROS JointState's names and radians) says what each
//                          column of the lines after it holds.

#include <cstdint>
#include <istream>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "halfdr/robot/robot_model.h"
#include "halfdr/robot/trajectory.h"

namespace halfdr {

class JointStateSource {
 public:
  virtual ~JointStateSource() = default;
  // Joint positions in the robot's order (radians, metres). Throws InputError when the
  // source cannot answer (a malformed line, no states at all).
  virtual Eigen::VectorXd At(std::int64_t timestamp_us) = 0;
};

class TrajectoryJointSource final : public JointStateSource {
 public:
  // Checks the trajectory against the robot (InputError naming `source`).
  TrajectoryJointSource(JointTrajectory trajectory, const RobotModel& robot, const std::string& source);
  Eigen::VectorXd At(std::int64_t timestamp_us) override;

 private:
  JointTrajectory trajectory_;
  const RobotModel& robot_;
};

class StreamJointSource final : public JointStateSource {
 public:
  // Reads `in` on a thread of its own. For a timestamp later than every line read so far,
  // At waits until a later line arrives, the stream ends, or `wait_s` passes (a controller
  // that has fallen behind), then takes the latest line.
  StreamJointSource(std::istream& in, std::string name, int num_joints, double wait_s = 0.5);
  // The same, with the robot's joint names, which a header line may use.
  StreamJointSource(std::istream& in, std::string name, std::vector<std::string> joint_names, double wait_s = 0.5);
  ~StreamJointSource() override;
  Eigen::VectorXd At(std::int64_t timestamp_us) override;

  struct Shared;  // what the reader thread fills; it outlives this object if need be

 private:

  std::string name_;
  int num_joints_;
  double wait_s_;
  std::shared_ptr<Shared> shared_;
};

}  // namespace halfdr
