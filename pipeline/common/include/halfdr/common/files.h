#pragma once

// Reading a whole text input (YAML, URDF, CSV) with one clear error for each way a path can
// be wrong: absent or unreadable, a directory, or larger than limits::kMaxTextFileBytes.

#include <filesystem>
#include <string>

namespace halfdr {

// The file's bytes. `what` names the file in the errors ("the file", "the URDF"):
//   rig.yaml: cannot open the file (does it exist?)
//   scenes: is a directory; expected the file
std::string ReadTextFile(const std::filesystem::path& path, const std::string& what = "the file");

}  // namespace halfdr
