#pragma once

// The one palette of every picture halfdr draws for people: the class map of `run` and
// `serve`, the true classes of `eval`'s report and of `halfdr view`, the report's class
// chart and the README's figures. Each color has one meaning wherever it appears
// (docs/method.md, "Pictures"); the continuous maps (depth, age, error) use color maps
// with a color bar instead.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "halfdr/eval/truth.h"
#include "halfdr/method/cover_colors.h"

namespace halfdr {

// The true classes' colors (BGR): a cyan, b purple, both white, c brown, no background grey;
// black for not arm. None of them is a cover class's color.
cv::Vec3b DisplayColor(OcclusionClass c);

// The true classes' legend: every class but "not arm", in code order (the cover classes':
// CoverClassSwatches, cover_colors.h).
std::vector<Swatch> TruthClassSwatches();

// "#rrggbb" for HTML and SVG.
std::string HexColor(const cv::Vec3b& bgr);

}  // namespace halfdr
