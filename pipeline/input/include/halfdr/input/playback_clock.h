#pragma once

// A recording or a simulated scene played at its own rate: each frame is due at its
// timestamp, counted from when the first one was handed on, and after the input starts
// again (a loop) the next frame is due one frame period after the last one.

#include <chrono>
#include <cstdint>
#include <optional>

namespace halfdr {

class PlaybackClock {
 public:
  using Clock = std::chrono::steady_clock;

  // period_us: the frame period until two frames show the input's own.
  explicit PlaybackClock(std::int64_t period_us) : period_us_(period_us) {}

  // When the frame with this timestamp is due. `restarted`: the input began again with it.
  Clock::time_point Due(std::int64_t timestamp_us, bool restarted, Clock::time_point now = Clock::now());
  // Waits until then.
  void WaitFor(std::int64_t timestamp_us, bool restarted);
  std::int64_t period_us() const { return period_us_; }

 private:
  std::int64_t period_us_;
  std::optional<Clock::time_point> origin_;  // when the frame with timestamp origin_us_ is due
  std::int64_t origin_us_ = 0;
  std::int64_t last_us_ = 0;
  Clock::time_point last_due_;
};

}  // namespace halfdr
