#pragma once

// Helpers shared by the tests: shipped data, scratch directories, and a matcher for
// InputError messages (error messages are pinned by the substring that names the field
// and the value).

#include <filesystem>
#include <string>

#include <Eigen/Core>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "halfdr/common/error.h"

namespace halfdr {
class RobotModel;
}

namespace halfdr::testing {

// A file of the source tree (robots/, scenes/).
std::filesystem::path SourcePath(const std::string& relative);

// The shipped HP3J model, loaded once.
const ::halfdr::RobotModel& Hp3j();

// Joint angles in degrees as a q vector in radians.
Eigen::VectorXd Degrees(std::initializer_list<double> values);

// The message of the InputError f throws, or "" when it throws none (or another error).
template <typename F>
std::string InputErrorOf(F&& f) {
  try {
    f();
  } catch (const ::halfdr::InputError& e) {
    return e.what();
  }
  return "";
}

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

// Skips the test in a build without the OSMesa arm rasterizer (HALFDR_WITH_OSMESA=OFF).
#if HALFDR_TEST_WITH_OSMESA
#define SKIP_WITHOUT_OSMESA() static_cast<void>(0)
#else
#define SKIP_WITHOUT_OSMESA() GTEST_SKIP() << "this halfdr is built without OSMesa (HALFDR_WITH_OSMESA=OFF)"
#endif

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
