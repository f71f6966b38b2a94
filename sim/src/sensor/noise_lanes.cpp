// Rows of the depth and color noise many pixels at a time (noise_lanes.h), compiled once per
// Highway target, with no fused multiply-adds (sim/CMakeLists.txt): each lane computes
// NoisyDepthPixel's arithmetic in its order and rounding.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "sensor/noise_lanes.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <cstdint>

#include "sensor/noise_lanes.h"

HWY_BEFORE_NAMESPACE();
namespace halfdr::sim {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using LaneInts = hn::ScalableTag<std::int32_t>;
using LaneFloats = hn::Rebind<float, LaneInts>;
using IntLanes = hn::Vec<LaneInts>;
using FloatLanes = hn::Vec<LaneFloats>;
using DeadMask = hn::Mask<LaneInts>;

// The lanes with no return: those dead already, and those whose source pixel (at; su, sv) is
// shadowed, an edge pixel whose edge bits drop it, or in a lost window (NoisyDepthPixel).
HWY_INLINE DeadMask DeadLanes(const NoisyDepthInputs& in, IntLanes at, IntLanes su, IntLanes sv, DeadMask dead,
                              const std::int32_t* edge_bits) {
  const LaneInts di;
  const auto zero = hn::Zero(di);
  const auto low8 = hn::Set(di, 0xFF);
  // The images are gathered 4 bytes at a time at their elements' byte offsets.
  if (in.flags != nullptr) {
    const auto f = hn::And(hn::GatherOffset(di, reinterpret_cast<const std::int32_t*>(in.flags), at), low8);
    const auto shadowed = hn::Ne(hn::And(f, hn::Set(di, kShadowed)), zero);
    const auto edge = hn::Ne(hn::And(f, hn::Set(di, kEdge)), zero);
    const auto dropped = hn::Lt(hn::Load(di, edge_bits), hn::Set(di, static_cast<std::int32_t>(in.edge_threshold)));
    dead = hn::Or(dead, hn::Or(shadowed, hn::And(edge, dropped)));
  }
  if (in.lost != nullptr) {
    const auto window = hn::Add(hn::Mul(hn::ShiftRight<2>(sv), hn::Set(di, in.lost_stride)), hn::ShiftRight<2>(su));
    const auto* lost_words = reinterpret_cast<const std::int32_t*>(in.lost);
    dead = hn::Or(dead, hn::Ne(hn::And(hn::GatherOffset(di, lost_words, window), low8), zero));
  }
  return dead;
}

// The depth z (mm) with its axial noise: sigma from the tables at z and the angle ratio, less
// the quantization's own share, times a normal sample (NoisyDepthPixel).
HWY_INLINE FloatLanes AxialNoise(const NoisyDepthInputs& in, FloatLanes z, FloatLanes angle_ratio,
                                 const std::int32_t* axial_index) {
  if (in.sigma_mm == nullptr) return z;
  const LaneInts di;
  const LaneFloats df;
  const auto mm = hn::ConvertTo(di, hn::Min(z, hn::Set(df, static_cast<float>(kDepthTableMm - 1))));
  auto sigma = hn::GatherIndex(df, in.sigma_mm, mm);
  if (in.angle_mm != nullptr) sigma = hn::Add(sigma, hn::Mul(hn::Mul(hn::GatherIndex(df, in.angle_mm, mm), angle_ratio), angle_ratio));
  if (in.step_per_mm2 > 0) {
    const auto step_mm = hn::Mul(hn::Mul(z, z), hn::Set(df, in.step_per_mm2));
    const auto variance = hn::Sub(hn::Mul(sigma, sigma), hn::Mul(hn::Mul(step_mm, step_mm), hn::Set(df, 1.0f / 12.0f)));
    sigma = hn::Sqrt(hn::Max(variance, hn::Zero(df)));
  }
  const auto sigma_scale = hn::Set(df, in.sigma_scale);
  return hn::Add(z, hn::Mul(hn::Mul(sigma_scale, sigma), hn::GatherIndex(df, in.normal, hn::Load(di, axial_index))));
}

// The depth each lane reports: z quantized to the sensor's steps (from the table, and beyond
// it one lane at a time as NoisyDepthPixel does) or rounded to whole mm, 0 where dead.
HWY_INLINE IntLanes QuantizedLanes(const NoisyDepthInputs& in, FloatLanes z, DeadMask dead) {
  const LaneInts di;
  const LaneFloats df;
  const auto zero = hn::Zero(di);
  const auto half = hn::Set(df, 0.5f);
  if (in.quantized == nullptr) {
    const auto in_range = hn::And(hn::Ge(z, half), hn::Lt(z, hn::Set(df, 65535.5f)));
    return hn::IfThenZeroElse(dead, hn::IfThenElseZero(hn::RebindMask(di, in_range), hn::ConvertTo(di, hn::Add(z, half))));
  }
  const auto mm = hn::ConvertTo(di, hn::Add(z, half));
  const auto positive = hn::Gt(mm, zero);
  const auto far = hn::And(positive, hn::Gt(mm, hn::Set(di, kDepthTableMm - 1)));
  const auto tabled = hn::AndNot(far, positive);
  auto result = hn::IfThenElseZero(tabled, hn::GatherIndex(di, in.quantized, hn::IfThenElseZero(tabled, mm)));
  result = hn::IfThenZeroElse(dead, result);
  const auto beyond = hn::AndNot(dead, far);
  if (hn::AllFalse(di, beyond)) return result;
  // Beyond the table (16 m and more): one lane at a time.
  HWY_ALIGN float noisy[hn::MaxLanes(di)];
  HWY_ALIGN std::int32_t depth[hn::MaxLanes(di)], lane_beyond[hn::MaxLanes(di)];
  hn::Store(z, df, noisy);
  hn::Store(result, di, depth);
  hn::Store(hn::VecFromMask(di, beyond), di, lane_beyond);
  const int lanes = static_cast<int>(hn::Lanes(di));
  for (int l = 0; l < lanes; ++l) {
    if (lane_beyond[l] != 0) depth[l] = QuantizedMm(in.fb, in.step, noisy[l]);
  }
  return hn::Load(di, depth);
}

void NoisyDepthRowImpl(const NoisyDepthInputs& in, int v, const std::uint64_t* bits, std::uint16_t* out) {
  const hn::ScalableTag<std::int32_t> di;
  const hn::Rebind<float, decltype(di)> df;
  const hn::Rebind<std::uint16_t, decltype(di)> du16;
  const int lanes = static_cast<int>(hn::Lanes(di));
  const int w = in.width;
  const std::uint16_t* row = in.perfect + static_cast<std::ptrdiff_t>(v) * w;
  // The image is gathered 4 bytes at a time at its elements' byte offsets.
  const auto* perfect_words = reinterpret_cast<const std::int32_t*>(in.perfect);
  const float* ratio_row = in.ratio != nullptr ? in.ratio + static_cast<std::ptrdiff_t>(v / kWindow) * in.ratio_stride : nullptr;
  const auto half = hn::Set(df, 0.5f);
  const auto sigma_scale = hn::Set(df, in.sigma_scale);
  const auto zero = hn::Zero(di);
  const auto low16 = hn::Set(di, 0xFFFF);
  HWY_ALIGN std::int32_t axial_index[hn::MaxLanes(di)], jitter_u[hn::MaxLanes(di)], jitter_v[hn::MaxLanes(di)],
      edge_bits[hn::MaxLanes(di)];
  int u0 = 0;
  for (; u0 + lanes <= w; u0 += lanes) {
    for (int l = 0; l < lanes; ++l) {
      const std::uint64_t b = bits[u0 + l];
      axial_index[l] = static_cast<std::int32_t>(b & 0xFFF);
      jitter_u[l] = static_cast<std::int32_t>((b >> 12) & 0xFFF);
      jitter_v[l] = static_cast<std::int32_t>((b >> 24) & 0xFFF);
      edge_bits[l] = static_cast<std::int32_t>(b >> 48);
    }
    const auto u = hn::Iota(di, u0);
    const auto own_mm = hn::PromoteTo(di, hn::LoadU(du16, row + u0));
    const auto has_return = hn::Ne(own_mm, zero);
    const auto angle_ratio = ratio_row != nullptr ? hn::GatherIndex(df, ratio_row, hn::ShiftRight<2>(u)) : hn::Zero(df);
    auto su = u;
    auto sv = hn::Set(di, v);
    if (in.jitter) {
      const auto sigma_l = hn::Mul(sigma_scale, hn::Add(hn::Set(df, 0.8f), hn::Mul(hn::Set(df, 0.035f), angle_ratio)));
      const auto shift_u = hn::Add(hn::Mul(sigma_l, hn::GatherIndex(df, in.normal, hn::Load(di, jitter_u))), half);
      const auto shift_v = hn::Add(hn::Mul(sigma_l, hn::GatherIndex(df, in.normal, hn::Load(di, jitter_v))), half);
      su = hn::Min(hn::Max(hn::Add(u, hn::ConvertTo(di, hn::Floor(shift_u))), zero), hn::Set(di, w - 1));
      sv = hn::Min(hn::Max(hn::Add(sv, hn::ConvertTo(di, hn::Floor(shift_v))), zero), hn::Set(di, in.height - 1));
    }
    auto at = hn::Add(hn::Mul(sv, hn::Set(di, w)), su);
    auto z_mm = hn::And(hn::GatherOffset(di, perfect_words, hn::ShiftLeft<1>(at)), low16);
    if (in.jitter && in.same_surface_mm >= 0) {
      // A shift onto the same surface reads the pixel itself.
      const auto same = hn::And(hn::Ne(z_mm, zero), hn::Lt(hn::Abs(hn::Sub(z_mm, own_mm)), hn::Set(di, in.same_surface_mm + 1)));
      su = hn::IfThenElse(same, u, su);
      sv = hn::IfThenElse(same, hn::Set(di, v), sv);
      at = hn::Add(hn::Mul(sv, hn::Set(di, w)), su);
      z_mm = hn::IfThenElse(same, own_mm, z_mm);
    }
    const auto dead = DeadLanes(in, at, su, sv, hn::Or(hn::Not(has_return), hn::Eq(z_mm, zero)), edge_bits);
    const auto z = AxialNoise(in, hn::ConvertTo(df, z_mm), angle_ratio, axial_index);
    hn::StoreU(hn::DemoteTo(du16, QuantizedLanes(in, z, dead)), du16, out + u0);
  }
  // The last pixels of a row that is not a whole number of vectors.
  for (int u = u0; u < w; ++u) out[u] = row[u] == 0 ? kNoDepth : NoisyDepthPixel(in, u, v, bits[u]);
}

void EdgeRowImpl(const std::uint16_t* above, const std::uint16_t* row, const std::uint16_t* below, int width, int jump_mm,
                 std::uint8_t* flags) {
  int u = 1;
  if (jump_mm >= 0 && jump_mm <= 0xFFFF) {
    // In 16-bit lanes: |a - b| as the larger of the two saturated differences.
    const hn::ScalableTag<std::uint16_t> d;
    const hn::Rebind<std::uint8_t, decltype(d)> d8;
    const hn::RebindToSigned<decltype(d)> di;
    const int lanes = static_cast<int>(hn::Lanes(d));
    const auto zero = hn::Zero(d);
    const auto jump = hn::Set(d, static_cast<std::uint16_t>(jump_mm));
    const auto edge = hn::Set(di, static_cast<std::int16_t>(kEdge));
    const auto apart = [&](hn::Vec<decltype(d)> a, hn::Vec<decltype(d)> b) {
      const auto difference = hn::Or(hn::SaturatedSub(a, b), hn::SaturatedSub(b, a));
      return hn::Or(hn::Eq(b, zero), hn::Gt(difference, jump));
    };
    for (; u + lanes <= width - 1; u += lanes) {
      const auto z = hn::LoadU(d, row + u);
      const auto near = hn::Or(hn::Or(apart(z, hn::LoadU(d, row + u - 1)), apart(z, hn::LoadU(d, row + u + 1))),
                               hn::Or(apart(z, hn::LoadU(d, above + u)), apart(z, hn::LoadU(d, below + u))));
      const auto marked = hn::AndNot(hn::Eq(z, zero), near);
      hn::StoreU(hn::DemoteTo(d8, hn::IfThenElseZero(hn::RebindMask(di, marked), edge)), d8, flags + u);
    }
  }
  for (; u + 1 < width; ++u) flags[u] = EdgeFlag(above, row, below, u, u - 1, u + 1, jump_mm);
}

void NoisyColorRowImpl(const NoisyColorInputs& in, int width, const std::uint64_t* bits, std::uint8_t* bgr) {
  const hn::ScalableTag<std::int32_t> di;
  const hn::Rebind<std::uint8_t, decltype(di)> d8;
  const int lanes = static_cast<int>(hn::Lanes(di));
  HWY_ALIGN std::int32_t noise_index[3][hn::MaxLanes(di)];
  const auto round = hn::Set(di, 8);
  const auto zero = hn::Zero(di);
  const auto top = hn::Set(di, 255);
  int u0 = 0;
  for (; u0 + lanes <= width; u0 += lanes) {
    for (int l = 0; l < lanes; ++l) {
      const std::uint64_t b = bits[u0 + l];
      for (int ch = 0; ch < 3; ++ch) noise_index[ch][l] = static_cast<std::int32_t>((b >> (12 * ch)) & 0xFFF);
    }
    std::uint8_t* pixels = bgr + 3 * static_cast<std::ptrdiff_t>(u0);
    hn::Vec<decltype(d8)> channel[3];
    hn::LoadInterleaved3(d8, pixels, channel[0], channel[1], channel[2]);
    for (int ch = 0; ch < 3; ++ch) {
      const auto level = hn::PromoteTo(di, channel[ch]);
      const auto value = hn::Add(hn::GatherIndex(di, in.gained[ch], level),
                                 hn::GatherIndex(di, in.noise16, hn::Load(di, noise_index[ch])));
      channel[ch] = hn::DemoteTo(d8, hn::Min(hn::Max(hn::ShiftRight<4>(hn::Add(value, round)), zero), top));
    }
    hn::StoreInterleaved3(channel[0], channel[1], channel[2], d8, pixels);
  }
  for (int u = u0; u < width; ++u) NoisyColorPixel(in, bits[u], bgr + 3 * static_cast<std::ptrdiff_t>(u));
}

}  // namespace HWY_NAMESPACE
}  // namespace halfdr::sim
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "halfdr/common/simd.h"

namespace halfdr::sim {

NoisyDepthRowFn ChooseNoisyDepthRow() { return HALFDR_CHOOSE_HWY_BUILD(NoisyDepthRowImpl); }
EdgeRowFn ChooseEdgeRow() { return HALFDR_CHOOSE_HWY_BUILD(EdgeRowImpl); }
NoisyColorRowFn ChooseNoisyColorRow() { return HALFDR_CHOOSE_HWY_BUILD(NoisyColorRowImpl); }

}  // namespace halfdr::sim
#endif  // HWY_ONCE
