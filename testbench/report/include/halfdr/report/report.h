#pragma once

// The validation report of `halfdr eval --report DIR`: one page (images embedded as PNG
// data, plots as inline SVG, the half-DR video beside it), a CSV of the per-frame figures.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "halfdr/display/colorize.h"

namespace halfdr {

// The pictures of one frame chosen for the report: each with its key (a legend or a color
// bar), or none for a camera image.
struct ReportFrame {
  int index = 0;
  double t_s = 0;
  std::vector<std::pair<std::string, ColoredMap>> images;  // caption, picture
};

// Writes DIR/index.html and DIR/per_frame.csv from eval's JSON (with its per_frame array)
// and the chosen frames; the page shows DIR/`video` when it is given. Throws InputError
// when DIR cannot be written.
void WriteReport(const std::filesystem::path& dir, const nlohmann::json& eval, const std::vector<ReportFrame>& frames,
                 const std::string& video = "");

}  // namespace halfdr
