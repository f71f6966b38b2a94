#include "halfdr/eval/truth.h"

namespace halfdr {

const char* ToString(OcclusionClass c) {
  switch (c) {
    case OcclusionClass::kNotArm:
      return "not_arm";
    case OcclusionClass::kLeftOnly:
      return "a_left_only";
    case OcclusionClass::kRightOnly:
      return "b_right_only";
    case OcclusionClass::kBoth:
      return "both";
    case OcclusionClass::kNeither:
      return "c_neither";
    case OcclusionClass::kNoBackground:
      return "no_background";
  }
  return "?";
}

std::string ArmFreeImageName(CameraRole role, CameraImage image) { return "armfree_" + DatasetImageName(role, image); }

}  // namespace halfdr
