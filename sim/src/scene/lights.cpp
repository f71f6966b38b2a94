#include "scene_file.h"

#include "halfdr/common/error.h"

namespace halfdr::sim {

namespace {

// One entry of "lights:": directional or a point light.
Light ReadLight(yaml::MapReader& l) {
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
  return light;
}

// "lighting_change:", the light changing after the past image.
LightingChange ReadLightingChange(yaml::MapReader& change) {
  LightingChange c;
  c.at_s = change.Number("at_s", 0.0);
  c.scale = static_cast<float>(change.Number("scale", 1.0));
  if (!(c.at_s > 0)) change.Problem("at_s", "at_s (" + FormatNumber(c.at_s) + ") should be > 0: the past image is taken at the start");
  if (!(c.scale >= 0 && c.scale <= 10)) change.Problem("scale", "scale (" + FormatNumber(c.scale) + ") should be in [0, 10]");
  change.RejectUnknownKeys();
  return c;
}

}  // namespace

void ReadLighting(yaml::MapReader& s, Scene* scene) {
  scene->ambient = static_cast<float>(s.Number("ambient", 0.3));
  scene->shadows = s.Boolean("shadows", false);
  if (s.Has("lighting_change")) {
    yaml::MapReader change = s.Map("lighting_change", "lighting_change");
    scene->lighting_change = ReadLightingChange(change);
  }
  ReadSequence(s, "lights", "light",
               [&](yaml::MapReader& light, std::size_t) { scene->lights.push_back(ReadLight(light)); });
  // The renderer tests shadows for up to 8 lights per hit (sim/src/render/shading.h).
  if (scene->lights.size() > kMaxLights) {
    s.Problem("lights", "lights: " + std::to_string(scene->lights.size()) + " lights; at most " +
                            std::to_string(kMaxLights) + " are rendered");
  }
  if (scene->lights.empty()) scene->lights.push_back(Light{std::nullopt, Eigen::Vector3d(0.3, -0.2, -1).normalized(), 0.7f});
}

}  // namespace halfdr::sim
