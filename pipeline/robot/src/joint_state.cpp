#include "halfdr/robot/joint_state.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <mutex>
#include <optional>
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
    std::int64_t t_us = 0;
    Eigen::VectorXd q;
  };
  std::mutex mutex;
  std::condition_variable changed;
  std::vector<Sample> samples;
  bool ended = false;
  std::string error;
};

namespace {

void ReadJointStates(std::istream& in, const std::string& name, const std::vector<std::string>& joint_names,
                     StreamJointSource::Shared& shared);

std::vector<std::string> NumberedJoints(int num_joints) {
  std::vector<std::string> names;
  for (int j = 0; j < num_joints; ++j) names.push_back("");
  return names;
}

}  // namespace

StreamJointSource::StreamJointSource(std::istream& in, std::string name, int num_joints, double wait_s)
    : StreamJointSource(in, std::move(name), NumberedJoints(num_joints), wait_s) {}

StreamJointSource::StreamJointSource(std::istream& in, std::string name, std::vector<std::string> joint_names,
                                     double wait_s)
    : name_(std::move(name)), num_joints_(static_cast<int>(joint_names.size())), wait_s_(wait_s),
      shared_(std::make_shared<Shared>()) {
  // The reader blocks in getline until the stream has a line or ends; a controller stream
  // that never ends must not hold the process at exit, so the thread runs detached and
  // shares ownership of what it fills.
  std::thread([&in, name = name_, names = std::move(joint_names), shared = shared_] {
    ReadJointStates(in, name, names, *shared);
  }).detach();
}

StreamJointSource::~StreamJointSource() = default;

namespace {

// Timestamps are microseconds in 64 bits.
constexpr double kMaxStreamSeconds = 9.2e12;

// The columns a header line names: which holds t_s, and per robot joint its column and
// the factor to radians (metres for prismatic joints).
struct Columns {
  std::size_t count = 0;
  std::size_t t = 0;
  std::vector<std::size_t> joint;
  std::vector<double> to_si;
};

// A header: "frame,t_s,joint_s_deg,..." as `halfdr orbit --csv` writes it, or any order of
// t_s and NAME_deg, NAME_rad or NAME_m for every joint (a ROS JointState's names and
// radians); an empty string on success, else what is wrong.
std::string ReadHeader(const std::vector<std::string>& fields, const std::vector<std::string>& joint_names,
                       Columns* columns) {
  std::string expected;
  for (const std::string& n : joint_names) expected += (expected.empty() ? "" : ", ") + n;
  if (joint_names.empty() || joint_names.front().empty()) return "a header line needs the robot's joint names";
  columns->count = fields.size();
  columns->joint.assign(joint_names.size(), fields.size());
  columns->to_si.assign(joint_names.size(), 1.0);
  bool has_t = false;
  for (std::size_t c = 0; c < fields.size(); ++c) {
    const std::string& f = fields[c];
    if (f == "frame") continue;
    if (f == "t_s") {
      has_t = true;
      columns->t = c;
      continue;
    }
    double factor = 0;
    std::string joint;
    for (const auto& [suffix, to_si] : {std::pair<std::string, double>{"_deg", DegToRad(1.0)}, {"_rad", 1.0}, {"_m", 1.0}}) {
      if (f.size() > suffix.size() && f.compare(f.size() - suffix.size(), suffix.size(), suffix) == 0) {
        joint = f.substr(0, f.size() - suffix.size());
        factor = to_si;
      }
    }
    const auto at = std::find(joint_names.begin(), joint_names.end(), joint);
    if (factor == 0 || at == joint_names.end()) {
      return "column \"" + f + "\": expected frame, t_s, or a joint's name with _deg, _rad or _m (joints: " +
             expected + ")";
    }
    const auto j = static_cast<std::size_t>(at - joint_names.begin());
    columns->joint[j] = c;
    columns->to_si[j] = factor;
  }
  if (!has_t) return "no t_s column";
  for (std::size_t j = 0; j < joint_names.size(); ++j) {
    if (columns->joint[j] == fields.size()) return "no column for joint " + joint_names[j];
  }
  return "";
}

// A line's fields: what comes before a '#', split at commas and spaces (CSV as well as
// whitespace); the line keeps only that part, for messages.
std::vector<std::string> SplitFields(std::string* line) {
  const std::size_t hash = line->find('#');
  if (hash != std::string::npos) line->resize(hash);
  std::string spaced = *line;
  std::replace(spaced.begin(), spaced.end(), ',', ' ');
  std::istringstream split(spaced);
  std::vector<std::string> fields;
  for (std::string field; split >> field;) fields.push_back(field);
  return fields;
}

// t_s and the joint positions (each in degrees where `degrees` says so) as a sample; empty
// on success, else what is wrong, after `where`.
std::string ToSample(const std::vector<double>& values, const std::vector<bool>& degrees, const std::string& where,
                     StreamJointSource::Shared::Sample* sample) {
  if (!(std::abs(values[0]) <= kMaxStreamSeconds)) {
    return where + "t_s " + FormatNumber(values[0]) + " should be within " + FormatNumber(-kMaxStreamSeconds) + " and " +
           FormatNumber(kMaxStreamSeconds) + " s (microseconds in 64 bits)";
  }
  const int num_joints = static_cast<int>(degrees.size());
  *sample = {std::llround(values[0] * 1e6), Eigen::VectorXd(num_joints)};
  for (int j = 0; j < num_joints; ++j) {
    const auto k = static_cast<std::size_t>(j);
    const double given = values[k + 1];
    sample->q[j] = degrees[k] ? DegToRad(given) : given;
    if (!std::isfinite(sample->q[j])) {
      return where + "joint position " + std::to_string(j + 1) + " (" + FormatNumber(given) +
             (degrees[k] ? " degrees" : "") + ") is too large: not a finite number of radians";
    }
  }
  return "";
}

void ReadJointStates(std::istream& in, const std::string& name, const std::vector<std::string>& joint_names,
                     StreamJointSource::Shared& shared) {
  const int num_joints = static_cast<int>(joint_names.size());
  std::string line;
  int number = 0;
  std::optional<Columns> header;
  bool first = true;
  while (std::getline(in, line)) {
    ++number;
    const std::vector<std::string> fields = SplitFields(&line);
    if (fields.empty()) continue;
    std::vector<double> values;
    bool clean = true;
    for (const std::string& field : fields) {
      double value = 0;
      clean = clean && ParseFiniteNumber(field, &value);  // the whole field: "2.5.5" is not 2.5
      values.push_back(value);
    }
    const std::string where = name + " line " + std::to_string(number) + ": ";
    if (first && std::isalpha(static_cast<unsigned char>(fields.front().front())) != 0 &&
        !ParseFiniteNumber(fields.front(), &values.front())) {
      // The first line names its columns (a name begins with a letter; "nan" is a number).
      first = false;
      header.emplace();
      const std::string problem = ReadHeader(fields, joint_names, &*header);
      if (problem.empty()) continue;
      std::lock_guard<std::mutex> lock(shared.mutex);
      shared.error = where + problem;
      break;
    }
    first = false;
    // Whether each joint's value is in degrees (else radians or metres, as a header says):
    // degrees without a header.
    std::vector<bool> degrees(static_cast<std::size_t>(num_joints), true);
    if (header && clean && values.size() == header->count) {
      std::vector<double> ordered{values[header->t]};
      for (int j = 0; j < num_joints; ++j) {
        const auto k = static_cast<std::size_t>(j);
        ordered.push_back(values[header->joint[k]]);
        degrees[k] = header->to_si[k] != 1.0;
      }
      values = ordered;
    }
    std::lock_guard<std::mutex> lock(shared.mutex);
    if (!clean || static_cast<int>(values.size()) != num_joints + 1) {
      shared.error = where + "expected " +
                     (header ? std::to_string(header->count) + " numbers, one per column of the header"
                             : std::to_string(num_joints + 1) + " numbers (t_s, then " + std::to_string(num_joints) +
                                   " joint positions in degrees)") +
                     ", got \"" + line + "\"";
      break;
    }
    StreamJointSource::Shared::Sample sample;
    shared.error = ToSample(values, degrees, where, &sample);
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
