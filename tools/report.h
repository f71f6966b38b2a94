#pragma once

// The validation report of `halfdr eval --report DIR`: one self-contained HTML page
// (images embedded as PNG data, plots as inline SVG) and a CSV of the per-frame figures.

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

namespace halfdr::cli {

// The pictures of one frame chosen for the report.
struct ReportFrame {
  int index = 0;
  double t_s = 0;
  std::vector<std::pair<std::string, cv::Mat>> images;  // caption, BGR image
};

// Writes DIR/index.html and DIR/per_frame.csv from eval's JSON (with its per_frame array)
// and the chosen frames. Throws InputError when DIR cannot be written.
void WriteReport(const std::filesystem::path& dir, const nlohmann::json& eval, const std::vector<ReportFrame>& frames);

// |cover - truth| averaged over the channels inside the mask, as a heat map (black
// outside): what the report shows as the cover image's error.
cv::Mat ErrorHeatMap(const cv::Mat& cover_bgr, const cv::Mat& truth_bgr, const cv::Mat& mask);

// The age of every arm pixel's content (HalfDrResult::age_s) as a color map: 0 s (seen
// this frame) dark purple to kAgeMapFullScale_s and older yellow, the past image's pixels
// (unknown age) white, the rest (outside the arm, inpainted) black.
inline constexpr double kAgeMapFullScale_s = 5.0;
cv::Mat AgeMap(const cv::Mat& age_s);

}  // namespace halfdr::cli
