#include "halfdr/robot/trajectory.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "halfdr/common/error.h"
#include "halfdr/common/limits.h"
#include "halfdr/geometry/pose.h"
#include "halfdr/robot/robot_model.h"
#include "halfdr/common/yaml_fields.h"

namespace halfdr {

namespace {

// Fritsch-Carlson slopes for one coordinate: the harmonic mean of neighbouring secant
// slopes where they agree in sign, zero where they do not and at both ends.
std::vector<double> PchipSlopes(const std::vector<double>& t, const std::vector<double>& y) {
  const std::size_t n = t.size();
  std::vector<double> slopes(n, 0.0);
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const double h0 = t[k] - t[k - 1];
    const double h1 = t[k + 1] - t[k];
    const double d0 = (y[k] - y[k - 1]) / h0;
    const double d1 = (y[k + 1] - y[k]) / h1;
    if (d0 * d1 <= 0) continue;
    const double w0 = 2 * h1 + h0;
    const double w1 = h1 + 2 * h0;
    slopes[k] = (w0 + w1) / (w0 / d0 + w1 / d1);
  }
  return slopes;
}

}  // namespace

JointTrajectory::JointTrajectory(std::vector<std::string> joint_names,
                                 std::vector<Keyframe> keyframes, double rate_hz)
    : joint_names_(std::move(joint_names)), keyframes_(std::move(keyframes)), rate_hz_(rate_hz) {
  ProblemList problems;
  if (joint_names_.empty()) problems.Add("the trajectory names no joints");
  if (keyframes_.empty()) problems.Add("the trajectory has no keyframes; expected at least one");
  if (!(std::isfinite(rate_hz_) && rate_hz_ > 0 && rate_hz_ <= limits::kMaxRateHz)) {
    problems.Add("rate_hz (" + FormatNumber(rate_hz_) + ") should be a positive number of frames per second, at most " +
                 FormatNumber(limits::kMaxRateHz));
  }
  for (std::size_t k = 0; k < keyframes_.size(); ++k) {
    const Keyframe& frame = keyframes_[k];
    const std::string where = "keyframe " + std::to_string(k) + " (t_s " + FormatNumber(frame.t_s) + ")";
    if (frame.q.size() != static_cast<Eigen::Index>(joint_names_.size())) {
      problems.Add(where + ": " + std::to_string(frame.q.size()) + " joint values; expected " +
                   std::to_string(joint_names_.size()) + ", one per name in joints");
    }
    if (!(std::isfinite(frame.t_s) && std::abs(frame.t_s) <= limits::kMaxOrbitSeconds)) {
      problems.Add(where + ": t_s should be a number of seconds in [-" + FormatNumber(limits::kMaxOrbitSeconds) + ", " +
                   FormatNumber(limits::kMaxOrbitSeconds) + "]");
    }
    if (k > 0 && !(frame.t_s > keyframes_[k - 1].t_s)) {
      problems.Add(where + ": times should increase; the keyframe before is at t_s " +
                   FormatNumber(keyframes_[k - 1].t_s));
    }
    for (Eigen::Index j = 0; j < frame.q.size(); ++j) {
      if (!std::isfinite(frame.q[j])) {
        problems.Add(where + ": value of \"" +
                     (j < static_cast<Eigen::Index>(joint_names_.size()) ? joint_names_[j] : "?") +
                     "\" (" + FormatNumber(frame.q[j]) + ") should be a finite number");
      }
    }
  }
  if (problems.empty()) {
    const double seconds = keyframes_.back().t_s - keyframes_.front().t_s;
    const double frames = std::floor(seconds * rate_hz_ + 1e-9) + 1;
    if (seconds > limits::kMaxOrbitSeconds || frames > static_cast<double>(limits::kMaxFrames)) {
      problems.Add("the orbit is " + FormatNumber(seconds) + " s long at " + FormatNumber(rate_hz_) + " Hz, " +
                   FormatNumber(frames) + " frames; an orbit has at most " + std::to_string(limits::kMaxFrames) +
                   " frames and lasts at most " + FormatNumber(limits::kMaxOrbitSeconds) + " s (docs/formats.md, \"Limits\")");
    }
  }
  problems.ThrowIfAny();

  const std::size_t n = keyframes_.size();
  const Eigen::Index dof = static_cast<Eigen::Index>(joint_names_.size());
  slopes_.assign(n, Eigen::VectorXd::Zero(dof));
  std::vector<double> t(n), y(n);
  for (std::size_t k = 0; k < n; ++k) t[k] = keyframes_[k].t_s;
  for (Eigen::Index j = 0; j < dof; ++j) {
    for (std::size_t k = 0; k < n; ++k) y[k] = keyframes_[k].q[j];
    const std::vector<double> m = PchipSlopes(t, y);
    for (std::size_t k = 0; k < n; ++k) slopes_[k][j] = m[k];
  }
}

JointTrajectory JointTrajectory::Read(yaml::MapReader& orbit) {
  ProblemList* problems = orbit.problems();
  const std::size_t problems_before = problems->problems().size();
  const double rate_hz = orbit.Number("rate_hz", 30.0);
  const std::vector<std::string> names = orbit.Strings("joints");
  const YAML::Node list = orbit.Child("keyframes");
  std::vector<Keyframe> keyframes;
  if (!orbit.valid()) return {};
  if (!list.IsDefined()) {
    orbit.Problem("missing \"keyframes\" (a sequence of {t_s, q_deg})");
  } else if (!list.IsSequence()) {
    orbit.Problem("keyframes",
                  "keyframes (" + yaml::Describe(list) + ") should be a sequence of {t_s, q_deg}");
  } else {
    for (std::size_t k = 0; k < list.size(); ++k) {
      yaml::MapReader entry(list[k], orbit.file(), "keyframe " + std::to_string(k), problems);
      Keyframe frame;
      frame.where = yaml::Where(orbit.file(), list[k]);
      frame.t_s = entry.Number("t_s");
      const std::vector<double> q_deg = entry.Numbers("q_deg", names.size());
      frame.q.resize(static_cast<Eigen::Index>(q_deg.size()));
      for (std::size_t j = 0; j < q_deg.size(); ++j) {
        frame.q[static_cast<Eigen::Index>(j)] = DegToRad(q_deg[j]);
      }
      entry.RejectUnknownKeys();
      keyframes.push_back(std::move(frame));
    }
  }
  orbit.RejectUnknownKeys();
  if (problems->problems().size() != problems_before) return {};
  try {
    return JointTrajectory(names, std::move(keyframes), rate_hz);
  } catch (const InputError& e) {
    std::stringstream lines(e.what());
    std::string line;
    while (std::getline(lines, line)) orbit.Problem(line);
    return {};
  }
}

JointTrajectory JointTrajectory::Load(const std::filesystem::path& path) {
  const YAML::Node root = yaml::LoadFile(path);
  ProblemList problems;
  yaml::MapReader top(root, path.string(), "", &problems);
  yaml::MapReader orbit = top.Map("orbit", "orbit");
  JointTrajectory trajectory = Read(orbit);
  top.RejectUnknownKeys();
  problems.ThrowIfAny();
  return trajectory;
}

int JointTrajectory::num_frames() const {
  if (keyframes_.empty()) return 0;
  // The small slack keeps a last keyframe that lies on the grid despite rounding.
  return static_cast<int>(std::floor((end_s() - start_s()) * rate_hz_ + 1e-9)) + 1;
}

Eigen::VectorXd JointTrajectory::Positions(double t_s) const {
  HALFDR_CHECK(!keyframes_.empty());
  if (!(t_s > keyframes_.front().t_s)) return keyframes_.front().q;
  if (!(t_s < keyframes_.back().t_s)) return keyframes_.back().q;
  const auto after = std::upper_bound(
      keyframes_.begin(), keyframes_.end(), t_s,
      [](double t, const Keyframe& frame) { return t < frame.t_s; });
  const std::size_t k1 = static_cast<std::size_t>(after - keyframes_.begin());
  const std::size_t k0 = k1 - 1;
  const double h = keyframes_[k1].t_s - keyframes_[k0].t_s;
  const double s = (t_s - keyframes_[k0].t_s) / h;
  // Cubic Hermite basis, written as q0 + (q1 - q0) h01 + ... so that a joint that does
  // not move between two keyframes keeps exactly its value.
  const double h10 = s * (1 - s) * (1 - s);
  const double h01 = s * s * (3 - 2 * s);
  const double h11 = s * s * (s - 1);
  const Eigen::VectorXd& q0 = keyframes_[k0].q;
  const Eigen::VectorXd& q1 = keyframes_[k1].q;
  return q0 + h01 * (q1 - q0) + (h10 * h) * slopes_[k0] + (h11 * h) * slopes_[k1];
}

void JointTrajectory::CheckAgainst(const RobotModel& robot, const std::string& source) const {
  ProblemList problems;
  const std::vector<std::string> robot_names = robot.position_names();
  std::map<std::string, int> seen;
  for (const std::string& name : joint_names_) {
    if (++seen[name] == 2) problems.Add(source + ": joint \"" + name + "\" is listed twice");
    if (robot.JointIndex(name) < 0 ||
        std::find(robot_names.begin(), robot_names.end(), name) == robot_names.end()) {
      std::string known;
      for (const std::string& n : robot_names) known += (known.empty() ? "" : ", ") + n;
      problems.Add(source + ": joint \"" + name + "\" is not a movable joint of robot \"" +
                   robot.name() + "\"; expected one of: " + known);
    }
  }
  for (const std::string& name : robot_names) {
    if (seen.count(name) == 0) {
      problems.Add(source + ": joint \"" + name + "\" of robot \"" + robot.name() +
                   "\" is missing from the trajectory's joints");
    }
  }
  problems.ThrowIfAny();
  for (const Keyframe& frame : keyframes_) {
    std::ostringstream what;
    what << (frame.where.empty() ? source : frame.where) << ": keyframe at t_s " << frame.t_s;
    try {
      robot.CheckPositions(RobotPositions(robot, frame.t_s), what.str());
    } catch (const InputError& e) {
      problems.Add(e.what());
    }
  }
  problems.ThrowIfAny();
}

Eigen::VectorXd JointTrajectory::RobotPositions(const RobotModel& robot, double t_s) const {
  const Eigen::VectorXd q = Positions(t_s);
  Eigen::VectorXd robot_q = Eigen::VectorXd::Zero(robot.num_positions());
  for (std::size_t j = 0; j < joint_names_.size(); ++j) {
    const int joint = robot.JointIndex(joint_names_[j]);
    HALFDR_CHECK(joint >= 0);
    const int index = robot.joints()[static_cast<std::size_t>(joint)].position_index;
    HALFDR_CHECK(index >= 0);
    robot_q[index] = q[static_cast<Eigen::Index>(j)];
  }
  return robot_q;
}

}  // namespace halfdr
