#pragma once

// One chart for every page halfdr writes (the eval report, the sweep report): series of
// values against an x axis, as inline SVG. The x axis is either to scale (numbers; lines
// through the points) or categories (evenly spaced labels; points side by side).

#include <optional>
#include <string>
#include <vector>

namespace halfdr {

struct ChartSeries {
  std::string name;
  std::vector<double> values;  // one per x value; NaN for none
  std::string color;           // empty: the next color of the chart's palette
  std::string dash;            // SVG stroke-dasharray ("6 3"); empty: solid
};

struct Chart {
  std::string title;
  std::string x_label;
  std::string y_label;              // empty: none
  std::vector<double> x;            // to scale: the x values; empty: categories
  std::vector<std::string> x_text;  // categories' labels (and, to scale, the points' tooltips)
  bool markers = false;             // a dot with a tooltip at every value
  std::optional<double> y_min;      // unset: a round range around the values; set: the range,
  std::optional<double> y_max;      // widened to round values around any value outside it
  std::vector<ChartSeries> series;
};

// Text escaped for HTML and SVG (& < > ").
std::string Html(const std::string& text);

// The chart as an <svg> element.
std::string ChartSvg(const Chart& chart);

}  // namespace halfdr
