#pragma once

// The background memory's agree-or-replace rule for one pixel, and the center's
// observation of a row N pixels at a time (memory_rows.cpp). Private to the pipeline:
// background_memory.cpp is its user (docs/method.md#background-memory).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "halfdr/geometry/camera.h"
#include "halfdr/method/background_memory.h"

namespace halfdr::memory {

// A pixel's running mean: one pointer per channel plane (B, G, R), 1/16 levels.
struct Mean {
  std::array<std::uint16_t*, 3> planes;
  std::uint16_t operator[](int k) const { return *planes[static_cast<std::size_t>(k)]; }
  void Set(int k, int value) const { *planes[static_cast<std::size_t>(k)] = static_cast<std::uint16_t>(value); }
};

inline Mean MeanAt(const std::array<std::uint16_t*, 3>& row, int u) { return {{row[0] + u, row[1] + u, row[2] + u}}; }

// The agree-or-replace rule in integers: colors in 1/16 levels, weights in 1/65536.
struct Rule {
  int color16 = 256;
  int depth_floor_mm = 10;
  int depth_ratio_q16 = 1311;
  int max_samples = 8;
  std::array<int, 256> weight_q16{};  // 65536 / n

  explicit Rule(const BackgroundMemoryParams& p)
      : color16(static_cast<int>(std::lround(16 * p.color_change_levels))),
        depth_floor_mm(static_cast<int>(std::lround(p.depth_floor_mm))),
        depth_ratio_q16(static_cast<int>(std::lround(65536 * p.depth_ratio))),
        max_samples(p.max_samples) {
    for (int n = 1; n < 256; ++n) weight_q16[static_cast<std::size_t>(n)] = (65536 + n / 2) / n;
  }

  template <typename MeanLike>
  bool Agrees(const MeanLike& mean, const std::uint8_t* color, int z_memory, int z) const {
    for (int k = 0; k < 3; ++k) {
      const int d = static_cast<int>(mean[k]) - 16 * color[k];
      if (d > color16 || d < -color16) return false;
    }
    return z_memory == kNoDepth || z == kNoDepth || DepthAgrees(z_memory, z);
  }

  bool DepthAgrees(int z_memory, int z) const {
    const int tolerance = std::max(depth_floor_mm, (z_memory * depth_ratio_q16) >> 16);
    const int dz = z - z_memory;
    return dz <= tolerance && dz >= -tolerance;
  }

  // Joins the observation to the mean when it agrees; else it replaces the memory.
  // Returns whether it replaced something the memory held (a change).
  bool Take(const Mean& mean, std::uint8_t* n, std::uint16_t* z_memory, const std::uint8_t* color, int z) const {
    if (*n > 0 && Agrees(mean, color, *z_memory, z)) {
      const int samples = std::min<int>(*n + 1, max_samples);
      const int w = weight_q16[static_cast<std::size_t>(samples)];
      *n = static_cast<std::uint8_t>(samples);
      for (int k = 0; k < 3; ++k) mean.Set(k, mean[k] + (((16 * color[k] - mean[k]) * w + 32768) >> 16));
      if (z != kNoDepth) {
        *z_memory = static_cast<std::uint16_t>(*z_memory == kNoDepth ? z : *z_memory + (((z - *z_memory) * w + 32768) >> 16));
      }
      return false;
    }
    const bool held = *n > 0;
    *n = 1;
    for (int k = 0; k < 3; ++k) mean.Set(k, 16 * color[k]);
    *z_memory = static_cast<std::uint16_t>(z);
    return held;
  }
};

// One row of the center's observation and of the memory it updates.
struct CenterRow {
  const std::uint8_t* color;     // BGR
  const std::uint16_t* depth;    // mm; nullptr: no depth
  const std::uint8_t* excluded;  // nonzero: not taken; nullptr: none
  std::array<std::uint16_t*, 3> mean;
  std::uint8_t* samples;
  std::uint16_t* depth_memory;
  float* time;
  std::uint8_t* source;
  std::uint8_t* changed;  // set to 255 where the observation replaced what was held
};

// Rule::Take on the pixels [0, N k) of a row, N at a time: N = 16 with AVX2, 8 with the
// baseline build. Returns the first pixel not done; the caller does the rest one by one.
using RowKernel = int (*)(const Rule& rule, const CenterRow& row, int cols, float t, std::uint8_t center_source);

// The row kernel for the processor (AVX2 where it has it, unless HALFDR_SIMD=baseline
// asks for the baseline), or nullptr where 16-bit lanes cannot hold the rule.
RowKernel ChooseRowKernel(const Rule& rule);

}  // namespace halfdr::memory
