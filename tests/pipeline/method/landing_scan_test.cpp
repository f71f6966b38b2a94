// The paper mode's landing scan (pipeline/method/src/landing_scan.h) against a plain loop,
// in the widest build the processor runs and in the baseline build: random landings, many
// without depth, every range and center pixel of a row, bounds below and above a pixel.
#include "landing_scan.h"

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "halfdr/common/random.h"
#include "test_support.h"

namespace halfdr {
namespace {

int PlainFirstLanding(const std::vector<float>& landing, int begin, int end, float u, float bound) {
  for (int k = begin; k <= end; ++k) {
    if (std::abs(u - landing[static_cast<std::size_t>(k)]) <= bound) return k;
  }
  return -1;
}

TEST(LandingScanTest, FindsTheFirstLandingThatFitsAsAPlainLoopDoes) {
  constexpr int kWidth = 97;
  for (const char* simd : {"", "baseline"}) {
    SCOPED_TRACE(std::string("HALFDR_SIMD=") + simd);
    ::setenv("HALFDR_SIMD", simd, 1);
    const FirstLandingFn first_landing = ChooseFirstLanding();
    Random random(5);
    std::vector<float> landing(kWidth + kLandingPad, kNoLanding);
    for (int k = 0; k < kWidth; ++k) {
      if (random.Uniform() < 0.3) continue;  // no depth
      landing[static_cast<std::size_t>(k)] = static_cast<float>(random.Uniform() * kWidth);
    }
    int found = 0;
    for (float bound : {0.05f, 0.55f, 2.0f}) {
      for (int begin = 0; begin < kWidth; begin += 3) {
        for (int end = begin; end < kWidth; end += 5) {
          for (int u = 0; u < kWidth; u += 7) {
            const int expected = PlainFirstLanding(landing, begin, end, static_cast<float>(u), bound);
            ASSERT_EQ(first_landing(landing.data(), begin, end, static_cast<float>(u), bound), expected)
                << "begin " << begin << ", end " << end << ", u " << u << ", bound " << bound;
            found += expected >= 0;
          }
        }
      }
    }
    EXPECT_GT(found, 1000);  // the cases hold landings that fit, not only misses
  }
  ::unsetenv("HALFDR_SIMD");
}

}  // namespace
}  // namespace halfdr
