#include "halfdr/common/worker_threads.h"

#include <atomic>
#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/core/utility.hpp>

namespace halfdr {
namespace {

int ThreadsOfThisProcess() {
  int count = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator("/proc/self/task")) ++count;
  return count;
}

int SumInParallel() {
  std::atomic<int> sum{0};
  cv::parallel_for_(cv::Range(0, 64), [&](const cv::Range& range) {
    for (int i = range.start; i < range.end; ++i) sum += i;
  });
  return sum.load();
}

TEST(WorkerThreadsTest, JoinLeavesOnlyTheMainThreadAndLoopsStillRun) {
  const int saved = cv::getNumThreads();
  cv::setNumThreads(2);
  ASSERT_EQ(SumInParallel(), 64 * 63 / 2);
  ASSERT_TRUE(JoinWorkerThreads());
  EXPECT_EQ(ThreadsOfThisProcess(), 1);
  EXPECT_EQ(SumInParallel(), 64 * 63 / 2);
  cv::setNumThreads(2);
  EXPECT_EQ(SumInParallel(), 64 * 63 / 2);
  EXPECT_TRUE(JoinWorkerThreads());
  EXPECT_EQ(ThreadsOfThisProcess(), 1);
  cv::setNumThreads(saved);
}

}  // namespace
}  // namespace halfdr
