#pragma once

// The sensor noise's depth and color parts, per pixel (private to sim/src/sensor;
// docs/method.md#sensor-noise). NoisyDepthPixel and NoisyColorPixel are the definitions;
// the row functions compute a row of them many pixels at a time (Highway,
// noise_lanes.cpp), with the same arithmetic in the same order, so the bytes are the same
// whatever the instruction set.

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstddef>
#include <cstdint>

#include "halfdr/common/rounding.h"
#include "halfdr/geometry/camera.h"

namespace halfdr::sim {

// The tables' sizes: 12-bit normal quantiles, whole millimetres to 16 m.
inline constexpr int kNormalSteps = 4096;
inline constexpr int kDepthTableMm = 16384;
// Per 4 x 4 window: the interference and angle maps.
inline constexpr int kWindow = 4;
// The per-pixel flags.
inline constexpr std::uint8_t kShadowed = 1;
inline constexpr std::uint8_t kEdge = 2;
// Bytes readable past the end of every image NoisyDepthRow gathers from (the perfect
// depth, the flags, the lost windows): it reads 4 bytes at a time.
inline constexpr int kGatherPadBytes = 4;

// Depth quantized by disparity, d = f b / z rounded to `step` px, per whole millimetre.
inline std::uint16_t QuantizedMm(float fb, float step, float z_mm) {
  // Disparities are positive: truncating d + 1/2 rounds them.
  const float disparity = static_cast<float>(static_cast<int>(fb / (z_mm * step) + 0.5f)) * step;
  const float z = disparity > 0 ? fb / disparity : 0.0f;
  return (z >= 0.5f && z < 65535.5f) ? static_cast<std::uint16_t>(z + 0.5f) : kNoDepth;
}

// What a view's depth noise reads. Images are continuous, `stride` elements a row.
struct NoisyDepthInputs {
  int width = 0, height = 0;
  const std::uint16_t* perfect = nullptr;  // the perfect depth, mm
  const std::uint8_t* flags = nullptr;     // kShadowed | kEdge per pixel; null: none
  const std::uint8_t* lost = nullptr;      // per window, 1 = lost to interference; null: none
  int lost_stride = 0;
  const float* ratio = nullptr;            // per window, Nguyen's angle ratio; null: 0
  int ratio_stride = 0;
  const float* normal = nullptr;           // kNormalSteps normal quantiles
  const float* sigma_mm = nullptr;         // axial sigma per mm (kDepthTableMm); null: none
  const float* angle_mm = nullptr;         // Nguyen's angle factor per mm; null: no angle term
  const std::int32_t* quantized = nullptr; // QuantizedMm per whole mm (kDepthTableMm); null: no quantization
  float fb = 0, step = 0, sigma_scale = 1;
  std::uint32_t edge_threshold = 0;        // an edge pixel is dropped when bits 48-63 are below it
  bool jitter = false;
  // The total composition (NoiseComposition::kTotal, sensor_noise.h). A jitter shift onto a
  // pixel whose perfect depth is within this many mm of the pixel's own reads the pixel
  // itself: on a smooth surface the shift moves nothing, only edges. -1: every shift reads
  // where it lands (stacked).
  int same_surface_mm = -1;
  // The quantization step per squared mm of depth, step / fb: the axial sigma leaves out the
  // step's share, sigma^2 - (z^2 step / fb)^2 / 12. 0: the whole sigma (stacked).
  float step_per_mm2 = 0;
};

// The noisy depth of pixel (u, v), which has perfect depth, from its 64 random bits: bits
// 0-11 the axial noise, 12-23 and 24-35 the lateral jitter, 48-63 the edge dropout.
inline std::uint16_t NoisyDepthPixel(const NoisyDepthInputs& in, int u, int v, std::uint64_t bits) {
  const float angle_ratio = in.ratio != nullptr ? in.ratio[(v / kWindow) * in.ratio_stride + u / kWindow] : 0.0f;
  // Lateral jitter: read the perfect depth a rounded Gaussian shift away.
  int su = u, sv = v;
  if (in.jitter) {
    const float sigma_l = in.sigma_scale * (0.8f + 0.035f * angle_ratio);
    su = std::clamp(u + FloorToInt(sigma_l * in.normal[(bits >> 12) & 0xFFF] + 0.5f), 0, in.width - 1);
    sv = std::clamp(v + FloorToInt(sigma_l * in.normal[(bits >> 24) & 0xFFF] + 0.5f), 0, in.height - 1);
    if (in.same_surface_mm >= 0) {
      const int own = in.perfect[static_cast<std::size_t>(v) * static_cast<std::size_t>(in.width) + static_cast<std::size_t>(u)];
      const int shifted =
          in.perfect[static_cast<std::size_t>(sv) * static_cast<std::size_t>(in.width) + static_cast<std::size_t>(su)];
      if (shifted != 0 && std::abs(shifted - own) < in.same_surface_mm + 1) {
        su = u;
        sv = v;
      }
    }
  }
  const std::size_t at = static_cast<std::size_t>(sv) * static_cast<std::size_t>(in.width) + static_cast<std::size_t>(su);
  float z = in.perfect[at];
  if (in.flags != nullptr) {
    const std::uint8_t f = in.flags[at];
    if ((f & kShadowed) != 0 || ((f & kEdge) != 0 && (bits >> 48) < in.edge_threshold)) z = 0;
  }
  if (in.lost != nullptr && in.lost[(sv / kWindow) * in.lost_stride + su / kWindow] != 0) z = 0;
  if (z == 0) return kNoDepth;
  if (in.sigma_mm != nullptr) {
    const auto mm = static_cast<std::size_t>(std::min(z, static_cast<float>(kDepthTableMm - 1)));
    float sigma_mm = in.sigma_mm[mm];
    if (in.angle_mm != nullptr) sigma_mm += in.angle_mm[mm] * angle_ratio * angle_ratio;
    if (in.step_per_mm2 > 0) {
      const float step_mm = z * z * in.step_per_mm2;
      sigma_mm = std::sqrt(std::max(sigma_mm * sigma_mm - step_mm * step_mm * (1.0f / 12.0f), 0.0f));
    }
    z += in.sigma_scale * sigma_mm * in.normal[bits & 0xFFF];
  }
  if (in.quantized != nullptr) {
    const int mm = static_cast<int>(z + 0.5f);
    return mm <= 0 ? kNoDepth
                   : mm < kDepthTableMm ? static_cast<std::uint16_t>(in.quantized[mm]) : QuantizedMm(in.fb, in.step, z);
  }
  return (z >= 0.5f && z < 65535.5f) ? static_cast<std::uint16_t>(z + 0.5f) : kNoDepth;
}

// Row v: out[u] = NoisyDepthPixel(in, u, v, bits[u]) where the perfect depth has a return,
// kNoDepth where it has none.
using NoisyDepthRowFn = void (*)(const NoisyDepthInputs& in, int v, const std::uint64_t* bits, std::uint16_t* out);

// The widest build of the row that ChosenSimdLevel allows (halfdr/common/simd.h).
NoisyDepthRowFn ChooseNoisyDepthRow();

// Whether pixel u of a row (with the rows above and below, and its neighbours u - 1 and
// u + 1) is beside a depth jump of more than jump_mm or a pixel without return: kEdge or 0.
inline std::uint8_t EdgeFlag(const std::uint16_t* above, const std::uint16_t* row, const std::uint16_t* below, int u,
                             int before, int after, int jump_mm) {
  const auto apart = [jump_mm](int a, int b) { return (b == 0) | (std::abs(a - b) > jump_mm); };
  const int z = row[u];
  return static_cast<std::uint8_t>(
      ((z != 0) & (apart(z, row[before]) | apart(z, row[after]) | apart(z, above[u]) | apart(z, below[u]))) * kEdge);
}

// flags[u] = EdgeFlag(above, row, below, u, u - 1, u + 1, jump_mm) for 0 < u < width - 1.
using EdgeRowFn = void (*)(const std::uint16_t* above, const std::uint16_t* row, const std::uint16_t* below, int width,
                           int jump_mm, std::uint8_t* flags);
EdgeRowFn ChooseEdgeRow();

// The color noise's tables, in 1/16 of a level: the gained value of each 8-bit level per
// channel (BGR), and the noise of each of the kNormalSteps quantiles.
struct NoisyColorInputs {
  const std::int32_t* gained[3] = {nullptr, nullptr, nullptr};
  const std::int32_t* noise16 = nullptr;
};

// A BGR pixel's gains and noise, 12 bits of its draw per channel.
inline void NoisyColorPixel(const NoisyColorInputs& in, std::uint64_t bits, std::uint8_t* bgr) {
  for (int ch = 0; ch < 3; ++ch) {
    const std::int32_t value = in.gained[ch][bgr[ch]] + in.noise16[(bits >> (12 * ch)) & 0xFFF];
    bgr[ch] = static_cast<std::uint8_t>(std::clamp((value + 8) >> 4, 0, 255));
  }
}

// A row of `width` BGR pixels: NoisyColorPixel(in, bits[u], bgr + 3 u) for every u.
using NoisyColorRowFn = void (*)(const NoisyColorInputs& in, int width, const std::uint64_t* bits, std::uint8_t* bgr);
NoisyColorRowFn ChooseNoisyColorRow();

}  // namespace halfdr::sim
