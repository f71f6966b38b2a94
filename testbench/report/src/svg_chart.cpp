#include "halfdr/report/svg_chart.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <sstream>

#include "halfdr/common/format.h"
#include "halfdr/common/markup.h"
#include "halfdr/display/ticks.h"

namespace halfdr {

namespace {

// Series without a color of their own are drawn in black and grey, told apart by their
// dashes and marker shapes: the bright colors belong to the palette's classes
// (halfdr/display/palette.h) and mean the same thing on every page.
constexpr const char* kLineColors[] = {"#222222", "#8c8c8c"};
constexpr const char* kDashes[] = {"", "6 3", "2 3", "8 3 2 3"};

// A marker of shape 0 (circle), 1 (square), 2 (triangle) or 3 (diamond) centred at (x, y),
// the rest of its attributes and its contents given.
std::string Marker(int shape, double x, double y, const std::string& attributes, const std::string& contents) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(1);
  constexpr double r = 3.5;
  switch (shape % 4) {
    case 0:
      out << "<circle cx=\"" << x << "\" cy=\"" << y << "\" r=\"" << r << "\"";
      break;
    case 1:
      out << "<rect x=\"" << x - r << "\" y=\"" << y - r << "\" width=\"" << 2 * r << "\" height=\"" << 2 * r << "\"";
      break;
    case 2:
      out << "<polygon points=\"" << x << "," << y - r * 1.2 << " " << x - r * 1.1 << "," << y + r * 0.9 << " " << x + r * 1.1
          << "," << y + r * 0.9 << "\"";
      break;
    default:
      out << "<polygon points=\"" << x << "," << y - r * 1.3 << " " << x + r * 1.1 << "," << y << " " << x << "," << y + r * 1.3
          << " " << x - r * 1.1 << "," << y << "\"";
  }
  out << " " << attributes << ">" << contents << (shape % 4 == 0 ? "</circle>" : shape % 4 == 1 ? "</rect>" : "</polygon>");
  return out.str();
}

}  // namespace

std::string Html(const std::string& text) { return EscapeMarkup(text); }

std::string ChartSvg(const Chart& chart) {
  const bool to_scale = !chart.x.empty();
  const std::size_t n = to_scale ? chart.x.size() : chart.x_text.size();
  const bool rotate = !to_scale && n > 3;
  // The legend beside the plot is as wide as its longest name (about 6.3 px a character at
  // 11 px), and the plot as tall as the legend's lines.
  std::size_t longest = 0;
  for (const ChartSeries& s : chart.series) longest = std::max(longest, s.name.size());
  const double right = 44 + 6.3 * static_cast<double>(longest);
  const double plot_w = 414, left = 56, top = 28, bottom = rotate ? 56 : 36;
  const double plot_h = std::max(196.0, 16.0 * static_cast<double>(chart.series.size()) + 8);
  const double width = left + plot_w + right, height = top + plot_h + bottom;

  double lo = INFINITY, hi = -INFINITY;
  for (const ChartSeries& s : chart.series) {
    for (double v : s.values) {
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    }
  }
  // A given range is widened to the values outside it: nothing is drawn off scale.
  const bool fixed = chart.y_min && chart.y_max && lo >= *chart.y_min && hi <= *chart.y_max;
  const Ticks y = fixed ? RoundTicks(*chart.y_min, *chart.y_max, false)
                        : RoundTicks(chart.y_min ? std::min(lo, *chart.y_min) : lo, chart.y_max ? std::max(hi, *chart.y_max) : hi, true);
  const auto Y = [&](double v) { return top + (1 - (v - y.min) / (y.max - y.min)) * plot_h; };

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
    svg << "<text x=\"" << left - 6 << "\" y=\"" << Y(v) + 4 << "\" text-anchor=\"end\">" << TickLabel(v, y.step) << "</text>";
    svg << "<line x1=\"" << left << "\" x2=\"" << left + plot_w << "\" y1=\"" << Y(v) << "\" y2=\"" << Y(v)
        << "\" stroke=\"#eee\"/>";
  }
  const double label_y = top + plot_h + 14;
  if (to_scale) {
    const Ticks xt = RoundTicks(x_lo, x_hi, false);
    for (double v = std::ceil(xt.min / xt.step - 1e-9) * xt.step; v <= xt.max + xt.step * 1e-6; v += xt.step) {
      const double xc = left + 12 + (v - x_lo) / (x_hi - x_lo) * (plot_w - 24);
      svg << "<text x=\"" << xc << "\" y=\"" << label_y << "\" text-anchor=\"middle\">" << TickLabel(v, xt.step) << "</text>";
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
    const bool own = !series.color.empty();
    const std::string color = own ? series.color : kLineColors[s % std::size(kLineColors)];
    const std::string dash_array = own ? series.dash : kDashes[(s / std::size(kLineColors)) % std::size(kDashes)];
    const int shape = own ? 0 : static_cast<int>(s / std::size(kLineColors));
    const std::size_t count = std::min(n, series.values.size());
    const std::string dash = dash_array.empty() ? "" : " stroke-dasharray=\"" + dash_array + "\"";
    if (to_scale) {
      // One line per run of values; a missing value leaves a gap.
      for (std::size_t i = 0; i < count;) {
        while (i < count && !std::isfinite(series.values[i])) ++i;
        if (i == count) break;
        svg << "<polyline fill=\"none\" stroke-width=\"1.8\" stroke=\"" << color << "\"" << dash << " points=\"";
        for (; i < count && std::isfinite(series.values[i]); ++i) svg << X(i, s) << "," << Y(series.values[i]) << " ";
        svg << "\"/>";
      }
    }
    if (chart.markers || !to_scale) {
      for (std::size_t i = 0; i < count; ++i) {
        if (!std::isfinite(series.values[i])) continue;
        const std::string at = i < chart.x_text.size() ? chart.x_text[i] : FormatNumber(chart.x[i]);
        svg << Marker(shape, X(i, s), Y(series.values[i]), "fill=\"" + color + "\"",
                      "<title>" + Html(series.name) + ", " + Html(at) + ": " + FormatNumber(series.values[i]) + "</title>");
      }
    }
    const double ly = top + 12 + 16.0 * static_cast<double>(s);
    if (chart.markers || !to_scale) {
      svg << Marker(shape, left + plot_w + 19, ly, "fill=\"" + color + "\"", "");
    } else {
      svg << "<line x1=\"" << left + plot_w + 10 << "\" x2=\"" << left + plot_w + 28 << "\" y1=\"" << ly << "\" y2=\""
          << ly << "\" stroke=\"" << color << "\" stroke-width=\"2\"" << dash << "/>";
    }
    svg << "<text x=\"" << left + plot_w + 32 << "\" y=\"" << ly + 4 << "\">" << Html(series.name) << "</text>";
  }
  svg << "</svg>";
  return svg.str();
}

}  // namespace halfdr
