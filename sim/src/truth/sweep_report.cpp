#include "halfdr/sim/truth/sweep_report.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

#include "halfdr/common/csv.h"
#include "halfdr/common/error.h"
#include "halfdr/common/files.h"
#include "halfdr/eval/figure_text.h"
#include "halfdr/report/report.h"
#include "halfdr/report/svg_chart.h"

namespace halfdr::sim {

namespace {

namespace fs = std::filesystem;

// A figure as the tables show it: fractions to 4 digits, dB to 1; "exact" or "n/a"
// without a value (figure_text.h).
std::string Shown(const Figure& f, const FigureValue& figure) {
  if (!figure.defined()) return TableText(figure, 0);
  const double v = figure.value;
  char text[32];
  const bool db = f.column.find("psnr") != std::string::npos;
  const bool fraction = !db && std::abs(v) <= 1;
  std::snprintf(text, sizeof text, db ? "%.1f" : (fraction ? "%.4f" : "%.4g"), v);
  return text;
}


// Axis a's table (and by_<axis>.csv in dir), and its plots when it has more than one value.
void AxisSection(const std::vector<Result>& results, const std::vector<Figure>& figures,
                 const std::array<std::vector<std::string>, kNumAxes>& values, std::size_t a, const fs::path& dir,
                 std::ostringstream* out) {
  std::ostringstream& html = *out;
  const std::string key = kAxes[a].key;
  CsvRow header({key, "runs"});
  for (const Figure& f : figures) header.Text(f.column);
  std::string by = header.Line();
  html << "<h2>By " << Html(key) << "</h2><table><tr><th>" << Html(key) << "</th><th>runs</th>";
  for (const Figure& f : figures) html << "<th>" << Html(f.label) << "</th>";
  html << "</tr>";
  for (const std::string& value : values[a]) {
    CsvRow row;
    row.Text(value).Integer(MeanOf(results, figures[0], a, value).runs);
    html << "<tr><td>" << Html(value) << "</td><td>" << MeanOf(results, figures[0], a, value).runs << "</td>";
    for (const Figure& f : figures) {
      const Mean mean = MeanOf(results, f, a, value);
      row.Text(CsvText(mean.figure()));
      html << "<td>" << Shown(f, mean.figure()) << "</td>";
    }
    by += row.Line();
    html << "</tr>";
  }
  html << "</table><p><a href=\"by_" << key << ".csv\">by_" << key << ".csv</a></p>";
  WriteTextFile(dir / ("by_" + key + ".csv"), by);
  if (values[a].size() < 2) return;

  // One series per value of the first other axis that varies (sensor first), else one.
  std::optional<std::size_t> group;
  for (std::size_t b : {std::size_t{1}, std::size_t{3}, std::size_t{0}, std::size_t{2}, std::size_t{4}}) {
    if (b != a && values[b].size() > 1) {
      group = b;
      break;
    }
  }
  std::vector<double> x_number;
  for (const std::string& value : values[a]) {
    const auto it = std::find_if(results.begin(), results.end(), [&](const Result& r) { return r.axis[a] == value; });
    x_number.push_back(it->axis_number[a]);
  }
  for (const Figure& f : figures) {
    std::vector<ChartSeries> series;
    const std::vector<std::string> groups = group ? values[*group] : std::vector<std::string>{"all runs"};
    bool any = false;
    for (const std::string& g : groups) {
      ChartSeries s{group ? std::string(kAxes[*group].key) + " " + g : g, {}, {}, {}};
      for (const std::string& value : values[a]) {
        s.values.push_back(group ? MeanOf(results, f, a, value, group, g).value() : MeanOf(results, f, a, value).value());
        any = any || std::isfinite(s.values.back());
      }
      series.push_back(std::move(s));
    }
    if (!any) continue;
    html << ChartSvg({.title = f.label + " by " + key, .x_label = key, .y_label = {},
                      .x = kAxes[a].line ? x_number : std::vector<double>{}, .x_text = values[a], .markers = true,
                      .y_min = {}, .y_max = {}, .series = std::move(series)});
  }
}

// The table of every run.
void AllRunsTable(const std::vector<Result>& results, const std::vector<Figure>& figures, std::ostringstream* out) {
  std::ostringstream& html = *out;
  html << "<h2>All runs</h2><table><tr><th>run</th>";
  for (const Axis& axis : kAxes) html << "<th>" << axis.key << "</th>";
  html << "<th>frames</th><th>every</th>";
  for (const Figure& f : figures) html << "<th>" << Html(f.label) << "</th>";
  html << "</tr>";
  for (const Result& r : results) {
    html << "<tr><td>" << Html(r.run) << "</td>";
    for (const std::string& value : r.axis) html << "<td>" << Html(value) << "</td>";
    html << "<td>" << Html(r.frames) << "</td><td>" << Html(r.every) << "</td>";
    for (const Figure& f : figures) html << "<td>" << Shown(f, FigureOf(r.figures, f.path)) << "</td>";
    html << "</tr>";
  }
  html << "</table>";
}

}  // namespace

void WriteSweepReport(const std::vector<Result>& results, const std::vector<std::string>& files,
                      const std::filesystem::path& dir) {
  const std::vector<Figure> figures = ReportFigures(results);
  std::error_code error;
  fs::create_directories(dir, error);
  if (error) throw InputError(dir.string() + ": cannot create the report directory: " + error.message());
  WriteTextFile(dir / "results.csv", ResultsCsv(results, figures));

  std::ostringstream html;
  html << "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>halfdr sweep report</title>"
          "<style>body{font-family:sans-serif;max-width:1400px;margin:1em auto;padding:0 1em}"
          "table{border-collapse:collapse;margin-bottom:1em}td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}"
          "td:first-child{text-align:left}svg{margin:4px}</style></head><body>";
  html << "<h1>halfdr sweep report</h1>";
  html << "<p>" << results.size() << " runs from";
  for (const std::string& file : files) html << " " << Html(file);
  html << ". Each table row is the mean over the runs with that value, whatever the other axes; a figure that "
          "is undefined in a run (the PSNR of an exact cover, a recall with nothing to recover) is left out of its "
          "mean, and a perfect sensor runs at the first noise level and seed only, so compare rows by their run "
          "counts. PSNR means are means of the runs' dB values. All runs: <a href=\"results.csv\">results.csv</a>.</p>";

  // by_<axis>.csv and a table per axis; plots against the axes with more than one value.
  std::array<std::vector<std::string>, kNumAxes> values;
  for (std::size_t a = 0; a < kNumAxes; ++a) values[a] = AxisValues(results, a);
  for (std::size_t a = 0; a < kNumAxes; ++a) AxisSection(results, figures, values, a, dir, &html);
  AllRunsTable(results, figures, &html);
  html << "</body></html>\n";
  WriteTextFile(dir / "index.html", html.str());
}

}  // namespace halfdr::sim
