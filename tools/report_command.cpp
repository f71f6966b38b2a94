// halfdr report: the results of one or more sweeps (halfdr sweep's JSON lines, e.g. one
// file per shard) as tables, CSV files and plots against each axis of the grid.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "halfdr/common/error.h"
#include "report.h"
#include "svg_chart.h"

namespace halfdr::cli {

namespace {

namespace fs = std::filesystem;

// The axes of a sweep grid, in its nesting order. The numeric ones sort by value, the
// others keep the order they first appear in; the noise level plots as lines (x to scale),
// the others as points (a seed is a name, not a quantity).
struct Axis {
  const char* key;
  bool numeric;
  bool line;
};
constexpr Axis kAxes[] = {{"scene", false, false}, {"sensor", false, false}, {"noise_level", true, true},
                          {"mode", false, false}, {"seed", true, false}};
constexpr std::size_t kNumAxes = std::size(kAxes);

// A figure the report averages: a column name and where it is in a line's "figures".
struct Figure {
  std::string column;
  std::string label;
  std::vector<std::string> path;
};

std::vector<Figure> FixedFigures() {
  return {{"precision", "precision", {"precision"}},
          {"recall", "recall", {"recall"}},
          {"class_c_detection", "class-c detection", {"class_c_detection"}},
          {"psnr_pipeline_db", "cover PSNR, pipeline (dB)", {"psnr_db", "pipeline"}},
          {"psnr_past_only_db", "cover PSNR, past only (dB)", {"psnr_db", "past_only"}},
          {"psnr_homography_db", "cover PSNR, homography (dB)", {"psnr_db", "homography"}},
          {"psnr_inpaint_db", "cover PSNR, inpaint (dB)", {"psnr_db", "inpaint"}}};
}

// The numeric (or undefined) leaves under j, as paths.
void Leaves(const nlohmann::json& j, std::vector<std::string>* path, std::vector<std::vector<std::string>>* out) {
  if (j.is_object()) {
    for (const auto& [key, value] : j.items()) {
      path->push_back(key);
      Leaves(value, path, out);
      path->pop_back();
    }
  } else if (j.is_number() || j.is_null()) {
    out->push_back(*path);
  }
}

// The value at path; NaN when absent, null (undefined, e.g. PSNR of an exact cover) or not a number.
double At(const nlohmann::json& j, const std::vector<std::string>& path) {
  const nlohmann::json* node = &j;
  for (const std::string& key : path) {
    if (!node->is_object() || !node->contains(key)) return NAN;
    node = &(*node)[key];
  }
  return node->is_number() ? node->get<double>() : NAN;
}

struct Result {
  std::string where;  // file:line
  std::string run;
  std::array<std::string, kNumAxes> axis;  // the value as text
  std::array<double, kNumAxes> axis_number{};
  std::string frames;
  std::string every;
  nlohmann::json figures;
};

// Reads the result lines of one sweep output. A last line without its newline that is not
// valid JSON is a run still being written (or interrupted): skipped with a warning.
void ReadResults(const std::string& file, std::vector<Result>* results, ProblemList* problems) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    problems->Add(file + ": cannot open the file (does it exist?)");
    return;
  }
  const std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t start = 0;
  for (int number = 1; start < content.size(); ++number) {
    const std::size_t end = content.find('\n', start);
    const bool terminated = end != std::string::npos;
    const std::string text = content.substr(start, terminated ? end - start : std::string::npos);
    start = terminated ? end + 1 : content.size();
    const std::string where = file + ":" + std::to_string(number);
    const nlohmann::json line = nlohmann::json::parse(text, nullptr, false);
    if (line.is_discarded()) {
      if (!terminated) {
        std::fprintf(stderr, "halfdr: warning: %s: skipped a cut last line (a sweep still running or interrupted)\n",
                     where.c_str());
      } else {
        problems->Add(where + ": not valid JSON; expected one halfdr sweep result per line");
      }
      continue;
    }
    std::vector<std::string> wrong;
    const auto need = [&](const char* key, bool ok, const char* what) {
      if (!line.contains(key)) {
        wrong.push_back("missing \"" + std::string(key) + "\" (" + what + ")");
      } else if (!ok) {
        wrong.push_back("\"" + std::string(key) + "\" (" + line[key].dump() + ") should be " + what);
      }
    };
    if (!line.is_object()) {
      problems->Add(where + ": expected a JSON object (a halfdr sweep result), found " + line.dump().substr(0, 40));
      continue;
    }
    const auto is = [&](const char* key, bool (nlohmann::json::*test)() const noexcept) {
      return line.contains(key) && (line[key].*test)();
    };
    need("run", is("run", &nlohmann::json::is_string), "a string");
    need("scene", is("scene", &nlohmann::json::is_string), "a string");
    need("sensor", is("sensor", &nlohmann::json::is_string), "a string");
    need("noise_level", is("noise_level", &nlohmann::json::is_number), "a number");
    need("mode", is("mode", &nlohmann::json::is_string), "a string");
    need("seed", is("seed", &nlohmann::json::is_number_unsigned), "an integer >= 0");
    need("figures", is("figures", &nlohmann::json::is_object), "an object");
    if (!wrong.empty()) {
      std::string message = where + ": not a halfdr sweep result: ";
      for (std::size_t i = 0; i < wrong.size(); ++i) message += (i > 0 ? ", " : "") + wrong[i];
      problems->Add(message);
      continue;
    }
    Result r;
    r.where = where;
    r.run = line["run"].get<std::string>();
    for (std::size_t a = 0; a < kNumAxes; ++a) {
      const nlohmann::json& value = line[kAxes[a].key];
      if (value.is_string()) {
        r.axis[a] = value.get<std::string>();
      } else if (value.is_number_unsigned()) {
        r.axis[a] = std::to_string(value.get<std::uint64_t>());
        r.axis_number[a] = value.get<double>();
      } else {
        r.axis[a] = FormatNumber(value.get<double>());
        r.axis_number[a] = value.get<double>();
      }
    }
    r.frames = line.contains("frames") && line["frames"].is_string() ? line["frames"].get<std::string>() : "";
    r.every = line.contains("every") ? line["every"].dump() : "";
    r.figures = line["figures"];
    results->push_back(std::move(r));
  }
}

// The distinct values of axis a, in order.
std::vector<std::string> AxisValues(const std::vector<Result>& results, std::size_t a) {
  std::vector<std::string> values;
  std::map<std::string, double> number;
  for (const Result& r : results) {
    if (std::find(values.begin(), values.end(), r.axis[a]) == values.end()) values.push_back(r.axis[a]);
    number[r.axis[a]] = r.axis_number[a];
  }
  if (kAxes[a].numeric) {
    std::stable_sort(values.begin(), values.end(), [&](const std::string& x, const std::string& y) { return number[x] < number[y]; });
  }
  return values;
}

struct Mean {
  int runs = 0;     // runs with this value
  int defined = 0;  // of them, runs where the figure is defined
  double sum = 0;
  double value() const { return defined > 0 ? sum / defined : NAN; }
};

// The mean of figure f over the runs whose axis a has `value` (and axis b `group`, when given).
Mean MeanOf(const std::vector<Result>& results, const Figure& f, std::size_t a, const std::string& value,
            std::optional<std::size_t> b = std::nullopt, const std::string& group = "") {
  Mean mean;
  for (const Result& r : results) {
    if (r.axis[a] != value || (b && r.axis[*b] != group)) continue;
    ++mean.runs;
    const double v = At(r.figures, f.path);
    if (std::isfinite(v)) {
      mean.sum += v;
      ++mean.defined;
    }
  }
  return mean;
}

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string CsvNumber(double v) {
  if (!std::isfinite(v)) return "";
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", v);
  return text;
}

// A figure as the tables show it: fractions to 4 digits, dB to 1.
std::string Shown(const Figure& f, double v) {
  if (!std::isfinite(v)) return "n/a";
  char text[32];
  const bool db = f.column.find("psnr") != std::string::npos;
  const bool fraction = !db && std::abs(v) <= 1;
  std::snprintf(text, sizeof text, db ? "%.1f" : (fraction ? "%.4f" : "%.4g"), v);
  return text;
}

void WriteFile(const fs::path& path, const std::string& text) {
  std::ofstream file(path, std::ios::binary);
  if (!file) throw InputError(path.string() + ": cannot write the file");
  file << text;
  if (!file) throw InputError(path.string() + ": cannot write the file (disk full?)");
}

// Every run of the results files; a file or a run given twice is a problem.
std::vector<Result> ReadAllResults(const std::vector<std::string>& files) {
  std::vector<Result> results;
  ProblemList problems;
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (std::find(files.begin(), files.begin() + static_cast<std::ptrdiff_t>(i), files[i]) != files.begin() + static_cast<std::ptrdiff_t>(i)) {
      problems.Add(files[i] + ": given twice; give each results file once");
      continue;
    }
    ReadResults(files[i], &results, &problems);
  }
  // One run twice (a file given twice, shards that overlap) would count twice in the means.
  std::map<std::string, std::string> seen;
  for (const Result& r : results) {
    const auto [it, inserted] = seen.emplace(r.run, r.where);
    if (!inserted) problems.Add(r.where + ": run \"" + r.run + "\" is also at " + it->second + "; give each run once");
  }
  problems.ThrowIfAny();
  if (results.empty()) {
    std::string names;
    for (const std::string& file : files) names += (names.empty() ? "" : ", ") + file;
    throw InputError("report: no runs in " + names + "; nothing to report");
  }
  return results;
}

// The figures: the fixed ones, then every number under "changed" in any run.
std::vector<Figure> ReportFigures(const std::vector<Result>& results) {
  std::vector<Figure> figures = FixedFigures();
  std::vector<std::vector<std::string>> changed;
  for (const Result& r : results) {
    if (!r.figures.contains("changed")) continue;
    std::vector<std::vector<std::string>> leaves;
    std::vector<std::string> path = {"changed"};
    Leaves(r.figures["changed"], &path, &leaves);
    for (const auto& leaf : leaves) {
      if (std::find(changed.begin(), changed.end(), leaf) == changed.end()) changed.push_back(leaf);
    }
  }
  for (const auto& leaf : changed) {
    std::string column, label;
    for (std::size_t i = 0; i < leaf.size(); ++i) {
      column += (i > 0 ? "_" : "") + leaf[i];
      label += (i > 0 ? "." : "") + leaf[i];
    }
    figures.push_back({column, label, leaf});
  }
  return figures;
}

// results.csv: one row per run.
std::string ResultsCsv(const std::vector<Result>& results, const std::vector<Figure>& figures) {
  std::ostringstream csv;
  csv << "run";
  for (const Axis& axis : kAxes) csv << "," << axis.key;
  csv << ",frames,every";
  for (const Figure& f : figures) csv << "," << f.column;
  csv << "\n";
  for (const Result& r : results) {
    csv << CsvField(r.run);
    for (const std::string& value : r.axis) csv << "," << CsvField(value);
    csv << "," << CsvField(r.frames) << "," << CsvField(r.every);
    for (const Figure& f : figures) csv << "," << CsvNumber(At(r.figures, f.path));
    csv << "\n";
  }
  return csv.str();
}

// Axis a's table (and by_<axis>.csv in dir), and its plots when it has more than one value.
void AxisSection(const std::vector<Result>& results, const std::vector<Figure>& figures,
                 const std::array<std::vector<std::string>, kNumAxes>& values, std::size_t a, const fs::path& dir,
                 std::ostringstream* out) {
  std::ostringstream& html = *out;
  const std::string key = kAxes[a].key;
  std::ostringstream by;
  by << key << ",runs";
  for (const Figure& f : figures) by << "," << f.column;
  by << "\n";
  html << "<h2>By " << Html(key) << "</h2><table><tr><th>" << Html(key) << "</th><th>runs</th>";
  for (const Figure& f : figures) html << "<th>" << Html(f.label) << "</th>";
  html << "</tr>";
  for (const std::string& value : values[a]) {
    by << CsvField(value) << "," << MeanOf(results, figures[0], a, value).runs;
    html << "<tr><td>" << Html(value) << "</td><td>" << MeanOf(results, figures[0], a, value).runs << "</td>";
    for (const Figure& f : figures) {
      const Mean mean = MeanOf(results, f, a, value);
      by << "," << CsvNumber(mean.value());
      html << "<td>" << Shown(f, mean.value()) << "</td>";
    }
    by << "\n";
    html << "</tr>";
  }
  html << "</table><p><a href=\"by_" << key << ".csv\">by_" << key << ".csv</a></p>";
  WriteFile(dir / ("by_" + key + ".csv"), by.str());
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
      ChartSeries s{group ? std::string(kAxes[*group].key) + " " + g : g, {}, {}};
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
    for (const Figure& f : figures) html << "<td>" << Shown(f, At(r.figures, f.path)) << "</td>";
    html << "</tr>";
  }
  html << "</table>";
}

void RunReport(const std::vector<std::string>& files, const std::string& out_dir) {
  const std::vector<Result> results = ReadAllResults(files);
  const std::vector<Figure> figures = ReportFigures(results);
  std::error_code error;
  fs::create_directories(out_dir, error);
  if (error) throw InputError(out_dir + ": cannot create the report directory: " + error.message());
  const fs::path dir(out_dir);
  WriteFile(dir / "results.csv", ResultsCsv(results, figures));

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
  WriteFile(dir / "index.html", html.str());

  std::printf("report: %zu run%s from %zu file(s); values per axis:", results.size(), results.size() == 1 ? "" : "s",
              files.size());
  for (std::size_t a = 0; a < kNumAxes; ++a) std::printf("%s %s %zu", a > 0 ? "," : "", kAxes[a].key, values[a].size());
  std::printf("\nwrote %s/index.html, results.csv and by_<axis>.csv\n", out_dir.c_str());
}

}  // namespace

void AddReportCommand(CLI::App& app) {
  struct Options {
    std::vector<std::string> results;
    std::string out;
  };
  auto options = std::make_shared<Options>();
  CLI::App* report = app.add_subcommand(
      "report", "Tables, CSV files and plots of halfdr sweep results (one or more files, e.g. one per shard)");
  report->add_option("results", options->results, "Sweep results files (JSON lines)")->required();
  report->add_option("--out", options->out, "Output directory: index.html, results.csv, by_<axis>.csv")->required();
  report->callback([options] { RunReport(options->results, options->out); });
}

}  // namespace halfdr::cli
