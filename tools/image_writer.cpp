#include "image_writer.h"

#include <algorithm>

#include "halfdr/common/images.h"
#include "halfdr/common/error.h"
#include "halfdr/input/dataset.h"

namespace halfdr::cli {

ImageWriter::ImageWriter(std::size_t max_queued, unsigned threads) : max_queued_(max_queued) {
  const unsigned count = std::max(1u, threads);
  for (unsigned i = 0; i < count; ++i) threads_.emplace_back([this] { Loop(); });
}

ImageWriter::~ImageWriter() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  changed_.notify_all();
  for (std::thread& thread : threads_) thread.join();
}

void ImageWriter::ThrowIfFailed() {
  if (failure_) std::rethrow_exception(failure_);
}

void ImageWriter::Write(const std::string& path, const cv::Mat& image) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return queue_.size() < max_queued_ || failure_; });
  ThrowIfFailed();
  // A spare buffer of the image's size and type if one is left, else a new one.
  cv::Mat copy;
  const auto spare = std::find_if(spare_.begin(), spare_.end(), [&](const cv::Mat& m) {
    return m.size() == image.size() && m.type() == image.type();
  });
  if (spare != spare_.end()) {
    copy = *spare;
    spare_.erase(spare);
  }
  lock.unlock();
  image.copyTo(copy);
  lock.lock();
  queue_.emplace_back(path, copy);
  lock.unlock();
  changed_.notify_all();
}

void ImageWriter::Finish() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return (queue_.empty() && busy_ == 0) || failure_; });
  ThrowIfFailed();
}

void ImageWriter::Loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    changed_.wait(lock, [this] { return !queue_.empty() || closing_; });
    if (queue_.empty()) return;  // closing, and nothing left
    auto [path, image] = std::move(queue_.front());
    queue_.pop_front();
    ++busy_;
    lock.unlock();
    changed_.notify_all();
    std::exception_ptr error;
    try {
      WritePng(path, image);
    } catch (const InputError&) {
      error = std::current_exception();
    }
    lock.lock();
    --busy_;
    // Its buffer serves a later copy (a bounded number: as many as can be queued).
    if (spare_.size() < max_queued_) spare_.push_back(image);
    if (error && !failure_) failure_ = error;
    changed_.notify_all();
  }
}

}  // namespace halfdr::cli
