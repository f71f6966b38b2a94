#include "halfdr/robot/joint_state.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <mutex>
#include <sstream>
#include <thread>
#include <vector>

#include "halfdr/geometry/pose.h"
#include "halfdr/common/error.h"
#include "halfdr/common/format.h"

namespace halfdr {

TrajectoryJointSource::TrajectoryJointSource(JointTrajectory trajectory, const RobotModel& robot,
                                             const std::string& source)
    : trajectory_(std::move(trajectory)), robot_(robot) {
  trajectory_.CheckAgainst(robot_, source);
}

Eigen::VectorXd TrajectoryJointSource::At(std::int64_t timestamp_us) {
  const double t_s = static_cast<double>(timestamp_us) / 1e6;
  const int last = std::max(0, trajectory_.num_frames() - 1);
  const int k = std::clamp(static_cast<int>(std::lround((t_s - trajectory_.start_s()) * trajectory_.rate_hz())), 0, last);
  return trajectory_.RobotPositions(robot_, trajectory_.FrameTime(k));
}

struct StreamJointSource::Shared {
  struct Sample {
    std::int64_t t_us;
    Eigen::VectorXd q;
  };
  std::mutex mutex;
  std::condition_variable changed;
  std::vector<Sample> samples;
  bool ended = false;
  std::string error;
};

namespace {

void ReadJointStates(std::istream& in, const std::string& name, int num_joints, StreamJointSource::Shared& shared);

}  // namespace

StreamJointSource::StreamJointSource(std::istream& in, std::string name, int num_joints, double wait_s)
    : name_(std::move(name)), num_joints_(num_joints), wait_s_(wait_s), shared_(std::make_shared<Shared>()) {
  // The reader blocks in getline until the stream has a line or ends; a controller stream
  // that never ends must not hold the process at exit, so the thread runs detached and
  // shares ownership of what it fills.
  std::thread([&in, name = name_, num_joints, shared = shared_] { ReadJointStates(in, name, num_joints, *shared); })
      .detach();
}

StreamJointSource::~StreamJointSource() = default;

namespace {

// Timestamps are microseconds in 64 bits.
constexpr double kMaxStreamSeconds = 9.2e12;

void ReadJointStates(std::istream& in, const std::string& name, int num_joints, StreamJointSource::Shared& shared) {
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream fields(line);
    std::vector<double> values;
    bool clean = true;
    for (std::string field; clean && fields >> field;) {
      double value = 0;
      clean = ParseFiniteNumber(field, &value);  // the whole field: "2.5.5" is not 2.5
      values.push_back(value);
    }
    if (values.empty()) continue;
    const std::string where = name + " line " + std::to_string(number) + ": ";
    std::lock_guard<std::mutex> lock(shared.mutex);
    if (!clean || static_cast<int>(values.size()) != num_joints + 1) {
      shared.error = where + "expected " + std::to_string(num_joints + 1) + " numbers (t_s, then " +
                     std::to_string(num_joints) + " joint positions in degrees), got \"" + line + "\"";
      break;
    }
    if (!(std::abs(values[0]) <= kMaxStreamSeconds)) {
      shared.error = where + "t_s " + FormatNumber(values[0]) + " should be within " + FormatNumber(-kMaxStreamSeconds) +
                     " and " + FormatNumber(kMaxStreamSeconds) + " s (microseconds in 64 bits)";
      break;
    }
    StreamJointSource::Shared::Sample sample{std::llround(values[0] * 1e6), Eigen::VectorXd(num_joints)};
    for (int j = 0; j < num_joints && shared.error.empty(); ++j) {
      const double degrees = values[static_cast<std::size_t>(j) + 1];
      sample.q[j] = DegToRad(degrees);
      if (!std::isfinite(sample.q[j])) {
        shared.error = where + "joint position " + std::to_string(j + 1) + " (" + FormatNumber(degrees) +
                       " degrees) is too large: not a finite number of radians";
      }
    }
    if (!shared.error.empty()) break;
    if (!shared.samples.empty() && sample.t_us <= shared.samples.back().t_us) {
      shared.error = name + " line " + std::to_string(number) + ": t_s " + FormatNumber(values[0]) +
                     " is not after the previous line's";
      break;
    }
    shared.samples.push_back(std::move(sample));
    shared.changed.notify_all();
  }
  std::lock_guard<std::mutex> lock(shared.mutex);
  shared.ended = true;
  shared.changed.notify_all();
}

}  // namespace

Eigen::VectorXd StreamJointSource::At(std::int64_t timestamp_us) {
  Shared& s = *shared_;
  std::unique_lock<std::mutex> lock(s.mutex);
  s.changed.wait_for(lock, std::chrono::duration<double>(wait_s_), [&] {
    return s.ended || !s.error.empty() || (!s.samples.empty() && s.samples.back().t_us >= timestamp_us);
  });
  if (!s.error.empty()) throw InputError(s.error);
  if (s.samples.empty()) {
    throw InputError(name_ + ": no joint states" + (s.ended ? " before the end of the stream" : " arrived in time") +
                     " (expected lines \"t_s q1 ... q" + std::to_string(num_joints_) + "\" in degrees)");
  }
  auto after = std::upper_bound(s.samples.begin(), s.samples.end(), timestamp_us,
                                [](std::int64_t t, const Shared::Sample& x) { return t < x.t_us; });
  return after == s.samples.begin() ? s.samples.front().q : std::prev(after)->q;
}

}  // namespace halfdr
