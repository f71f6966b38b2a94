#include "halfdr/common/version.h"

namespace halfdr {

const char* Version() { return HALFDR_VERSION; }

}  // namespace halfdr
