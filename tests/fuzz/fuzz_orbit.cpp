// libFuzzer target: halfdr::JointTrajectory::Load on the input as an orbit file. The class
// has no writer, so a trajectory that loads is checked instead: a frame count in
// [1, limits::kMaxFrames] and finite positions of the right size at its start, end and
// middle and at the first and last frame times.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.h"
#include "halfdr/common/limits.h"
#include "halfdr/robot/trajectory.h"

namespace {

void CheckPositions(const halfdr::JointTrajectory& trajectory, double t_s, const char* what) {
  const Eigen::VectorXd q = trajectory.Positions(t_s);
  if (q.size() != static_cast<Eigen::Index>(trajectory.joint_names().size())) {
    halfdr::fuzz::Fail(std::string("Positions at the ") + what + " has " + std::to_string(q.size()) + " values for " +
                       std::to_string(trajectory.joint_names().size()) + " joints");
  }
  if (!q.allFinite()) halfdr::fuzz::Fail(std::string("Positions at the ") + what + " is not finite");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fuzz = halfdr::fuzz;
  const auto input = fuzz::ScratchDir() / "input_orbit.yaml";
  fuzz::WriteFile(input, fuzz::AsText(data, size));
  halfdr::JointTrajectory trajectory;
  if (!fuzz::Expect([&] { trajectory = halfdr::JointTrajectory::Load(input); })) return 0;

  const int frames = trajectory.num_frames();
  if (frames < 1 || frames > halfdr::limits::kMaxFrames) {
    fuzz::Fail("num_frames() is " + std::to_string(frames) + "; expected [1, " +
               std::to_string(halfdr::limits::kMaxFrames) + "]");
  }
  if (!std::isfinite(trajectory.start_s()) || !std::isfinite(trajectory.end_s())) fuzz::Fail("start or end not finite");
  CheckPositions(trajectory, trajectory.start_s(), "start");
  CheckPositions(trajectory, trajectory.end_s(), "end");
  CheckPositions(trajectory, 0.5 * (trajectory.start_s() + trajectory.end_s()), "middle");
  CheckPositions(trajectory, trajectory.FrameTime(0), "first frame");
  CheckPositions(trajectory, trajectory.FrameTime(frames - 1), "last frame");
  return 0;
}
