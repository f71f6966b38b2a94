#include "halfdr/sim/scene/scene.h"

#include <map>

#include "halfdr/common/error.h"
#include "halfdr/geometry/pose.h"
#include "halfdr/common/yaml_fields.h"

namespace halfdr::sim {

namespace fs = std::filesystem;

namespace {

// Reads `key` as a path relative to the scene file; empty when absent and optional.
fs::path RelativePath(yaml::MapReader& map, const std::string& key, const fs::path& base,
                      bool required) {
  const std::string text = required ? map.String(key) : map.String(key, "");
  if (text.empty()) return {};
  const fs::path path(text);
  return path.is_absolute() ? path : base / path;
}

Eigen::Vector3d Vector3(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

// Materials are named in a map; bodies refer to them by name.
class MaterialTable {
 public:
  void Read(yaml::MapReader& scene, const fs::path& base, std::vector<Material>* materials) {
    materials_ = materials;
    const YAML::Node node = scene.Child("materials");
    if (!node.IsDefined()) return;
    yaml::MapReader table(node, scene.file(), "materials", scene.problems());
    if (!table.valid()) return;
    for (const auto& entry : node) {
      const std::string name = entry.first.Scalar();
      yaml::MapReader m = table.Map(name, "material \"" + name + "\"");
      Material material;
      material.name = name;
      const std::optional<std::vector<double>> rgb = m.OptionalNumbers("rgb", 3);
      material.texture_path = RelativePath(m, "texture", base, false);
      if (rgb) {
        for (int k = 0; k < 3; ++k) {
          if (!((*rgb)[k] >= 0.0 && (*rgb)[k] <= 1.0)) {
            m.Problem("rgb", "rgb[" + std::to_string(k) + "] (" + FormatNumber((*rgb)[k]) +
                                 ") should be in [0, 1] (linear reflectance)");
          }
        }
        material.albedo_rgb = Vector3(*rgb).cast<float>();
      }
      if (!rgb && material.texture_path.empty()) m.Problem("a material needs rgb: [r, g, b] or texture: FILE");
      if (!material.texture_path.empty()) {
        try {
          material.texture = Texture::Load(material.texture_path);
        } catch (const InputError& e) {
          m.Problem("texture", e.what());
        }
      }
      m.RejectUnknownKeys();
      index_[name] = static_cast<int>(materials->size());
      materials->push_back(std::move(material));
    }
  }

  // The index of the material named by `key`; a default grey when the key is absent.
  int Find(yaml::MapReader& map, const std::string& key = "material") {
    if (!map.Has(key)) {
      map.Child(key);
      return DefaultMaterial();
    }
    const std::string name = map.String(key);
    const auto found = index_.find(name);
    if (found != index_.end()) return found->second;
    std::string known;
    for (const auto& [n, i] : index_) known += (known.empty() ? "" : ", ") + n;
    map.Problem(key, "material \"" + name + "\" is not defined under materials" +
                         (known.empty() ? std::string(" (none are)") : "; defined: " + known));
    return DefaultMaterial();
  }

 private:
  int DefaultMaterial() {
    const auto found = index_.find("");
    if (found != index_.end()) return found->second;
    index_[""] = static_cast<int>(materials_->size());
    materials_->push_back(Material{});
    return index_[""];
  }

  std::vector<Material>* materials_ = nullptr;
  std::map<std::string, int> index_;
};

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
  scene.seed = static_cast<std::uint64_t>(s.Integer("seed", 1));

  // The rig: a file name or an inline mapping.
  const YAML::Node rig_node = s.Child("rig");
  if (!rig_node.IsDefined()) {
    s.Problem("missing \"rig\" (a rig file name or an inline rig mapping)");
  } else if (rig_node.IsScalar()) {
    scene.rig_file = RelativePath(s, "rig", base, true);
    try {
      scene.rig = Rig::Load(scene.rig_file);
    } catch (const InputError& e) {
      s.Problem("rig", e.what());
    }
  } else {
    yaml::MapReader rig(rig_node, s.file(), "rig", &problems);
    scene.rig = Rig::Read(rig);
  }

  MaterialTable materials;
  materials.Read(s, base, &scene.materials);

  // The robot.
  yaml::MapReader robot = s.Map("robot", "robot");
  const fs::path urdf = RelativePath(robot, "urdf", base, true);
  if (robot.Has("base")) {
    yaml::MapReader pose = robot.Map("base", "robot base");
    scene.X_WBase = yaml::ReadPose(pose);
  }
  scene.arm_material = materials.Find(robot);
  bool have_robot = false;
  if (!urdf.empty()) {
    try {
      scene.robot = RobotModel::Load(urdf);
      have_robot = true;
    } catch (const InputError& e) {
      robot.Problem("urdf", e.what());
    }
  }
  const YAML::Node orbit_node = robot.Child("orbit");
  bool have_orbit = false;
  std::string orbit_source = path.string();
  if (!orbit_node.IsDefined()) {
    robot.Problem("missing \"orbit\" (an orbit file name or an inline orbit mapping)");
  } else if (orbit_node.IsScalar()) {
    const fs::path orbit_file = RelativePath(robot, "orbit", base, true);
    orbit_source = orbit_file.string();
    try {
      scene.orbit = JointTrajectory::Load(orbit_file);
      have_orbit = true;
    } catch (const InputError& e) {
      robot.Problem("orbit", e.what());
    }
  } else {
    const std::size_t before = problems.problems().size();
    yaml::MapReader orbit(orbit_node, s.file(), "robot orbit", &problems);
    scene.orbit = JointTrajectory::Read(orbit);
    have_orbit = problems.problems().size() == before;
  }
  if (have_robot && have_orbit) {
    try {
      scene.orbit.CheckAgainst(scene.robot, orbit_source);
    } catch (const InputError& e) {
      robot.Problem("orbit", e.what());
    }
  }
  robot.RejectUnknownKeys();

  // The floor: the plane z = 0.
  if (s.Has("floor")) {
    yaml::MapReader floor = s.Map("floor", "floor");
    scene.floor_material = materials.Find(floor);
    scene.floor_half_size_m = floor.Number("half_size_m", 3.0);
    if (!(scene.floor_half_size_m > 0)) {
      floor.Problem("half_size_m", "half_size_m (" + FormatNumber(scene.floor_half_size_m) + ") should be positive");
    }
    floor.RejectUnknownKeys();
  }

  // Static bodies.
  const YAML::Node bodies = s.Child("bodies");
  if (bodies.IsDefined() && !bodies.IsSequence()) {
    s.Problem("bodies", "bodies (" + yaml::Describe(bodies) + ") should be a sequence of bodies");
  } else if (bodies.IsDefined()) {
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      yaml::MapReader b(bodies[i], s.file(), "body " + std::to_string(i), &problems);
      StaticBody body;
      body.name = b.String("name");
      const std::optional<std::vector<double>> box = b.OptionalNumbers("box_m", 3);
      body.mesh_path = RelativePath(b, "mesh", base, false);
      if (box.has_value() == !body.mesh_path.empty()) {
        b.Problem("a body needs exactly one shape: box_m: [x, y, z] or mesh: FILE");
      }
      if (box) {
        body.box_size_m = Vector3(*box);
        if (!(body.box_size_m->minCoeff() > 0)) b.Problem("box_m", "box_m sizes should be positive");
      }
      if (const auto scale = b.OptionalNumbers("scale", 3)) body.mesh_scale = Vector3(*scale);
      if (!body.mesh_path.empty()) {
        try {
          body.mesh = LoadMesh(body.mesh_path, body.mesh_scale);
        } catch (const InputError& e) {
          b.Problem("mesh", e.what());
        }
      }
      if (b.Has("pose")) {
        yaml::MapReader pose = b.Map("pose", "body \"" + body.name + "\" pose");
        body.X_WO = yaml::ReadPose(pose);
      }
      body.material = materials.Find(b);
      b.RejectUnknownKeys();
      scene.bodies.push_back(std::move(body));
    }
  }

  // Debris: explicit poses or a seeded scatter.
  if (s.Has("debris")) {
    yaml::MapReader d = s.Map("debris", "debris");
    const std::vector<double> size = d.OptionalNumbers("size_m", 3).value_or(std::vector<double>{0.2, 0.2, 0.1});
    const double mass = d.Number("mass_kg", 2.0);
    scene.debris_material = materials.Find(d);
    const YAML::Node poses = d.Child("poses");
    const bool scattered = d.Has("scatter");
    if (poses.IsDefined() == scattered) {
      d.Problem("debris needs exactly one of poses: [...] or scatter: {...}");
    }
    if (poses.IsDefined()) {
      if (!poses.IsSequence()) {
        d.Problem("poses", "poses (" + yaml::Describe(poses) + ") should be a sequence of poses");
      } else {
        for (std::size_t i = 0; i < poses.size(); ++i) {
          yaml::MapReader pose(poses[i], s.file(), "debris pose " + std::to_string(i), &problems);
          Cuboid block;
          block.name = "debris_" + std::to_string(i);
          block.size_m = Vector3(size);
          block.mass_kg = mass;
          block.X_WO = yaml::ReadPose(pose);
          scene.debris.push_back(block);
        }
      }
    }
    if (scattered) {
      yaml::MapReader sc = d.Map("scatter", "debris scatter");
      ScatterSpec spec;
      spec.count = sc.Integer("count");
      spec.size_m = Vector3(size);
      spec.mass_kg = mass;
      const std::vector<double> lo = sc.Numbers("region_min_m", 2);
      const std::vector<double> hi = sc.Numbers("region_max_m", 2);
      spec.region_min_m = {lo[0], lo[1]};
      spec.region_max_m = {hi[0], hi[1]};
      spec.drop_height_m = sc.Number("drop_height_m", spec.drop_height_m);
      spec.seed = static_cast<std::uint64_t>(sc.Integer("seed", static_cast<int>(scene.seed)));
      sc.RejectUnknownKeys();
      scene.scatter = spec;
    }
    d.RejectUnknownKeys();
  }

  // Physics of the arm along the orbit.
  if (s.Has("physics")) {
    yaml::MapReader physics = s.Map("physics", "physics");
    const std::string arm = physics.String("arm", "report");
    if (arm == "report") {
      scene.arm_physics = ArmPhysics::kReport;
    } else if (arm == "push") {
      scene.arm_physics = ArmPhysics::kPush;
    } else {
      physics.Problem("arm", "arm (\"" + arm + "\") should be report or push");
    }
    physics.RejectUnknownKeys();
  }

  // Lights.
  scene.ambient = static_cast<float>(s.Number("ambient", 0.3));
  scene.shadows = s.Boolean("shadows", false);
  if (s.Has("lighting_change")) {
    yaml::MapReader change = s.Map("lighting_change", "lighting_change");
    LightingChange c;
    c.at_s = change.Number("at_s", 0.0);
    c.scale = static_cast<float>(change.Number("scale", 1.0));
    if (!(c.at_s > 0)) change.Problem("at_s", "at_s (" + FormatNumber(c.at_s) + ") should be > 0: the past image is taken at the start");
    if (!(c.scale >= 0 && c.scale <= 10)) change.Problem("scale", "scale (" + FormatNumber(c.scale) + ") should be in [0, 10]");
    change.RejectUnknownKeys();
    scene.lighting_change = c;
  }
  const YAML::Node lights = s.Child("lights");
  if (lights.IsDefined() && !lights.IsSequence()) {
    s.Problem("lights", "lights (" + yaml::Describe(lights) + ") should be a sequence of lights");
  } else if (lights.IsDefined()) {
    for (std::size_t i = 0; i < lights.size(); ++i) {
      yaml::MapReader l(lights[i], s.file(), "light " + std::to_string(i), &problems);
      Light light;
      const auto direction = l.OptionalNumbers("direction", 3);
      const auto position = l.OptionalNumbers("position_m", 3);
      if (direction.has_value() == position.has_value()) {
        l.Problem("a light needs exactly one of direction: [x, y, z] or position_m: [x, y, z]");
      }
      if (direction) {
        light.direction = Vector3(*direction);
        if (!(light.direction.norm() > 0)) {
          l.Problem("direction", "direction should not be zero");
        } else {
          light.direction.normalize();
        }
      }
      if (position) light.position_m = Vector3(*position);
      light.intensity = static_cast<float>(l.Number("intensity", 1.0));
      l.RejectUnknownKeys();
      scene.lights.push_back(light);
    }
  }
  if (scene.lights.empty()) scene.lights.push_back(Light{std::nullopt, Eigen::Vector3d(0.3, -0.2, -1).normalized(), 0.7f});

  // The sensor model: a preset, and each of its parts on or off, or set.
  if (s.Has("sensor")) {
    yaml::MapReader sensor = s.Map("sensor", "sensor");
    scene.sensor = SensorModel::Read(sensor);
  }
  s.RejectUnknownKeys();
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
