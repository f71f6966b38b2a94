// libFuzzer target: halfdr::RobotModel::Load on the input as a URDF, written as
// <scratch>/hp3j/input.urdf beside a link to the shipped meshes so that the package://
// mesh paths of the shipped robot resolve. A model that loads has its forward kinematics
// checked at the zero pose.

#include <cstddef>
#include <cstdint>

#include "fuzz_support.h"
#include "halfdr/robot/robot_model.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  halfdr::fuzz::Link(halfdr::fuzz::ScratchDir() / "hp3j" / "meshes",
                     std::filesystem::path(HALFDR_SOURCE_DIR) / "robots" / "hp3j" / "meshes");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fuzz = halfdr::fuzz;
  const auto input = fuzz::ScratchDir() / "hp3j" / "input.urdf";
  fuzz::WriteFile(input, fuzz::AsText(data, size));
  halfdr::RobotModel robot;
  if (!fuzz::Expect([&] { robot = halfdr::RobotModel::Load(input); })) return 0;

  // Zero is not always within a joint's limits; ForwardKinematicsUnchecked takes it anyway.
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(robot.num_positions());
  const auto X_WL = robot.ForwardKinematicsUnchecked(q);
  if (X_WL.size() != robot.links().size()) fuzz::Fail("forward kinematics gives a pose per link");
  return 0;
}
