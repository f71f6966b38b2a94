#include "live_view.h"

#include <cstdio>
#include <cstdlib>

#include <opencv2/highgui.hpp>
#include <opencv2/imgproc.hpp>

namespace halfdr::cli {

namespace {
constexpr const char* kWindow = "halfdr";
}

LiveView::LiveView() {
  const char* display = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if ((display == nullptr || *display == '\0') && (wayland == nullptr || *wayland == '\0')) {
    std::fprintf(stderr, "halfdr: note: --view: no display (DISPLAY is not set); going on headless\n");
    return;
  }
  try {
    cv::namedWindow(kWindow, cv::WINDOW_AUTOSIZE);
    open_ = true;
  } catch (const cv::Exception& e) {
    std::fprintf(stderr, "halfdr: note: --view: cannot open a window (%s); going on headless\n", e.what());
  }
}

LiveView::~LiveView() {
  if (open_) cv::destroyWindow(kWindow);
}

bool LiveView::Show(const HalfDrResult& result, HalfDrPipeline* pipeline) {
  if (!open_) return true;
  cv::Mat shown = (show_class_ ? result.class_bgr : result.half_dr_bgr).clone();
  char caption[64];
  std::snprintf(caption, sizeof caption, "alpha %.1f%s", pipeline->params().alpha, show_class_ ? "  class map" : "");
  cv::putText(shown, caption, {8, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {255, 255, 255}, 2);
  cv::imshow(kWindow, shown);
  const int key = cv::waitKey(1);
  switch (key & 0xFF) {
    case '+':
    case '=':
      pipeline->set_alpha(pipeline->params().alpha + 0.1);
      break;
    case '-':
      pipeline->set_alpha(pipeline->params().alpha - 0.1);
      break;
    case 'c':
      show_class_ = !show_class_;
      break;
    case 'q':
    case 27:
      return false;
    default:
      break;
  }
  return true;
}

}  // namespace halfdr::cli
