#include "halfdr/report/report.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "halfdr/common/error.h"
#include "halfdr/common/csv.h"
#include "halfdr/common/files.h"
#include "halfdr/common/format.h"
#include "halfdr/display/palette.h"
#include "halfdr/eval/figure_text.h"
#include "halfdr/report/svg_chart.h"

namespace halfdr {

namespace {

std::string Base64(const std::vector<std::uint8_t>& bytes) {
  static const char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t a = bytes[i];
    const std::uint32_t b = i + 1 < bytes.size() ? bytes[i + 1] : 0;
    const std::uint32_t c = i + 2 < bytes.size() ? bytes[i + 2] : 0;
    const std::uint32_t triple = (a << 16) | (b << 8) | c;
    out += kAlphabet[(triple >> 18) & 63];
    out += kAlphabet[(triple >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(triple >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kAlphabet[triple & 63] : '=';
  }
  return out;
}

bool HasKey(const ColorKey& key) { return !key.title.empty() || !key.swatches.empty() || key.colormap >= 0; }

// The picture at half size, with its key at full size beside it.
std::string ImageTag(const ColoredMap& picture, const std::string& caption) {
  const bool map = HasKey(picture.key);
  ColoredMap half{cv::Mat(), picture.key};
  // A map's colors stay the palette's: no blending between classes.
  cv::resize(picture.bgr, half.bgr, {}, 0.5, 0.5, map ? cv::INTER_NEAREST : cv::INTER_AREA);
  std::vector<std::uint8_t> png;
  cv::imencode(".png", map ? WithKey(half) : half.bgr, png);
  return "<figure><img src=\"data:image/png;base64," + Base64(png) + "\" alt=\"" + Html(caption) + "\"><figcaption>" +
         Html(caption) + "</figcaption></figure>";
}

// A figure of a table with the reason of an undefined one as its tooltip.
std::string Cell(const nlohmann::json& figures, const std::string& path, int digits) {
  const FigureValue figure = LookUpFigure(figures, path);
  std::string cell = "<td";
  if (!figure.defined() && figures.contains("absent") && figures["absent"].contains(path)) {
    cell += " title=\"" + Html(figures["absent"][path].get<std::string>()) + "\"";
  }
  return cell + ">" + TableText(figure, digits) + "</td>";
}

// A run's fact as text: a string, a number, or "n/a".
std::string Fact(const nlohmann::json& eval, const char* key) {
  if (!eval.contains(key) || eval[key].is_null()) return "n/a";
  return eval[key].is_string() ? eval[key].get<std::string>() : eval[key].dump();
}

// The pipeline classes the report plots, in the palette's order and colors.
constexpr std::array<CoverClass, 6> kPlotted = {CoverClass::kOwnSide, CoverClass::kLeftFromRight, CoverClass::kRightFromLeft,
                                                CoverClass::kPast,    CoverClass::kStale,         CoverClass::kForeground};

std::string SwatchName(CoverClass c) {
  for (const Swatch& s : CoverClassSwatches()) {
    if (s.bgr == DisplayColor(c)) return s.name;
  }
  return ToString(c);
}

}  // namespace

namespace {

// Each figure along the orbit: the frames' times and, per "mode/figure" (or
// "baseline/psnr"), its values.
struct Series {
  std::vector<double> t;
  std::map<std::string, std::vector<double>> column;
};

// The per-frame CSV ("n/a" for an undefined figure, "inf" for an exact PSNR), and the
// series the charts draw.
Series WriteFrameCsv(const std::filesystem::path& dir, const nlohmann::json& eval) {
  std::string csv;
  const std::array<const char*, 7> kCsvFigures = {"precision",          "recall",           "class_c_detection",
                                                  "psnr_db.pipeline",   "psnr_db.past_only", "psnr_db.homography",
                                                  "psnr_db.inpaint"};
  csv = CsvRow({"frame", "t_s", "mode", "precision", "recall", "class_c_detection", "psnr_pipeline_db",
                "psnr_past_only_db", "psnr_homography_db", "psnr_inpaint_db", "green", "red", "blue", "yellow", "orange",
                "magenta"})
            .Line();
  Series series;
  std::vector<double>& t = series.t;
  std::map<std::string, std::vector<double>>& column = series.column;
  for (const nlohmann::json& f : eval["per_frame"]) {
    t.push_back(f.value("t_s", 0.0));
    bool baselines_done = false;
    for (const auto& [name, m] : f.items()) {
      if (!m.is_object() || name == "absent") continue;
      std::array<double, kPlotted.size()> classes{};
      double arm = 0;
      const nlohmann::json& confusion = m.contains("confusion") ? m["confusion"] : nlohmann::json();
      for (std::size_t k = 0; k < kPlotted.size(); ++k) {
        const char* key = ToString(kPlotted[k]);
        if (confusion.is_object() && confusion.contains(key)) {
          for (const auto& [truth, count] : confusion[key].items()) classes[k] += count.get<double>();
        }
        arm += classes[k];
      }
      CsvRow row;
      row.Integer(f["frame"].get<std::int64_t>()).Number(f.value("t_s", 0.0)).Text(name);
      for (const char* figure : kCsvFigures) row.Text(CsvText(LookUpFigure(m, figure)));
      for (double c : classes) row.Text(arm > 0 ? CsvText(c / arm) : "n/a");
      csv += row.Line();
      column[name + "/precision"].push_back(LookUpFigure(m, "precision").value);
      column[name + "/recall"].push_back(LookUpFigure(m, "recall").value);
      column[name + "/psnr"].push_back(LookUpFigure(m, "psnr_db.pipeline").value);
      if (!baselines_done) {  // the same for every mode
        for (const char* baseline : {"past_only", "homography", "inpaint"}) {
          column[std::string(baseline) + "/psnr"].push_back(LookUpFigure(m, std::string("psnr_db.") + baseline).value);
        }
        baselines_done = true;
      }
      for (std::size_t k = 0; k < kPlotted.size(); ++k) {
        column[name + "/class" + std::to_string(k)].push_back(arm > 0 ? classes[k] / arm : NAN);
      }
    }
  }
  WriteTextFile(dir / "per_frame.csv", csv);
  return series;
}

// The page's head, title, and what made these figures.
void WriteHead(const nlohmann::json& eval, const std::vector<std::string>& order, std::ostringstream& html) {
  html << "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>halfdr validation: " << Html(eval.value("scene", ""))
       << "</title><style>body{font-family:sans-serif;max-width:1400px;margin:1em auto;padding:0 1em}"
          "figure{display:inline-block;margin:4px;vertical-align:top}figcaption{font-size:12px;text-align:center}"
          "table{border-collapse:collapse;margin-bottom:1em}td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}"
          "th{background:#f4f4f4}td[title]{text-decoration:underline dotted}</style></head><body>";
  html << "<h1>halfdr validation: " << Html(eval.value("scene", "")) << "</h1>";

  // What made these figures.
  html << "<table><tr><th>scene</th><th>sensor</th><th>noise level</th><th>seed</th><th>frames</th><th>mode</th>"
          "<th>halfdr</th></tr><tr>";
  std::string modes;
  for (const std::string& name : order) modes += (modes.empty() ? "" : ", ") + name;
  html << "<td>" << Html(eval.contains("dataset") ? Fact(eval, "dataset") : Fact(eval, "scene")) << "</td>";
  for (const char* key : {"sensor", "noise_level", "seed", "frames"}) {
    const bool known = eval.contains(key) && !eval[key].is_null();
    html << "<td" << (!known && eval.contains("absent") && eval["absent"].contains(key)
                          ? " title=\"" + Html(eval["absent"][key].get<std::string>()) + "\""
                          : "")
         << ">" << Html(Fact(eval, key)) << "</td>";
  }
  const std::string commit = eval.contains("halfdr_commit") ? " (commit " + Fact(eval, "halfdr_commit") + ")" : "";
  html << "<td>" << Html(modes) << "</td><td>" << Html(Fact(eval, "halfdr_version") + commit) << "</td></tr></table>";
  html << "<p>A recovered pixel is correct when its depth is within half a pixel of disparity of the arm-free depth "
          "behind it and the camera it came from sees that point. n/a: the figure is undefined here (hover for why); "
          "exact: the cover equals the truth (an infinite PSNR).</p>";
}

// The summary: each mode's figures and the baselines'.
void WriteSummary(const nlohmann::json& eval, const std::vector<std::string>& order, std::ostringstream& html) {
  html << "<table><tr><th>method</th><th>precision</th><th>recall</th><th>class-c detection</th><th>cover PSNR (dB)</th>"
          "<th>color MAE</th></tr>";
  for (const std::string& name : order) {
    const nlohmann::json& m = eval["modes"][name];
    html << "<tr><td>" << Html(name) << "</td>" << Cell(m, "precision", 4) << Cell(m, "recall", 4)
         << Cell(m, "class_c_detection", 4) << Cell(m, "psnr_db.pipeline", 1) << Cell(m, "color_mae.pipeline", 2) << "</tr>";
  }
  for (const char* baseline : {"past_only", "homography", "inpaint"}) {
    html << "<tr><td>baseline: " << baseline << "</td><td></td><td></td><td></td>"
         << Cell(eval, std::string("psnr_db.") + baseline, 1) << Cell(eval, std::string("color_mae.") + baseline, 2) << "</tr>";
  }
  html << "</table>";
}

// The charts along the orbit: the pipeline's classes, precision and recall, the PSNRs.
void WriteCharts(const std::string& mode, const std::vector<std::string>& order, Series& along, std::ostringstream& html) {
  const std::vector<double>& t = along.t;
  std::map<std::string, std::vector<double>>& column = along.column;
  html << "<h2>Along the orbit</h2>";
  const auto chart = [&](const std::string& title, const std::string& y_label, std::vector<ChartSeries> series) {
    return ChartSvg({.title = title, .x_label = "t (s)", .y_label = y_label, .x = t, .x_text = {},
                     .markers = false, .y_min = {}, .y_max = {}, .series = std::move(series)});
  };
  std::vector<ChartSeries> classes;
  for (std::size_t k = 0; k < kPlotted.size(); ++k) {
    const std::vector<double>& values = column[mode + "/class" + std::to_string(k)];
    const bool any = std::any_of(values.begin(), values.end(), [](double v) { return v > 0; });
    if (any || k < 4) classes.push_back({SwatchName(kPlotted[k]), values, HexColor(DisplayColor(kPlotted[k])), ""});
  }
  html << chart("Pipeline classes (" + mode + ")", "fraction of arm pixels", classes);
  // Figures other than classes in black and grey: the palette's colors mean classes.
  std::vector<ChartSeries> quality;
  std::vector<ChartSeries> psnr;
  for (const std::string& name : order) {  // the pipeline's mode in black
    const std::string color = name == mode ? "#222222" : "#8c8c8c";
    quality.push_back({name + " precision", column[name + "/precision"], color, ""});
    quality.push_back({name + " recall", column[name + "/recall"], color, "6 3"});
    psnr.push_back({name, column[name + "/psnr"], color, ""});
  }
  html << chart("Precision and recall", "fraction", quality);
  psnr.push_back({"homography", column["homography/psnr"], "#222222", "6 3"});
  psnr.push_back({"inpaint", column["inpaint/psnr"], "#222222", "2 3"});
  // The past image is the memory's: its color.
  psnr.push_back({"past only", column["past_only/psnr"], HexColor(DisplayColor(CoverClass::kPast)), ""});
  html << chart("Cover PSNR per method (no point where a method is exact)", "dB", psnr);
}

}  // namespace

void WriteReport(const std::filesystem::path& dir, const nlohmann::json& eval, const std::vector<ReportFrame>& frames,
                 const std::string& video) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw InputError(dir.string() + ": cannot create the report directory: " + error.message());
  const std::string mode = eval.value("mode", "zero-crossing");
  // The pipeline's mode first.
  std::vector<std::string> order = {mode};
  for (const auto& [name, m] : eval["modes"].items()) {
    if (name != mode) order.push_back(name);
  }
  Series series = WriteFrameCsv(dir, eval);
  std::ostringstream html;
  WriteHead(eval, order, html);
  WriteSummary(eval, order, html);
  if (!video.empty()) {
    html << "<h2>The half-DR video (" << Html(mode) << ")</h2><video src=\"" << Html(video)
         << "\" controls loop muted playsinline width=\"640\"></video>";
  }
  WriteCharts(mode, order, series, html);
  html << "<h2>Chosen frames</h2>";
  for (const ReportFrame& f : frames) {
    html << "<h3>frame " << f.index << ", t = " << FormatFixed(f.t_s, 2) << " s</h3><div>";
    for (const auto& [caption, image] : f.images) html << ImageTag(image, caption);
    html << "</div>";
  }
  html << "<p>Per-frame figures: <a href=\"per_frame.csv\">per_frame.csv</a> (n/a: undefined; inf: an exact PSNR).</p>"
          "</body></html>\n";
  WriteTextFile(dir / "index.html", html.str());
}

}  // namespace halfdr
