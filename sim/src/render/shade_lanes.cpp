// Lane-parallel textured shading (shade_lanes.h). Compiled once per Highway target; every
// operation mirrors Shader::Shade, Shader::Albedo, Texture::Sample, Texture::Bilinear and
// Shader::ToBgr8 in the same order (Eigen sums a 3-vector's products as x + (y + z)), and
// this file is compiled without contraction into fused multiply-adds, so each lane gives the
// bytes the scalar code gives.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/shade_lanes.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "shade_lanes.h"

HWY_BEFORE_NAMESPACE();
namespace halfdr::sim {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using DF = hn::ScalableTag<float>;
using DI = hn::RebindToSigned<DF>;
using VF = hn::Vec<DF>;
using VI = hn::Vec<DI>;

// a * b + (c * d + e * f): Eigen's order for a 3-vector dot product.
HWY_INLINE VF Dot3(VF a, VF b, VF c, VF d, VF e, VF f) { return hn::Add(hn::Mul(a, b), hn::Add(hn::Mul(c, d), hn::Mul(e, f))); }

// x > 0 ? (x < 1 ? x : 1) : 0, NaN to 0 (Texture::Sample).
HWY_INLINE VF Clamp01NanToZero(DF df, VF x) {
  const VF one = hn::Set(df, 1.0f);
  return hn::IfThenElseZero(hn::Gt(x, hn::Zero(df)), hn::IfThenElse(hn::Lt(x, one), x, one));
}

struct Bgr {
  VF b, g, r;
};

// Texture::Bilinear of level `level` (per lane) at (u, v) in [0, 1].
HWY_INLINE Bgr Bilinear(DF df, const Texture::MipTable& mips, VI level, VF u, VF v) {
  const DI di;
  const VI cols = hn::GatherIndex(di, mips.cols.data(), level);
  const VI rows = hn::GatherIndex(di, mips.rows.data(), level);
  const VI offset = hn::GatherIndex(di, mips.offset.data(), level);
  const VF half = hn::Set(df, 0.5f);
  const VF one = hn::Set(df, 1.0f);
  const VI one_i = hn::Set(di, 1);
  const VF x = hn::Sub(hn::Mul(u, hn::ConvertTo(df, cols)), half);
  const VF y = hn::Sub(hn::Mul(v, hn::ConvertTo(df, rows)), half);
  const VI x0 = hn::Sub(hn::ConvertTo(di, hn::Add(x, one)), one_i);
  const VI y0 = hn::Sub(hn::ConvertTo(di, hn::Add(y, one)), one_i);
  const VF fx = hn::Sub(x, hn::ConvertTo(df, x0));
  const VF fy = hn::Sub(y, hn::ConvertTo(df, y0));
  const VI three = hn::Set(di, 3);
  const VI xa = hn::Mul(three, hn::Max(x0, hn::Zero(di)));
  const VI xb = hn::Mul(three, hn::Min(hn::Add(x0, one_i), hn::Sub(cols, one_i)));
  const VI row_floats = hn::Mul(three, cols);
  const VI row_a = hn::Add(offset, hn::Mul(hn::Max(y0, hn::Zero(di)), row_floats));
  const VI row_b = hn::Add(offset, hn::Mul(hn::Min(hn::Add(y0, one_i), hn::Sub(rows, one_i)), row_floats));
  const VF w00 = hn::Mul(hn::Sub(one, fx), hn::Sub(one, fy));
  const VF w01 = hn::Mul(fx, hn::Sub(one, fy));
  const VF w10 = hn::Mul(hn::Sub(one, fx), fy);
  const VF w11 = hn::Mul(fx, fy);
  const VI aa = hn::Add(row_a, xa);
  const VI ab = hn::Add(row_a, xb);
  const VI ba = hn::Add(row_b, xa);
  const VI bb = hn::Add(row_b, xb);
  const float* texels = mips.texels;
  const auto blend = [&](int c) {
    const VI k = hn::Set(di, c);
    const VF t00 = hn::GatherIndex(df, texels, hn::Add(aa, k));
    const VF t01 = hn::GatherIndex(df, texels, hn::Add(ab, k));
    const VF t10 = hn::GatherIndex(df, texels, hn::Add(ba, k));
    const VF t11 = hn::GatherIndex(df, texels, hn::Add(bb, k));
    return hn::Add(hn::Add(hn::Add(hn::Mul(w00, t00), hn::Mul(w01, t01)), hn::Mul(w10, t10)), hn::Mul(w11, t11));
  };
  return {blend(0), blend(1), blend(2)};
}

// Shader::ToBgr8 of one channel: the sRGB table's entry at clamp(c, 0, 1) * steps + 0.5.
HWY_INLINE VI Encode(DF df, const ShadeLanesConstants& k, VF c) {
  const DI di;
  const VF one = hn::Set(df, 1.0f);
  // std::clamp(c, 0, 1): c < 0 ? 0 : (1 < c ? 1 : c).
  const VF clamped = hn::IfThenZeroElse(hn::Lt(c, hn::Zero(df)), hn::IfThenElse(hn::Lt(one, c), one, c));
  const VF index = hn::Add(hn::Mul(clamped, hn::Set(df, static_cast<float>(k.srgb_steps))), hn::Set(df, 0.5f));
  return hn::GatherIndex(di, k.srgb, hn::ConvertTo(di, index));
}

void ShadeTexturedHitsImpl(const TexturedHits& hits, const ShadeLanesConstants& k, std::uint8_t* bgr) {
  const DF df;
  const DI di;
  const Texture::MipTable& mips = *k.mips;
  const int lanes = static_cast<int>(hn::Lanes(df));
  const VF zero = hn::Zero(df);
  const VF one = hn::Set(df, 1.0f);
  const VI coarsest = hn::Set(di, mips.count - 1);
  alignas(64) std::int32_t out_b[kPacketSize], out_g[kPacketSize], out_r[kPacketSize];
  for (int i = 0; i < hits.count; i += lanes) {
    const VF t = hn::Load(df, hits.t.data() + i);
    const VF dx = hn::Load(df, hits.dir_x.data() + i);
    const VF dy = hn::Load(df, hits.dir_y.data() + i);
    const VF dz = hn::Load(df, hits.dir_z.data() + i);
    // Shader::Shade: the side the ray sees, and the cosine of its incidence.
    const VF facing = Dot3(hn::Load(df, hits.n_x.data() + i), dx, hn::Load(df, hits.n_y.data() + i), dy,
                           hn::Load(df, hits.n_z.data() + i), dz);
    const VF light = hn::IfThenElse(hn::Lt(facing, zero), hn::Load(df, hits.light_front.data() + i),
                                    hn::Load(df, hits.light_back.data() + i));
    const VF cos_incidence = hn::Div(hn::Abs(facing), hn::Sqrt(Dot3(dx, dx, dy, dy, dz, dz)));
    // Shader::Albedo: the texture coordinates of p_W = origin + t dir, and the footprint.
    const VF px = hn::Add(hn::Set(df, k.origin_x), hn::Mul(t, dx));
    const VF py = hn::Add(hn::Set(df, k.origin_y), hn::Mul(t, dy));
    const VF pz = hn::Add(hn::Set(df, k.origin_z), hn::Mul(t, dz));
    VF u = hn::Add(Dot3(hn::Load(df, hits.a00.data() + i), px, hn::Load(df, hits.a01.data() + i), py,
                        hn::Load(df, hits.a02.data() + i), pz),
                   hn::Load(df, hits.b0.data() + i));
    VF v = hn::Add(Dot3(hn::Load(df, hits.a10.data() + i), px, hn::Load(df, hits.a11.data() + i), py,
                        hn::Load(df, hits.a12.data() + i), pz),
                   hn::Load(df, hits.b1.data() + i));
    const auto wrap = hn::Ne(hn::Load(df, hits.wrap.data() + i), zero);
    u = hn::IfThenElse(wrap, hn::Sub(u, hn::Floor(u)), u);
    v = hn::IfThenElse(wrap, hn::Sub(v, hn::Floor(v)), v);
    // std::max(cos_incidence, 0.2f) is cos_incidence < 0.2f ? 0.2f : cos_incidence.
    const VF floor_cos = hn::Set(df, 0.2f);
    const VF texels = hn::Mul(hn::Div(hn::Div(t, hn::Set(df, k.fx)),
                                      hn::IfThenElse(hn::Lt(cos_incidence, floor_cos), floor_cos, cos_incidence)),
                              hn::Load(df, hits.texels_per_metre.data() + i));
    // Texture::Sample: the finer level from the footprint's exponent, the coarser one's
    // weight from a cubic of its mantissa; one level (weight 0) below a texel and at the
    // coarsest level.
    u = Clamp01NanToZero(df, u);
    v = Clamp01NanToZero(df, v);
    const auto full_size = hn::Not(hn::Gt(texels, one));  // NaN too
    const VI bits = hn::BitCast(di, texels);
    const VI fine = hn::Sub(hn::ShiftRight<23>(bits), hn::Set(di, 127));
    const auto at_coarsest = hn::Not(hn::Lt(fine, coarsest));
    const VI level_a = hn::IfThenZeroElse(hn::RebindMask(di, full_size), hn::Min(fine, coarsest));
    const VI level_b = hn::Min(hn::Add(level_a, hn::Set(di, 1)), coarsest);
    const VF m = hn::Sub(hn::BitCast(df, hn::Or(hn::And(bits, hn::Set(di, 0x007FFFFF)), hn::Set(di, 0x3F800000))), one);
    const VF cubic = hn::Mul(m, hn::Add(hn::Set(df, 1.423f),
                                        hn::Mul(m, hn::Add(hn::Set(df, -0.582f), hn::Mul(m, hn::Set(df, 0.159f))))));
    const auto one_level = hn::Or(full_size, hn::RebindMask(df, at_coarsest));
    const VF weight = hn::IfThenZeroElse(one_level, cubic);
    const Bgr a = Bilinear(df, mips, level_a, u, v);
    const Bgr b = Bilinear(df, mips, level_b, u, v);
    // a + 0 (b - a) is a, as the scalar code's early return gives.
    const VF blue = hn::Add(a.b, hn::Mul(weight, hn::Sub(b.b, a.b)));
    const VF green = hn::Add(a.g, hn::Mul(weight, hn::Sub(b.g, a.g)));
    const VF red = hn::Add(a.r, hn::Mul(weight, hn::Sub(b.r, a.r)));
    // Shader::ToBgr8 of albedo * light.
    hn::Store(Encode(df, k, hn::Mul(blue, light)), di, out_b + i);
    hn::Store(Encode(df, k, hn::Mul(green, light)), di, out_g + i);
    hn::Store(Encode(df, k, hn::Mul(red, light)), di, out_r + i);
  }
  for (int i = 0; i < hits.count; ++i) {
    bgr[3 * i + 0] = static_cast<std::uint8_t>(out_b[i]);
    bgr[3 * i + 1] = static_cast<std::uint8_t>(out_g[i]);
    bgr[3 * i + 2] = static_cast<std::uint8_t>(out_r[i]);
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace halfdr::sim
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include <atomic>

#include "halfdr/common/simd.h"

namespace halfdr::sim {

namespace {

std::atomic<bool>& Portable() {
  static std::atomic<bool> portable = SimdBaselineRequested();
  return portable;
}

}  // namespace

void SetShadeLanesPortable(bool portable) { Portable() = portable; }

void ShadeTexturedHits(const TexturedHits& hits, const ShadeLanesConstants& constants, std::uint8_t* bgr) {
  // Chosen once: the level does not change while the program runs, unless a test says so.
  static const auto best = HALFDR_CHOOSE_HWY_BUILD(ShadeTexturedHitsImpl);
  (Portable() ? &HWY_STATIC_DISPATCH(ShadeTexturedHitsImpl) : best)(hits, constants, bgr);
}

const char* ShadeLanesTarget() {
  return Portable() ? ToString(SimdLevel::kBaseline) : ToString(ChosenSimdLevel());
}

}  // namespace halfdr::sim
#endif  // HWY_ONCE
