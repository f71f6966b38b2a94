#pragma once

// `halfdr run --view`: the half-DR image in an OpenCV HighGUI window, updated per frame.
// Keys: + and - change the arm's opacity by 0.1, c toggles the class map, q or Esc stops.
// Without a display it says so once and the run goes on headless.

#include "halfdr/method/half_dr.h"

namespace halfdr::cli {

class LiveView {
 public:
  LiveView();
  ~LiveView();
  LiveView(const LiveView&) = delete;
  LiveView& operator=(const LiveView&) = delete;

  // Shows the frame and handles keys; false when the user asked to stop.
  bool Show(const HalfDrResult& result, HalfDrPipeline* pipeline);

 private:
  bool open_ = false;
  bool show_class_ = false;
};

}  // namespace halfdr::cli
