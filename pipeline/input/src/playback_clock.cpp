#include "halfdr/input/playback_clock.h"

#include <thread>

namespace halfdr {

PlaybackClock::Clock::time_point PlaybackClock::Due(std::int64_t timestamp_us, bool restarted, Clock::time_point now) {
  if (!origin_ || restarted) {
    origin_ = restarted && origin_ ? last_due_ + std::chrono::microseconds(period_us_) : now;
    origin_us_ = timestamp_us;
  } else if (timestamp_us > last_us_) {
    period_us_ = timestamp_us - last_us_;
  }
  last_us_ = timestamp_us;
  last_due_ = *origin_ + std::chrono::microseconds(timestamp_us - origin_us_);
  return last_due_;
}

void PlaybackClock::WaitFor(std::int64_t timestamp_us, bool restarted) { std::this_thread::sleep_until(Due(timestamp_us, restarted)); }

}  // namespace halfdr
