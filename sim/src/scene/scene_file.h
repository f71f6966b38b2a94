#pragma once

// The readers of a scene file's sections (docs/formats.md, "Scene file"), each beside the type it
// builds: materials.cpp, bodies.cpp (static bodies and debris), lights.cpp, scene.cpp (the
// rig, the robot and its orbit, the floor, the arm's physics) and, outside this folder,
// SensorModel::Read (sensor_model.h). Scene::Load calls them in the file's order; each
// adds its problems to the reader's ProblemList and goes on, so that one load reports
// every problem. Private to sim/.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "halfdr/common/yaml_fields.h"
#include "halfdr/sim/scene/scene.h"

namespace halfdr::sim {

// Reads `key` as a path relative to the scene file's directory `base`, or in the shipped
// data when it begins halfdr:// (halfdr/common/data_path.h); empty when absent and optional.
std::filesystem::path RelativePath(yaml::MapReader& map, const std::string& key, const std::filesystem::path& base,
                                   bool required);

inline Eigen::Vector3d Vector3(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

// Calls read_entry(entry, i) for each mapping of the sequence under `key` (nothing when the
// key is absent), its messages prefixed `<entry_context> <i>`; a problem when the key holds
// something other than a sequence.
template <typename ReadEntry>
void ReadSequence(yaml::MapReader& map, const std::string& key, const std::string& entry_context,
                  ReadEntry read_entry) {
  const YAML::Node sequence = map.Child(key);
  if (!sequence.IsDefined()) return;
  if (!sequence.IsSequence()) {
    map.Problem(key, key + " (" + yaml::Describe(sequence) + ") should be a sequence of " + key);
    return;
  }
  for (std::size_t i = 0; i < sequence.size(); ++i) {
    yaml::MapReader entry(sequence[i], map.file(), entry_context + " " + std::to_string(i), map.problems());
    read_entry(entry, i);
  }
}

// Materials are named in a map; bodies refer to them by name.
class MaterialTable {
 public:
  // Reads the scene's "materials:" into *materials, remembering each one's index.
  void Read(yaml::MapReader& scene, const std::filesystem::path& base, std::vector<Material>* materials);

  // The index of the material named by `key`; a default grey when the key is absent.
  int Find(yaml::MapReader& map, const std::string& key = "material");

  // Adds a material no entry of "materials:" names (a body's own); returns its index.
  int Add(Material material);

 private:
  int DefaultMaterial();

  std::vector<Material>* materials_ = nullptr;
  std::map<std::string, int> index_;
};

// One entry of "materials:", named `name`, its texture loaded.
Material ReadMaterial(yaml::MapReader& material, const std::string& name, const std::filesystem::path& base);

// One entry of "bodies:", its mesh loaded.
StaticBody ReadStaticBody(yaml::MapReader& body, const std::filesystem::path& base, MaterialTable& materials);

// The scene's "debris:": explicit poses into scene->debris or a seeded scatter into
// scene->scatter (settled by Scene::Load once the whole file is read), and its material.
void ReadDebris(yaml::MapReader& debris, MaterialTable& materials, Scene* scene);

// The scene's "ambient:", "shadows:", "lighting_change:" and "lights:" (a default light
// when there are none).
void ReadLighting(yaml::MapReader& scene_map, Scene* scene);

}  // namespace halfdr::sim
