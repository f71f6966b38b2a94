#include "halfdr/eval/truth.h"

namespace halfdr {

const char* ToString(OcclusionClass c) { return NameOf(kOcclusionClassNames, c); }

std::string ArmFreeImageName(CameraRole role, CameraImage image) { return "armfree_" + DatasetImageName(role, image); }

}  // namespace halfdr
