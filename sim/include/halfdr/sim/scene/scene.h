#pragma once

// A simulated scene: the rig, the robot on its orbit, static bodies, debris, materials,
// lights and the sensor model, read from a scene file (YAML; docs/formats.md, "Scene file").
// Frames follow halfdr/camera.h: the world W is REP-103 with the floor at z = 0.
//
// Paths in a scene file are relative to the file's directory. Problems throw InputError
// listing every one with file and line; unknown keys are errors.

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "halfdr/geometry/rig.h"
#include "halfdr/robot/robot_model.h"
#include "halfdr/sim/physics/physics.h"
#include "halfdr/sim/scene/texture.h"
#include "halfdr/sim/sensor/sensor_model.h"
#include "halfdr/robot/trajectory.h"

namespace halfdr::sim {

// Lambertian: albedo in linear RGB [0, 1] (scene files say `rgb`), or a texture.
struct Material {
  std::string name;
  Eigen::Vector3f albedo_rgb = Eigen::Vector3f(0.7f, 0.7f, 0.7f);
  std::optional<Texture> texture;
  std::filesystem::path texture_path;
};

// A body that does not move. Exactly one shape: a box (size_m) or a mesh file.
struct StaticBody {
  std::string name;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  std::optional<Eigen::Vector3d> box_size_m;
  std::filesystem::path mesh_path;
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();
  TriangleMesh mesh;  // mesh bodies: the file's triangles, scaled, in the body frame
  int material = 0;   // index into Scene::materials
};

// The most lights a scene may have.
inline constexpr std::size_t kMaxLights = 8;

struct Light {
  // Directional when position is absent: `direction` points from the light into the scene.
  std::optional<Eigen::Vector3d> position_m;
  Eigen::Vector3d direction = Eigen::Vector3d(0, 0, -1);
  float intensity = 1.0f;
};

// How the arm and the debris interact along the orbit.
enum class ArmPhysics {
  kReport,  // debris stays where it settled; contacts are reported as warnings
  kPush,    // the arm is a kinematic body that pushes debris, which then moves
};

// The light changes after the past image: from at_s on, every light and the ambient are
// scaled by `scale` (a lamp switched, a cloud, the sun coming round).
struct LightingChange {
  double at_s = 0;
  float scale = 1.0f;
};

struct Scene {
  std::string name;
  std::filesystem::path file;
  std::uint64_t seed = 1;
  Rig rig;
  std::filesystem::path rig_file;  // empty when inline
  RobotModel robot;
  Eigen::Isometry3d X_WBase = Eigen::Isometry3d::Identity();
  JointTrajectory orbit;
  std::vector<Material> materials;
  int arm_material = 0;
  std::optional<int> floor_material;  // the plane z = 0, when present
  double floor_half_size_m = 3.0;
  std::vector<StaticBody> bodies;
  std::vector<Cuboid> debris;  // settled poses when scattered
  int debris_material = 0;
  std::optional<ScatterSpec> scatter;
  ArmPhysics arm_physics = ArmPhysics::kReport;
  std::vector<Light> lights;
  float ambient = 0.3f;
  bool shadows = false;
  std::optional<LightingChange> lighting_change;
  // The scale of the lights at time t_s (1 before any change).
  float LightScale(double t_s) const {
    return lighting_change && t_s >= lighting_change->at_s ? lighting_change->scale : 1.0f;
  }
  SensorModel sensor;  // sensor_model.h
  // Whether the background may change after the past image: the arm pushes the debris, or
  // the light changes.
  bool MayChange() const { return arm_physics == ArmPhysics::kPush || lighting_change.has_value(); }

  // Reads a scene file, loads the rig, robot, orbit, textures and meshes it names, and
  // settles scattered debris.
  static Scene Load(const std::filesystem::path& path);

  // The static boxes the physics sees (boxes among the bodies; meshes are not simulated).
  std::vector<StaticBox> StaticBoxes() const;
};

}  // namespace halfdr::sim
