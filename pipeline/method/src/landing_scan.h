#pragma once

// The paper mode's search for the nearest side pixel that fits (hidden_area.cpp,
// docs/method.md#paper-mode), many candidates at a time. Private to the pipeline.
//
// Side pixel i of a row lands in the center row at c_i = i - sign D_i (D_i = f b / z_i),
// and J for center pixel u at the candidate i is |u - c_i| (in pixels of disparity). The
// landings are stored in the order the search visits them, nearest the arm first.

namespace halfdr {

// Floats readable beyond the last landing (set to kNoLanding): whole vectors are loaded.
inline constexpr int kLandingPad = 16;
// The landing of a side pixel without a valid depth: far from every center pixel.
inline constexpr float kNoLanding = 1e9f;

// The first k in [begin, end] with |u - landing[k]| <= bound, or -1. landing holds at least
// end + 1 + kLandingPad floats.
using FirstLandingFn = int (*)(const float* landing, int begin, int end, float u, float bound);

// The widest build of FirstLanding that ChosenSimdLevel allows (halfdr/common/simd.h).
FirstLandingFn ChooseFirstLanding();

}  // namespace halfdr
