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

namespace {

// Where everything of a chart goes: the plot's box, the legend's width, the y ticks and the
// maps from values to the page.
struct ChartLayout {
  explicit ChartLayout(const Chart& chart)
      : to_scale(!chart.x.empty()), n(to_scale ? chart.x.size() : chart.x_text.size()), rotate(!to_scale && n > 3),
        num_series(chart.series.size()), chart_(chart) {
    // The legend beside the plot is as wide as its longest name (about 6.3 px a character at
    // 11 px), and the plot as tall as the legend's lines.
    std::size_t longest = 0;
    for (const ChartSeries& s : chart.series) longest = std::max(longest, s.name.size());
    right = 44 + 6.3 * static_cast<double>(longest);
    bottom = rotate ? 56 : 36;
    plot_h = std::max(196.0, 16.0 * static_cast<double>(chart.series.size()) + 8);
    width = left + plot_w + right;
    height = top + plot_h + bottom;
    double lo = INFINITY, hi = -INFINITY;
    for (const ChartSeries& s : chart.series) {
      for (double v : s.values) {
        if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
      }
    }
    // A given range is widened to the values outside it: nothing is drawn off scale.
    const bool fixed = chart.y_min && chart.y_max && lo >= *chart.y_min && hi <= *chart.y_max;
    y = fixed ? RoundTicks(*chart.y_min, *chart.y_max, false)
              : RoundTicks(chart.y_min ? std::min(lo, *chart.y_min) : lo, chart.y_max ? std::max(hi, *chart.y_max) : hi, true);
    x_lo = to_scale ? chart.x.front() : 0;
    x_hi = to_scale && chart.x.back() > x_lo ? chart.x.back() : x_lo + 1;
  }

  double Y(double v) const { return top + (1 - (v - y.min) / (y.max - y.min)) * plot_h; }
  double X(std::size_t i, std::size_t s) const {
    if (to_scale) return left + 12 + (chart_.x[i] - x_lo) / (x_hi - x_lo) * (plot_w - 24);
    // Categories evenly spaced; the series side by side within one.
    const double slot = plot_w / static_cast<double>(n);
    const double spread = std::min(slot * 0.6, 12.0 * static_cast<double>(num_series));
    const double offset =
        num_series > 1 ? (static_cast<double>(s) / static_cast<double>(num_series - 1) - 0.5) * spread : 0;
    return left + slot * (static_cast<double>(i) + 0.5) + offset;
  }

  const bool to_scale;
  const std::size_t n;
  const bool rotate;
  const std::size_t num_series;
  const double plot_w = 414, left = 56, top = 28;
  double right = 0, bottom = 0, plot_h = 0, width = 0, height = 0;
  Ticks y;
  double x_lo = 0, x_hi = 1;

 private:
  const Chart& chart_;
};

// The title, the plot's box, the ticks and the axis labels.
void DrawAxes(const Chart& chart, const ChartLayout& l, std::ostringstream& svg) {
  svg << "<text x=\"" << l.left << "\" y=\"16\" font-size=\"13\" font-weight=\"bold\">" << Html(chart.title) << "</text>";
  svg << "<rect x=\"" << l.left << "\" y=\"" << l.top << "\" width=\"" << l.plot_w << "\" height=\"" << l.plot_h
      << "\" fill=\"none\" stroke=\"#999\"/>";
  const Ticks& y = l.y;
  for (double v = y.min; v <= y.max + y.step * 1e-6; v += y.step) {
    svg << "<text x=\"" << l.left - 6 << "\" y=\"" << l.Y(v) + 4 << "\" text-anchor=\"end\">" << TickLabel(v, y.step) << "</text>";
    svg << "<line x1=\"" << l.left << "\" x2=\"" << l.left + l.plot_w << "\" y1=\"" << l.Y(v) << "\" y2=\"" << l.Y(v)
        << "\" stroke=\"#eee\"/>";
  }
  const double label_y = l.top + l.plot_h + 14;
  if (l.to_scale) {
    const Ticks xt = RoundTicks(l.x_lo, l.x_hi, false);
    for (double v = std::ceil(xt.min / xt.step - 1e-9) * xt.step; v <= xt.max + xt.step * 1e-6; v += xt.step) {
      const double xc = l.left + 12 + (v - l.x_lo) / (l.x_hi - l.x_lo) * (l.plot_w - 24);
      svg << "<text x=\"" << xc << "\" y=\"" << label_y << "\" text-anchor=\"middle\">" << TickLabel(v, xt.step) << "</text>";
    }
  } else {
    for (std::size_t i = 0; i < l.n; ++i) {
      const double xc = l.left + l.plot_w / static_cast<double>(l.n) * (static_cast<double>(i) + 0.5);
      const std::string& full = chart.x_text[i];
      const std::string text = full.size() > 28 ? "..." + full.substr(full.size() - 25) : full;
      svg << "<text x=\"" << xc << "\" y=\"" << label_y << "\" text-anchor=\"" << (l.rotate ? "end" : "middle") << "\"";
      if (l.rotate) svg << " transform=\"rotate(-20 " << xc << " " << label_y << ")\"";
      svg << ">" << Html(text) << "</text>";
    }
  }
  svg << "<text x=\"" << l.left + l.plot_w / 2 << "\" y=\"" << l.height - 4 << "\" text-anchor=\"middle\">"
      << Html(chart.x_label) << "</text>";
  if (!chart.y_label.empty()) {
    svg << "<text x=\"12\" y=\"" << l.top + l.plot_h / 2 << "\" transform=\"rotate(-90 12 " << l.top + l.plot_h / 2
        << ")\" text-anchor=\"middle\">" << Html(chart.y_label) << "</text>";
  }
}

// Series s: its lines or markers, and its line of the legend.
void DrawSeries(const Chart& chart, const ChartLayout& l, std::size_t s, std::ostringstream& svg) {
  const ChartSeries& series = chart.series[s];
  const bool own = !series.color.empty();
  const std::string color = own ? series.color : kLineColors[s % std::size(kLineColors)];
  const std::string dash_array = own ? series.dash : kDashes[(s / std::size(kLineColors)) % std::size(kDashes)];
  const int shape = own ? 0 : static_cast<int>(s / std::size(kLineColors));
  const std::size_t count = std::min(l.n, series.values.size());
  const std::string dash = dash_array.empty() ? "" : " stroke-dasharray=\"" + dash_array + "\"";
  if (l.to_scale) {
    // One line per run of values; a missing value leaves a gap.
    for (std::size_t i = 0; i < count;) {
      while (i < count && !std::isfinite(series.values[i])) ++i;
      if (i == count) break;
      svg << "<polyline fill=\"none\" stroke-width=\"1.8\" stroke=\"" << color << "\"" << dash << " points=\"";
      for (; i < count && std::isfinite(series.values[i]); ++i) svg << l.X(i, s) << "," << l.Y(series.values[i]) << " ";
      svg << "\"/>";
    }
  }
  if (chart.markers || !l.to_scale) {
    for (std::size_t i = 0; i < count; ++i) {
      if (!std::isfinite(series.values[i])) continue;
      const std::string at = i < chart.x_text.size() ? chart.x_text[i] : FormatNumber(chart.x[i]);
      svg << Marker(shape, l.X(i, s), l.Y(series.values[i]), "fill=\"" + color + "\"",
                    "<title>" + Html(series.name) + ", " + Html(at) + ": " + FormatNumber(series.values[i]) + "</title>");
    }
  }
  const double ly = l.top + 12 + 16.0 * static_cast<double>(s);
  if (chart.markers || !l.to_scale) {
    svg << Marker(shape, l.left + l.plot_w + 19, ly, "fill=\"" + color + "\"", "");
  } else {
    svg << "<line x1=\"" << l.left + l.plot_w + 10 << "\" x2=\"" << l.left + l.plot_w + 28 << "\" y1=\"" << ly << "\" y2=\""
        << ly << "\" stroke=\"" << color << "\" stroke-width=\"2\"" << dash << "/>";
  }
  svg << "<text x=\"" << l.left + l.plot_w + 32 << "\" y=\"" << ly + 4 << "\">" << Html(series.name) << "</text>";
}

}  // namespace

std::string ChartSvg(const Chart& chart) {
  const ChartLayout layout(chart);
  std::ostringstream svg;
  svg.setf(std::ios::fixed);
  svg.precision(1);
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << layout.width << "\" height=\"" << layout.height
      << "\" font-family=\"sans-serif\" font-size=\"11\">";
  DrawAxes(chart, layout, svg);
  for (std::size_t s = 0; s < layout.num_series; ++s) DrawSeries(chart, layout, s, svg);
  svg << "</svg>";
  return svg.str();
}

}  // namespace halfdr
