#include "halfdr/common/png_encoder.h"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "halfdr/common/error.h"

namespace halfdr {

namespace {

// libpng's defaults as OpenCV sets them for a PNG written without parameters
// (docs/formats.md#images): the "sub" filter on every row, zlib level 1 with run-length
// matching, zlib's default memory level, and IDAT chunks of libpng's 8 KiB buffer.
constexpr int kLevel = 1;
constexpr int kStrategy = Z_RLE;
constexpr int kMemLevel = 8;
constexpr std::size_t kIdatBytes = 8192;
constexpr std::size_t kSmallData = 16384;  // libpng narrows zlib's window for data up to this

void Put32(std::uint32_t value, std::string* out) {
  const std::array<char, 4> bytes{static_cast<char>(value >> 24), static_cast<char>(value >> 16),
                                  static_cast<char>(value >> 8), static_cast<char>(value)};
  out->append(bytes.data(), bytes.size());
}

void PutChunk(const char* type, const unsigned char* data, std::size_t length, std::string* out) {
  Put32(static_cast<std::uint32_t>(length), out);
  const std::size_t start = out->size();
  out->append(type, 4);
  if (length > 0) out->append(reinterpret_cast<const char*>(data), length);
  const uLong crc = crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(out->data() + start),
                          static_cast<uInt>(length + 4));
  Put32(static_cast<std::uint32_t>(crc), out);
}

// zlib's window as libpng chooses it for `data_size` bytes of filtered rows: the smallest
// that still holds the data and the 262 bytes zlib looks ahead, for small images.
int WindowBits(std::size_t data_size) {
  int bits = 15;
  if (data_size <= kSmallData) {
    std::size_t half_window = std::size_t{1} << (bits - 1);
    while (data_size + 262 <= half_window) {
      half_window >>= 1;
      --bits;
    }
  }
  return bits;
}

// libpng's rewrite of the zlib header of a small image's first IDAT: the window it names is
// the smallest that holds the data (inflate, unlike deflate, needs no look-ahead).
void NarrowZlibHeader(std::size_t data_size, unsigned char* header) {
  if (data_size > kSmallData) return;
  unsigned int cmf = header[0];
  if ((cmf & 0x0f) != 8 || (cmf & 0xf0) > 0x70) return;
  unsigned int cinfo = cmf >> 4;
  unsigned int half_window = 1U << (cinfo + 7);
  if (data_size > half_window) return;
  do {
    half_window >>= 1;
    --cinfo;
  } while (cinfo > 0 && data_size <= half_window);
  cmf = (cmf & 0x0f) | (cinfo << 4);
  header[0] = static_cast<unsigned char>(cmf);
  unsigned int flags = header[1] & 0xe0u;
  flags += 0x1f - ((cmf << 8) + flags) % 0x1f;
  header[1] = static_cast<unsigned char>(flags);
}

// One row of the image as PNG stores it (RGB order, 16-bit samples big-endian) after the
// "sub" filter, behind the filter's code: each byte less the byte one pixel before it. The
// filter works byte by byte within a pixel, so it is applied first, in OpenCV's order, and
// the bytes are put in PNG's order after (the same bytes, in loops the compiler vectorizes).
void FilterRow(const cv::Mat& image, int v, std::vector<unsigned char>* sub, std::vector<unsigned char>* filtered) {
  const int channels = image.channels();
  const std::size_t pixel = image.elemSize();
  const std::size_t bytes = pixel * static_cast<std::size_t>(image.cols);
  const unsigned char* in = image.ptr<unsigned char>(v);
  unsigned char* out = filtered->data();
  // libpng drops "sub" for an image one pixel wide, where it changes nothing: "none".
  out[0] = image.cols == 1 ? 0 : 1;
  // Gray needs no reordering of channels: filtered straight into place.
  unsigned char* d = channels == 1 ? out + 1 : sub->data();
  const std::size_t reach = std::min(pixel, bytes);
  for (std::size_t i = 0; i < reach; ++i) d[i] = in[i];
  if (image.cols > 1) {
    for (std::size_t i = reach; i < bytes; ++i) d[i] = static_cast<unsigned char>(in[i] - in[i - pixel]);
  }
  if (channels >= 3) {
    // OpenCV's channels are BGR(A); PNG's are RGB(A).
    const cv::Mat from(1, image.cols, image.type(), d);
    cv::Mat to(1, image.cols, image.type(), out + 1);
    cv::cvtColor(from, to, channels == 3 ? cv::COLOR_BGR2RGB : cv::COLOR_BGRA2RGBA);
  }
  if (image.elemSize1() == 2) {
    // Big-endian samples.
    unsigned char* b = out + 1;
    for (std::size_t i = 0; i + 1 < bytes; i += 2) std::swap(b[i], b[i + 1]);
  }
}

// A zlib stream kept between images (reset, which gives the bytes of a new one), with the
// buffers of one image.
class Compressor {
 public:
  Compressor() = default;
  Compressor(const Compressor&) = delete;
  Compressor& operator=(const Compressor&) = delete;
  ~Compressor() { Stop(); }

  // The stream, ready for an image with zlib's window of `window_bits`.
  z_stream& Start(int window_bits) {
    if (started_ && window_bits == window_bits_ && deflateReset(&stream_) == Z_OK) return stream_;
    Stop();
    stream_ = z_stream{};
    if (deflateInit2(&stream_, kLevel, Z_DEFLATED, window_bits, kMemLevel, kStrategy) != Z_OK) {
      throw InputError("zlib: cannot start compressing a PNG");
    }
    started_ = true;
    window_bits_ = window_bits;
    return stream_;
  }
  void Stop() {
    if (started_) deflateEnd(&stream_);
    started_ = false;
  }

  std::vector<unsigned char> compressed;
  std::vector<unsigned char> sub;
  std::vector<unsigned char> filtered;

 private:
  z_stream stream_{};
  bool started_ = false;
  int window_bits_ = 0;
};

bool EncodesItself(const cv::Mat& image) {
  const int depth = image.depth();
  const int channels = image.channels();
  return (depth == CV_8U || depth == CV_16U) && (channels == 1 || channels == 3 || channels == 4);
}

}  // namespace

void EncodePng(const cv::Mat& image, std::string* png) {
  HALFDR_CHECK(png != nullptr);
  png->clear();
  if (image.empty()) throw InputError("cannot encode an empty image as PNG");
  if (!EncodesItself(image)) {
    std::vector<unsigned char> bytes;
    if (!cv::imencode(".png", image, bytes)) throw InputError("cannot encode a " + cv::typeToString(image.type()) + " image as PNG");
    png->assign(bytes.begin(), bytes.end());
    return;
  }
  const std::size_t row_bytes = image.elemSize() * static_cast<std::size_t>(image.cols);
  const std::size_t data_size = (row_bytes + 1) * static_cast<std::size_t>(image.rows);

  png->append("\x89PNG\r\n\x1a\n", 8);
  std::array<unsigned char, 13> header{};
  const auto width = static_cast<std::uint32_t>(image.cols);
  const auto height = static_cast<std::uint32_t>(image.rows);
  for (int i = 0; i < 4; ++i) {
    header[static_cast<std::size_t>(i)] = static_cast<unsigned char>(width >> (24 - 8 * i));
    header[static_cast<std::size_t>(4 + i)] = static_cast<unsigned char>(height >> (24 - 8 * i));
  }
  header[8] = static_cast<unsigned char>(8 * image.elemSize1());
  header[9] = image.channels() == 1 ? 0 : image.channels() == 3 ? 2 : 6;  // gray, RGB, RGBA
  PutChunk("IHDR", header.data(), header.size(), png);

  // The compressor and buffers stay with the thread between images: a run writes seven
  // images a frame, and zlib's state alone is a quarter of a megabyte.
  thread_local Compressor compressor;
  z_stream& zs = compressor.Start(WindowBits(data_size));
  std::vector<unsigned char>& compressed = compressor.compressed;
  compressed.resize(deflateBound(&zs, static_cast<uLong>(data_size)));
  compressor.sub.resize(row_bytes);
  compressor.filtered.resize(row_bytes + 1);
  zs.next_out = compressed.data();
  zs.avail_out = static_cast<uInt>(compressed.size());
  int status = Z_OK;
  for (int v = 0; v < image.rows && status == Z_OK; ++v) {
    FilterRow(image, v, &compressor.sub, &compressor.filtered);
    zs.next_in = compressor.filtered.data();
    zs.avail_in = static_cast<uInt>(compressor.filtered.size());
    status = deflate(&zs, v + 1 == image.rows ? Z_FINISH : Z_NO_FLUSH);
  }
  const std::size_t length = compressed.size() - zs.avail_out;
  if (status != Z_STREAM_END) {
    compressor.Stop();
    throw InputError("zlib: cannot compress a PNG (status " + std::to_string(status) + ")");
  }
  NarrowZlibHeader(data_size, compressed.data());
  for (std::size_t at = 0; at < length; at += kIdatBytes) {
    PutChunk("IDAT", compressed.data() + at, std::min(kIdatBytes, length - at), png);
  }
  PutChunk("IEND", nullptr, 0, png);
}

}  // namespace halfdr
