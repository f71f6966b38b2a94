#include "ground_truth.h"

#include <algorithm>
#include <cstdlib>

#include <tbb/parallel_for.h>

#include "halfdr/eval/truth.h"
#include "halfdr/sim/render/simulator.h"

namespace halfdr::sim {

void ClassifyHiddenPoints(const RayScene& statics, const RayScene& arm, const Rig& rig, double min_depth_m,
                          double max_depth_m, const RayHitPacket& hits, const PendingPixels& pending,
                          std::uint8_t* truth, int stride) {
  alignas(64) RayPacket visibility{};
  for (CameraRole role : kSideRoles) {
    const PinholeCamera& side = rig.camera(role);
    const Eigen::Vector3f o = side.p_WCo().cast<float>();
    LaneMask vis_valid{};
    PrepareRays(&visibility);
    for (int k = 0; k < pending.count; ++k) {
      const int lane = pending.lane[k];
      const Eigen::Vector3f origin(hits.ray.org_x[lane], hits.ray.org_y[lane], hits.ray.org_z[lane]);
      const Eigen::Vector3f d(hits.ray.dir_x[lane], hits.ray.dir_y[lane], hits.ray.dir_z[lane]);
      const Eigen::Vector3f x_gt = origin + hits.ray.tfar[lane] * d;
      double z = 0;
      const Eigen::Vector2d uv = side.ProjectToImage(x_gt.cast<double>(), &z);
      if (!(z >= std::max(min_depth_m, 1e-6) && z <= max_depth_m && side.Contains(uv))) continue;
      const Eigen::Vector3f to = x_gt - o;
      vis_valid[k] = -1;
      SetRay(&visibility, k, o, to, 0.0f, 1.0f - static_cast<float>(kVisibilityTolerance_m) / to.norm());
    }
    RayPacket through_arm = visibility;
    statics.Occluded(vis_valid, &visibility);
    arm.Occluded(vis_valid, &through_arm);
    const std::uint8_t bit = role == CameraRole::kLeft ? 1 : 2;
    for (int k = 0; k < pending.count; ++k) {
      if (!(vis_valid[k] && visibility.tfar[k] >= 0 && through_arm.tfar[k] >= 0)) continue;
      const int lane = pending.lane[k];
      std::uint8_t& cls = truth[lane / kTile * stride + lane % kTile];
      // kNeither (4) becomes a (1), b (2) or both (3) as visibilities are found.
      cls = static_cast<std::uint8_t>(cls == static_cast<std::uint8_t>(OcclusionClass::kNeither) ? bit : cls | bit);
    }
  }
}

void ChangedRegion(const View& then, const View& now, cv::Mat* changed) {
  changed->create(now.depth_mm.size(), CV_8UC1);
  tbb::parallel_for(0, now.depth_mm.rows, [&](int v) {
    const auto* label0 = then.label.ptr<std::uint16_t>(v);
    const auto* label1 = now.label.ptr<std::uint16_t>(v);
    const auto* depth0 = then.depth_mm.ptr<std::uint16_t>(v);
    const auto* depth1 = now.depth_mm.ptr<std::uint16_t>(v);
    const auto* color0 = then.color_bgr.ptr<cv::Vec3b>(v);
    const auto* color1 = now.color_bgr.ptr<cv::Vec3b>(v);
    auto* out = changed->ptr<std::uint8_t>(v);
    for (int u = 0; u < now.depth_mm.cols; ++u) {
      const bool moved = label0[u] != label1[u] || BackgroundChanged(depth0[u], depth1[u], color0[u], color1[u]);
      out[u] = moved ? 255 : 0;
    }
  });
}

}  // namespace halfdr::sim
