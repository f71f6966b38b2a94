#include "halfdr/input/triplet_assembler.h"

#include <cstdio>
#include <cstdlib>
#include <limits>

#include "halfdr/common/error.h"

namespace halfdr {

namespace {
const int kReference = StreamId(CameraRole::kCenter, StreamKind::kDepth);
}

const char* ToString(StreamKind kind) { return NameOf(kStreamKindNames, kind); }

std::string StreamName(int stream) {
  HALFDR_CHECK(stream >= 0 && stream < kNumStreams);
  return std::string(ToString(StreamRole(stream))) + " " + ToString(static_cast<StreamKind>(stream % 2));
}

std::string AssemblerStats::ToString() const {
  std::string text;
  for (int s = 0; s < kNumStreams; ++s) {
    if (unmatched[s] == 0 && out_of_order[s] == 0) continue;
    char line[160];
    std::snprintf(line, sizeof line, "%s: %lld of %lld frames dropped (%lld without a partner within the skew, %lld out of order)\n",
                  StreamName(s).c_str(), static_cast<long long>(unmatched[s] + out_of_order[s]),
                  static_cast<long long>(received[s]), static_cast<long long>(unmatched[s]),
                  static_cast<long long>(out_of_order[s]));
    text += line;
  }
  return text.empty() ? "no frames dropped\n" : text;
}

TripletAssembler::TripletAssembler(std::int64_t max_skew_us) : max_skew_us_(max_skew_us) {
  HALFDR_CHECK(max_skew_us >= 0);
  last_timestamp_.fill(std::numeric_limits<std::int64_t>::min());
}

void TripletAssembler::SetActive(CameraRole role, bool active) {
  active_[role] = active;
  if (!active) {
    for (StreamKind kind : {StreamKind::kDepth, StreamKind::kColor}) queues_[StreamId(role, kind)].clear();
  }
}

std::size_t TripletAssembler::queued() const {
  std::size_t n = 0;
  for (const auto& q : queues_) n += q.size();
  return n;
}

void TripletAssembler::Push(StreamFrame frame) {
  HALFDR_CHECK(frame.stream >= 0 && frame.stream < kNumStreams);
  const int s = frame.stream;
  ++stats_.received[s];
  if (!active_[StreamRole(s)]) return;
  if (frame.timestamp_us <= last_timestamp_[s]) {
    ++stats_.out_of_order[s];
    return;
  }
  last_timestamp_[s] = frame.timestamp_us;
  queues_[s].push_back(std::move(frame));
}

bool TripletAssembler::Pop(AssembledTriplet* triplet, bool flush) {
  HALFDR_CHECK(triplet != nullptr);
  std::deque<StreamFrame>& ref_queue = queues_[kReference];
  while (!ref_queue.empty()) {
    const std::int64_t t = ref_queue.front().timestamp_us;
    std::array<int, kNumStreams> pick{};
    bool waiting = false;
    bool impossible = false;
    for (int s = 0; s < kNumStreams && !impossible; ++s) {
      if (s == kReference || !active_[StreamRole(s)]) continue;
      std::deque<StreamFrame>& q = queues_[s];
      // Frames too old for this reference frame are too old for every later one.
      while (!q.empty() && q.front().timestamp_us < t - max_skew_us_) {
        ++stats_.unmatched[s];
        q.pop_front();
      }
      if (q.empty()) {
        if (flush) {
          impossible = true;
          last_mismatch_ = StreamName(s) + " has no frame left";
        } else {
          waiting = true;
        }
        continue;
      }
      if (q.front().timestamp_us > t + max_skew_us_) {
        impossible = true;
        char text[160];
        std::snprintf(text, sizeof text, "%s is %.1f ms from center depth", StreamName(s).c_str(),
                      static_cast<double>(q.front().timestamp_us - t) / 1000.0);
        last_mismatch_ = text;
        continue;
      }
      // The nearest frame in the window among those that have come. (At 30 Hz and a skew of
      // at most half a period, a window holds one frame of a stream.)
      std::size_t best = 0;
      for (std::size_t k = 1; k < q.size() && q[k].timestamp_us <= t + max_skew_us_; ++k) {
        if (std::llabs(q[k].timestamp_us - t) < std::llabs(q[best].timestamp_us - t)) best = k;
      }
      pick[s] = static_cast<int>(best);
    }
    if (impossible) {
      ++stats_.unmatched[kReference];
      ++consecutive_unmatched_;
      ref_queue.pop_front();
      continue;
    }
    if (waiting) return false;
    AssembledTriplet out;
    out.timestamp_us = t;
    out.frame_index = ref_queue.front().frame_index;
    out.images[kReference] = std::move(ref_queue.front().image);
    ref_queue.pop_front();
    for (int s = 0; s < kNumStreams; ++s) {
      if (s == kReference || !active_[StreamRole(s)]) continue;
      std::deque<StreamFrame>& q = queues_[s];
      for (int k = 0; k < pick[s]; ++k) {
        ++stats_.unmatched[s];
        q.pop_front();
      }
      out.max_skew_us = std::max<std::int64_t>(out.max_skew_us, std::llabs(q.front().timestamp_us - t));
      out.images[s] = std::move(q.front().image);
      q.pop_front();
    }
    ++stats_.triplets;
    consecutive_unmatched_ = 0;
    *triplet = std::move(out);
    return true;
  }
  return false;
}

}  // namespace halfdr
