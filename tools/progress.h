#pragma once

// A progress bar on stderr when it is a terminal; silent otherwise (CI logs, pipes). Each
// update rewrites the whole line (ANSI "erase to the end of the line"), and Finish()
// erases it, so that what is printed next starts on a clean line.

#include <chrono>
#include <cstdio>
#include <string>

#include <unistd.h>

namespace halfdr::cli {

class Progress {
 public:
  Progress(std::string what, int total)
      : what_(std::move(what)), total_(total), enabled_(isatty(STDERR_FILENO) != 0),
        start_(std::chrono::steady_clock::now()) {}
  ~Progress() { Finish(); }
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void Update(int done) {
    if (!enabled_ || total_ <= 0) return;
    const double seconds = Elapsed();
    const double rate = seconds > 0 ? done / seconds : 0;
    const int width = 30;
    const int filled = done * width / total_;
    std::fprintf(stderr, "\r\033[K%s [%s%s] %d/%d %.1f/s", what_.c_str(), std::string(static_cast<std::size_t>(filled), '#').c_str(),
                 std::string(static_cast<std::size_t>(width - filled), ' ').c_str(), done, total_, rate);
    if (rate > 0 && done < total_) std::fprintf(stderr, ", %.0f s left", (total_ - done) / rate);
    std::fflush(stderr);
  }
  void Finish() {
    if (enabled_ && !finished_) std::fprintf(stderr, "\r\033[K");
    finished_ = true;
  }
  double Elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::string what_;
  int total_;
  bool enabled_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace halfdr::cli
