// One camera's images traced a tile of 4 x 4 pixels at a time (Simulator's inner loop):
// the rays cast as one Embree packet, each pixel of the arm-free view and of the view with
// the arm shaded and written, and the center camera's ground-truth classes.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include <opencv2/core.hpp>

#include "camera_rays.h"
#include "embree_scene.h"
#include "ground_truth.h"
#include "halfdr/geometry/camera.h"
#include "halfdr/sim/scene/scene.h"
#include "shading.h"

namespace halfdr::sim {

constexpr float kInfinity = std::numeric_limits<float>::infinity();

// Primary rays have a direction whose z in the camera frame is 1 (CameraRays), so the ray
// parameter of a hit is its depth z (metres), not its range.
inline double DepthFromRayParameter(float t) { return static_cast<double>(t); }

// One camera's trace: its rays, what must be traced, and where the result goes (the
// images' first pixels, row-major).
struct CameraTrace {
  explicit CameraTrace(const CameraRays& camera_rays) : rays(camera_rays) {}
  const CameraRays& rays;
  PixelBox arm_box;
  bool from_cache = false;  // the arm-free views are already there; trace the arm only
  bool center = false;      // the center camera: its ground truth too
  double min_depth_m = 0;
  double max_depth_m = 0;
  cv::Vec3b* view_color = nullptr;
  std::uint16_t* view_depth = nullptr;
  std::uint16_t* view_label = nullptr;
  cv::Vec3b* free_color = nullptr;
  std::uint16_t* free_depth = nullptr;
  std::uint16_t* free_label = nullptr;
  float* static_t = nullptr;  // the static hit's ray parameter, +inf for none
  std::uint8_t* mask = nullptr;
  std::uint8_t* truth = nullptr;  // center only

  // The sensor's depth of a hit: millimetres within its range, else no return.
  std::uint16_t ToMm(float t) const {
    const double z = DepthFromRayParameter(t);
    return (z >= min_depth_m && z <= max_depth_m) ? DepthMToMm(z) : kNoDepth;
  }
};

// Packets reused from tile to tile by one thread.
struct TileScratch {
  alignas(64) RayHitPacket hits{};
  alignas(64) RayHitPacket arm_hits{};
  PacketLights lit_free{};
  PacketLights lit_arm{};
  PendingPixels pending;
  TexturedPacket textured;  // the static hits on a textured material, shaded lane-parallel
  LaneMask valid{};         // the lanes whose pixel is in the image
};

// Traces tiles of one camera against the scene's static and arm geometry; it holds
// references only, to what the simulator owns.
class TileTracer {
 public:
  TileTracer(const Scene& scene, const RayScene& statics, const RayScene& arm, const std::vector<Surface>& static_surfaces,
             const std::vector<Surface>& arm_surfaces, const Shader& shader)
      : scene_(scene), statics_(statics), arm_(arm), static_surfaces_(static_surfaces), arm_surfaces_(arm_surfaces),
        shader_(shader) {}

  // The 4 x 4 pixels of one packet whose first pixel is (u0, v0).
  void Trace(const CameraTrace& trace, int u0, int v0, TileScratch* scratch) const;

 private:
  bool Cast(const CameraTrace& trace, int u0, int v0, TileScratch* scratch) const;
  void ShadeStaticLanes(const CameraTrace& trace, int u0, int v0, bool arm_possible, TileScratch* scratch) const;
  void ShadeArmLanes(const CameraTrace& trace, int u0, int v0, TileScratch* scratch) const;

  const Scene& scene_;
  const RayScene& statics_;
  const RayScene& arm_;
  const std::vector<Surface>& static_surfaces_;
  const std::vector<Surface>& arm_surfaces_;
  const Shader& shader_;
};

}  // namespace halfdr::sim
