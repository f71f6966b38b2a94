#pragma once

// The class map's colors: what `run` and `serve` show the operator, one color per cover
// class (docs/method.md, "Pictures"). The pictures of the test-bench use the same ones
// beside the true classes' (halfdr/display/palette.h).

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "halfdr/method/hidden_area.h"

namespace halfdr {

// One color of the palette and what it means.
struct Swatch {
  std::string name;     // short, for legends: "own side"
  std::string meaning;  // one sentence, for people
  cv::Vec3b bgr;
};

// The class map's colors (BGR): green, red, blue, yellow, magenta, orange; black for not arm.
cv::Vec3b DisplayColor(CoverClass c);

// The legend: every cover class but "not arm", in code order.
std::vector<Swatch> CoverClassSwatches();

}  // namespace halfdr
