#pragma once

// halfdr's vector code (Highway's per-target builds, or a target attribute) runs the widest
// instruction set the processor has, chosen at run time. In the environment,
// HALFDR_SIMD=baseline asks for the build every x86-64 processor runs (for comparisons and
// tests), and HALFDR_SIMD=avx2 for nothing beyond AVX2.

#include "halfdr/common/enum_names.h"

namespace halfdr {

// The instruction sets halfdr's vector code is built for, in Highway's groups: AVX2 with
// BMI2, FMA and F16C; AVX-512 F, VL, DQ and BW; and with VNNI, VBMI2, VPOPCNTDQ, BITALG, GFNI,
// VAES and VPCLMULQDQ as well (Highway's AVX3_DL).
enum class SimdLevel { kBaseline, kAvx2, kAvx512, kAvx512Dl };

// The widest level the processor and its operating system run, lowered by HALFDR_SIMD
// (read on every call, so that a test can set it).
SimdLevel ChosenSimdLevel();
// The names of the values (enum_names.h): ToString, parsing and the listed choices.
inline constexpr std::array<EnumName<SimdLevel>, 4> kSimdLevelNames{{
    {SimdLevel::kBaseline, "baseline"},
    {SimdLevel::kAvx2, "avx2"},
    {SimdLevel::kAvx512, "avx512"},
    {SimdLevel::kAvx512Dl, "avx512-dl"},
}};
const char* ToString(SimdLevel level);

// Whether ChosenSimdLevel is the baseline.
bool SimdBaselineRequested();

// The widest of a function's builds that ChosenSimdLevel allows (null for a build that was
// not compiled); the baseline build always exists.
template <typename Fn>
Fn ChooseSimdBuild(Fn baseline, Fn avx2, Fn avx512, Fn avx512_dl) {
  const SimdLevel level = ChosenSimdLevel();
  if (level >= SimdLevel::kAvx512Dl && avx512_dl != nullptr) return avx512_dl;
  if (level >= SimdLevel::kAvx512 && avx512 != nullptr) return avx512;
  if (level >= SimdLevel::kAvx2 && avx2 != nullptr) return avx2;
  return baseline;
}

}  // namespace halfdr

// In a source compiled for each Highway target (hwy/foreach_target.h), after the targets:
// the build of FN to call. halfdr chooses it itself rather than through libhwy's dispatch,
// whose library runs RDTSCP as it loads, which valgrind cannot run.
#define HALFDR_CHOOSE_HWY_BUILD(FN)                                                                    \
  ::halfdr::ChooseSimdBuild<decltype(&HWY_STATIC_DISPATCH(FN))>(&HWY_STATIC_DISPATCH(FN), HWY_CHOOSE_AVX2(FN), \
                                                                 HWY_CHOOSE_AVX3(FN), HWY_CHOOSE_AVX3_DL(FN))

namespace halfdr {

}  // namespace halfdr
