#pragma once

// Errors in halfdr.
//
// Bad input from a user (a file, a flag, an image, a device) throws InputError, whose
// message names the thing, the value and what was expected, and lists every problem at
// once, one per line:
//   rig.yaml:12: camera "left": width (-13) should be positive
// Programmer invariants are checked with HALFDR_CHECK, which is always on (never assert
// on user data) and throws std::logic_error naming the source line.

#include <stdexcept>
#include <string>
#include <vector>

#include "halfdr/common/format.h"  // FormatNumber, for messages

namespace halfdr {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Gathers the problems found while validating one input so that they are reported together.
class ProblemList {
 public:
  void Add(std::string problem) { problems_.push_back(std::move(problem)); }
  bool empty() const { return problems_.empty(); }
  std::size_t size() const { return problems_.size(); }
  const std::vector<std::string>& problems() const { return problems_; }
  // Throws InputError with one problem per line when any were added.
  void ThrowIfAny() const;

 private:
  std::vector<std::string> problems_;
};

[[noreturn]] void ThrowCheckFailure(const char* condition, const char* file, int line);

}  // namespace halfdr

#define HALFDR_CHECK(condition)                                         \
  do {                                                                  \
    if (!(condition)) ::halfdr::ThrowCheckFailure(#condition, __FILE__, __LINE__); \
  } while (false)
