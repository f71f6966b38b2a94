#pragma once

// Round tick marks for an axis or a color bar: steps of 1, 2 or 5 times a power of ten.

#include <string>

namespace halfdr {

struct Ticks {
  double min = 0;
  double max = 1;
  double step = 0.25;
};

// Ticks for [lo, hi], about four steps; widened to whole steps when `widen`. A flat range
// gets a little room, a non-finite one becomes [0, 1].
Ticks RoundTicks(double lo, double hi, bool widen);

// A tick's text: the value with at most six significant digits, 0 without a sign.
std::string TickLabel(double value, double step);

}  // namespace halfdr
