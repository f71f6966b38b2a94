// The chart scales to its values: nothing is drawn off its axis.

#include "halfdr/report/svg_chart.h"

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace halfdr {
namespace {

// The y coordinates of the polylines' points ("x,y x,y ...").
std::vector<double> PointYs(const std::string& svg) {
  std::vector<double> ys;
  const std::string key = "points=\"";
  for (std::size_t at = svg.find(key); at != std::string::npos; at = svg.find(key, at + 1)) {
    std::istringstream points(svg.substr(at + key.size(), svg.find('"', at + key.size()) - at - key.size()));
    std::string pair;
    while (points >> pair) ys.push_back(std::stod(pair.substr(pair.find(',') + 1)));
  }
  return ys;
}

// The number in the attribute of the first element that has it.
double Attribute(const std::string& svg, const std::string& name) {
  const std::size_t at = svg.find(" " + name + "=\"");
  return std::stod(svg.substr(at + name.size() + 3));
}

Chart Precision(std::optional<double> lo, std::optional<double> hi) {
  return {.title = "Precision", .x_label = "t (s)", .y_label = "", .x = {0, 1, 2, 3}, .x_text = {}, .markers = false,
          .y_min = lo, .y_max = hi, .series = {{"xtion", {0.76, 0.81, 0.87, 0.79}, "", ""}}};
}

TEST(SvgChartTest, ValuesBelowAGivenRangeWidenItInsteadOfLyingOnItsEdge) {
  for (const Chart& chart : {Precision({}, {}), Precision(0.9, 1.0)}) {
    const std::string svg = ChartSvg(chart);
    const std::vector<double> ys = PointYs(svg);
    ASSERT_EQ(ys.size(), 4u) << svg;
    // Four different values, four different heights, in their order.
    EXPECT_GT(ys[0], ys[1]);
    EXPECT_GT(ys[1], ys[2]);
    EXPECT_LT(ys[2], ys[3]);
    EXPECT_GT(ys[0], ys[3]);
    // Inside the plot (y 28 to 224), the lowest value above its bottom edge or on a tick.
    for (double y : ys) EXPECT_TRUE(y >= 28 && y <= 224) << y;
  }
  EXPECT_NE(ChartSvg(Precision({}, {})).find(">0.75</text>"), std::string::npos);
  EXPECT_NE(ChartSvg(Precision(0.9, 1.0)).find(">0.7</text>"), std::string::npos);
  // A range that holds the values is kept.
  const std::string kept = ChartSvg(Precision(0, 1));
  EXPECT_NE(kept.find(">0</text>"), std::string::npos);
  EXPECT_NE(kept.find(">1</text>"), std::string::npos);
}

TEST(SvgChartTest, AMissingValueBreaksTheLineAndTheLegendFitsItsNames) {
  Chart chart = Precision({}, {});
  chart.series[0].values = {0.8, NAN, 0.85, 0.9};
  chart.series[0].name = "a series with a rather long name for its legend";
  const std::string svg = ChartSvg(chart);
  EXPECT_EQ(PointYs(svg).size(), 3u);
  std::size_t lines = 0;
  for (std::size_t at = svg.find("<polyline"); at != std::string::npos; at = svg.find("<polyline", at + 1)) ++lines;
  EXPECT_EQ(lines, 2u);  // one before the gap, one after
  // 48 characters at about 6.3 px beside a 414 px plot.
  EXPECT_GT(Attribute(svg, "width"), 56 + 414 + 48 * 6.0);
}

TEST(SvgChartTest, SeriesWithoutAColorAreBlackAndGreyWithDashes) {
  Chart chart = Precision({}, {});
  chart.series = {{"a", {1, 2, 3, 4}, "", ""}, {"b", {2, 3, 4, 5}, "", ""}, {"c", {3, 4, 5, 6}, "", ""}};
  const std::string svg = ChartSvg(chart);
  EXPECT_NE(svg.find("stroke=\"#222222\""), std::string::npos);
  EXPECT_NE(svg.find("stroke=\"#8c8c8c\""), std::string::npos);
  EXPECT_NE(svg.find("stroke-dasharray=\"6 3\""), std::string::npos);
  for (const char* bright : {"#1a9a1a", "#d62020", "#2050d6"}) EXPECT_EQ(svg.find(bright), std::string::npos) << bright;
}

}  // namespace
}  // namespace halfdr
