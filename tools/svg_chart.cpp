#include "svg_chart.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <sstream>

#include "halfdr/common/format.h"

namespace halfdr::cli {

namespace {

constexpr const char* kPalette[] = {"#1a9a1a", "#d62020", "#2050d6", "#8a2be2", "#d6b400", "#777", "#e67e22", "#16a085"};

// A round step near range / 4: 1, 2 or 5 times a power of ten.
double NiceStep(double range) {
  const double raw = range / 4;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * power >= raw * (1 - 1e-9)) return m * power;
  }
  return 10 * power;
}

// [lo, hi] widened to whole steps; a flat range gets a little room.
struct Ticks {
  double min = 0;
  double max = 1;
  double step = 0.25;
};

Ticks RoundTicks(double lo, double hi, bool widen) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) lo = 0, hi = 1;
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

std::string Label(double v, double step) { return FormatNumber(std::abs(v) < step * 1e-6 ? 0.0 : v, 6); }

}  // namespace

std::string Html(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string ChartSvg(const Chart& chart) {
  const bool to_scale = !chart.x.empty();
  const std::size_t n = to_scale ? chart.x.size() : chart.x_text.size();
  const bool rotate = !to_scale && n > 3;
  const double width = 640, height = rotate ? 280 : 260, left = 56, right = 170, top = 28, bottom = rotate ? 56 : 36;
  const double plot_w = width - left - right, plot_h = height - top - bottom;

  double lo = INFINITY, hi = -INFINITY;
  for (const ChartSeries& s : chart.series) {
    for (double v : s.values) {
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    }
  }
  const bool fixed = chart.y_min && chart.y_max;
  const Ticks y = fixed ? RoundTicks(*chart.y_min, *chart.y_max, false) : RoundTicks(lo, hi, true);
  const auto Y = [&](double v) { return top + (1 - (std::clamp(v, y.min, y.max) - y.min) / (y.max - y.min)) * plot_h; };

  const double x_lo = to_scale ? chart.x.front() : 0;
  const double x_hi = to_scale && chart.x.back() > x_lo ? chart.x.back() : x_lo + 1;
  const std::size_t num_series = chart.series.size();
  const auto X = [&](std::size_t i, std::size_t s) {
    if (to_scale) return left + 12 + (chart.x[i] - x_lo) / (x_hi - x_lo) * (plot_w - 24);
    // Categories evenly spaced; the series side by side within one.
    const double slot = plot_w / static_cast<double>(n);
    const double spread = std::min(slot * 0.6, 12.0 * static_cast<double>(num_series));
    const double offset =
        num_series > 1 ? (static_cast<double>(s) / static_cast<double>(num_series - 1) - 0.5) * spread : 0;
    return left + slot * (static_cast<double>(i) + 0.5) + offset;
  };

  std::ostringstream svg;
  svg.setf(std::ios::fixed);
  svg.precision(1);
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
      << "\" font-family=\"sans-serif\" font-size=\"11\">";
  svg << "<text x=\"" << left << "\" y=\"16\" font-size=\"13\" font-weight=\"bold\">" << Html(chart.title) << "</text>";
  svg << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << plot_w << "\" height=\"" << plot_h
      << "\" fill=\"none\" stroke=\"#999\"/>";
  for (double v = y.min; v <= y.max + y.step * 1e-6; v += y.step) {
    svg << "<text x=\"" << left - 6 << "\" y=\"" << Y(v) + 4 << "\" text-anchor=\"end\">" << Label(v, y.step) << "</text>";
    svg << "<line x1=\"" << left << "\" x2=\"" << left + plot_w << "\" y1=\"" << Y(v) << "\" y2=\"" << Y(v)
        << "\" stroke=\"#eee\"/>";
  }
  const double label_y = top + plot_h + 14;
  if (to_scale) {
    const Ticks xt = RoundTicks(x_lo, x_hi, false);
    for (double v = std::ceil(xt.min / xt.step - 1e-9) * xt.step; v <= xt.max + xt.step * 1e-6; v += xt.step) {
      const double xc = left + 12 + (v - x_lo) / (x_hi - x_lo) * (plot_w - 24);
      svg << "<text x=\"" << xc << "\" y=\"" << label_y << "\" text-anchor=\"middle\">" << Label(v, xt.step) << "</text>";
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      const double xc = left + plot_w / static_cast<double>(n) * (static_cast<double>(i) + 0.5);
      const std::string& full = chart.x_text[i];
      const std::string text = full.size() > 28 ? "..." + full.substr(full.size() - 25) : full;
      svg << "<text x=\"" << xc << "\" y=\"" << label_y << "\" text-anchor=\"" << (rotate ? "end" : "middle") << "\"";
      if (rotate) svg << " transform=\"rotate(-20 " << xc << " " << label_y << ")\"";
      svg << ">" << Html(text) << "</text>";
    }
  }
  svg << "<text x=\"" << left + plot_w / 2 << "\" y=\"" << height - 4 << "\" text-anchor=\"middle\">"
      << Html(chart.x_label) << "</text>";
  if (!chart.y_label.empty()) {
    svg << "<text x=\"12\" y=\"" << top + plot_h / 2 << "\" transform=\"rotate(-90 12 " << top + plot_h / 2
        << ")\" text-anchor=\"middle\">" << Html(chart.y_label) << "</text>";
  }

  for (std::size_t s = 0; s < num_series; ++s) {
    const ChartSeries& series = chart.series[s];
    const std::string color = series.color.empty() ? kPalette[s % std::size(kPalette)] : series.color;
    const std::size_t count = std::min(n, series.values.size());
    if (to_scale) {
      svg << "<polyline fill=\"none\" stroke-width=\"1.8\" stroke=\"" << color << "\" points=\"";
      for (std::size_t i = 0; i < count; ++i) {
        if (std::isfinite(series.values[i])) svg << X(i, s) << "," << Y(series.values[i]) << " ";
      }
      svg << "\"/>";
    }
    if (chart.markers || !to_scale) {
      for (std::size_t i = 0; i < count; ++i) {
        if (!std::isfinite(series.values[i])) continue;
        const std::string at = i < chart.x_text.size() ? chart.x_text[i] : FormatNumber(chart.x[i]);
        svg << "<circle cx=\"" << X(i, s) << "\" cy=\"" << Y(series.values[i]) << "\" r=\"3.5\" fill=\"" << color
            << "\"><title>" << Html(series.name) << ", " << Html(at) << ": " << FormatNumber(series.values[i])
            << "</title></circle>";
      }
    }
    const double ly = top + 12 + 16.0 * static_cast<double>(s);
    if (chart.markers || !to_scale) {
      svg << "<circle cx=\"" << left + plot_w + 19 << "\" cy=\"" << ly << "\" r=\"3.5\" fill=\"" << color << "\"/>";
    } else {
      svg << "<line x1=\"" << left + plot_w + 10 << "\" x2=\"" << left + plot_w + 28 << "\" y1=\"" << ly << "\" y2=\""
          << ly << "\" stroke=\"" << color << "\" stroke-width=\"2\"/>";
    }
    svg << "<text x=\"" << left + plot_w + 32 << "\" y=\"" << ly + 4 << "\">" << Html(series.name) << "</text>";
  }
  svg << "</svg>";
  return svg.str();
}

}  // namespace halfdr::cli
