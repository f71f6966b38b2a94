#include "halfdr/common/error.h"

namespace halfdr {

void ProblemList::ThrowIfAny() const {
  if (problems_.empty()) return;
  std::string message;
  for (const std::string& problem : problems_) {
    if (!message.empty()) message += '\n';
    message += problem;
  }
  throw InputError(message);
}

void ThrowCheckFailure(const char* condition, const char* file, int line) {
  throw std::logic_error(std::string("internal check failed: ") + condition + " at " + file +
                         ":" + std::to_string(line));
}

}  // namespace halfdr
