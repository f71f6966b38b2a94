#pragma once

// Reading and writing a whole text file (YAML, URDF, CSV, JSON, HTML) with one clear error
// for each way a path can be wrong: absent or unreadable, a directory, larger than
// limits::kMaxTextFileBytes, or not writable.

#include <filesystem>
#include <string>

namespace halfdr {

// The file's bytes. `what` names the file in the errors ("the file", "the URDF"):
//   rig.yaml: cannot open the file (does it exist?)
//   scenes: is a directory; expected the file
std::string ReadTextFile(const std::filesystem::path& path, const std::string& what = "the file");

// Writes the text to path whole or not at all: into path + ".partial", renamed into place
// when it is complete, so that an interrupted or failed write never leaves half a file
// (a reader sees the old file or the new one). `what` names the file in the errors:
//   out/eval.json: cannot open the file for writing (no such directory?)
//   out/eval.json: cannot write the file (disk full?)
void WriteTextFile(const std::filesystem::path& path, const std::string& text, const std::string& what = "the file");

}  // namespace halfdr
