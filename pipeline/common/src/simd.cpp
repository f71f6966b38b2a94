#include "halfdr/common/simd.h"

#include <cstdint>
#include <cstdlib>
#include <string_view>

#if defined(__x86_64__)
#include <cpuid.h>
#endif

namespace halfdr {

namespace {

// The processor's level from CPUID and the register state the operating system saves (XCR0).
SimdLevel ProcessorLevel() {
#if defined(__x86_64__)
  unsigned a = 0, b = 0, c = 0, d = 0;
  if (__get_cpuid_max(0, nullptr) < 7) return SimdLevel::kBaseline;
  __cpuid(1, a, b, c, d);
  const unsigned leaf1_ecx = c;
  const bool osxsave = (leaf1_ecx & (1u << 27)) != 0;
  const bool fma = (leaf1_ecx & (1u << 12)) != 0;
  const bool f16c = (leaf1_ecx & (1u << 29)) != 0;
  const bool avx = (leaf1_ecx & (1u << 28)) != 0;
  if (!osxsave || !avx) return SimdLevel::kBaseline;
  unsigned xcr0_low = 0, xcr0_high = 0;
  __asm__("xgetbv" : "=a"(xcr0_low), "=d"(xcr0_high) : "c"(0));
  if ((xcr0_low & 0x6u) != 0x6u) return SimdLevel::kBaseline;  // SSE and AVX state
  __cpuid_count(7, 0, a, b, c, d);
  const auto bit = [](unsigned word, int n) { return (word & (1u << n)) != 0; };
  const bool avx2 = bit(b, 5) && bit(b, 3) && bit(b, 8) && fma && f16c;  // AVX2, BMI1, BMI2
  if (!avx2) return SimdLevel::kBaseline;
  const bool zmm_state = (xcr0_low & 0xE0u) == 0xE0u;  // opmask, upper ZMM, ZMM16-31
  const bool avx512 = zmm_state && bit(b, 16) && bit(b, 17) && bit(b, 30) && bit(b, 31);  // F DQ BW VL
  if (!avx512) return SimdLevel::kAvx2;
  const bool dl = bit(c, 1) && bit(c, 6) && bit(c, 8) && bit(c, 9) && bit(c, 10) && bit(c, 11) && bit(c, 12) &&
                  bit(c, 14);  // VBMI VBMI2 GFNI VAES VPCLMULQDQ VNNI BITALG VPOPCNTDQ
  return dl ? SimdLevel::kAvx512Dl : SimdLevel::kAvx512;
#else
  return SimdLevel::kBaseline;
#endif
}

}  // namespace

SimdLevel ChosenSimdLevel() {
  static const SimdLevel processor = ProcessorLevel();
  const char* simd = std::getenv("HALFDR_SIMD");
  if (simd != nullptr && std::string_view(simd) == "baseline") return SimdLevel::kBaseline;
  if (simd != nullptr && std::string_view(simd) == "avx2" && processor > SimdLevel::kAvx2) return SimdLevel::kAvx2;
  return processor;
}

const char* ToString(SimdLevel level) { return NameOf(kSimdLevelNames, level); }

bool SimdBaselineRequested() { return ChosenSimdLevel() == SimdLevel::kBaseline; }

}  // namespace halfdr
