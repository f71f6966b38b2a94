#pragma once

// The worker threads of halfdr's parallel loops: OpenCV's (on oneTBB) and halfdr's own
// oneTBB loops share one pool, which oneTBB otherwise leaves running while the process
// exits. A program that wants a quiet exit (no thread still running while the static
// objects are destroyed, and while LeakSanitizer checks the heap) calls JoinWorkerThreads
// as main returns; halfdr's command line and test programs do.

namespace halfdr {

// Ends OpenCV's use of the pool and waits for the pool's threads to finish. True when
// they did; false when something still holds the pool (a loop running on another thread,
// another oneTBB scheduler handle), and the threads then end with the process. Later
// parallel loops still run, OpenCV's serially until cv::setNumThreads is called again.
bool JoinWorkerThreads();

// At most `threads` threads (the calling one included) for every parallel loop from now on,
// oneTBB's and OpenCV's; 0 lifts the limit (the processor count). The results are the
// same for any count (a test holds it), only the time differs.
void LimitWorkerThreads(int threads);

}  // namespace halfdr
