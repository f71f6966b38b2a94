#include "fuzz_support.h"

#include <cxxabi.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <memory>
#include <sstream>
#include <typeinfo>

#include "halfdr/common/error.h"

namespace halfdr::fuzz {

namespace fs = std::filesystem;

namespace {

std::string Demangle(const char* name) {
  int status = 0;
  std::unique_ptr<char, void (*)(void*)> demangled(abi::__cxa_demangle(name, nullptr, nullptr, &status), std::free);
  return status == 0 && demangled ? demangled.get() : name;
}

void RemoveScratch() {
  std::error_code ignored;
  fs::remove_all(ScratchDir(), ignored);
}

}  // namespace

const fs::path& ScratchDir() {
  static const fs::path dir = [] {
    std::error_code error;
    const fs::path base = fs::is_directory("/dev/shm", error) ? fs::path("/dev/shm") : fs::temp_directory_path();
    fs::path made = base / ("halfdr_fuzz_" + std::to_string(::getpid()));
    fs::remove_all(made, error);
    fs::create_directories(made, error);
    if (error) Fail("cannot create the scratch directory " + made.string() + ": " + error.message());
    std::atexit(RemoveScratch);
    return made;
  }();
  return dir;
}

void WriteFile(const fs::path& path, std::string_view bytes) {
  std::error_code error;
  fs::create_directories(path.parent_path(), error);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) Fail("cannot write " + path.string());
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) Fail("cannot read " + path.string());
  return text.str();
}

void Link(const fs::path& link, const fs::path& target) {
  std::error_code error;
  fs::create_directories(link.parent_path(), error);
  fs::remove(link, error);
  fs::create_symlink(target, link, error);
  if (error) Fail("cannot link " + link.string() + " to " + target.string() + ": " + error.message());
}

void Fail(const std::string& why) {
  std::fprintf(stderr, "\n==halfdr fuzz== FINDING: %s\n", why.c_str());
  std::fflush(stderr);
  std::abort();
}

bool HandleCurrentException() {
  try {
    throw;
  } catch (const InputError& e) {
    if (std::string_view(e.what()).empty()) Fail("an InputError with an empty message");
    return false;
  } catch (const std::exception& e) {
    Fail("an exception other than InputError: " + Demangle(typeid(e).name()) + ": " + e.what());
  } catch (...) {
    Fail("an exception that is not a std::exception");
  }
}

}  // namespace halfdr::fuzz
