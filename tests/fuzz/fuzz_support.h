#pragma once

// What the libFuzzer targets share. halfdr's loaders take paths, so each target writes the
// fuzz input to a file in a scratch directory of its own process and calls the real loader.
//
// The outcome rule for every target: bad input throws halfdr::InputError with a message;
// anything else (std::logic_error from HALFDR_CHECK, a YAML::Exception, std::out_of_range,
// std::bad_alloc, a filesystem_error, a crash, a hang) is a finding and aborts, so that
// libFuzzer records the input.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace halfdr::fuzz {

// The process's scratch directory (under /dev/shm when it exists, else the system's
// temporary directory), made on first use and removed at exit.
const std::filesystem::path& ScratchDir();

// Writes `bytes` as the whole file, creating its directory; aborts when it cannot.
void WriteFile(const std::filesystem::path& path, std::string_view bytes);
// The whole file; aborts when it cannot be read.
std::string ReadFile(const std::filesystem::path& path);

// A symbolic link at `link` to `target` (replaced when it exists).
void Link(const std::filesystem::path& link, const std::filesystem::path& target);

// Prints the finding's reason to stderr and aborts.
[[noreturn]] void Fail(const std::string& why);

// Runs `body`: an InputError with a non-empty message is the expected outcome for bad
// input and returns false; any other exception fails. True when body returned normally.
template <typename Body>
bool Expect(Body&& body);

// The same, for the exception currently being handled (used by Expect).
bool HandleCurrentException();

template <typename Body>
bool Expect(Body&& body) {
  try {
    body();
    return true;
  } catch (...) {
    return HandleCurrentException();
  }
}

// The fuzz input as text.
inline std::string_view AsText(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace halfdr::fuzz
