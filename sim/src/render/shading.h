#pragma once

// How the simulator colors a ray's hit (private to sim/src/render): what each geometry id
// stands for (Surface), Lambertian shading in linear light with directional and point
// lights and optional shadows, textures sampled with the pixel's footprint, and the sRGB
// encoding of the 8-bit images (docs/method.md#simulator).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "embree_scene.h"
#include "shade_lanes.h"
#include "halfdr/sim/scene/scene.h"

namespace halfdr::sim {

enum class SurfaceKind { kFloor, kBox, kMesh, kArm };

// What a geometry id stands for.
struct Surface {
  SurfaceKind kind = SurfaceKind::kMesh;
  std::uint16_t label = 0;
  const Material* material = nullptr;
  Eigen::Isometry3f X_OW = Eigen::Isometry3f::Identity();  // boxes: world to body
  Eigen::Vector3f half_size = Eigen::Vector3f::Ones();     // boxes
  // Per triangle, for scenes lit by directional lights without shadows, where a flat
  // triangle's light does not vary across it: the unit normal (v1 - v0) x (v2 - v0), the
  // light on its front [0] and back [1], and for untextured materials the final color.
  std::vector<Eigen::Vector3f> normals;
  std::vector<std::array<float, 2>> light;
  std::vector<std::array<cv::Vec3b, 2>> color;
  // Per triangle of a textured surface: texture coordinates as an affine map of the world
  // point, uv = A p_W + b (wrapped to [0, 1) when `wrap`), and the texture's density.
  struct UvMap {
    Eigen::Matrix<float, 2, 3> A = Eigen::Matrix<float, 2, 3>::Zero();
    Eigen::Vector2f b = Eigen::Vector2f::Zero();
    float texels_per_metre = 1.0f;
    bool wrap = false;
  };
  std::vector<UvMap> uv;
};

Surface MakeSurface(SurfaceKind kind, std::uint16_t label, const Material& material);

// Adds a hit of triangle `prim` of a textured surface at depth t along dir to a packet
// for ShadeTexturedHits (flat lighting: the surface's light tables are set); returns its
// index in the packet.
inline int AppendTexturedHit(const Surface& surface, unsigned prim, float t, const Eigen::Vector3f& dir,
                             TexturedHits* hits) {
  const int k = hits->count++;
  hits->t[k] = t;
  hits->dir_x[k] = dir.x();
  hits->dir_y[k] = dir.y();
  hits->dir_z[k] = dir.z();
  const Eigen::Vector3f& n = surface.normals[prim];
  hits->n_x[k] = n.x();
  hits->n_y[k] = n.y();
  hits->n_z[k] = n.z();
  const Surface::UvMap& map = surface.uv[prim];
  hits->a00[k] = map.A(0, 0);
  hits->a01[k] = map.A(0, 1);
  hits->a02[k] = map.A(0, 2);
  hits->a10[k] = map.A(1, 0);
  hits->a11[k] = map.A(1, 1);
  hits->a12[k] = map.A(1, 2);
  hits->b0[k] = map.b.x();
  hits->b1[k] = map.b.y();
  hits->texels_per_metre[k] = map.texels_per_metre;
  hits->wrap[k] = map.wrap ? 1.0f : 0.0f;
  hits->light_front[k] = surface.light[prim][0];
  hits->light_back[k] = surface.light[prim][1];
  return k;
}

// A packet's static hits on one textured material, shaded lane-parallel: slot[i] is lane
// i's index in `hits` (-1 for none), and its color is bgr[3 slot[i]] on.
struct TexturedPacket {
  TexturedHits hits;
  std::array<std::int8_t, kPacketSize> slot{};
  std::array<std::uint8_t, 3 * kPacketSize> bgr{};
};

// Which of the scene's lights (at most kMaxLights) reach a hit.
using LitLights = std::array<bool, kMaxLights>;
using PacketLights = std::array<LitLights, kPacketSize>;

class Shader {
 public:
  explicit Shader(const Scene& scene);

  // Directional lights only and no shadows: light is constant across each triangle, and
  // the per-triangle tables hold it.
  bool flat_lighting() const { return flat_lighting_; }
  float light_scale() const { return light_scale_; }
  // Every light scaled (a lighting change); the tables must be computed again.
  void set_light_scale(float scale) { light_scale_ = scale; }

  // The constants ShadeTexturedHits needs for a camera (shade_lanes.h).
  ShadeLanesConstants LanesConstants(const Eigen::Vector3f& origin, float fx, const Texture& texture) const {
    return {origin.x(), origin.y(), origin.z(), fx, &texture.mip_table(), srgb32_.data(), kSrgbSteps};
  }

  // Flat lighting: shades the packet's hits (`surfaces` by geometry id) on the first textured
  // material among them, all lanes at once, and notes which lanes it shaded in `out` (its
  // slots must be -1 on entry). Hits on other materials are left to Shade.
  void ShadeTexturedHits(const std::vector<Surface>& surfaces, const Eigen::Vector3f& origin, float fx,
                         const LaneMask& valid, const RayHitPacket& hits, TexturedPacket* out) const;

  // Per-triangle normals, texture maps and (with flat lighting) light and colors.
  void ComputeTriangleTables(Surface* surface, const TriangleMesh& mesh_W) const;

  // The color of a hit of triangle `prim` at p_W seen along `dir` (geometric normal Ng)
  // from `depth_m` by a camera of focal length fx. `lit` says which lights reach the point
  // (shadows); with flat lighting it is ignored and the per-triangle tables are used.
  // Untextured surfaces under flat lighting, the most common case, take their color from
  // the triangle's table inline; the rest is ShadeComputed.
  cv::Vec3b Shade(const Surface& surface, unsigned prim, const Eigen::Vector3f& p_W, const Eigen::Vector3f& dir,
                  const Eigen::Vector3f& Ng, float depth_m, float fx, const LitLights& lit) const {
    if (flat_lighting_ && !surface.material->texture) return surface.color[prim][surface.normals[prim].dot(dir) < 0 ? 0 : 1];
    return ShadeComputed(surface, prim, p_W, dir, Ng, depth_m, fx, lit);
  }

  // Which lights reach the hits of a packet: for the arm-free view (static occluders) and
  // the view with the arm (static and arm occluders). All lit when the scene has no shadows.
  void CastShadows(const RayScene& statics, const RayScene& arm, const LaneMask& valid,
                   const RayHitPacket& statics_hits, const RayHitPacket* arm_hits, PacketLights* lit_free,
                   PacketLights* lit_arm) const;

 private:
  // Ambient plus every directional light on a surface of unit normal n.
  float DirectionalLight(const Eigen::Vector3f& n) const;
  // Shade of a textured surface under flat lighting, or of any surface with point lights or
  // shadows (the light of each hit on its own).
  cv::Vec3b ShadeComputed(const Surface& surface, unsigned prim, const Eigen::Vector3f& p_W, const Eigen::Vector3f& dir,
                          const Eigen::Vector3f& Ng, float depth_m, float fx, const LitLights& lit) const;
  // BGR reflectance in [0, 1] at a point of triangle `prim`; the depth and the cosine of
  // the incidence angle size the pixel's footprint on the texture.
  Eigen::Vector3f Albedo(const Surface& surface, unsigned prim, const Eigen::Vector3f& p_W, float depth_m, float fx,
                         float cos_incidence) const {
    const Material& m = *surface.material;
    if (!m.texture) return {m.albedo_rgb.z(), m.albedo_rgb.y(), m.albedo_rgb.x()};
    const Surface::UvMap& map = surface.uv[prim];
    Eigen::Vector2f uv = map.A * p_W + map.b;
    if (map.wrap) uv -= Eigen::Vector2f(std::floor(uv.x()), std::floor(uv.y()));
    const float texels = depth_m / fx / std::max(cos_incidence, 0.2f) * map.texels_per_metre;
    return m.texture->Sample(uv.x(), uv.y(), texels);
  }
  // Linear BGR in [0, 1] to 8-bit sRGB, through a table of kSrgbSteps steps, which keeps
  // the encoding exact to the 8-bit step.
  cv::Vec3b ToBgr8(const Eigen::Vector3f& bgr) const {
    auto channel = [&](float c) {
      return srgb_[static_cast<std::size_t>(std::clamp(c, 0.0f, 1.0f) * kSrgbSteps + 0.5f)];
    };
    return {channel(bgr.x()), channel(bgr.y()), channel(bgr.z())};
  }

  static constexpr int kSrgbSteps = 4096;
  std::array<std::uint8_t, kSrgbSteps + 1> srgb_{};
  std::array<std::int32_t, kSrgbSteps + 1> srgb32_{};  // the same, for vector gathers

  const Scene& scene_;
  bool flat_lighting_ = true;
  float light_scale_ = 1.0f;
};

}  // namespace halfdr::sim
