#include "halfdr/sim/scene/scene.h"

#include "halfdr/common/data_path.h"
#include "halfdr/common/error.h"
#include "halfdr/common/limits.h"
#include "halfdr/common/yaml_fields.h"
#include "halfdr/geometry/pose_yaml.h"
#include "scene_file.h"

namespace halfdr::sim {

namespace fs = std::filesystem;

fs::path RelativePath(yaml::MapReader& map, const std::string& key, const fs::path& base, bool required) {
  const std::string text = required ? map.String(key) : map.String(key, "");
  if (text.empty()) return {};
  try {
    return ResolvePath(text, base);
  } catch (const InputError& e) {
    map.Problem(key, e.what());
    return {};
  }
}

namespace {

// "rig:": a file name or an inline mapping.
void ReadRig(yaml::MapReader& s, const fs::path& base, Scene* scene) {
  const YAML::Node rig_node = s.Child("rig");
  if (!rig_node.IsDefined()) {
    s.Problem("missing \"rig\" (a rig file name or an inline rig mapping)");
  } else if (rig_node.IsScalar()) {
    scene->rig_file = RelativePath(s, "rig", base, true);
    try {
      scene->rig = Rig::Load(scene->rig_file);
    } catch (const InputError& e) {
      s.Problem("rig", e.what());
    }
  } else {
    yaml::MapReader rig(rig_node, s.file(), "rig", s.problems());
    scene->rig = Rig::Read(rig);
  }
  for (CameraRole side : kSideRoles) {
    if (!scene->rig.has(side)) {
      s.Problem("rig", std::string("the simulator renders three cameras; the rig has no ") + ToString(side) + " camera");
    }
  }
}

// The robot's "orbit:": a file name or an inline mapping. Whether it was read without
// problems; *source is where it came from, for messages.
bool ReadOrbit(yaml::MapReader& robot, const fs::path& base, JointTrajectory* orbit, std::string* source) {
  const YAML::Node orbit_node = robot.Child("orbit");
  if (!orbit_node.IsDefined()) {
    robot.Problem("missing \"orbit\" (an orbit file name or an inline orbit mapping)");
    return false;
  }
  if (orbit_node.IsScalar()) {
    const fs::path orbit_file = RelativePath(robot, "orbit", base, true);
    *source = orbit_file.string();
    try {
      *orbit = JointTrajectory::Load(orbit_file);
      return true;
    } catch (const InputError& e) {
      robot.Problem("orbit", e.what());
      return false;
    }
  }
  const std::size_t before = robot.problems()->problems().size();
  yaml::MapReader inline_orbit(orbit_node, robot.file(), "robot orbit", robot.problems());
  *orbit = JointTrajectory::Read(inline_orbit);
  return robot.problems()->problems().size() == before;
}

// "robot:": the URDF, its base pose and material, and the orbit checked against it.
void ReadRobot(yaml::MapReader& robot, const fs::path& base, MaterialTable& materials, Scene* scene) {
  const fs::path urdf = RelativePath(robot, "urdf", base, true);
  if (robot.Has("base")) {
    yaml::MapReader pose = robot.Map("base", "robot base");
    scene->X_WBase = yaml::ReadPose(pose);
  }
  scene->arm_material = materials.Find(robot);
  bool have_robot = false;
  if (!urdf.empty()) {
    try {
      scene->robot = RobotModel::Load(urdf);
      have_robot = true;
    } catch (const InputError& e) {
      robot.Problem("urdf", e.what());
    }
  }
  std::string orbit_source = scene->file.string();
  const bool have_orbit = ReadOrbit(robot, base, &scene->orbit, &orbit_source);
  if (have_robot && have_orbit) {
    try {
      scene->orbit.CheckAgainst(scene->robot, orbit_source);
    } catch (const InputError& e) {
      robot.Problem("orbit", e.what());
    }
  }
  robot.RejectUnknownKeys();
}

// "floor:", the plane z = 0.
void ReadFloor(yaml::MapReader& floor, MaterialTable& materials, Scene* scene) {
  scene->floor_material = materials.Find(floor);
  scene->floor_half_size_m = floor.Number("half_size_m", 3.0);
  if (!(scene->floor_half_size_m > 0 && scene->floor_half_size_m <= limits::kMaxExtentM)) {
    floor.Problem("half_size_m", "half_size_m (" + FormatNumber(scene->floor_half_size_m) + ") should be positive, at most " +
                                     FormatNumber(limits::kMaxExtentM) + " m (docs/formats.md, \"Limits\")");
  }
  floor.RejectUnknownKeys();
}

// "physics:", how the arm and the debris interact along the orbit.
ArmPhysics ReadArmPhysics(yaml::MapReader& physics) {
  ArmPhysics result = ArmPhysics::kReport;
  const std::string arm = physics.String("arm", "report");
  if (arm == "push") {
    result = ArmPhysics::kPush;
  } else if (arm != "report") {
    physics.Problem("arm", "arm (\"" + arm + "\") should be report or push");
  }
  physics.RejectUnknownKeys();
  return result;
}

}  // namespace

Scene Scene::Load(const fs::path& path) {
  const YAML::Node root = yaml::LoadFile(path);
  const fs::path base = path.parent_path();
  ProblemList problems;
  yaml::MapReader top(root, path.string(), "", &problems);
  yaml::MapReader s = top.Map("scene", "scene");
  top.RejectUnknownKeys();

  Scene scene;
  scene.file = path;
  scene.name = s.String("name", path.stem().string());
  scene.seed = s.Seed("seed", 1);
  ReadRig(s, base, &scene);
  MaterialTable materials;
  materials.Read(s, base, &scene.materials);
  yaml::MapReader robot = s.Map("robot", "robot");
  ReadRobot(robot, base, materials, &scene);
  if (s.Has("floor")) {
    yaml::MapReader floor = s.Map("floor", "floor");
    ReadFloor(floor, materials, &scene);
  }
  if (const YAML::Node bodies = s.Child("bodies"); bodies.IsDefined() && bodies.IsSequence() && bodies.size() > limits::kMaxBodies) {
    s.Problem("bodies", std::to_string(bodies.size()) + " bodies; a scene holds at most " +
                            std::to_string(limits::kMaxBodies) + " (docs/formats.md, \"Limits\")");
    problems.ThrowIfAny();
  }
  ReadSequence(s, "bodies", "body", [&](yaml::MapReader& body, std::size_t) {
    scene.bodies.push_back(ReadStaticBody(body, base, materials));
  });
  if (s.Has("debris")) {
    yaml::MapReader debris = s.Map("debris", "debris");
    ReadDebris(debris, materials, &scene);
  }
  if (s.Has("physics")) {
    yaml::MapReader physics = s.Map("physics", "physics");
    scene.arm_physics = ReadArmPhysics(physics);
  }
  ReadLighting(s, &scene);
  if (s.Has("sensor")) {
    yaml::MapReader sensor = s.Map("sensor", "sensor");
    scene.sensor = SensorModel::Read(sensor);
  }
  s.RejectUnknownKeys();
  std::int64_t triangles = static_cast<std::int64_t>(scene.robot.num_triangles());
  for (const StaticBody& body : scene.bodies) triangles += static_cast<std::int64_t>(body.mesh.triangles.size());
  if (triangles > limits::kMaxTriangles) {
    s.Problem(std::to_string(triangles) + " triangles in the robot and the bodies' meshes; a scene holds at most " +
              std::to_string(limits::kMaxTriangles) + " (docs/formats.md, \"Limits\")");
  }
  problems.ThrowIfAny();

  if (scene.scatter) {
    try {
      scene.debris = ScatterDebris(*scene.scatter, scene.StaticBoxes());
    } catch (const InputError& e) {
      throw InputError(path.string() + ": " + e.what());
    }
  }
  return scene;
}

std::vector<StaticBox> Scene::StaticBoxes() const {
  std::vector<StaticBox> boxes;
  for (const StaticBody& body : bodies) {
    if (body.box_size_m) boxes.push_back(StaticBox{body.name, *body.box_size_m, body.X_WO});
  }
  return boxes;
}

}  // namespace halfdr::sim
