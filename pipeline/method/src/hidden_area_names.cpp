// The names of the hidden area's modes and cover classes (hidden_area.h).

#include <string>

#include "halfdr/common/error.h"
#include "halfdr/method/hidden_area.h"

namespace halfdr {

const char* ToString(HiddenAreaMode mode) { return NameOf(kHiddenAreaModeNames, mode); }

HiddenAreaMode ParseHiddenAreaMode(const std::string& name) {
  if (const std::optional<HiddenAreaMode> mode = ValueNamed(kHiddenAreaModeNames, name)) return *mode;
  throw InputError("mode \"" + name + "\": expected " + NameChoice(kHiddenAreaModeNames));
}

const char* ToString(CoverClass c) { return NameOf(kCoverClassNames, c); }

}  // namespace halfdr
