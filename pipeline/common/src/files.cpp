#include "halfdr/common/files.h"

#include <fstream>
#include <sstream>

#include "halfdr/common/error.h"
#include "halfdr/common/limits.h"

namespace halfdr {

std::string ReadTextFile(const std::filesystem::path& path, const std::string& what) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw InputError(path.string() + ": is a directory; expected " + what);
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open " + what + " (does it exist?)");
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (!error && size > static_cast<std::uintmax_t>(limits::kMaxTextFileBytes)) {
    throw InputError(path.string() + ": " + std::to_string(size) + " bytes; the largest text file halfdr reads is " +
                     std::to_string(limits::kMaxTextFileBytes >> 20) + " MiB (docs/formats.md, \"Limits\")");
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path.string() + ": cannot read " + what);
  return text.str();
}

void WriteTextFile(const std::filesystem::path& path, const std::string& text, const std::string& what) {
  const std::filesystem::path temp = path.string() + ".partial";
  std::error_code ignored;
  {
    std::ofstream out(temp, std::ios::binary);
    if (!out) throw InputError(path.string() + ": cannot open " + what + " for writing (no such directory?)");
    out << text;
    out.close();
    if (!out) {
      std::filesystem::remove(temp, ignored);
      throw InputError(path.string() + ": cannot write " + what + " (disk full?)");
    }
  }
  std::error_code error;
  std::filesystem::rename(temp, path, error);
  if (error) {
    std::filesystem::remove(temp, ignored);
    throw InputError(path.string() + ": cannot write " + what + ": " + error.message());
  }
}

}  // namespace halfdr
