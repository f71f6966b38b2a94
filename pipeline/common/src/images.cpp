#include "halfdr/common/images.h"

#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <string_view>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "halfdr/common/error.h"
#include "halfdr/common/files.h"
#include "halfdr/common/png_encoder.h"

namespace halfdr {

namespace {

constexpr std::string_view kPngSignature = "\x89PNG\r\n\x1a\n";

std::uint32_t BigEndian32(const std::vector<unsigned char>& bytes, std::size_t at) {
  return (std::uint32_t{bytes[at]} << 24) | (std::uint32_t{bytes[at + 1]} << 16) | (std::uint32_t{bytes[at + 2]} << 8) |
         std::uint32_t{bytes[at + 3]};
}

// What is wrong with a PNG's chunks (empty when nothing): each must be whole, with its CRC,
// up to IEND (the PNG specification, section 5). libpng would find the same, but print it.
std::string PngProblem(const std::vector<unsigned char>& bytes) {
  std::size_t at = kPngSignature.size();
  while (true) {
    if (at + 8 > bytes.size()) return "a PNG cut off at byte " + std::to_string(bytes.size()) + ", before its end";
    const std::uint32_t length = BigEndian32(bytes, at);
    const std::string type(bytes.begin() + static_cast<std::ptrdiff_t>(at + 4), bytes.begin() + static_cast<std::ptrdiff_t>(at + 8));
    if (length > 0x7FFFFFFFu || at + 12 + length > bytes.size()) {
      return "a PNG cut off at byte " + std::to_string(bytes.size()) + ", in its " + type + " chunk";
    }
    const uLong crc = crc32(crc32(0L, Z_NULL, 0), bytes.data() + at + 4, static_cast<uInt>(length + 4));
    if (crc != BigEndian32(bytes, at + 8 + length)) {
      return "a damaged PNG: its " + type + " chunk at byte " + std::to_string(at) + " fails its CRC";
    }
    at += 12 + length;
    if (type == "IEND") return "";
  }
}

// What is wrong with a JPEG's end (empty when nothing): its last marker, EOI, must be there.
std::string JpegProblem(const std::vector<unsigned char>& bytes) {
  std::size_t end = bytes.size();
  while (end > 2 && bytes[end - 1] == 0) --end;  // zero padding after EOI is harmless
  if (end >= 4 && bytes[end - 2] == 0xFF && bytes[end - 1] == 0xD9) return "";
  return "a JPEG cut off before its end";
}

bool StartsWith(const std::vector<unsigned char>& bytes, std::string_view start) {
  return bytes.size() >= start.size() && std::equal(start.begin(), start.end(), bytes.begin(),
                                                    [](char a, unsigned char b) { return static_cast<unsigned char>(a) == b; });
}

}  // namespace

cv::Mat ReadImage(const std::filesystem::path& path, int flags, const std::string& expected) {
  const auto fail = [&](const std::string& why) {
    return InputError(path.string() + ": cannot read the image (" + why + "); expected " + expected);
  };
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) throw fail("a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw fail(std::filesystem::exists(path, error) ? "cannot open the file" : "no such file");
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string problem;
  if (StartsWith(bytes, kPngSignature)) problem = PngProblem(bytes);
  if (StartsWith(bytes, "\xFF\xD8\xFF")) problem = JpegProblem(bytes);
  if (!problem.empty()) throw fail(problem);
  cv::Mat image;
  try {
    image = cv::imdecode(bytes, flags);
  } catch (const cv::Exception&) {
    image.release();
  }
  if (image.empty()) throw fail(bytes.empty() ? "an empty file" : "not an image file OpenCV decodes");
  return image;
}

void WritePng(const std::filesystem::path& path, const cv::Mat& image) {
  thread_local std::string png;  // kept: its memory serves the thread's next image
  try {
    EncodePng(image, &png);
  } catch (const InputError& e) {
    throw InputError(path.string() + ": cannot write the image: " + e.what());
  }
  WriteTextFile(path, png, "the image");
}

}  // namespace halfdr
