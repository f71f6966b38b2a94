#include "halfdr/common/version.h"

#include "halfdr_commit.h"  // generated: cmake/git_commit.cmake

namespace halfdr {

const char* Version() { return HALFDR_VERSION; }

const char* Commit() { return HALFDR_COMMIT; }

std::string VersionText() {
  const std::string commit = Commit();
  return std::string(Version()) + (commit.empty() ? "" : " (commit " + commit + ")");
}

}  // namespace halfdr
