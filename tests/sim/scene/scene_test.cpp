#include "halfdr/sim/scene/scene.h"

#include <cmath>
#include <fstream>
#include <iterator>

#include "halfdr/common/error.h"
#include "test_support.h"

namespace halfdr::sim {
namespace {

using testing::ScratchDir;
using testing::SourcePath;

std::string SceneText() {
  const std::string root = SourcePath("").string();
  return "scene:\n"
         "  name: probe\n"
         "  rig: " + root + "/scenes/rigs/paper_rig.yaml\n"
         "  robot:\n"
         "    urdf: " + root + "/robots/hp3j/hp3j.urdf\n"
         "    orbit: " + root + "/robots/hp3j/debris_removal_orbit.yaml\n"
         "    material: blue\n"
         "  materials:\n"
         "    blue: {rgb: [0.1, 0.2, 0.6]}\n"
         "    grey: {rgb: [0.5, 0.5, 0.5]}\n"
         "  floor: {material: grey}\n"
         "  bodies:\n"
         "    - {name: board, box_m: [0.02, 1.0, 0.8], pose: {xyz_m: [0.71, 0, 0.4]}, material: grey}\n"
         "  debris:\n"
         "    size_m: [0.2, 0.2, 0.1]\n"
         "    poses:\n"
         "      - {xyz_m: [0.4, 0, 0.05]}\n"
         "  lights:\n"
         "    - {direction: [0, 0, -1], intensity: 0.8}\n";
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(SceneTest, ThePaperSceneLoads) {
  const Scene scene = Scene::Load(SourcePath("scenes/paper_debris.yaml"));
  EXPECT_EQ(scene.name, "paper_debris");
  EXPECT_EQ(scene.robot.num_positions(), 6);
  EXPECT_EQ(scene.debris.size(), 4u);
  ASSERT_EQ(scene.bodies.size(), 1u);
  EXPECT_EQ(*scene.bodies[0].box_size_m, Eigen::Vector3d(0.02, 1.0, 0.8));
  // The board's picture: the shipped brick wall, 1 px per mm.
  const Material& board = scene.materials[scene.bodies[0].material];
  ASSERT_TRUE(board.texture.has_value());
  EXPECT_EQ(board.texture->width(), 1000);
  // The debris rests on the floor within the arm's 532 mm reach and at least 0.8 m from
  // every sensor (the Xtion's minimum range).
  for (const Cuboid& block : scene.debris) {
    const Eigen::Vector3d p = block.X_WO.translation();
    EXPECT_LT(std::hypot(p.x(), p.y()), 0.532) << block.name;
    EXPECT_GT(p.z(), 0.0) << block.name;
    EXPECT_LT(p.z(), 0.25) << block.name;
    for (CameraRole role : kCameraRoles) {
      EXPECT_GT((p - scene.rig.camera(role).p_WCo()).norm(), 0.8) << block.name;
    }
  }
}

TEST(SceneTest, ACopiedShippedSceneFindsTheShippedDataByName) {
  // scenes/paper_debris.yaml names its rig, robot, orbit and texture halfdr://...: copied
  // elsewhere, it loads the same.
  const ScratchDir dir;
  std::ifstream shipped(SourcePath("scenes/paper_debris.yaml"));
  const std::string text((std::istreambuf_iterator<char>(shipped)), std::istreambuf_iterator<char>());
  ASSERT_NE(text.find("urdf: halfdr://robots/hp3j/hp3j.urdf"), std::string::npos);
  const Scene copied = Scene::Load(dir.Write("copied.yaml", text));
  const Scene original = Scene::Load(SourcePath("scenes/paper_debris.yaml"));
  EXPECT_EQ(copied.rig_file, original.rig_file);
  EXPECT_EQ(copied.robot.urdf_path(), original.robot.urdf_path());
  EXPECT_EQ(copied.robot.num_positions(), 6);
  // A name that leaves the shipped data, and one that names nothing.
  EXPECT_INPUT_ERROR(Scene::Load(dir.Write("out.yaml", Replace(text, "halfdr://robots/hp3j/hp3j.urdf", "halfdr://../etc/x.urdf"))),
                     "expected halfdr:// followed by a path inside the shipped data");
  EXPECT_INPUT_ERROR(Scene::Load(dir.Write("none.yaml", Replace(text, "halfdr://robots/hp3j/hp3j.urdf", "halfdr://robots/none.urdf"))),
                     "robots/none.urdf");
}

TEST(SceneTest, InlineParts) {
  const ScratchDir dir;
  const Scene scene = Scene::Load(dir.Write("scene.yaml", SceneText()));
  EXPECT_EQ(scene.debris.size(), 1u);
  EXPECT_TRUE(scene.floor_material.has_value());
  EXPECT_EQ(scene.materials[scene.arm_material].name, "blue");
  EXPECT_EQ(scene.lights.size(), 1u);
  EXPECT_EQ(scene.arm_physics, ArmPhysics::kReport);
}

TEST(SceneTest, MeshBodiesAreLoadedScaledAndPosed) {
  const ScratchDir dir;
  const std::string mesh = SourcePath("robots/hp3j/meshes/link_t.stl").string();
  const Scene scene = Scene::Load(dir.Write("mesh.yaml", Replace(SceneText(), "box_m: [0.02, 1.0, 0.8]",
                                                                  "mesh: " + mesh + ", scale: [2, 2, 2]")));
  ASSERT_EQ(scene.bodies.size(), 1u);
  const TriangleMesh reference = LoadMesh(mesh);
  EXPECT_EQ(scene.bodies[0].mesh.num_triangles(), reference.num_triangles());
  EXPECT_TRUE(scene.bodies[0].mesh.Bounds().sizes().isApprox(2 * reference.Bounds().sizes(), 1e-6));
  EXPECT_TRUE(scene.bodies[0].X_WO.translation().isApprox(Eigen::Vector3d(0.71, 0, 0.4)));
}

TEST(SceneTest, TheXtionPresetAndItsParts) {
  const testing::ScratchDir dir;
  const Scene xtion = Scene::Load(dir.Write("xtion.yaml", SceneText() + "  sensor: {model: xtion}\n"));
  EXPECT_EQ(xtion.sensor.min_depth_m, 0.8);
  EXPECT_EQ(xtion.sensor.max_depth_m, 3.5);
  EXPECT_EQ(xtion.sensor.noise.axial, AxialNoise::kNguyen);
  EXPECT_EQ(xtion.sensor.noise.disparity_step_px, 0.125);
  EXPECT_TRUE(xtion.sensor.noise.projector_shadows);
  EXPECT_TRUE(xtion.sensor.unsynchronized);
  const Scene quiet = Scene::Load(dir.Write(
      "quiet.yaml", SceneText() + "  sensor: {model: xtion, axial_noise: khoshelham, color_noise_sigma: 0, "
                                  "projector_shadows: false, unsynchronized: false, noise_level: 2}\n"));
  EXPECT_EQ(quiet.sensor.noise.axial, AxialNoise::kKhoshelham);
  EXPECT_EQ(quiet.sensor.noise.color_noise_sigma, 0);
  EXPECT_EQ(quiet.sensor.noise.color_gain_sigma, 0.06);  // twice the preset's
  EXPECT_EQ(quiet.sensor.noise.sigma_scale, 2);
  EXPECT_EQ(quiet.sensor.noise.disparity_step_px, 0.125);
  EXPECT_FALSE(quiet.sensor.noise.projector_shadows);
  EXPECT_FALSE(quiet.sensor.unsynchronized);
  const Scene timed = Scene::Load(dir.Write("timed.yaml", SceneText() + "  sensor: {frame_offsets_ms: [-10, 0, 12]}\n"));
  EXPECT_EQ(FrameOffsets(timed.sensor, 1, 30).right(), 0.012);
  const auto drawn = FrameOffsets(xtion.sensor, 5, 30);
  EXPECT_EQ(drawn.center(), 0);
  for (double offset : {drawn.left(), drawn.right()}) EXPECT_LE(std::abs(offset), 0.5 / 30);
  EXPECT_NE(drawn.left(), drawn.right());
  EXPECT_EQ(drawn, FrameOffsets(xtion.sensor, 5, 30));
  EXPECT_NE(drawn, FrameOffsets(xtion.sensor, 6, 30));
  const Scene perfect = Scene::Load(dir.Write("perfect.yaml", SceneText()));
  EXPECT_FALSE(perfect.sensor.noise.any());
}

TEST(SceneTest, ErrorsNameFileLineAndValue) {
  const ScratchDir dir;
  EXPECT_INPUT_ERROR(Scene::Load(dir.path() / "none.yaml"), "none.yaml: cannot open the file");
  EXPECT_INPUT_ERROR(Scene::Load(dir.Write("typo.yaml", Replace(SceneText(), "  lights:", "  light:"))),
                     "typo.yaml:18: scene: unknown key \"light\"");
  EXPECT_INPUT_ERROR(Scene::Load(dir.Write("material.yaml", Replace(SceneText(), "material: grey}\n  bodies", "material: gray}\n  bodies"))),
                     "material.yaml:11: floor: material \"gray\" is not defined under materials; defined: blue, grey");
  EXPECT_INPUT_ERROR(Scene::Load(dir.Write("rgb.yaml", Replace(SceneText(), "[0.1, 0.2, 0.6]", "[0.1, 2, 0.6]"))),
                     "rgb.yaml:9: material \"blue\": rgb[1] (2) should be in [0, 1]");
  EXPECT_INPUT_ERROR(Scene::Load(dir.Write("shape.yaml", Replace(SceneText(), "box_m: [0.02, 1.0, 0.8], ", ""))),
                     "shape.yaml:13: body 0: a body needs exactly one shape");
  EXPECT_INPUT_ERROR(Scene::Load(dir.Write("rig.yaml", Replace(SceneText(), "paper_rig.yaml", "absent_rig.yaml"))),
                     "absent_rig.yaml: cannot open the file");
  EXPECT_INPUT_ERROR(Scene::Load(dir.Write("urdf.yaml", Replace(SceneText(), "hp3j.urdf", "absent.urdf"))),
                     "absent.urdf: cannot open the URDF");
  EXPECT_INPUT_ERROR(Scene::Load(dir.Write("mesh.yaml", Replace(SceneText(), "box_m: [0.02, 1.0, 0.8]", "mesh: absent.stl"))),
                     "absent.stl: mesh file not found");
  EXPECT_INPUT_ERROR(Scene::Load(dir.Write("physics.yaml", SceneText() + "  physics: {arm: shove}\n")),
                     "physics: arm (\"shove\") should be report or push");
  EXPECT_INPUT_ERROR(Scene::Load(dir.Write("debris.yaml", Replace(SceneText(), "    poses:\n      - {xyz_m: [0.4, 0, 0.05]}\n", ""))),
                     "debris: debris needs exactly one of poses: [...] or scatter: {...}");
  EXPECT_INPUT_ERROR(Scene::Load(dir.Write("sensor.yaml", SceneText() + "  sensor: {model: kinect}\n")),
                     "sensor: sensor model \"kinect\": expected perfect, xtion or xtion_stacked");
  EXPECT_INPUT_ERROR(Scene::Load(dir.Write("light.yaml", SceneText() + "  lighting_change: {at_s: 0, scale: 0.5}\n")),
                     "at_s (0) should be > 0: the past image is taken at the start");
  EXPECT_INPUT_ERROR(Scene::Load(dir.Write("axial.yaml", SceneText() + "  sensor: {axial_noise: gauss}\n")),
                     "axial_noise (\"gauss\") should be none, khoshelham or nguyen");
  EXPECT_INPUT_ERROR(Scene::Load(dir.Write("drop.yaml", SceneText() + "  sensor: {edge_dropout: 1.5}\n")),
                     "edge_dropout (1.5) should be a probability in [0, 1]");
  EXPECT_INPUT_ERROR(Scene::Load(dir.Write("both.yaml", SceneText() + "  sensor: {model: xtion, frame_offsets_ms: [1, 0, 2]}\n")),
                     "give frame_offsets_ms or unsynchronized: true, not both");
  std::string nine;
  for (int i = 0; i < 9; ++i) nine += "    - {direction: [0, 0, -1], intensity: 0.1}\n";
  EXPECT_INPUT_ERROR(Scene::Load(dir.Write("nine.yaml", Replace(SceneText(), "    - {direction: [0, 0, -1], intensity: 0.8}\n", nine))),
                     "9 lights; at most 8 are rendered");
  EXPECT_INPUT_ERROR(Scene::Load(dir.Write("center.yaml", SceneText() + "  sensor: {frame_offsets_ms: [1, 5, 2]}\n")),
                     "the center's offset (5 ms) must be 0");
  EXPECT_INPUT_ERROR(Scene::Load(dir.Write("step.yaml", SceneText() + "  sensor: {model: xtion, disparity_step_px: 2}\n")),
                     "disparity_step_px (2) should be in [0, 1]");
}

}  // namespace
}  // namespace halfdr::sim
