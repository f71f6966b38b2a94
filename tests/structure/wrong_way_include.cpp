// Compiled as part of geometry (tests/structure/CMakeLists.txt): geometry stands below the
// method, so this include must fail to build.
#include "halfdr/method/half_dr.h"
