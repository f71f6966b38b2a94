#include "image_writer.h"

#include "halfdr/common/images.h"
#include "halfdr/common/error.h"
#include "halfdr/input/dataset.h"

namespace halfdr::cli {

ImageWriter::ImageWriter(std::size_t max_queued) : max_queued_(max_queued), thread_([this] { Loop(); }) {}

ImageWriter::~ImageWriter() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void ImageWriter::ThrowIfFailed() {
  if (failure_) std::rethrow_exception(failure_);
}

void ImageWriter::Write(const std::string& path, const cv::Mat& image) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return queue_.size() < max_queued_ || failure_; });
  ThrowIfFailed();
  queue_.emplace_back(path, image.clone());
  lock.unlock();
  changed_.notify_all();
}

void ImageWriter::Finish() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return (queue_.empty() && !busy_) || failure_; });
  ThrowIfFailed();
}

void ImageWriter::Loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    changed_.wait(lock, [this] { return !queue_.empty() || closing_; });
    if (queue_.empty()) return;  // closing, and nothing left
    auto [path, image] = std::move(queue_.front());
    queue_.pop_front();
    busy_ = true;
    lock.unlock();
    changed_.notify_all();
    std::exception_ptr error;
    try {
      WritePng(path, image);
    } catch (const InputError&) {
      error = std::current_exception();
    }
    lock.lock();
    busy_ = false;
    if (error && !failure_) failure_ = error;
    changed_.notify_all();
  }
}

}  // namespace halfdr::cli
