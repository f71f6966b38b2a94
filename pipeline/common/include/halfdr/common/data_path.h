#pragma once

// The data halfdr ships (robots/, scenes/) and the names for it: a path written
// `halfdr://robots/hp3j/hp3j.urdf` in a scene file is that file of the shipped data,
// wherever the scene file itself is.

#include <filesystem>
#include <string>

namespace halfdr {

inline constexpr char kDataScheme[] = "halfdr://";

// Where the shipped data is: HALFDR_DATA_DIR when it is set; else the directory
// SetDataDirectory gave (the halfdr command line gives its installed share/halfdr, or the
// source tree it was built from); else the source tree this library was built from.
std::filesystem::path DataDirectory();
void SetDataDirectory(const std::filesystem::path& dir);

// A path as a file names it: `halfdr://REST` is DataDirectory() / REST, an absolute path
// is itself, and a relative one is relative to `base`. Throws InputError for a halfdr://
// path that is empty or climbs out of the data (`..`).
std::filesystem::path ResolvePath(const std::string& text, const std::filesystem::path& base);

}  // namespace halfdr
