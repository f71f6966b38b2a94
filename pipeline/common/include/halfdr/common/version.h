#pragma once

// halfdr's version, defined once (CMakeLists.txt, project()), and the git commit it was
// built from: in `halfdr --version`, in every JSON halfdr writes and on its report pages
// (docs/releasing.md, "Releasing").

#include <string>

namespace halfdr {

// "0.2.0".
const char* Version();

// The git commit the build's source tree was at, "3f2a9c1d0e5b", with "-dirty" when it had
// uncommitted changes; "" when it was not a git checkout.
const char* Commit();

// "0.2.0 (commit 3f2a9c1d0e5b)", or "0.2.0" without a commit.
std::string VersionText();

// Writes "halfdr_version" and, when known, "halfdr_commit" into a JSON object (nlohmann's
// json or ordered_json).
template <class Json>
void StampVersion(Json* j) {
  (*j)["halfdr_version"] = Version();
  if (*Commit() != '\0') (*j)["halfdr_commit"] = Commit();
}

}  // namespace halfdr
