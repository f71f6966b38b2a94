#include "tile_tracer.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "halfdr/eval/truth.h"

namespace halfdr::sim {

// One tile's rays: the static hits (or, from the cache, their distances), the arm's where it
// can be and nearer, the shadow rays and the lane-parallel texture shading. Returns whether
// the arm can be in the tile.
bool TileTracer::Cast(const CameraTrace& trace, int u0, int v0, TileScratch* scratch) const {
  const CameraRays& rays = trace.rays;
  const int w = rays.width;
  const int h = rays.height;
  const bool from_cache = trace.from_cache;
  RayHitPacket& hits = scratch->hits;
  RayHitPacket& arm_hits = scratch->arm_hits;
  LaneMask& valid = scratch->valid;
  PrepareRayHits(&hits);
  for (int i = 0; i < kPacketSize; ++i) {
    const int u = u0 + i % kTile;
    const int v = v0 + i / kTile;
    valid[i] = (u < w && v < h) ? -1 : 0;
    const int uc = std::min(u, w - 1);
    const int vc = std::min(v, h - 1);
    SetRay(&hits.ray, i, rays.origin, rays.Direction(uc, vc), 0.0f,
           from_cache ? trace.static_t[vc * w + uc] : kInfinity);
    // From the cache, a finite distance stands for the static hit.
    if (from_cache && std::isfinite(hits.ray.tfar[i])) hits.hit.geomID[i] = 0;
  }
  if (!from_cache) statics_.Intersect(valid, &hits);
  // The arm only where it can be, and only nearer than the static hit (tfar).
  const bool arm_possible = trace.arm_box.Overlaps(u0, v0) && !arm_.empty();
  if (arm_possible) {
    arm_hits = hits;
    PrepareRayHits(&arm_hits);
    arm_.Intersect(valid, &arm_hits);
  }
  if (!from_cache) {
    shader_.CastShadows(statics_, arm_, valid, hits, arm_possible ? &arm_hits : nullptr, &scratch->lit_free,
                       &scratch->lit_arm);
  }

  TexturedPacket& textured = scratch->textured;
  textured.slot.fill(-1);
  if (!from_cache && shader_.flat_lighting()) shader_.ShadeTexturedHits(static_surfaces_, rays.origin, rays.fx, valid, hits, &textured);
  return arm_possible;
}

// One tile of a camera's images: its rays cast (Cast), the arm-free view and the view
// with the arm where the arm is not (ShadeStaticLanes), the arm's pixels and the mask
// (ShadeArmLanes), and the center's ground-truth classes of the arm's pixels.
void TileTracer::Trace(const CameraTrace& trace, int u0, int v0, TileScratch* scratch) const {
  const bool arm_possible = Cast(trace, u0, v0, scratch);
  if (!trace.from_cache) ShadeStaticLanes(trace, u0, v0, arm_possible, scratch);
  PendingPixels& pending = scratch->pending;
  pending.count = 0;
  if (arm_possible) ShadeArmLanes(trace, u0, v0, scratch);
  // Ground truth of this tile's center arm pixels: can each side camera see X_gt?
  if (pending.count > 0) {
    const int w = trace.rays.width;
    ClassifyHiddenPoints(statics_, arm_, scene_.rig, trace.min_depth_m, trace.max_depth_m, scratch->hits, pending,
                         trace.truth + v0 * w + u0, w);
  }
}

// The static hits of a tile cast afresh: the arm-free view, the static distances for the
// cache, and the view with the arm at each pixel the arm does not cover.
void TileTracer::ShadeStaticLanes(const CameraTrace& trace, int u0, int v0, bool arm_possible,
                                       TileScratch* scratch) const {
  const CameraRays& rays = trace.rays;
  const int w = rays.width;
  const RayHitPacket& hits = scratch->hits;
  const RayHitPacket& arm_hits = scratch->arm_hits;
  const TexturedPacket& textured = scratch->textured;
  // The images through local pointers that alias nothing: a byte store through a member
  // pointer would make the compiler load every pointer again.
  cv::Vec3b* __restrict free_color = trace.free_color;
  std::uint16_t* __restrict free_depth = trace.free_depth;
  std::uint16_t* __restrict free_label = trace.free_label;
  float* __restrict static_t = trace.static_t;
  cv::Vec3b* __restrict view_color = trace.view_color;
  std::uint16_t* __restrict view_depth = trace.view_depth;
  std::uint16_t* __restrict view_label = trace.view_label;
  std::uint8_t* __restrict mask = trace.mask;
  std::uint8_t* __restrict truth = trace.truth;
  const bool center = trace.center;
  const bool shadows = scene_.shadows;
  for (int i = 0; i < kPacketSize; ++i) {
    if (!scratch->valid[i]) continue;
    const int pixel = (v0 + i / kTile) * w + u0 + i % kTile;
    const Eigen::Vector3f d(hits.ray.dir_x[i], hits.ray.dir_y[i], hits.ray.dir_z[i]);
    const bool static_hit = hits.hit.geomID[i] != kNoGeometry;
    const bool arm_hit = arm_possible && arm_hits.hit.geomID[i] != kNoGeometry;
    cv::Vec3b color(0, 0, 0);
    std::uint16_t depth = kNoDepth;
    std::uint16_t label = 0;
    const float t = hits.ray.tfar[i];
    const Eigen::Vector3f Ng(hits.hit.Ng_x[i], hits.hit.Ng_y[i], hits.hit.Ng_z[i]);
    if (static_hit) {
      const Surface& surface = static_surfaces_[hits.hit.geomID[i]];
      const int slot = textured.slot[i];
      color = slot >= 0 ? cv::Vec3b(textured.bgr[3 * slot], textured.bgr[3 * slot + 1], textured.bgr[3 * slot + 2])
                        : shader_.Shade(surface, hits.hit.primID[i], rays.origin + t * d, d, Ng, t, rays.fx,
                                       scratch->lit_free[i]);
      depth = trace.ToMm(t);
      label = surface.label;
    }
    free_color[pixel] = color;
    free_depth[pixel] = depth;
    free_label[pixel] = label;
    static_t[pixel] = static_hit ? t : kInfinity;
    if (arm_hit) continue;
    if (static_hit && shadows) {
      color = shader_.Shade(static_surfaces_[hits.hit.geomID[i]], hits.hit.primID[i], rays.origin + t * d, d, Ng, t,
                           rays.fx, scratch->lit_arm[i]);
    }
    view_color[pixel] = color;
    view_depth[pixel] = depth;
    view_label[pixel] = label;
    mask[pixel] = 0;
    if (center) truth[pixel] = static_cast<std::uint8_t>(OcclusionClass::kNotArm);
  }
}

// The arm's hits of a tile: the view with the arm and the mask where the arm is, the center's
// class of each such pixel, and the pixels whose ground truth needs the side cameras (pending).
void TileTracer::ShadeArmLanes(const CameraTrace& trace, int u0, int v0, TileScratch* scratch) const {
  const CameraRays& rays = trace.rays;
  const int w = rays.width;
  const RayHitPacket& hits = scratch->hits;
  const RayHitPacket& arm_hits = scratch->arm_hits;
  const std::uint16_t* __restrict free_depth = trace.free_depth;
  cv::Vec3b* __restrict view_color = trace.view_color;
  std::uint16_t* __restrict view_depth = trace.view_depth;
  std::uint16_t* __restrict view_label = trace.view_label;
  std::uint8_t* __restrict mask = trace.mask;
  std::uint8_t* __restrict truth = trace.truth;
  PendingPixels& pending = scratch->pending;
  for (int i = 0; i < kPacketSize; ++i) {
    if (!scratch->valid[i] || arm_hits.hit.geomID[i] == kNoGeometry) continue;
    const int pixel = (v0 + i / kTile) * w + u0 + i % kTile;
    const Eigen::Vector3f d(hits.ray.dir_x[i], hits.ray.dir_y[i], hits.ray.dir_z[i]);
    const Surface& surface = arm_surfaces_[arm_hits.hit.geomID[i]];
    const float t = arm_hits.ray.tfar[i];
    const Eigen::Vector3f Ng(arm_hits.hit.Ng_x[i], arm_hits.hit.Ng_y[i], arm_hits.hit.Ng_z[i]);
    view_color[pixel] =
        shader_.Shade(surface, arm_hits.hit.primID[i], rays.origin + t * d, d, Ng, t, rays.fx, scratch->lit_arm[i]);
    view_depth[pixel] = trace.ToMm(t);
    view_label[pixel] = surface.label;
    mask[pixel] = 255;
    if (!trace.center) continue;
    const bool measurable = hits.hit.geomID[i] != kNoGeometry && free_depth[pixel] != kNoDepth;
    truth[pixel] = static_cast<std::uint8_t>(measurable ? OcclusionClass::kNeither : OcclusionClass::kNoBackground);
    if (measurable) pending.lane[pending.count++] = i;
  }
}

}  // namespace halfdr::sim
