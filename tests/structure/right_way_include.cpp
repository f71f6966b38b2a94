// Compiled as part of geometry (tests/structure/CMakeLists.txt): what geometry stands on.
#include "halfdr/common/error.h"
#include "halfdr/geometry/rig.h"

int RightWayIncludeBuilds() { return 0; }
