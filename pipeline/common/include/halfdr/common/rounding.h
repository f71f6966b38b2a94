#pragma once

// Rounding to int without a library call. The default build targets baseline x86-64,
// where std::floor and std::lround are calls into libm; these are a compare and a
// conversion. Valid for values well inside int's range.

namespace halfdr {

// The largest integer not above x.
inline int FloorToInt(double x) {
  const int i = static_cast<int>(x);
  return i - (x < static_cast<double>(i) ? 1 : 0);
}

inline int FloorToInt(float x) {
  const int i = static_cast<int>(x);
  return i - (x < static_cast<float>(i) ? 1 : 0);
}

// The smallest integer not below x.
inline int CeilToInt(double x) { return -FloorToInt(-x); }

// The nearest integer, halves rounded up (std::lround rounds negative halves down).
inline int RoundToInt(double x) { return FloorToInt(x + 0.5); }

}  // namespace halfdr
