#include "halfdr/common/data_path.h"

#include <cstdlib>
#include <mutex>

#include "halfdr/common/error.h"

namespace halfdr {

namespace {

std::mutex& DirectoryMutex() {
  static std::mutex mutex;
  return mutex;
}

std::filesystem::path& GivenDirectory() {
  static std::filesystem::path given;
  return given;
}

}  // namespace

std::filesystem::path DataDirectory() {
  if (const char* dir = std::getenv("HALFDR_DATA_DIR"); dir != nullptr && *dir != '\0') return dir;
  std::lock_guard<std::mutex> lock(DirectoryMutex());
  return GivenDirectory().empty() ? std::filesystem::path(HALFDR_BUILD_DATA_DIR) : GivenDirectory();
}

void SetDataDirectory(const std::filesystem::path& dir) {
  std::lock_guard<std::mutex> lock(DirectoryMutex());
  GivenDirectory() = dir;
}

std::filesystem::path ResolvePath(const std::string& text, const std::filesystem::path& base) {
  const std::string scheme = kDataScheme;
  if (text.rfind(scheme, 0) == 0) {
    const std::filesystem::path rest = std::filesystem::path(text.substr(scheme.size())).lexically_normal();
    if (rest.empty() || rest == "." || rest.is_absolute() || *rest.begin() == "..") {
      throw InputError("\"" + text + "\": expected halfdr:// followed by a path inside the shipped data, e.g. "
                       "halfdr://robots/hp3j/hp3j.urdf");
    }
    return DataDirectory() / rest;
  }
  const std::filesystem::path path(text);
  return path.is_absolute() ? path : base / path;
}

}  // namespace halfdr
