#pragma once

// halfdr's vector code picks the best instruction set the processor has at run time
// (Highway's dispatch, or a target attribute); HALFDR_SIMD=baseline in the environment asks
// for the build that every x86-64 processor runs, for comparisons and tests.

namespace halfdr {

// Whether HALFDR_SIMD is "baseline" now (read on every call, so that a test can set it).
bool SimdBaselineRequested();

}  // namespace halfdr
