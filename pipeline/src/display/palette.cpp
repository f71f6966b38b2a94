// The palette (palette.h): one table of colors and meanings for every picture.

#include "halfdr/display/palette.h"

#include <cstdio>

namespace halfdr {

namespace {

cv::Vec3b Rgb(int r, int g, int b) {
  return {static_cast<std::uint8_t>(b), static_cast<std::uint8_t>(g), static_cast<std::uint8_t>(r)};
}

}  // namespace

cv::Vec3b DisplayColor(CoverClass c) {
  switch (c) {
    case CoverClass::kNotArm:
      return Rgb(0, 0, 0);
    case CoverClass::kOwnSide:
      return Rgb(0, 200, 0);
    case CoverClass::kLeftFromRight:
      return Rgb(230, 0, 0);
    case CoverClass::kRightFromLeft:
      return Rgb(0, 60, 230);
    case CoverClass::kPast:
      return Rgb(240, 220, 0);
    case CoverClass::kForeground:
      return Rgb(230, 0, 230);
    case CoverClass::kStale:
      return Rgb(255, 120, 0);
  }
  return Rgb(0, 0, 0);
}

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

std::vector<Swatch> CoverClassSwatches() {
  return {
      {"own side", "found by its own half's camera", DisplayColor(CoverClass::kOwnSide)},
      {"left from right", "a left-half pixel found by the right camera", DisplayColor(CoverClass::kLeftFromRight)},
      {"right from left", "a right-half pixel found by the left camera", DisplayColor(CoverClass::kRightFromLeft)},
      {"memory", "filled from the background memory or the past image", DisplayColor(CoverClass::kPast)},
      {"kept live", "something in front of the arm, shown as seen", DisplayColor(CoverClass::kForeground)},
      {"stale memory", "filled from the memory with content older than its limit", DisplayColor(CoverClass::kStale)},
  };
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
