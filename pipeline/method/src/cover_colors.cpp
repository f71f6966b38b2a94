// The class map's colors (cover_colors.h).

#include "halfdr/method/cover_colors.h"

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

}  // namespace halfdr
