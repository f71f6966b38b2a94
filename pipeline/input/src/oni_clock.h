#pragma once

// The file beside a .oni recording that keeps what OpenNI2's recorder does not: the
// sensor's clock at the first frame (the recorder starts every stream at 0) and the
// sensor's frame numbers (it counts from 1). The recorder (openni2_recorder.cpp) writes
// it; playback (openni2_source.cpp) puts them back from it. Private to the pipeline.

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

namespace halfdr {

// Per stream of a recording, indexed by StreamKind.
struct OniClock {
  std::array<std::int64_t, 2> first_timestamp_us{};
  std::array<std::vector<int>, 2> frame_indices;
};

// "left.oni.clock.yaml" for "left.oni".
inline std::filesystem::path OniClockPath(const std::filesystem::path& oni_file) {
  return oni_file.string() + ".clock.yaml";
}

// Writes the clock file of `oni_file` (through a temporary file, so that it is whole or
// absent). Throws InputError naming the file when it cannot be written.
void WriteOniClock(const std::filesystem::path& oni_file, const OniClock& clock);

// The clock file of `oni_file`; none when there is none. Throws InputError (file and key)
// for a malformed one.
std::optional<OniClock> ReadOniClock(const std::filesystem::path& oni_file);

}  // namespace halfdr
