#include "halfdr/common/worker_threads.h"

#include <new>

#include <oneapi/tbb/global_control.h>
#include <opencv2/core/utility.hpp>

namespace halfdr {

bool JoinWorkerThreads() {
  oneapi::tbb::task_scheduler_handle scheduler(oneapi::tbb::attach{});
  // OpenCV keeps a task arena on the pool for its loops; while it lives oneTBB will not
  // finish. Zero threads ends the arena.
  cv::setNumThreads(0);
  return oneapi::tbb::finalize(scheduler, std::nothrow);
}

}  // namespace halfdr
