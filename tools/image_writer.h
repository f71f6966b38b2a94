#pragma once

// Writes images on threads of their own, so that encoding them does not hold up the frames
// (halfdr run writes seven PNGs per frame), each thread taking the next image queued.
// Images are copied when queued, into buffers kept for the next ones; the queue is
// bounded, so a slow disk slows the run instead of filling the memory.

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

namespace halfdr::cli {

class ImageWriter {
 public:
  // Images are written as PNG (WritePng) by `threads` threads; at most max_queued wait. One
  // by default: on two cores, with the frames read ahead (prefetch.h), a second encoding
  // thread slowed halfdr run by 4 % (docs/speed.md).
  explicit ImageWriter(std::size_t max_queued = 28, unsigned threads = 1);
  // Writes what is still queued, then ends the threads (errors are dropped here: call
  // Finish to see them).
  ~ImageWriter();
  ImageWriter(const ImageWriter&) = delete;
  ImageWriter& operator=(const ImageWriter&) = delete;

  // Queues a copy of `image` for `path`; waits while the queue is full. Throws the first
  // write that failed so far (InputError naming the file).
  void Write(const std::string& path, const cv::Mat& image);
  // Waits until everything queued is written; throws the first write that failed.
  void Finish();

 private:
  void Loop();
  void ThrowIfFailed();

  const std::size_t max_queued_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::pair<std::string, cv::Mat>> queue_;
  std::vector<cv::Mat> spare_;  // buffers of images written, for the next copies
  std::size_t busy_ = 0;        // images the threads are writing
  bool closing_ = false;
  std::exception_ptr failure_;
  std::vector<std::thread> threads_;
};

}  // namespace halfdr::cli
