#pragma once

// The one place where halfdr calls Embree (its API changed between versions 3 and 4; a
// port touches this header and embree_scene.cpp only). Private to sim/.
//
// Rays come in packets of 16 (Embree's RTCRayHit16, structure of arrays). Directions are
// not normalized: the renderer gives primary rays a direction whose z component in the
// camera frame is 1, so that the ray parameter t of a hit is its depth in metres (see
// DepthFromRayParameter in renderer.cpp).

#include <array>
#include <memory>
#include <vector>

#include <embree3/rtcore.h>

#include "halfdr/robot/robot_model.h"

namespace halfdr::sim {

using RayHitPacket = RTCRayHit16;
using RayPacket = RTCRay16;
inline constexpr int kPacketSize = 16;
inline constexpr unsigned kNoGeometry = RTC_INVALID_GEOMETRY_ID;
// Lane masks as Embree wants them: -1 active, 0 inactive, aligned to the packet size
// (rtcIntersect16 loads the mask with aligned vector loads; a stack array that happens to
// be aligned in one build faults in another, as the sanitizer build showed).
struct alignas(sizeof(int) * kPacketSize) LaneMask : std::array<int, kPacketSize> {};

// A triangle scene: static bodies, or the arm's links, each added as one mesh.
class RayScene {
 public:
  // robust: Embree's robust (watertight, no-shortcut) traversal, which keeps hits along
  // shared edges and renders the same bytes every run. dynamic: for meshes whose vertices
  // change every frame (the arm).
  explicit RayScene(bool dynamic = false);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  // Adds a mesh in world coordinates; returns its geometry id (0, 1, 2, ... in order).
  unsigned AddMesh(const TriangleMesh& mesh_W);
  // Replaces the vertices of mesh `id` (same count, same triangles). Commit() after.
  void UpdateVertices(unsigned id, const TriangleMesh& mesh_W);
  void Commit();
  bool empty() const { return meshes_.empty(); }

  // Closest hits of the active lanes: tfar, geomID, primID and Ng are set for hits;
  // geomID is kNoGeometry for misses. Rays must have tnear, tfar, mask and flags set.
  // Embree only chooses the triangle: the hit's distance and normal are computed again
  // from the triangle's vertices by ExactHit, because Embree's own come from approximate
  // reciprocals whose last bits differ from processor to processor
  // (docs/method.md#the-same-bytes-on-every-machine). u and v are left as Embree set them.
  void Intersect(const LaneMask& valid, RayHitPacket* packet) const;
  // Any hit within [tnear, tfar]: sets tfar to -inf in occluded lanes.
  void Occluded(const LaneMask& valid, RayPacket* packet) const;

 private:
  RTCScene scene_ = nullptr;
  std::vector<TriangleMesh> meshes_;  // what Embree holds, for ExactHit
};

// The ray parameter t at which origin + t * direction meets the plane of the triangle
// (v0, v1, v2), and the triangle's normal (v1 - v0) x (v2 - v0) (Embree's Ng), both
// computed in double precision from the single-precision inputs and rounded once to
// single precision: the same bits on every processor. Returns false for a ray parallel to
// the plane (or a degenerate triangle), leaving t and Ng unchanged.
bool ExactHit(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, const Eigen::Vector3f& v0,
              const Eigen::Vector3f& v1, const Eigen::Vector3f& v2, float* t, Eigen::Vector3f* Ng);

// Sets lane `i` of a packet to the segment origin + t * direction, t in [tnear, tfar].
inline void SetRay(RayPacket* rays, int i, const Eigen::Vector3f& origin, const Eigen::Vector3f& direction,
                   float tnear, float tfar) {
  rays->org_x[i] = origin.x();
  rays->org_y[i] = origin.y();
  rays->org_z[i] = origin.z();
  rays->dir_x[i] = direction.x();
  rays->dir_y[i] = direction.y();
  rays->dir_z[i] = direction.z();
  rays->tnear[i] = tnear;
  rays->tfar[i] = tfar;
}

// Fills the ray fields that the renderer does not set itself (time, mask, id, flags) and
// clears the hit ids, for a packet about to be traced.
void PrepareRays(RayPacket* rays);
void PrepareRayHits(RayHitPacket* packet);

}  // namespace halfdr::sim
