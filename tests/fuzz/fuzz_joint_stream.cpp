// libFuzzer target: halfdr::StreamJointSource reading the input as a joint-state stream
// for 6 joints, drained to its end. Round trip: each state it answers, written back as a
// line the way joint_state.h says the stream is written ("t_s q1 ... q6", seconds and
// degrees), is read by a new source to the same positions.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "fuzz_support.h"
#include "halfdr/geometry/pose.h"
#include "halfdr/robot/joint_state.h"

namespace {

constexpr int kJoints = 6;
// Long enough that only a hang runs into it (the reader thread reads a string in memory).
constexpr double kWaitS = 20;
constexpr std::int64_t kLatest = std::numeric_limits<std::int64_t>::max();

// The timestamps to ask the source about: each line's first field as this harness reads
// it (the source's own reading is what is under test), then before and after all of them.
std::vector<std::int64_t> Timestamps(const std::string& text) {
  std::vector<std::int64_t> stamps = {std::numeric_limits<std::int64_t>::min(), 0};
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    char* end = nullptr;
    const double t_s = std::strtod(line.c_str(), &end);
    if (end != line.c_str() && std::isfinite(t_s) && std::abs(t_s) < 9e12) stamps.push_back(std::llround(t_s * 1e6));
  }
  stamps.push_back(kLatest);
  return stamps;
}

// The process's threads.
int CountThreads() {
  int threads = 0;
  for ([[maybe_unused]] const auto& task : std::filesystem::directory_iterator("/proc/self/task")) ++threads;
  return threads;
}

// What the stream answers at each timestamp once it has ended; nullopt when it reported
// bad input.
std::optional<std::vector<Eigen::VectorXd>> Drain(const std::string& text, const std::vector<std::int64_t>& stamps) {
  // The source reads `in` on a detached thread. The first call waits for the stream's end
  // (or an error); then the thread is waited for, since libFuzzer would take what it still
  // holds for a leak, and `in` must outlive it.
  const int threads_before = CountThreads();
  std::istringstream in(text);
  halfdr::StreamJointSource source(in, "stdin", kJoints, kWaitS);
  std::vector<Eigen::VectorXd> answers;
  const bool ok = halfdr::fuzz::Expect([&] {
    source.At(kLatest);
    for (std::int64_t t_us : stamps) answers.push_back(source.At(t_us));
  });
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(kWaitS);
  while (CountThreads() > threads_before) {
    if (std::chrono::steady_clock::now() > deadline) halfdr::fuzz::Fail("the reader thread does not end");
    std::this_thread::sleep_for(std::chrono::microseconds(20));
  }
  if (!ok) return std::nullopt;
  for (const Eigen::VectorXd& q : answers) {
    if (q.size() != kJoints) halfdr::fuzz::Fail("a state with " + std::to_string(q.size()) + " positions");
  }
  return answers;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fuzz = halfdr::fuzz;
  const std::string text(fuzz::AsText(data, size));
  const std::vector<std::int64_t> stamps = Timestamps(text);
  const auto answers = Drain(text, stamps);
  if (!answers) return 0;

  for (std::size_t i = 0; i < stamps.size(); ++i) {
    // A source with one line answers it at any time, so the timestamp need not be exact;
    // the first and last query times are beyond what a line may state.
    char line[512];
    int length = std::snprintf(line, sizeof line, "%.17g", std::clamp(static_cast<double>(stamps[i]) / 1e6, -9e12, 9e12));
    // Degrees, divided first so that no finite position overflows (RadToDeg multiplies first).
    for (int j = 0; j < kJoints; ++j) {
      length += std::snprintf(line + length, sizeof line - static_cast<std::size_t>(length), " %.17g",
                              (*answers)[i][j] / halfdr::kPi * 180.0);
    }
    line[length++] = '\n';
    const std::string written(line, static_cast<std::size_t>(length));
    const auto again = Drain(written, {stamps[i]});
    if (!again) fuzz::Fail("a state written back as a line does not read: " + written);
    const Eigen::VectorXd& a = (*answers)[i];
    const Eigen::VectorXd& b = again->front();
    // Degrees to radians and back rounds; the positions must agree to that rounding.
    if (!((a - b).cwiseAbs().maxCoeff() <= 1e-12 * std::max(1.0, a.cwiseAbs().maxCoeff()))) {
      fuzz::Fail("a state written back as a line reads as other positions: " + written);
    }
  }
  return 0;
}
