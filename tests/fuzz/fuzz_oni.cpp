// libFuzzer target: halfdr::ReadOniFile on the input as a .oni recording. A recording that
// reads is checked instead of written back (the reader has no writer): each stream's frame
// count within limits::kMaxFrames, its declared size and rate not negative, and its gaps
// (FindMissingFrames) and their description (DescribeFrames, at the stream's own rate or
// 30 Hz) found without a failure, every gap between frames the stream holds and missing at
// least one frame.

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.h"
#include "halfdr/common/limits.h"
#include "halfdr/input/oni_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fuzz = halfdr::fuzz;
  const auto input = fuzz::ScratchDir() / "input.oni";
  fuzz::WriteFile(input, fuzz::AsText(data, size));
  halfdr::OniFileRecords records;
  if (!fuzz::Expect([&] { records = halfdr::ReadOniFile(input); })) return 0;
  for (const halfdr::OniStreamRecords& stream : records.streams) {
    if (!stream.present) continue;
    if (stream.frames.size() > static_cast<std::size_t>(halfdr::limits::kMaxFrames)) {
      fuzz::Fail(std::to_string(stream.frames.size()) + " frames in a stream; at most " +
                 std::to_string(halfdr::limits::kMaxFrames) + " are read");
    }
    if (stream.width < 0 || stream.height < 0 || stream.fps < 0) fuzz::Fail("a negative size or rate");
    const double fps = stream.fps > 0 ? stream.fps : 30.0;
    for (const halfdr::OniGap& gap : halfdr::FindMissingFrames(stream, fps)) {
      if (gap.missing < 1) fuzz::Fail("a gap of " + std::to_string(gap.missing) + " missing frames");
    }
    if (halfdr::DescribeFrames(stream, fps).empty()) fuzz::Fail("an empty description of a stream");
  }
  return 0;
}
