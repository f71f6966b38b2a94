#pragma once

// How the simulator colors a ray's hit (private to sim/src/render): what each geometry id
// stands for (Surface), Lambertian shading in linear light with directional and point
// lights and optional shadows, textures sampled with the pixel's footprint, and the sRGB
// encoding of the 8-bit images (docs/method.md#simulator).

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "embree_scene.h"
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

  // Per-triangle normals, texture maps and (with flat lighting) light and colors.
  void ComputeTriangleTables(Surface* surface, const TriangleMesh& mesh_W) const;

  // The color of a hit of triangle `prim` at p_W seen along `dir` (geometric normal Ng)
  // from `depth_m` by a camera of focal length fx. `lit` says which lights reach the point
  // (shadows); with flat lighting it is ignored and the per-triangle tables are used.
  cv::Vec3b Shade(const Surface& surface, unsigned prim, const Eigen::Vector3f& p_W, const Eigen::Vector3f& dir,
                  const Eigen::Vector3f& Ng, float depth_m, float fx, const LitLights& lit) const;

  // Which lights reach the hits of a packet: for the arm-free view (static occluders) and
  // the view with the arm (static and arm occluders). All lit when the scene has no shadows.
  void CastShadows(const RayScene& statics, const RayScene& arm, const LaneMask& valid,
                   const RayHitPacket& statics_hits, const RayHitPacket* arm_hits, PacketLights* lit_free,
                   PacketLights* lit_arm) const;

 private:
  // Ambient plus every directional light on a surface of unit normal n.
  float DirectionalLight(const Eigen::Vector3f& n) const;
  // BGR reflectance in [0, 1] at a point of triangle `prim`; the depth and the cosine of
  // the incidence angle size the pixel's footprint on the texture.
  Eigen::Vector3f Albedo(const Surface& surface, unsigned prim, const Eigen::Vector3f& p_W, float depth_m, float fx,
                         float cos_incidence) const;

  const Scene& scene_;
  bool flat_lighting_ = true;
  float light_scale_ = 1.0f;
};

}  // namespace halfdr::sim
