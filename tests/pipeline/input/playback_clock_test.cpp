#include "halfdr/input/playback_clock.h"

#include "test_support.h"

namespace halfdr {
namespace {

using std::chrono::microseconds;

TEST(PlaybackClockTest, FramesAreDueAtTheirTimestampsAndALoopOnePeriodOn) {
  PlaybackClock clock(40000);
  const PlaybackClock::Clock::time_point start{};  // the first frame is handed on now
  EXPECT_EQ(clock.Due(1000000, false, start), start);
  EXPECT_EQ(clock.Due(1033333, false, start + microseconds(5)), start + microseconds(33333));
  EXPECT_EQ(clock.period_us(), 33333);  // the input's own period, from its timestamps
  EXPECT_EQ(clock.Due(1066666, false, start), start + microseconds(66666));
  // The input starts again at its first timestamp: one period after the last frame.
  EXPECT_EQ(clock.Due(1000000, true, start + microseconds(999999)), start + microseconds(66666 + 33333));
  EXPECT_EQ(clock.Due(1033333, false, start), start + microseconds(66666 + 33333 + 33333));
}

}  // namespace
}  // namespace halfdr
