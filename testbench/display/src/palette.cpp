// The palette (palette.h): one table of colors and meanings for every picture.

#include "halfdr/display/palette.h"

#include <cstdio>

namespace halfdr {

namespace {

cv::Vec3b Rgb(int r, int g, int b) {
  return {static_cast<std::uint8_t>(b), static_cast<std::uint8_t>(g), static_cast<std::uint8_t>(r)};
}

}  // namespace

cv::Vec3b DisplayColor(OcclusionClass c) {
  switch (c) {
    case OcclusionClass::kNotArm:
      return Rgb(0, 0, 0);
    case OcclusionClass::kLeftOnly:
      return Rgb(0, 200, 210);
    case OcclusionClass::kRightOnly:
      return Rgb(150, 80, 220);
    case OcclusionClass::kBoth:
      return Rgb(240, 240, 240);
    case OcclusionClass::kNeither:
      return Rgb(150, 90, 30);
    case OcclusionClass::kNoBackground:
      return Rgb(120, 120, 120);
  }
  return Rgb(0, 0, 0);
}

std::vector<Swatch> TruthClassSwatches() {
  return {
      {"a: left sees", "only the left camera sees the background", DisplayColor(OcclusionClass::kLeftOnly)},
      {"b: right sees", "only the right camera sees the background", DisplayColor(OcclusionClass::kRightOnly)},
      {"both see", "both side cameras see the background", DisplayColor(OcclusionClass::kBoth)},
      {"c: neither", "no side camera sees the background", DisplayColor(OcclusionClass::kNeither)},
      {"no background", "nothing behind the arm within the sensor's range", DisplayColor(OcclusionClass::kNoBackground)},
  };
}

std::string HexColor(const cv::Vec3b& bgr) {
  char text[8];
  std::snprintf(text, sizeof text, "#%02x%02x%02x", bgr[2], bgr[1], bgr[0]);
  return text;
}

}  // namespace halfdr
