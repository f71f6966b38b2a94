#include "halfdr/common/simd.h"

#include <cstdlib>
#include <string_view>

namespace halfdr {

bool SimdBaselineRequested() {
  const char* simd = std::getenv("HALFDR_SIMD");
  return simd != nullptr && std::string_view(simd) == "baseline";
}

}  // namespace halfdr
