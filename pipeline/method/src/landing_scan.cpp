// The landing scan (landing_scan.h), compiled once per Highway target.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "landing_scan.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <cmath>
#include <cstddef>

#include "landing_scan.h"

HWY_BEFORE_NAMESPACE();
namespace halfdr {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

int FirstLandingImpl(const float* landing, int begin, int end, float u, float bound) {
  const hn::ScalableTag<float> d;
  const int lanes = static_cast<int>(hn::Lanes(d));
  const auto center = hn::Set(d, u);
  const auto limit = hn::Set(d, bound);
  for (int k = begin; k <= end; k += lanes) {
    const auto fits = hn::Le(hn::Abs(hn::Sub(center, hn::LoadU(d, landing + k))), limit);
    const intptr_t first = hn::FindFirstTrue(d, fits);
    if (first >= 0) return k + static_cast<int>(first) <= end ? k + static_cast<int>(first) : -1;
  }
  return -1;
}

}  // namespace HWY_NAMESPACE
}  // namespace halfdr
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "halfdr/common/simd.h"

namespace halfdr {

FirstLandingFn ChooseFirstLanding() { return HALFDR_CHOOSE_HWY_BUILD(FirstLandingImpl); }

}  // namespace halfdr
#endif  // HWY_ONCE
