#include "halfdr/common/images.h"

#include <opencv2/imgcodecs.hpp>

#include "halfdr/common/error.h"

namespace halfdr {

void WritePng(const std::filesystem::path& path, const cv::Mat& image) {
  // No parameters: OpenCV then tunes libpng for speed (the "sub" filter, zlib level 1). An
  // explicit compression level makes libpng try every filter on every row, which takes
  // twice as long for a file no smaller. The bytes are the same every run.
  bool ok = false;
  try {
    ok = cv::imwrite(path.string(), image);
  } catch (const cv::Exception& e) {
    throw InputError(path.string() + ": cannot write the image: " + e.what());
  }
  if (!ok) throw InputError(path.string() + ": cannot write the image");
}

}  // namespace halfdr
