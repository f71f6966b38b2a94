#include "scene_file.h"

#include <optional>
#include <utility>

#include "halfdr/common/error.h"

namespace halfdr::sim {

Material ReadMaterial(yaml::MapReader& m, const std::string& name, const std::filesystem::path& base) {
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
  return material;
}

void MaterialTable::Read(yaml::MapReader& scene, const std::filesystem::path& base, std::vector<Material>* materials) {
  materials_ = materials;
  const YAML::Node node = scene.Child("materials");
  if (!node.IsDefined()) return;
  yaml::MapReader table(node, scene.file(), "materials", scene.problems());
  if (!table.valid()) return;
  for (const auto& entry : node) {
    const std::string name = entry.first.Scalar();
    yaml::MapReader m = table.Map(name, "material \"" + name + "\"");
    Material material = ReadMaterial(m, name, base);
    index_[name] = static_cast<int>(materials->size());
    materials->push_back(std::move(material));
  }
}

int MaterialTable::Find(yaml::MapReader& map, const std::string& key) {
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

int MaterialTable::Add(Material material) {
  materials_->push_back(std::move(material));
  return static_cast<int>(materials_->size()) - 1;
}

int MaterialTable::DefaultMaterial() {
  const auto found = index_.find("");
  if (found != index_.end()) return found->second;
  index_[""] = static_cast<int>(materials_->size());
  materials_->push_back(Material{});
  return index_[""];
}

}  // namespace halfdr::sim
