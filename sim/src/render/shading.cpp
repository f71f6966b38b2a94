#include "shading.h"

#include <algorithm>
#include <cmath>

namespace halfdr::sim {

namespace {

// Texture coordinates of a box face, the picture upright for a viewer facing the face:
// "up" is the body's z axis (its x axis on the top and bottom faces). n_O is the face's
// outward normal in the body frame.
Surface::UvMap BoxFaceUvMap(const Eigen::Vector3f& n_O, const Eigen::Vector3f& half, const Eigen::Isometry3f& X_OW,
                            int texture_width) {
  int axis = 0;
  if (std::abs(n_O.y()) > std::abs(n_O[axis])) axis = 1;
  if (std::abs(n_O.z()) > std::abs(n_O[axis])) axis = 2;
  Eigen::Vector3f n = Eigen::Vector3f::Zero();
  n[axis] = n_O[axis] >= 0 ? 1.0f : -1.0f;
  const Eigen::Vector3f up = axis == 2 ? Eigen::Vector3f::UnitX() : Eigen::Vector3f::UnitZ();
  const Eigen::Vector3f right = up.cross(n);
  const float width = 2 * std::abs(right.dot(half));
  const float height = 2 * std::abs(up.dot(half));
  // uv = (0.5 + right . p_O / width, 0.5 - up . p_O / height) with p_O = X_OW p_W.
  Surface::UvMap map;
  map.A.row(0) = right.transpose() * X_OW.linear() / width;
  map.A.row(1) = -up.transpose() * X_OW.linear() / height;
  map.b = Eigen::Vector2f(0.5f + right.dot(X_OW.translation()) / width, 0.5f - up.dot(X_OW.translation()) / height);
  map.texels_per_metre = static_cast<float>(texture_width) / width;
  return map;
}

// Shading is linear (materials and textures are linear reflectance); 8-bit images are sRGB,
// like a camera's (Shader::ToBgr8).
Eigen::Vector3f AlbedoBgr(const Material& m) { return {m.albedo_rgb.z(), m.albedo_rgb.y(), m.albedo_rgb.x()}; }

}  // namespace

Surface MakeSurface(SurfaceKind kind, std::uint16_t label, const Material& material) {
  Surface surface;
  surface.kind = kind;
  surface.label = label;
  surface.material = &material;
  return surface;
}

Shader::Shader(const Scene& scene) : scene_(scene) {
  for (int i = 0; i <= kSrgbSteps; ++i) {
    const double linear = static_cast<double>(i) / kSrgbSteps;
    const double encoded = linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
    srgb_[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(std::lround(encoded * 255.0));
    srgb32_[static_cast<std::size_t>(i)] = srgb_[static_cast<std::size_t>(i)];
  }
  flat_lighting_ = !scene.shadows;
  for (const Light& light : scene.lights) flat_lighting_ = flat_lighting_ && !light.position_m;
}

float Shader::DirectionalLight(const Eigen::Vector3f& n) const {
  float light = scene_.ambient;
  for (const Light& l : scene_.lights) light += l.intensity * std::max(0.0f, -n.dot(l.direction.cast<float>()));
  return light * light_scale_;
}

void Shader::ComputeTriangleTables(Surface* surface, const TriangleMesh& mesh_W) const {
  const std::size_t n = mesh_W.triangles.size();
  const Material& material = *surface->material;
  surface->normals.resize(n);
  if (material.texture) surface->uv.resize(n);
  if (flat_lighting_) {
    surface->light.resize(n);
    surface->color.resize(n);
  }
  const Eigen::Vector3f albedo = AlbedoBgr(material);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3i& t = mesh_W.triangles[i];
    const Eigen::Vector3f& a = mesh_W.vertices[t[0]];
    const Eigen::Vector3f normal = (mesh_W.vertices[t[1]] - a).cross(mesh_W.vertices[t[2]] - a).normalized();
    surface->normals[i] = normal;
    if (material.texture) {
      if (surface->kind == SurfaceKind::kBox) {
        surface->uv[i] = BoxFaceUvMap(surface->X_OW.linear() * normal, surface->half_size, surface->X_OW,
                                      material.texture->width());
      } else {
        // The floor and meshes without texture coordinates: the texture tiles every
        // metre of world x and y.
        Surface::UvMap& map = surface->uv[i];
        map.A << 1, 0, 0, 0, 1, 0;
        map.texels_per_metre = static_cast<float>(material.texture->width());
        map.wrap = true;
      }
    }
    if (flat_lighting_) {
      surface->light[i] = {DirectionalLight(normal), DirectionalLight(-normal)};
      surface->color[i] = {ToBgr8(albedo * surface->light[i][0]), ToBgr8(albedo * surface->light[i][1])};
    }
  }
}

cv::Vec3b Shader::ShadeComputed(const Surface& surface, unsigned prim, const Eigen::Vector3f& p_W,
                                const Eigen::Vector3f& dir, const Eigen::Vector3f& Ng, float depth_m, float fx,
                                const LitLights& lit) const {
  if (flat_lighting_) {
    const float facing = surface.normals[prim].dot(dir);
    const int side = facing < 0 ? 0 : 1;  // textured: Shade returns the untextured ones' table colors itself
    const float cos_incidence = std::abs(facing) / dir.norm();
    return ToBgr8(Albedo(surface, prim, p_W, depth_m, fx, cos_incidence) * surface.light[prim][side]);
  }
  Eigen::Vector3f n = Ng.normalized();
  const Eigen::Vector3f view = dir.normalized();
  if (n.dot(view) > 0) n = -n;
  float light = scene_.ambient;
  for (std::size_t i = 0; i < scene_.lights.size() && i < lit.size(); ++i) {
    if (!lit[i]) continue;
    const Light& l = scene_.lights[i];
    const Eigen::Vector3f to_light =
        l.position_m ? (l.position_m->cast<float>() - p_W).normalized() : Eigen::Vector3f(-l.direction.cast<float>());
    light += l.intensity * std::max(0.0f, n.dot(to_light));
  }
  return ToBgr8(Albedo(surface, prim, p_W, depth_m, fx, -n.dot(view)) * (light * light_scale_));
}

void Shader::ShadeTexturedHits(const std::vector<Surface>& surfaces, const Eigen::Vector3f& origin, float fx,
                               const LaneMask& valid, const RayHitPacket& hits, TexturedPacket* out) const {
  out->hits.count = 0;
  const Texture* texture = nullptr;
  for (int i = 0; i < kPacketSize; ++i) {
    if (!valid[i] || hits.hit.geomID[i] == kNoGeometry) continue;
    const Surface& surface = surfaces[hits.hit.geomID[i]];
    if (!surface.material->texture) continue;
    const Texture* mine = &*surface.material->texture;
    if (texture == nullptr) texture = mine;
    if (mine != texture) continue;  // another texture: shaded one at a time
    const int k = AppendTexturedHit(surface, hits.hit.primID[i], hits.ray.tfar[i],
                                    Eigen::Vector3f(hits.ray.dir_x[i], hits.ray.dir_y[i], hits.ray.dir_z[i]), &out->hits);
    out->slot[static_cast<std::size_t>(i)] = static_cast<std::int8_t>(k);
  }
  if (out->hits.count > 0) sim::ShadeTexturedHits(out->hits, LanesConstants(origin, fx, *texture), out->bgr.data());
}

void Shader::CastShadows(const RayScene& statics, const RayScene& arm, const LaneMask& valid,
                         const RayHitPacket& statics_hits, const RayHitPacket* arm_hits, PacketLights* lit_free,
                         PacketLights* lit_arm) const {
  for (auto& l : *lit_free) l.fill(true);
  for (auto& l : *lit_arm) l.fill(true);
  if (!scene_.shadows) return;
  const std::size_t num_lights = std::min(scene_.lights.size(), kMaxLights);
  alignas(64) RayPacket shadow{};
  for (std::size_t li = 0; li < num_lights; ++li) {
    const Light& light = scene_.lights[li];
    for (int pass = 0; pass < (arm_hits != nullptr ? 2 : 1); ++pass) {
      // Pass 0 shadows the static hits, pass 1 the arm's hits.
      const RayHitPacket& source = pass == 0 ? statics_hits : *arm_hits;
      LaneMask shadow_valid{};
      PrepareRays(&shadow);
      for (int i = 0; i < kPacketSize; ++i) {
        const bool hit = valid[i] && source.hit.geomID[i] != kNoGeometry;
        shadow_valid[i] = hit ? -1 : 0;
        if (!hit) continue;
        const float t = source.ray.tfar[i];
        const Eigen::Vector3f p(source.ray.org_x[i] + t * source.ray.dir_x[i], source.ray.org_y[i] + t * source.ray.dir_y[i],
                                source.ray.org_z[i] + t * source.ray.dir_z[i]);
        const Eigen::Vector3f to = light.position_m ? Eigen::Vector3f(light.position_m->cast<float>() - p)
                                                    : Eigen::Vector3f(-light.direction.cast<float>() * 100.0f);
        // Start a millimetre off the surface so that it does not shadow itself.
        SetRay(&shadow, i, p + to.normalized() * 1e-3f, to, 0.0f, 1.0f);
      }
      RayPacket arm_shadow = shadow;
      statics.Occluded(shadow_valid, &shadow);
      if (!arm.empty()) arm.Occluded(shadow_valid, &arm_shadow);
      for (int i = 0; i < kPacketSize; ++i) {
        if (!shadow_valid[i]) continue;
        const bool blocked_static = shadow.tfar[i] < 0;
        const bool blocked_arm = arm_shadow.tfar[i] < 0;
        if (pass == 0) (*lit_free)[i][li] = !blocked_static;
        (*lit_arm)[i][li] = !blocked_static && !blocked_arm;
      }
    }
  }
}

}  // namespace halfdr::sim
