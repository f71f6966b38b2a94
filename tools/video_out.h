#pragma once

// --video FILE: images as a video at the data's frame rate. By the file's extension: .mp4
// is H.264, which browsers play (OpenCV through Debian's FFmpeg and its x264); .avi is
// Motion JPEG. (No .webm: OpenCV 4.6 warns on stderr for every WebM tag.) The rate comes
// from the first two frames' timestamps (a dataset rendered with --every 10 plays at a
// tenth of the orbit's rate), so the first frame waits for the second.

#include <cstdint>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

namespace halfdr::cli {

class VideoOut {
 public:
  // Throws InputError naming `option` and the path when it is not a .mp4 or .avi
  // file, or when no video can be written there (the directory, the codec).
  VideoOut(const std::string& path, const std::string& option, cv::Size size);
  ~VideoOut();
  VideoOut(const VideoOut&) = delete;
  VideoOut& operator=(const VideoOut&) = delete;

  void Write(const cv::Mat& bgr, std::int64_t timestamp_us);
  // Writes what waits (a video of one frame plays at 30 Hz) and closes the file; the
  // frames per second it was written at, 0 when no frame came.
  double Finish();

  // The frames given to Write.
  int frames() const { return frames_; }

  static void CheckPath(const std::string& path, const std::string& option);

 private:
  void Open(double rate_hz);

  std::string path_, option_;
  cv::Size size_;
  cv::VideoWriter writer_;
  cv::Mat first_;
  std::int64_t first_us_ = 0;
  double rate_hz_ = 0;
  int frames_ = 0;
  bool finished_ = false;
};

}  // namespace halfdr::cli
