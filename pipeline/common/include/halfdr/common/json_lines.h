#pragma once

// A file of JSON lines (halfdr sweep's results): one JSON value per line, the last line
// possibly cut (a writer still running or interrupted).

#include <cstddef>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

namespace halfdr {

// One line of a JSON-lines text.
struct JsonLine {
  int number = 0;          // 1-based
  std::size_t start = 0;   // where it starts in the text
  bool terminated = true;  // false: the text's last line, without its newline
  bool last = false;       // no line after it
  nlohmann::json value;    // discarded (is_discarded()) where the line is not valid JSON
};

// Calls `each` for every line of `text` in order, until it returns false.
void ForEachJsonLine(const std::string& text, const std::function<bool(const JsonLine&)>& each);

}  // namespace halfdr
