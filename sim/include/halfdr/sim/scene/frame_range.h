#pragma once

// A range of an orbit's frames, as the command line's --frames and a sweep grid's frames
// key write it.

#include <string>

#include "halfdr/common/error.h"

namespace halfdr::sim {

// Frames begin to end-1 of an orbit.
struct FrameRange {
  int begin = 0;
  int end = 0;  // exclusive
};

// The range `text` names in an orbit of num_frames frames; the whole orbit when text is
// empty. Throws InputError when it is malformed or not inside the orbit.
// "A:B" is frames A to B-1; "A:" runs to the end; ":B" starts at 0; "A" is one frame.
inline FrameRange ParseFrames(const std::string& text, int num_frames) {
  FrameRange range{0, num_frames};
  if (text.empty()) return range;
  const auto bad = [&] {
    return InputError("--frames \"" + text + "\": expected A:B (frames A to B-1, 0 <= A < B <= " +
                      std::to_string(num_frames) + "), A: or a single frame A");
  };
  const std::size_t colon = text.find(':');
  try {
    std::size_t used = 0;
    if (colon == std::string::npos) {
      range.begin = std::stoi(text, &used);
      if (used != text.size()) throw bad();
      range.end = range.begin + 1;
    } else {
      const std::string a = text.substr(0, colon);
      const std::string b = text.substr(colon + 1);
      if (!a.empty()) {
        range.begin = std::stoi(a, &used);
        if (used != a.size()) throw bad();
      }
      if (!b.empty()) {
        range.end = std::stoi(b, &used);
        if (used != b.size()) throw bad();
      }
    }
  } catch (const std::logic_error&) {
    throw bad();
  }
  if (!(range.begin >= 0 && range.begin < range.end && range.end <= num_frames)) throw bad();
  return range;
}

}  // namespace halfdr::sim
