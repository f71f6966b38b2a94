// libFuzzer target: halfdr::sim::Scene::Load on the input as a scene file. Scenes name a
// rig, a URDF, an orbit, textures and meshes by paths relative to the file, so the scratch
// directory mirrors the source tree with links to the shipped data and the input is
// <scratch>/scenes/input.yaml: rigs/paper_rig.yaml, textures/brick_wall.png,
// hard/pipes_pipe.obj and ../robots/hp3j/hp3j.urdf resolve as in scenes/paper_debris.yaml.
// Loading reads the robot's meshes and may settle debris, so this target is slow.

#include <cstddef>
#include <cstdint>

#include "fuzz_support.h"
#include "halfdr/sim/scene/scene.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  namespace fuzz = halfdr::fuzz;
  const std::filesystem::path source(HALFDR_SOURCE_DIR);
  for (const char* dir : {"scenes/rigs", "scenes/textures", "scenes/hard", "robots"}) {
    fuzz::Link(fuzz::ScratchDir() / dir, source / dir);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fuzz = halfdr::fuzz;
  const auto input = fuzz::ScratchDir() / "scenes" / "input.yaml";
  fuzz::WriteFile(input, fuzz::AsText(data, size));
  halfdr::sim::Scene scene;
  if (!fuzz::Expect([&] { scene = halfdr::sim::Scene::Load(input); })) return 0;
  if (scene.orbit.num_frames() < 1) fuzz::Fail("a scene whose orbit has no frames loaded");
  return 0;
}
