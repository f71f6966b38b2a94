// The main of halfdr's test programs: Google Test's, and the worker threads joined before
// the exit (halfdr/common/worker_threads.h), so that LeakSanitizer's check at exit never
// races a thread of the pool that is still ending.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "halfdr/common/worker_threads.h"

int main(int argc, char** argv) {
  ::testing::InitGoogleMock(&argc, argv);
  const int result = RUN_ALL_TESTS();
  halfdr::JoinWorkerThreads();
  return result;
}
