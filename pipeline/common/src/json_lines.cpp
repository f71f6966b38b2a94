#include "halfdr/common/json_lines.h"

namespace halfdr {

void ForEachJsonLine(const std::string& text, const std::function<bool(const JsonLine&)>& each) {
  std::size_t start = 0;
  for (int number = 1; start < text.size(); ++number) {
    const std::size_t end = text.find('\n', start);
    JsonLine line;
    line.number = number;
    line.start = start;
    line.terminated = end != std::string::npos;
    line.last = !line.terminated || end + 1 == text.size();
    line.value = nlohmann::json::parse(text.substr(start, line.terminated ? end - start : std::string::npos), nullptr, false);
    if (!each(line) || !line.terminated) return;
    start = end + 1;
  }
}

}  // namespace halfdr
