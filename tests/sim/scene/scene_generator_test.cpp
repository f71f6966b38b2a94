#include "halfdr/sim/scene/scene_generator.h"

#include <fstream>
#include <sstream>

#include "halfdr/common/error.h"
#include "halfdr/sim/scene/scene.h"
#include "test_support.h"

namespace halfdr::sim {
namespace {

using testing::ScratchDir;
using testing::SourcePath;

SceneAssets Assets() {
  return {SourcePath("scenes/rigs/paper_rig.yaml"), SourcePath("robots/hp3j/hp3j.urdf"),
          SourcePath("robots/hp3j/debris_removal_orbit.yaml"), SourcePath("scenes/textures/brick_wall.png")};
}

std::string Read(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

TEST(SceneGeneratorTest, EveryKindLoadsWithItsBodiesInTheWorkArea) {
  const ScratchDir dir;
  ASSERT_GE(SceneKinds().size(), 6u);
  for (const std::string& kind : SceneKinds()) {
    const auto out = dir.path() / (kind + ".yaml");
    GenerateScene(kind, 3, out, Assets());
    const Scene scene = Scene::Load(out);
    EXPECT_EQ(scene.name, kind + "_3");
    EXPECT_GE(scene.bodies.size() + scene.debris.size(), 3u) << kind;
    // Everything stands between the robot and the board.
    for (const StaticBody& body : scene.bodies) {
      const Eigen::Vector3d p = body.X_WO.translation();
      EXPECT_TRUE(p.x() > 0.2 && p.x() < 0.75 && std::abs(p.y()) < 0.5 && p.z() < 0.8) << kind << " " << body.name;
    }
    for (const Cuboid& block : scene.debris) {
      const Eigen::Vector3d p = block.X_WO.translation();
      // Blocks may tumble off what they were dropped on, toward the robot.
      EXPECT_TRUE(p.x() > 0.05 && p.x() < 0.7 && std::abs(p.y()) < 0.5 && p.z() > 0) << kind << " " << block.name;
    }
    EXPECT_FALSE(KindDescription(kind).empty());
  }
}

TEST(SceneGeneratorTest, TheSameKindAndSeedGiveTheSameBytes) {
  const ScratchDir dir;
  GenerateScene("pipes", 5, dir.path() / "a.yaml", Assets());
  GenerateScene("pipes", 5, dir.path() / "b.yaml", Assets());
  GenerateScene("pipes", 6, dir.path() / "c.yaml", Assets());
  EXPECT_EQ(Read(dir.path() / "a_pipe.obj"), Read(dir.path() / "b_pipe.obj"));
  std::string a = Read(dir.path() / "a.yaml"), b = Read(dir.path() / "b.yaml");
  // The files differ only in the mesh's name.
  const auto replace = [](std::string text, const std::string& from, const std::string& to) {
    for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) text.replace(at, from.size(), to);
    return text;
  };
  EXPECT_EQ(replace(a, "a_pipe.obj", "X"), replace(b, "b_pipe.obj", "X"));
  EXPECT_NE(replace(a, "a_pipe.obj", "X"), replace(Read(dir.path() / "c.yaml"), "c_pipe.obj", "X"));
}

TEST(SceneGeneratorTest, BadKindAndBadPlace) {
  const ScratchDir dir;
  EXPECT_INPUT_ERROR(GenerateScene("maze", 1, dir.path() / "m.yaml", Assets()),
                     "scene kind \"maze\": expected one of u_channel, bin, stairs");
  EXPECT_INPUT_ERROR(GenerateScene("bin", 1, dir.path() / "none" / "m.yaml", Assets()), "does not exist");
}

}  // namespace
}  // namespace halfdr::sim
