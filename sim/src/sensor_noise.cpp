#include "halfdr/sim/sensor_noise.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <tbb/parallel_for.h>

#include "halfdr/error.h"

namespace halfdr::sim {

namespace {

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// One key per (seed, frame, camera, what, pixel).
std::uint64_t Key(std::uint64_t seed, int frame, CameraRole role, int what, std::int64_t pixel) {
  std::uint64_t k = SplitMix64(seed);
  k = SplitMix64(k ^ static_cast<std::uint64_t>(frame + 1));
  k = SplitMix64(k ^ (static_cast<std::uint64_t>(role) << 8 | static_cast<std::uint64_t>(what)));
  return k ^ static_cast<std::uint64_t>(pixel);
}

constexpr double kTwoPi = 6.283185307179586;

}  // namespace

// Quantiles of the standard normal at (i + 0.5) / 65536: drawing an index uniformly gives
// a normal number to 1/65536 in probability (tails to +-4.3 sigma), for the cost of a table
// look-up. Computed once by bisection on erfc.
const std::vector<float>& NormalQuantiles() {
  static const std::vector<float> table = [] {
    std::vector<float> q(65536);
    for (std::size_t i = 0; i < q.size(); ++i) {
      const double p = (static_cast<double>(i) + 0.5) / 65536.0;
      double lo = -10, hi = 10;
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
      }
      q[i] = static_cast<float>(0.5 * (lo + hi));
    }
    return q;
  }();
  return table;
}

double NormalFromKey(std::uint64_t key) { return NormalQuantiles()[SplitMix64(key) >> 48]; }

SensorNoise XtionNoise() {
  SensorNoise n;
  n.axial_noise = true;
  n.disparity_step_px = 1.0 / 8.0;
  n.color_noise_sigma = 2.0;
  n.color_gain_sigma = 0.03;
  return n;
}

void ApplySensorNoise(const SensorNoise& noise, std::uint64_t seed, int frame, CameraRole role,
                      const PinholeCamera& camera, cv::Mat* depth_mm, cv::Mat* color_bgr) {
  HALFDR_CHECK(depth_mm != nullptr && color_bgr != nullptr);
  HALFDR_CHECK(depth_mm->type() == CV_16UC1 && color_bgr->type() == CV_8UC3);
  const int w = depth_mm->cols;
  const int h = depth_mm->rows;
  const double fb = camera.intrinsics().fx * noise.projector_baseline_m;  // px m
  const bool depth = noise.axial_noise || noise.disparity_step_px > 0;
  // The sensor's gains: once per camera, the same in every frame.
  float gain[3] = {1, 1, 1};
  if (noise.color_gain_sigma > 0) {
    for (int ch = 0; ch < 3; ++ch) {
      gain[ch] = static_cast<float>(std::max(0.0, 1.0 + noise.color_gain_sigma * NormalFromKey(Key(seed, -2, role, 10 + ch, 0))));
    }
  }
  const std::vector<float>& normal = NormalQuantiles();
  const std::uint64_t depth_key = Key(seed, frame, role, 0, 0);
  const std::uint64_t color_key = Key(seed, frame, role, 1, 0);
  const auto sigma_c = static_cast<float>(noise.color_noise_sigma);
  const bool color = noise.color_noise_sigma > 0 || noise.color_gain_sigma > 0;
  tbb::parallel_for(0, h, [&](int v) {
    std::uint16_t* d = depth_mm->ptr<std::uint16_t>(v);
    cv::Vec3b* c = color_bgr->ptr<cv::Vec3b>(v);
    for (int u = 0; u < w; ++u) {
      const std::int64_t pixel = static_cast<std::int64_t>(v) * w + u;
      if (depth && d[u] != 0) {
        double z = d[u] * 1e-3;
        if (noise.axial_noise) z += 1.425e-3 * z * z * normal[SplitMix64(depth_key ^ static_cast<std::uint64_t>(pixel)) >> 48];
        if (noise.disparity_step_px > 0 && z > 0) {
          const double disparity = std::round(fb / z / noise.disparity_step_px) * noise.disparity_step_px;
          z = disparity > 0 ? fb / disparity : 0;
        }
        d[u] = z > 0 ? DepthMToMm(z) : 0;
      }
      if (color) {
        // One 64-bit draw gives the three channels' noise, 16 bits each.
        const std::uint64_t bits = noise.color_noise_sigma > 0 ? SplitMix64(color_key ^ static_cast<std::uint64_t>(pixel)) : 0;
        for (int ch = 0; ch < 3; ++ch) {
          // BGR in memory; gains and noise are per channel.
          float value = static_cast<float>(c[u][ch]) * gain[2 - ch];
          if (noise.color_noise_sigma > 0) value += sigma_c * normal[(bits >> (16 * ch)) & 0xFFFF];
          c[u][ch] = cv::saturate_cast<std::uint8_t>(value);
        }
      }
    }
  });
}

}  // namespace halfdr::sim
