#include "halfdr/method/visibility.h"

#include <algorithm>
#include <cmath>

#include "halfdr/common/error.h"

namespace halfdr {

namespace {

// Whether `side` sees free space where the point p_W is: the pixels around its projection
// that show a surface (depth known, not the camera's own arm) all show one farther than the
// point by more than behind_px of disparity, and there is at least one.
bool SeesFreeSpace(const VisibilitySide& side, const Eigen::Vector3d& p_W, const VisibilityParams& params) {
  if (side.camera == nullptr || side.depth_mm.empty()) return false;
  double z_m = 0;
  const Eigen::Vector2d uv = side.camera->ProjectToImage(p_W, &z_m);
  if (!(z_m > 0) || !side.camera->Contains(uv)) return false;
  const int u0 = static_cast<int>(std::lround(uv.x()));
  const int v0 = static_cast<int>(std::lround(uv.y()));
  const int r = params.window_px;
  const cv::Rect image(0, 0, side.depth_mm.cols, side.depth_mm.rows);
  // Free where the seen surface's disparity f b / z_seen is below the point's f b / z_m by
  // more than behind_px: z_seen > the depth this bound gives (infinite when none is near enough).
  const double point_disparity = side.fb_px_m / z_m;
  const double free_disparity = point_disparity - params.behind_px;
  const double free_beyond_mm = free_disparity > 0 ? 1e3 * side.fb_px_m / free_disparity : HUGE_VAL;
  bool seen = false;
  for (int v = v0 - r; v <= v0 + r; ++v) {
    for (int u = u0 - r; u <= u0 + r; ++u) {
      if (!image.contains(cv::Point(u, v))) continue;
      // The camera's own arm is in front of whatever is there: no evidence either way.
      if (!side.arm_mask.empty() && side.arm_mask.at<std::uint8_t>(v, u) != 0) continue;
      const std::uint16_t z_seen = side.depth_mm.at<std::uint16_t>(v, u);
      if (z_seen == kNoDepth) continue;
      if (!(static_cast<double>(z_seen) > free_beyond_mm)) return false;
      seen = true;
    }
  }
  return seen;
}

// Whether the matched camera's line of sight to the match, p_WX, passes through the
// remembered surface where that surface is continuous: then the surface cannot be there any
// more, for the camera sees the match through it. The line is walked from the match toward
// the camera's optical center, about half a center pixel at a time, in the center image: it
// starts behind the remembered surface and, where it comes out in front of it, the
// remembered depths on either side of that step are one surface (within behind_px of
// disparity of each other) or a depth edge (the line passed beside a surface, as every line
// of sight past an edge does). Unknown memory on the way is no evidence.
bool PiercesMemory(const VisibilityInput& input, const VisibilitySide& matched, const Eigen::Vector3d& p_WX,
                   const VisibilityParams& params) {
  const PinholeCamera& center = *input.center;
  const Eigen::Vector3d x_C = center.X_CW() * p_WX;
  const Eigen::Vector3d k_C = center.X_CW() * matched.camera->p_WCo();
  const double fb = matched.fb_px_m;
  const cv::Rect image(0, 0, input.memory_depth_mm.cols, input.memory_depth_mm.rows);
  cv::Point last(-1, -1);
  double last_memory_disparity = 0;
  double t = 0;
  for (int step = 0; step < 4 * (image.width + image.height); ++step) {
    const Eigen::Vector3d p_C = x_C + t * (k_C - x_C);
    if (!(p_C.z() > 1e-3)) return false;
    const Eigen::Vector2d uv = center.ImagePointFromCamera(p_C);
    const cv::Point pixel(static_cast<int>(std::lround(uv.x())), static_cast<int>(std::lround(uv.y())));
    if (!image.contains(pixel)) return false;
    // The next t moves the point about half a pixel in the image (from the local rate).
    const double dt = 1e-3 * (1.0 - t);
    const Eigen::Vector2d ahead = center.ImagePointFromCamera(x_C + (t + dt) * (k_C - x_C));
    const double px_per_t = (ahead - uv).norm() / dt;
    t += px_per_t > 0 ? 0.5 / px_per_t : dt;
    if (pixel == last) continue;
    const std::uint16_t m = input.memory_depth_mm.at<std::uint16_t>(pixel);
    if (m == kNoDepth) return false;
    const double memory_disparity = 1e3 * fb / m;
    if (fb / p_C.z() >= memory_disparity) {  // in front of the remembered surface: out
      return last.x >= 0 && std::abs(memory_disparity - last_memory_disparity) <= params.behind_px;
    }
    last = pixel;
    last_memory_disparity = memory_disparity;
  }
  return false;
}

}  // namespace

int RejectMatchesBehindMemory(const VisibilityInput& input, const VisibilityParams& params, HiddenArea* hidden,
                              cv::Mat* seen_gone) {
  HALFDR_CHECK(hidden != nullptr && input.center != nullptr);
  if (seen_gone != nullptr) {
    if (seen_gone->size() != hidden->source.size() || seen_gone->type() != CV_8UC1) {
      *seen_gone = cv::Mat::zeros(hidden->source.size(), CV_8UC1);
    }
    (*seen_gone)(hidden->box).setTo(0);
  }
  if (!params.enabled || input.memory_depth_mm.empty() || hidden->box.empty()) return 0;
  HALFDR_CHECK(input.memory_depth_mm.type() == CV_16UC1 && input.memory_depth_mm.size() == hidden->source.size());
  HALFDR_CHECK(input.center_rays.type() == CV_32FC2 && input.center_rays.size() == hidden->source.size());
  const Eigen::Isometry3d& X_WC = input.center->X_WC();
  int rejected = 0;
  const cv::Rect box = hidden->box;
  for (int v = box.y; v < box.y + box.height; ++v) {
    auto* source = hidden->source.ptr<std::uint8_t>(v);
    auto* cls = hidden->cover_class.ptr<std::uint8_t>(v);
    auto* cover = hidden->cover_bgr.ptr<cv::Vec3b>(v);
    auto* match_u = hidden->match_u.ptr<float>(v);
    auto* depth_m = hidden->depth_m.ptr<float>(v);
    const auto* memory_mm = input.memory_depth_mm.ptr<std::uint16_t>(v);
    const auto* rays = input.center_rays.ptr<cv::Vec2f>(v);
    const auto* near_change = input.near_change.empty() ? nullptr : input.near_change.ptr<std::uint8_t>(v);
    for (int u = box.x; u < box.x + box.width; ++u) {
      if (source[u] == 0 || memory_mm[u] == kNoDepth || !(depth_m[u] > 0)) continue;
      if (near_change != nullptr && near_change[u] != 0) continue;
      const VisibilitySide& matched = input.sides[source[u] == 1 ? 0 : 1];
      // Behind: the match's disparity f b / z below the memory's f b / z_m by more than behind_px.
      const double z_memory_m = 1e-3 * memory_mm[u];
      if (!(matched.fb_px_m / z_memory_m - matched.fb_px_m / depth_m[u] > params.behind_px)) continue;
      const Eigen::Vector3d p_C(z_memory_m * rays[u][0], z_memory_m * rays[u][1], z_memory_m);
      const Eigen::Vector3d p_W = X_WC * p_C;
      const Eigen::Vector3d p_WX = X_WC * Eigen::Vector3d(depth_m[u] * rays[u][0], depth_m[u] * rays[u][1], depth_m[u]);
      if (SeesFreeSpace(input.sides[0], p_W, params) || SeesFreeSpace(input.sides[1], p_W, params) ||
          PiercesMemory(input, matched, p_WX, params)) {
        if (seen_gone != nullptr) seen_gone->at<std::uint8_t>(v, u) = 255;
        continue;
      }
      source[u] = 0;
      cls[u] = static_cast<std::uint8_t>(CoverClass::kPast);
      cover[u] = cv::Vec3b(0, 0, 0);
      match_u[u] = 0.0f;
      depth_m[u] = 0.0f;
      ++rejected;
    }
  }
  return rejected;
}

}  // namespace halfdr
