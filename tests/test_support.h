#pragma once

// Helpers shared by the tests: shipped data, scratch directories, and a matcher for
// InputError messages (error messages are pinned by the substring that names the field
// and the value).

#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace halfdr::testing {

// A file of the source tree (robots/, scenes/).
std::filesystem::path SourcePath(const std::string& relative);

// A fresh empty directory for this test, removed when the object goes away.
class ScratchDir {
 public:
  ScratchDir();
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  // Writes text to a file in the directory and returns its path.
  std::filesystem::path Write(const std::string& name, const std::string& text) const;

 private:
  std::filesystem::path path_;
};

}  // namespace halfdr::testing

// Expects `statement` to throw halfdr::InputError whose message contains `substring`.
#define EXPECT_INPUT_ERROR(statement, substring)                                     \
  EXPECT_THROW(                                                                      \
      {                                                                              \
        try {                                                                        \
          statement;                                                                 \
        } catch (const ::halfdr::InputError& e) {                                    \
          EXPECT_THAT(std::string(e.what()), ::testing::HasSubstr(substring));       \
          throw;                                                                     \
        }                                                                            \
      },                                                                             \
      ::halfdr::InputError)
