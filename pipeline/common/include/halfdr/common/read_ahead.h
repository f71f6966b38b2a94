#pragma once

// Reading one item ahead on a thread of its own: while the caller works on an item, the
// next is read (a dataset's frame decoded, a scene's frame simulated). The items, their
// order and their bytes are the reader's own; an error the reader throws reaches the caller
// at the item it belongs to, and ends the items.

#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>

#include <opencv2/core.hpp>

#include "halfdr/common/error.h"

namespace halfdr {

template <typename T>
class ReadAhead {
 public:
  // `read` gives the next item (false at the end), on the reading thread; `keep` copies what
  // it gave into storage of ours, which a reader's next item may not overwrite (a reader
  // may hand out its own buffers: the simulator does). Nothing is read before the first
  // call to Next.
  ReadAhead(std::function<bool(T*)> read, std::function<void(const T&, T*)> keep)
      : read_(std::move(read)), keep_(std::move(keep)) {}
  // Waits for the item being read, then ends the thread.
  ~ReadAhead() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      closing_ = true;
    }
    changed_.notify_all();
    if (thread_.joinable()) thread_.join();
  }
  ReadAhead(const ReadAhead&) = delete;
  ReadAhead& operator=(const ReadAhead&) = delete;

  // The next item, as `read` gave it (a copy made by `keep`), or false at the end; rethrows
  // what `read` threw. The storage `item` held before is reused for a later item: nothing of
  // it may be kept (a copy may).
  bool Next(T* item) {
    HALFDR_CHECK(item != nullptr);
    std::unique_lock<std::mutex> lock(mutex_);
    if (!thread_.joinable()) {
      wanted_ = true;
      thread_ = std::thread([this] { Loop(); });
    }
    changed_.wait(lock, [this] { return ready_ || finished_; });
    if (!ready_) return false;  // the end, or the error, was given before
    ready_ = false;
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
    if (!more_) return false;
    std::swap(*item, ahead_);
    // The next item is read into the storage the caller has just given back.
    wanted_ = true;
    lock.unlock();
    changed_.notify_all();
    return true;
  }

 private:
  void Loop() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      changed_.wait(lock, [this] { return wanted_ || closing_; });
      if (closing_) return;
      wanted_ = false;
      lock.unlock();
      bool more = false;
      std::exception_ptr error;
      try {
        more = read_(&read_item_);
        if (more) keep_(read_item_, &ahead_);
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

  std::function<bool(T*)> read_;
  std::function<void(const T&, T*)> keep_;
  std::mutex mutex_;
  std::condition_variable changed_;
  T read_item_;            // what `read` gave, perhaps in the reader's own buffers
  T ahead_;                // a copy of it in storage of ours, when ready_
  bool wanted_ = false;    // the thread is to read the next item
  bool ready_ = false;     // ahead_ holds the next item (or its end, or its error)
  bool more_ = true;       // `read` gave an item
  bool finished_ = false;  // the reader ended or failed: the thread has stopped
  bool closing_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

// `from` into `to`, in to's own memory where it has the size and type already (an empty
// image stays empty).
inline void KeepImage(const cv::Mat& from, cv::Mat* to) {
  if (from.empty()) {
    to->release();
  } else {
    from.copyTo(*to);
  }
}

}  // namespace halfdr
