#include "halfdr/input/prefetch.h"

#include <utility>

#include "halfdr/geometry/per_camera.h"

#include "halfdr/common/error.h"

namespace halfdr {

namespace {

// `from` into `to`, images and all, in to's own memory where its images have the size and
// type already: a source may give its own buffers (the simulator does), which its next
// frame overwrites while the caller still runs this one.
void CopyTriplet(const Triplet& from, Triplet* to) {
  to->index = from.index;
  to->timestamp_us = from.timestamp_us;
  to->q = from.q;
  for (CameraRole role : kCameraRoles) {
    const RgbdView& f = from.views[role];
    RgbdView& t = to->views[role];
    for (const auto& [source, copy] : {std::pair{&f.color_bgr, &t.color_bgr}, {&f.depth_mm, &t.depth_mm}, {&f.arm_mask, &t.arm_mask}}) {
      if (source->empty()) {
        copy->release();
      } else {
        source->copyTo(*copy);
      }
    }
  }
}

}  // namespace

PrefetchFrameSource::PrefetchFrameSource(FrameSource* source) : source_(source) { HALFDR_CHECK(source_ != nullptr); }

PrefetchFrameSource::~PrefetchFrameSource() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
}

bool PrefetchFrameSource::Next(Triplet* triplet) {
  HALFDR_CHECK(triplet != nullptr);
  std::unique_lock<std::mutex> lock(mutex_);
  if (!thread_.joinable()) {
    // The first frame: read ahead from now on.
    wanted_ = true;
    thread_ = std::thread([this] { Loop(); });
  }
  changed_.wait(lock, [this] { return ready_ || finished_; });
  if (!ready_) return false;  // the end, or the error, was given before
  ready_ = false;
  // The source stops at its error, as it would without this wrapper.
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  if (!more_) return false;
  std::swap(*triplet, ahead_);
  // The next frame is read into the images the caller has just given back.
  wanted_ = true;
  lock.unlock();
  changed_.notify_all();
  return true;
}

void PrefetchFrameSource::Loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    changed_.wait(lock, [this] { return wanted_ || closing_; });
    if (closing_) return;
    wanted_ = false;
    lock.unlock();
    bool more = false;
    std::exception_ptr error;
    try {
      more = source_->Next(&read_);
      if (more) CopyTriplet(read_, &ahead_);
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    more_ = more;
    error_ = error;
    ready_ = true;
    // After the end, or an error, nothing more is read.
    finished_ = !more || error;
    changed_.notify_all();
    if (finished_) return;
  }
}

}  // namespace halfdr
