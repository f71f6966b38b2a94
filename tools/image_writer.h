#pragma once

// Writes images on a thread of its own, so that encoding them does not hold up the frames
// (halfdr run writes seven PNGs per frame). Images are copied when queued and written in
// the order given; the queue is bounded, so a slow disk slows the run instead of filling
// the memory.

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <utility>

#include <opencv2/core.hpp>

namespace halfdr::cli {

class ImageWriter {
 public:
  // Images are written as PNG (WritePng); at most max_queued wait.
  explicit ImageWriter(std::size_t max_queued = 28);
  // Writes what is still queued, then ends the thread (errors are dropped here: call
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
  bool busy_ = false;  // the thread holds an image it is writing
  bool closing_ = false;
  std::exception_ptr failure_;
  std::thread thread_;
};

}  // namespace halfdr::cli
