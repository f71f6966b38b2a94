#include "halfdr/common/worker_threads.h"

#include <memory>
#include <new>

#include <oneapi/tbb/global_control.h>
#include <opencv2/core/utility.hpp>

namespace halfdr {

namespace {

// LimitWorkerThreads's limit while it holds.
std::unique_ptr<oneapi::tbb::global_control>& Limit() {
  static std::unique_ptr<oneapi::tbb::global_control> limit;
  return limit;
}

}  // namespace

bool JoinWorkerThreads() {
  Limit().reset();
  oneapi::tbb::task_scheduler_handle scheduler(oneapi::tbb::attach{});
  // OpenCV keeps a task arena on the pool for its loops; while it lives oneTBB will not
  // finish. Zero threads ends the arena.
  cv::setNumThreads(0);
  return oneapi::tbb::finalize(scheduler, std::nothrow);
}

void LimitWorkerThreads(int threads) {
  Limit().reset();
  if (threads > 0) {
    Limit() = std::make_unique<oneapi::tbb::global_control>(oneapi::tbb::global_control::max_allowed_parallelism,
                                                         static_cast<std::size_t>(threads));
  }
  cv::setNumThreads(threads > 0 ? threads : -1);
}

}  // namespace halfdr
