#include "halfdr/display/ticks.h"

#include <algorithm>
#include <cmath>

#include "halfdr/common/format.h"

namespace halfdr {

namespace {

// A round step near range / 4.
double NiceStep(double range) {
  const double raw = range / 4;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * power >= raw * (1 - 1e-9)) return m * power;
  }
  return 10 * power;
}

}  // namespace

Ticks RoundTicks(double lo, double hi, bool widen) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) lo = 0, hi = 1;
  if (lo > hi) std::swap(lo, hi);
  if (hi - lo < 1e-9 * std::max(1.0, std::abs(hi))) {
    const double pad = std::abs(hi) > 0 ? std::abs(hi) * 0.01 : 0.01;
    lo -= pad, hi += pad;
  }
  Ticks ticks;
  ticks.step = NiceStep(hi - lo);
  ticks.min = widen ? std::floor(lo / ticks.step) * ticks.step : lo;
  ticks.max = widen ? std::ceil(hi / ticks.step) * ticks.step : hi;
  return ticks;
}

std::string TickLabel(double value, double step) { return FormatNumber(std::abs(value) < step * 1e-6 ? 0.0 : value, 6); }

}  // namespace halfdr
