#include "report.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "halfdr/common/error.h"
#include "svg_chart.h"

namespace halfdr::cli {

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

std::string ImageTag(const cv::Mat& bgr, const std::string& caption) {
  cv::Mat half;
  cv::resize(bgr, half, {}, 0.5, 0.5, cv::INTER_AREA);
  std::vector<std::uint8_t> png;
  cv::imencode(".png", half, png);
  return "<figure><img src=\"data:image/png;base64," + Base64(png) + "\" alt=\"" + caption + "\"><figcaption>" +
         caption + "</figcaption></figure>";
}

double Get(const nlohmann::json& j, std::initializer_list<const char*> path) {
  const nlohmann::json* node = &j;
  for (const char* key : path) {
    if (!node->contains(key)) return NAN;
    node = &(*node)[key];
  }
  return node->is_number() ? node->get<double>() : NAN;
}

// A figure of the tables; "n/a" where there is none.
std::string Fixed(double v, int digits) { return std::isfinite(v) ? FormatFixed(v, digits) : "n/a"; }

}  // namespace

cv::Mat ErrorHeatMap(const cv::Mat& cover_bgr, const cv::Mat& truth_bgr, const cv::Mat& mask) {
  cv::Mat difference;
  cv::absdiff(cover_bgr, truth_bgr, difference);
  cv::Mat gray;
  cv::transform(difference, gray, cv::Matx13f(1.0f / 3, 1.0f / 3, 1.0f / 3));
  // 64 levels of error and more saturate the color map.
  cv::Mat scaled;
  gray.convertTo(scaled, CV_8U, 4.0);
  cv::Mat heat;
  cv::applyColorMap(scaled, heat, cv::COLORMAP_INFERNO);
  heat.setTo(cv::Scalar(0, 0, 0), mask == 0);
  return heat;
}

cv::Mat AgeMap(const cv::Mat& age_s) {
  cv::Mat level(age_s.size(), CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < age_s.rows; ++v) {
    const float* age = age_s.ptr<float>(v);
    auto* out = level.ptr<std::uint8_t>(v);
    for (int u = 0; u < age_s.cols; ++u) {
      if (age[u] >= 0 && std::isfinite(age[u])) {
        out[u] = static_cast<std::uint8_t>(std::lround(255.0 * std::min(1.0, age[u] / kAgeMapFullScale_s)));
      }
    }
  }
  cv::Mat map;
  cv::applyColorMap(level, map, cv::COLORMAP_VIRIDIS);
  map.setTo(cv::Scalar(0, 0, 0), age_s < 0);
  map.setTo(cv::Scalar(255, 255, 255), age_s == std::numeric_limits<float>::infinity());
  return map;
}

void WriteReport(const std::filesystem::path& dir, const nlohmann::json& eval, const std::vector<ReportFrame>& frames) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw InputError(dir.string() + ": cannot create the report directory: " + error.message());
  const std::string mode = eval.value("mode", "zero-crossing");

  // The per-frame CSV.
  std::ofstream csv(dir / "per_frame.csv");
  if (!csv) throw InputError((dir / "per_frame.csv").string() + ": cannot write the file");
  csv << "frame,t_s,mode,precision,recall,class_c_detection,psnr_pipeline_db,psnr_past_only_db,psnr_homography_db,"
         "psnr_inpaint_db,green,red,blue,yellow,orange\n";
  std::vector<double> t;
  std::map<std::string, std::vector<double>> column;
  for (const nlohmann::json& f : eval["per_frame"]) {
    t.push_back(f.value("t_s", 0.0));
    for (const auto& [name, m] : f.items()) {
      if (!m.is_object()) continue;
      double arm = 0;
      std::array<double, 5> classes{};
      const char* names[5] = {"green_own_side", "red_left_half_from_right", "blue_right_half_from_left", "yellow_past_image",
                              "orange_stale_memory"};
      for (int k = 0; k < 5; ++k) {
        double sum = 0;
        if (m["confusion"].contains(names[k])) {
          for (const auto& [truth, count] : m["confusion"][names[k]].items()) sum += count.get<double>();
        }
        classes[static_cast<std::size_t>(k)] = sum;
        arm += sum;
      }
      csv << f["frame"] << "," << f["t_s"] << "," << name << "," << Get(m, {"precision"}) << "," << Get(m, {"recall"}) << ","
          << Get(m, {"class_c_detection"}) << "," << Get(m, {"psnr_db", "pipeline"}) << ","
          << Get(m, {"psnr_db", "past_only"}) << "," << Get(m, {"psnr_db", "homography"}) << ","
          << Get(m, {"psnr_db", "inpaint"});
      for (double c : classes) csv << "," << (arm > 0 ? c / arm : 0.0);
      csv << "\n";
      column[name + "/precision"].push_back(Get(m, {"precision"}));
      column[name + "/recall"].push_back(Get(m, {"recall"}));
      column[name + "/psnr"].push_back(Get(m, {"psnr_db", "pipeline"}));
      column["past_only/psnr"].push_back(Get(m, {"psnr_db", "past_only"}));
      column["homography/psnr"].push_back(Get(m, {"psnr_db", "homography"}));
      column["inpaint/psnr"].push_back(Get(m, {"psnr_db", "inpaint"}));
      for (int k = 0; k < 5; ++k) column[name + "/class" + std::to_string(k)].push_back(arm > 0 ? classes[static_cast<std::size_t>(k)] / arm : NAN);
    }
  }
  // Baseline columns were filled once per mode; keep one value per frame.
  for (const char* baseline : {"past_only/psnr", "homography/psnr", "inpaint/psnr"}) {
    std::vector<double>& values = column[baseline];
    const std::size_t per = t.empty() ? 1 : std::max<std::size_t>(1, values.size() / t.size());
    std::vector<double> one;
    for (std::size_t i = 0; i < values.size(); i += per) one.push_back(values[i]);
    values = one;
  }

  std::ostringstream html;
  html << "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>halfdr validation: " << eval.value("scene", "")
       << "</title><style>body{font-family:sans-serif;max-width:1400px;margin:1em auto;padding:0 1em}"
          "figure{display:inline-block;margin:4px}figcaption{font-size:12px;text-align:center}"
          "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}</style></head><body>";
  html << "<h1>halfdr validation: scene " << eval.value("scene", "") << "</h1>";
  html << "<p>" << eval.value("frames", 0) << " frames. A recovered pixel is correct when its depth is within half a "
          "pixel of disparity of the arm-free depth behind it and the camera it came from sees that point.</p>";
  html << "<table><tr><th>mode</th><th>precision</th><th>recall</th><th>class-c detection</th><th>cover PSNR (dB)</th>"
          "<th>color MAE</th></tr>";
  for (const auto& [name, m] : eval["modes"].items()) {
    html << "<tr><td>" << name << "</td><td>" << Fixed(Get(m, {"precision"}), 4) << "</td><td>"
         << Fixed(Get(m, {"recall"}), 4) << "</td><td>" << Fixed(Get(m, {"class_c_detection"}), 4) << "</td><td>"
         << Fixed(Get(m, {"psnr_db", "pipeline"}), 1) << "</td><td>" << Fixed(Get(m, {"color_mae", "pipeline"}), 2)
         << "</td></tr>";
  }
  for (const char* baseline : {"past_only", "homography", "inpaint"}) {
    const double psnr = Get(eval, {"psnr_db", baseline});
    const std::string key = std::string("psnr_db.") + baseline;
    const bool absent = eval.contains("absent") && eval["absent"].contains(key);
    html << "<tr><td>baseline: " << baseline << "</td><td></td><td></td><td></td><td>"
         << (std::isfinite(psnr) ? Fixed(psnr, 1) : absent ? eval["absent"][key].get<std::string>() : "exact") << "</td><td>"
         << (absent ? "" : Fixed(Get(eval, {"color_mae", baseline}), 2)) << "</td></tr>";
  }
  html << "</table>";
  html << "<h2>Along the orbit</h2>";
  const auto chart = [&](const std::string& title, const std::string& y_label, std::vector<ChartSeries> series,
                         double y_min, double y_max) {
    return ChartSvg({.title = title, .x_label = "t (s)", .y_label = y_label, .x = t, .x_text = {},
                     .markers = false, .y_min = y_min, .y_max = y_max, .series = std::move(series)});
  };
  html << chart("Pipeline classes (" + mode + ")", "fraction of arm pixels",
                {{"green: own side", column[mode + "/class0"], "#1a9a1a"},
                 {"red: left from right", column[mode + "/class1"], "#d62020"},
                 {"blue: right from left", column[mode + "/class2"], "#2050d6"},
                 {"yellow: memory", column[mode + "/class3"], "#d6b400"},
                 {"orange: stale memory", column[mode + "/class4"], "#ff7800"}},
                0, 1);
  std::vector<ChartSeries> quality;
  const std::vector<std::string> colors = {"#1a9a1a", "#d62020", "#2050d6", "#8a2be2"};
  std::size_t c = 0;
  for (const auto& [name, m] : eval["modes"].items()) {
    (void)m;
    quality.push_back({name + " precision", column[name + "/precision"], colors[c % colors.size()]});
    quality.push_back({name + " recall", column[name + "/recall"], colors[(c + 1) % colors.size()]});
    c += 2;
  }
  html << chart("Precision and recall", "fraction", quality, 0.9, 1.0);
  std::vector<ChartSeries> psnr;
  for (const auto& [name, m] : eval["modes"].items()) {
    (void)m;
    psnr.push_back({name, column[name + "/psnr"], name == mode ? "#1a9a1a" : "#8a2be2"});
  }
  psnr.push_back({"homography", column["homography/psnr"], "#d62020"});
  psnr.push_back({"inpaint", column["inpaint/psnr"], "#2050d6"});
  psnr.push_back({"past only", column["past_only/psnr"], "#777"});
  html << chart("Cover PSNR per method (past only: none when exact)", "dB", psnr, 10, 50);
  html << "<h2>Chosen frames</h2>";
  for (const ReportFrame& f : frames) {
    html << "<h3>frame " << f.index << ", t = " << Fixed(f.t_s, 2) << " s</h3><div>";
    for (const auto& [caption, image] : f.images) html << ImageTag(image, caption);
    html << "</div>";
  }
  html << "<p>Per-frame figures: <a href=\"per_frame.csv\">per_frame.csv</a>.</p></body></html>\n";
  std::ofstream page(dir / "index.html");
  if (!page) throw InputError((dir / "index.html").string() + ": cannot write the file");
  page << html.str();
}

}  // namespace halfdr::cli
