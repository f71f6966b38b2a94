#pragma once

// A joint trajectory given as timed keyframes (an "orbit file"), interpolated smoothly and
// sampled at the sensors' frame rate.
//
// Orbit files are YAML (docs/formats.md, "Orbit file"):
//   orbit:
//     rate_hz: 30                  # sampling rate (the sensors' frame rate)
//     joints: [joint_s, joint_l, joint_u, joint_r, joint_b, joint_t]
//     keyframes:                   # seconds; degrees in the order of `joints`
//       - {t_s: 0.0, q_deg: [-60, 0, 0, 0, -90, 0]}
//       - {t_s: 3.0, q_deg: [0, 40, 10, 0, -90, 0]}
//
// Interpolation is piecewise cubic Hermite with Fritsch-Carlson slopes (PCHIP): C1-smooth,
// and it never overshoots the keyframes, so a trajectory whose keyframes are within the
// joint limits stays within them everywhere. The velocity is zero at the first and last
// keyframe and wherever a joint's motion changes direction. Before the first keyframe and
// after the last, the trajectory holds still.

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace halfdr {

class RobotModel;
namespace yaml {
class MapReader;
}

class JointTrajectory {
 public:
  struct Keyframe {
    double t_s = 0;
    Eigen::VectorXd q;  // radians (metres for prismatic joints), order of joint_names()
    std::string where;  // "file:line" of the keyframe when it was read from a file, else empty
  };

  JointTrajectory() = default;
  // Throws InputError when times are not increasing or sizes do not match the names.
  JointTrajectory(std::vector<std::string> joint_names, std::vector<Keyframe> keyframes,
                  double rate_hz);

  static JointTrajectory Load(const std::filesystem::path& path);
  static JointTrajectory Read(yaml::MapReader& orbit);

  const std::vector<std::string>& joint_names() const { return joint_names_; }
  const std::vector<Keyframe>& keyframes() const { return keyframes_; }
  double rate_hz() const { return rate_hz_; }
  double start_s() const { return keyframes_.front().t_s; }
  double end_s() const { return keyframes_.back().t_s; }
  // Frames sampled at rate_hz from start_s() to end_s(), both included when they fall on
  // the grid.
  int num_frames() const;
  double FrameTime(int frame) const { return start_s() + frame / rate_hz_; }

  // Joint positions at time t in the trajectory's joint order.
  Eigen::VectorXd Positions(double t_s) const;

  // Checks the trajectory against a robot: every movable joint of the robot named once,
  // no unknown names, keyframes within the limits. Throws InputError listing every
  // problem; `source` names the file in messages.
  void CheckAgainst(const RobotModel& robot, const std::string& source) const;
  // Positions at t in the robot's joint order (after CheckAgainst passed).
  Eigen::VectorXd RobotPositions(const RobotModel& robot, double t_s) const;

 private:
  std::vector<std::string> joint_names_;
  std::vector<Keyframe> keyframes_;
  std::vector<Eigen::VectorXd> slopes_;  // dq/dt at each keyframe
  double rate_hz_ = 30;
};

}  // namespace halfdr
