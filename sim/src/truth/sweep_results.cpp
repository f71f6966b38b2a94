#include "halfdr/sim/truth/sweep_results.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

#include "halfdr/common/csv.h"
#include "halfdr/common/format.h"
#include "halfdr/common/json_lines.h"
#include "halfdr/eval/figure_text.h"

namespace halfdr::sim {

std::vector<Figure> FixedFigures() {
  return {{"precision", "precision", {"precision"}},
          {"recall", "recall", {"recall"}},
          {"class_c_detection", "class-c detection", {"class_c_detection"}},
          {"psnr_pipeline_db", "cover PSNR, pipeline (dB)", {"psnr_db", "pipeline"}},
          {"psnr_past_only_db", "cover PSNR, past only (dB)", {"psnr_db", "past_only"}},
          {"psnr_homography_db", "cover PSNR, homography (dB)", {"psnr_db", "homography"}},
          {"psnr_inpaint_db", "cover PSNR, inpaint (dB)", {"psnr_db", "inpaint"}}};
}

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

FigureValue FigureOf(const nlohmann::json& figures, const std::vector<std::string>& path) {
  std::string dotted;
  for (const std::string& key : path) {
    if (!dotted.empty()) dotted += '.';
    dotted += key;
  }
  return LookUpFigure(figures, dotted);
}

double At(const nlohmann::json& j, const std::vector<std::string>& path) {
  const nlohmann::json* node = &j;
  for (const std::string& key : path) {
    if (!node->is_object() || !node->contains(key)) return NAN;
    node = &(*node)[key];
  }
  return node->is_number() ? node->get<double>() : NAN;
}

void ReadResults(const std::string& file, std::vector<Result>* results, ProblemList* problems, const Notify& notify) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    problems->Add(file + ": cannot open the file (does it exist?)");
    return;
  }
  const std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ForEachJsonLine(content, [&](const JsonLine& entry) {
    const std::string where = file + ":" + std::to_string(entry.number);
    const nlohmann::json& line = entry.value;
    if (line.is_discarded()) {
      if (!entry.terminated) {
        if (notify) notify(where + ": skipped a cut last line (a sweep still running or interrupted)");
      } else {
        problems->Add(where + ": not valid JSON; expected one halfdr sweep result per line");
      }
      return true;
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
      return true;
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
      return true;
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
    return true;
  });
}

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

Mean MeanOf(const std::vector<Result>& results, const Figure& f, std::size_t a, const std::string& value,
            std::optional<std::size_t> b, const std::string& group) {
  Mean mean;
  for (const Result& r : results) {
    if (r.axis[a] != value || (b && r.axis[*b] != group)) continue;
    ++mean.runs;
    const double v = At(r.figures, f.path);
    if (std::isfinite(v)) {
      mean.sum += v;
      ++mean.defined;
    } else if (FigureOf(r.figures, f.path).exact) {
      ++mean.exact;
    }
  }
  return mean;
}

std::vector<Result> ReadAllResults(const std::vector<std::string>& files, const Notify& notify) {
  std::vector<Result> results;
  ProblemList problems;
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (std::find(files.begin(), files.begin() + static_cast<std::ptrdiff_t>(i), files[i]) != files.begin() + static_cast<std::ptrdiff_t>(i)) {
      problems.Add(files[i] + ": given twice; give each results file once");
      continue;
    }
    ReadResults(files[i], &results, &problems, notify);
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

std::string ResultsCsv(const std::vector<Result>& results, const std::vector<Figure>& figures) {
  CsvRow header({"run"});
  for (const Axis& axis : kAxes) header.Text(axis.key);
  header.Text("frames").Text("every");
  for (const Figure& f : figures) header.Text(f.column);
  std::string csv = header.Line();
  for (const Result& r : results) {
    CsvRow row({r.run});
    for (const std::string& value : r.axis) row.Text(value);
    row.Text(r.frames).Text(r.every);
    for (const Figure& f : figures) row.Text(CsvText(FigureOf(r.figures, f.path)));
    csv += row.Line();
  }
  return csv;
}

}  // namespace halfdr::sim

namespace halfdr::sim {

nlohmann::json PooledEval(const std::vector<const Result*>& lines, const std::string& group, const std::string& sensor,
                          const std::string& mode) {
  // Each ratio's numerator, taken back from the ratio and its denominator (exact once
  // rounded: both are pixel counts), and the denominators, added over the lines.
  struct Ratio {
    const char* figure;
    const char* pixels;
    std::int64_t part = 0, whole = 0;
  };
  std::array<Ratio, 3> ratios = {{{"precision", "recovered_pixels"},
                                  {"recall", "recoverable_pixels"},
                                  {"class_c_detection", "class_c_pixels"}}};
  for (const Result* line : lines) {
    for (Ratio& r : ratios) {
      const double whole = At(line->figures, {r.pixels});
      if (!std::isfinite(whole)) {
        throw InputError(line->where + ": run \"" + line->run + "\" has no " + r.pixels + "; its " + r.figure +
                         " cannot be pooled (was it written by an older halfdr?)");
      }
      const double ratio = At(line->figures, {r.figure});
      r.whole += static_cast<std::int64_t>(std::llround(whole));
      if (whole > 0 && std::isfinite(ratio)) r.part += static_cast<std::int64_t>(std::llround(ratio * whole));
    }
  }
  nlohmann::json figures = {{"mode", mode}, {"runs", lines.size()}};
  for (const Ratio& r : ratios) {
    figures[r.pixels] = r.whole;
    if (r.whole > 0) {
      figures[r.figure] = static_cast<double>(r.part) / static_cast<double>(r.whole);
    } else {
      figures[r.figure] = nullptr;
      figures["absent"][r.figure] = std::string("no ") + r.pixels + " in the pooled runs";
    }
  }
  return {{"pool", group}, {"scene", group}, {"sensor", sensor}, {"runs", lines.size()}, {"modes", {{mode, figures}}}};
}

}  // namespace halfdr::sim
