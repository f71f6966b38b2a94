// The names of the hidden area's modes and cover classes (hidden_area.h).

#include <string>

#include "halfdr/common/error.h"
#include "halfdr/method/hidden_area.h"

namespace halfdr {

const char* ToString(HiddenAreaMode mode) {
  switch (mode) {
    case HiddenAreaMode::kPaper:
      return "paper";
    case HiddenAreaMode::kZeroCrossing:
      return "zero-crossing";
  }
  return "?";
}

HiddenAreaMode ParseHiddenAreaMode(const std::string& name) {
  if (name == "paper") return HiddenAreaMode::kPaper;
  if (name == "zero-crossing") return HiddenAreaMode::kZeroCrossing;
  throw InputError("mode \"" + name + "\": expected paper or zero-crossing");
}

const char* ToString(CoverClass c) {
  switch (c) {
    case CoverClass::kNotArm:
      return "not_arm";
    case CoverClass::kOwnSide:
      return "green_own_side";
    case CoverClass::kLeftFromRight:
      return "red_left_half_from_right";
    case CoverClass::kRightFromLeft:
      return "blue_right_half_from_left";
    case CoverClass::kPast:
      return "yellow_past_image";
    case CoverClass::kForeground:
      return "magenta_foreground_kept";
    case CoverClass::kStale:
      return "orange_stale_memory";
  }
  return "?";
}

}  // namespace halfdr
