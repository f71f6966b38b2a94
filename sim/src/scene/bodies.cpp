#include "scene_file.h"

#include <optional>

#include "halfdr/common/error.h"

namespace halfdr::sim {

StaticBody ReadStaticBody(yaml::MapReader& b, const std::filesystem::path& base, MaterialTable& materials) {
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
  return body;
}

namespace {

// "scatter:", its seed the scene's unless given.
ScatterSpec ReadScatter(yaml::MapReader& sc, const Eigen::Vector3d& size_m, double mass_kg, std::uint64_t scene_seed) {
  ScatterSpec spec;
  spec.count = sc.Integer("count");
  spec.size_m = size_m;
  spec.mass_kg = mass_kg;
  const std::vector<double> lo = sc.Numbers("region_min_m", 2);
  const std::vector<double> hi = sc.Numbers("region_max_m", 2);
  spec.region_min_m = {lo[0], lo[1]};
  spec.region_max_m = {hi[0], hi[1]};
  spec.drop_height_m = sc.Number("drop_height_m", spec.drop_height_m);
  spec.seed = static_cast<std::uint64_t>(sc.Integer("seed", static_cast<int>(scene_seed)));
  sc.RejectUnknownKeys();
  return spec;
}

}  // namespace

void ReadDebris(yaml::MapReader& d, MaterialTable& materials, Scene* scene) {
  const Eigen::Vector3d size_m = Vector3(d.OptionalNumbers("size_m", 3).value_or(std::vector<double>{0.2, 0.2, 0.1}));
  const double mass_kg = d.Number("mass_kg", 2.0);
  scene->debris_material = materials.Find(d);
  const bool posed = d.Has("poses");
  const bool scattered = d.Has("scatter");
  if (posed == scattered) {
    d.Problem("debris needs exactly one of poses: [...] or scatter: {...}");
  }
  ReadSequence(d, "poses", "debris pose", [&](yaml::MapReader& pose, std::size_t i) {
    Cuboid block;
    block.name = "debris_" + std::to_string(i);
    block.size_m = size_m;
    block.mass_kg = mass_kg;
    block.X_WO = yaml::ReadPose(pose);
    scene->debris.push_back(block);
  });
  if (scattered) {
    yaml::MapReader sc = d.Map("scatter", "debris scatter");
    scene->scatter = ReadScatter(sc, size_m, mass_kg, scene->seed);
  }
  d.RejectUnknownKeys();
}

}  // namespace halfdr::sim
