#pragma once

// halfdr's version, defined once (CMakeLists.txt, project()): in `halfdr --version`, in the
// JSON halfdr writes and on its report pages.

namespace halfdr {

// "0.1.0".
const char* Version();

}  // namespace halfdr
