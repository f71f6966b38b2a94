#include "video_out.h"

#include <algorithm>
#include <filesystem>

#include "halfdr/common/error.h"

namespace halfdr::cli {

namespace {

int FourCc(const std::string& path) {
  const std::string extension = std::filesystem::path(path).extension().string();
  if (extension == ".mp4") return cv::VideoWriter::fourcc('a', 'v', 'c', '1');
  return cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
}

}  // namespace

void VideoOut::CheckPath(const std::string& path, const std::string& option) {
  const std::string extension = std::filesystem::path(path).extension().string();
  if (std::filesystem::is_directory(path) || (extension != ".mp4" && extension != ".avi")) {
    throw InputError(option + " " + path + ": expected a .mp4 (H.264, which browsers play) or .avi (Motion JPEG) file to write");
  }
}

VideoOut::VideoOut(const std::string& path, const std::string& option, cv::Size size)
    : path_(path), option_(option), size_(size) {
  CheckPath(path, option);
  // Opened once now to find out whether it can be, before any frame is worked on.
  Open(30);
  writer_.release();
  rate_hz_ = 0;
}

VideoOut::~VideoOut() {
  try {
    Finish();
  } catch (...) {  // NOLINT(bugprone-empty-catch): a destructor does not throw
  }
}

void VideoOut::Open(double rate_hz) {
  if (!writer_.open(path_, FourCc(path_), rate_hz, size_)) {
    throw InputError(option_ + " " + path_ +
                     ": cannot write a video there (a writable directory, and this OpenCV's FFmpeg with the codec)");
  }
  rate_hz_ = rate_hz;
}

void VideoOut::Write(const cv::Mat& bgr, std::int64_t timestamp_us) {
  ++frames_;
  if (writer_.isOpened()) {
    writer_.write(bgr);
    return;
  }
  if (first_.empty()) {
    bgr.copyTo(first_);
    first_us_ = timestamp_us;
    return;
  }
  const double interval_s = static_cast<double>(timestamp_us - first_us_) * 1e-6;
  Open(interval_s > 0 ? std::clamp(1.0 / interval_s, 0.1, 240.0) : 30.0);
  writer_.write(first_);
  first_.release();
  writer_.write(bgr);
}

double VideoOut::Finish() {
  if (finished_) return rate_hz_;
  finished_ = true;
  if (!first_.empty()) {
    Open(30);
    writer_.write(first_);
    first_.release();
  }
  writer_.release();
  return rate_hz_;
}

}  // namespace halfdr::cli
