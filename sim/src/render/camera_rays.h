#pragma once

// Primary rays of a camera, traced in square tiles of one packet each (private to
// sim/src/render).

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "embree_scene.h"
#include "halfdr/geometry/camera.h"

namespace halfdr::sim {

inline constexpr int kTile = 4;  // 4 x 4 pixels = one packet of 16 rays
static_assert(kTile * kTile == kPacketSize);

// The ray through pixel (u, v) starts at the optical center; its direction has z = 1 in the
// camera frame, so the ray parameter of a hit is its depth z (metres), not its range. The
// directions are computed once per camera, in the world frame, as a table of one row per
// image row (a camera with lens distortion brings its rays through PinholeCamera::ImageRays).
struct CameraRays {
  Eigen::Vector3f origin;
  float fx;
  int width, height;
  std::vector<Eigen::Vector3f> directions;  // row-major, one per pixel, in W

  explicit CameraRays(const PinholeCamera& camera)
      : origin(camera.p_WCo().cast<float>()),
        fx(static_cast<float>(camera.intrinsics().fx)),
        width(camera.width()),
        height(camera.height()),
        directions(static_cast<std::size_t>(width) * height) {
    const Eigen::Matrix3f R_WC = camera.X_WC().linear().cast<float>();
    const float fy = static_cast<float>(camera.intrinsics().fy);
    const float cx = static_cast<float>(camera.intrinsics().cx);
    const float cy = static_cast<float>(camera.intrinsics().cy);
    const cv::Mat lens = camera.intrinsics().distorted() ? camera.ImageRays() : cv::Mat();
    for (int v = 0; v < height; ++v) {
      for (int u = 0; u < width; ++u) {
        Eigen::Vector3f ray_C((static_cast<float>(u) - cx) / fx, (static_cast<float>(v) - cy) / fy, 1.0f);
        if (!lens.empty()) ray_C.head<2>() = Eigen::Vector2f(lens.at<cv::Vec2f>(v, u)[0], lens.at<cv::Vec2f>(v, u)[1]);
        directions[static_cast<std::size_t>(v) * width + u] = R_WC * ray_C;
      }
    }
  }
  const Eigen::Vector3f& Direction(int u, int v) const { return directions[static_cast<std::size_t>(v) * width + u]; }
};

// A rectangle of pixels, inclusive; empty when u1 < u0.
struct PixelBox {
  int u0 = 0, v0 = 0, u1 = -1, v1 = -1;
  // Whether the tile whose first pixel is (u, v) meets the box.
  bool Overlaps(int u, int v) const { return u + kTile - 1 >= u0 && u <= u1 && v + kTile - 1 >= v0 && v <= v1; }
};

// The pixels a mesh can cover in a camera, with a pixel of margin (eight through a lens,
// whose curved edges may bulge past the projected vertices): empty for no mesh, the whole
// image when a vertex is behind the camera.
inline PixelBox ProjectedBox(const PinholeCamera& camera, const TriangleMesh& mesh) {
  PixelBox box{camera.width(), camera.height(), -1, -1};
  if (mesh.vertices.empty()) return box;
  double lo_u = std::numeric_limits<double>::infinity(), lo_v = lo_u, hi_u = -lo_u, hi_v = -lo_u;
  for (const Eigen::Vector3f& p : mesh.vertices) {
    double z = 0;
    const Eigen::Vector2d uv = camera.ProjectToImage(p.cast<double>(), &z);
    if (!(z > 1e-3)) return PixelBox{0, 0, camera.width() - 1, camera.height() - 1};
    lo_u = std::min(lo_u, uv.x());
    hi_u = std::max(hi_u, uv.x());
    lo_v = std::min(lo_v, uv.y());
    hi_v = std::max(hi_v, uv.y());
  }
  const int margin = camera.intrinsics().distorted() ? 8 : 1;
  box.u0 = std::max(0, static_cast<int>(std::floor(lo_u)) - margin);
  box.v0 = std::max(0, static_cast<int>(std::floor(lo_v)) - margin);
  box.u1 = std::min(camera.width() - 1, static_cast<int>(std::ceil(hi_u)) + margin);
  box.v1 = std::min(camera.height() - 1, static_cast<int>(std::ceil(hi_v)) + margin);
  return box;
}

}  // namespace halfdr::sim
