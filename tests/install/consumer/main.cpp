// Loads the installed paper rig and robot through the installed pipeline libraries alone
// (what a program beside a robot links) and prints what install_test.cmake checks against
// the files and the installed command line.
#include <exception>
#include <filesystem>
#include <iostream>

#include "halfdr/geometry/rig.h"
#include "halfdr/robot/robot_model.h"

int main() {
  const std::filesystem::path data = HALFDR_DATA_DIR;
  try {
    const halfdr::Rig rig = halfdr::Rig::Load(data / "scenes/rigs/paper_rig.yaml");
    const halfdr::RobotModel robot = halfdr::RobotModel::Load(data / "robots/hp3j/hp3j.urdf");
    std::cout << "data " << data.string() << "\n";
    std::cout << "center fx " << rig.center().intrinsics().fx << "\n";
    std::cout << "robot " << robot.name() << ", " << robot.links().size() << " links, " << robot.joints().size()
              << " joints\n";
  } catch (const std::exception& e) {
    std::cerr << "consumer: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
