// Loads the installed paper rig and scene through the installed libraries and prints what
// install_test.cmake checks against the files and the installed command line.
#include <exception>
#include <filesystem>
#include <iostream>

#include "halfdr/geometry/rig.h"
#include "halfdr/sim/scene/scene.h"

int main() {
  const std::filesystem::path data = HALFDR_DATA_DIR;
  try {
    const halfdr::Rig rig = halfdr::Rig::Load(data / "scenes/rigs/paper_rig.yaml");
    const halfdr::sim::Scene scene = halfdr::sim::Scene::Load(data / "scenes/paper_debris.yaml");
    std::cout << "data " << data.string() << "\n";
    std::cout << "center fx " << rig.center().intrinsics().fx << "\n";
    std::cout << "scene " << scene.name << " debris " << scene.debris.size() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "consumer: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
