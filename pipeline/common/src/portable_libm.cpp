#include "halfdr/common/portable_libm.h"

#include <unistd.h>

#include <cstdlib>
#include <string>

namespace halfdr {

namespace {

constexpr const char* kMarker = "HALFDR_PORTABLE_LIBM";
constexpr const char* kHwcaps = "glibc.cpu.hwcaps=-AVX2,-FMA,-FMA4";

}  // namespace

void RestartWithPortableLibm(char** argv) {
  if (PortableLibm()) return;
  const char* existing = std::getenv("GLIBC_TUNABLES");
  const std::string tunables = existing != nullptr && *existing != '\0' ? std::string(existing) + ":" + kHwcaps : kHwcaps;
  if (::setenv("GLIBC_TUNABLES", tunables.c_str(), 1) != 0 || ::setenv(kMarker, "1", 1) != 0) return;
  ::execv("/proc/self/exe", argv);
  // The restart failed (no /proc): go on as before, without the marker.
  ::unsetenv(kMarker);
  if (existing != nullptr) {
    ::setenv("GLIBC_TUNABLES", existing, 1);
  } else {
    ::unsetenv("GLIBC_TUNABLES");
  }
}

bool PortableLibm() { return std::getenv(kMarker) != nullptr; }

}  // namespace halfdr
