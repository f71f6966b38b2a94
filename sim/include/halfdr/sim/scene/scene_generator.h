#pragma once

// Scenes that are hard for half-diminished reality, generated from a kind and a seed
// (`halfdr scene generate`): concave and cluttered layouts in the paper's work area, with
// its rig, robot, orbit and brick-wall board. The seed varies sizes, positions and yaws a
// little; the same kind and seed give the same file, byte for byte.
//
// Kinds (what makes each hard is in KindDescription):
//   u_channel, bin, stairs, pipes, debris_pile, overhang, arm_close, debris_near_board,
//   tower, pile, rods, plates

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace halfdr::sim {

// The files a generated scene refers to, at their real locations.
// Paths, or halfdr:// names written as they are (halfdr/common/data_path.h).
struct SceneAssets {
  std::filesystem::path rig;      // scenes/rigs/paper_rig.yaml
  std::filesystem::path urdf;     // robots/hp3j/hp3j.urdf
  std::filesystem::path orbit;    // robots/hp3j/debris_removal_orbit.yaml
  std::filesystem::path texture;  // scenes/textures/brick_wall.png
};

const std::vector<std::string>& SceneKinds();
// One line on what makes the kind hard; throws InputError for an unknown kind.
std::string KindDescription(const std::string& kind);

// Writes the scene file `out` (paths in it relative to its directory) and, for kinds with
// curved bodies, their meshes beside it (OBJ, named after `out`). Returns the files
// written. Throws InputError for an unknown kind or a file that cannot be written.
std::vector<std::filesystem::path> GenerateScene(const std::string& kind, std::uint64_t seed,
                                                 const std::filesystem::path& out, const SceneAssets& assets);

}  // namespace halfdr::sim
