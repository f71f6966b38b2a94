#include "halfdr/method/background_memory.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string_view>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "halfdr/common/error.h"
#include "halfdr/geometry/camera.h"
#include "halfdr/method/hidden_area.h"

namespace halfdr {

namespace {

constexpr float kNever = -std::numeric_limits<float>::infinity();

std::uint16_t ToMm(float depth_m) {
  const float mm = depth_m * 1e3f + 0.5f;
  return mm >= 1.0f && mm < 65535.0f ? static_cast<std::uint16_t>(mm) : kNoDepth;
}

// A pixel's running mean: one pointer per channel plane (B, G, R), 1/16 levels.
struct Mean {
  std::array<std::uint16_t*, 3> planes;
  std::uint16_t operator[](int k) const { return *planes[static_cast<std::size_t>(k)]; }
  void Set(int k, int value) const { *planes[static_cast<std::size_t>(k)] = static_cast<std::uint16_t>(value); }
};

Mean MeanAt(const std::array<std::uint16_t*, 3>& row, int u) { return {{row[0] + u, row[1] + u, row[2] + u}}; }

// The agree-or-replace rule in integers: colors in 1/16 levels, weights in 1/65536.
struct Rule {
  int color16 = 256;
  int depth_floor_mm = 10;
  int depth_ratio_q16 = 1311;
  int max_samples = 8;
  std::array<int, 256> weight_q16{};  // 65536 / n

  explicit Rule(const BackgroundMemoryParams& p)
      : color16(static_cast<int>(std::lround(16 * p.color_change_levels))),
        depth_floor_mm(static_cast<int>(std::lround(p.depth_floor_mm))),
        depth_ratio_q16(static_cast<int>(std::lround(65536 * p.depth_ratio))),
        max_samples(p.max_samples) {
    for (int n = 1; n < 256; ++n) weight_q16[static_cast<std::size_t>(n)] = (65536 + n / 2) / n;
  }

  template <typename MeanLike>
  bool Agrees(const MeanLike& mean, const std::uint8_t* color, int z_memory, int z) const {
    for (int k = 0; k < 3; ++k) {
      const int d = static_cast<int>(mean[k]) - 16 * color[k];
      if (d > color16 || d < -color16) return false;
    }
    return z_memory == kNoDepth || z == kNoDepth || DepthAgrees(z_memory, z);
  }

  bool DepthAgrees(int z_memory, int z) const {
    const int tolerance = std::max(depth_floor_mm, (z_memory * depth_ratio_q16) >> 16);
    const int dz = z - z_memory;
    return dz <= tolerance && dz >= -tolerance;
  }

  // Joins the observation to the mean when it agrees; else it replaces the memory.
  // Returns whether it replaced something the memory held (a change).
  bool Take(const Mean& mean, std::uint8_t* n, std::uint16_t* z_memory, const std::uint8_t* color, int z) const {
    if (*n > 0 && Agrees(mean, color, *z_memory, z)) {
      const int samples = std::min<int>(*n + 1, max_samples);
      const int w = weight_q16[static_cast<std::size_t>(samples)];
      *n = static_cast<std::uint8_t>(samples);
      for (int k = 0; k < 3; ++k) mean.Set(k, mean[k] + (((16 * color[k] - mean[k]) * w + 32768) >> 16));
      if (z != kNoDepth) {
        *z_memory = static_cast<std::uint16_t>(*z_memory == kNoDepth ? z : *z_memory + (((z - *z_memory) * w + 32768) >> 16));
      }
      return false;
    }
    const bool held = *n > 0;
    *n = 1;
    for (int k = 0; k < 3; ++k) mean.Set(k, 16 * color[k]);
    *z_memory = static_cast<std::uint16_t>(z);
    return held;
  }
};

// One row of the center's observation and of the memory it updates.
struct CenterRow {
  const std::uint8_t* color;     // BGR
  const std::uint16_t* depth;    // mm; nullptr: no depth
  const std::uint8_t* excluded;  // nonzero: not taken; nullptr: none
  std::array<std::uint16_t*, 3> mean;
  std::uint8_t* samples;
  std::uint16_t* depth_memory;
  float* time;
  std::uint8_t* source;
  std::uint8_t* changed;  // set to 255 where the observation replaced what was held
};

// N pixels at a time in GCC's vector extensions: one source, compiled for the baseline
// (x86-64: SSE2, 8 lanes of 16 bits, the width it compares natively) and, in a second
// function, for AVX2 (16 lanes), chosen at run time.
// The helpers pass vectors by value: GCC warns that their calling convention differs
// between targets (-Wpsabi), which does not matter for functions of internal linkage that
// are always inlined. (GCC reports it at the end of the file, so it is off from here on.)
#pragma GCC diagnostic ignored "-Wpsabi"
// N lanes of each element type, N = 8 or 16 (GCC takes no vector size that depends on a
// template parameter).
template <int N>
struct Lanes;
template <>
struct Lanes<8> {
  using U8 = std::uint8_t __attribute__((vector_size(8)));
  using U16 = std::uint16_t __attribute__((vector_size(16)));
  using I16 = std::int16_t __attribute__((vector_size(16)));
  using U32 = std::uint32_t __attribute__((vector_size(32)));
  using I32 = std::int32_t __attribute__((vector_size(32)));
};
template <>
struct Lanes<16> {
  using U8 = std::uint8_t __attribute__((vector_size(16)));
  using U16 = std::uint16_t __attribute__((vector_size(32)));
  using I16 = std::int16_t __attribute__((vector_size(32)));
  using U32 = std::uint32_t __attribute__((vector_size(64)));
  using I32 = std::int32_t __attribute__((vector_size(64)));
};
template <int N> using U8v = typename Lanes<N>::U8;
template <int N> using U16v = typename Lanes<N>::U16;
template <int N> using I16v = typename Lanes<N>::I16;
template <int N> using U32v = typename Lanes<N>::U32;
template <int N> using I32v = typename Lanes<N>::I32;

template <typename V>
[[gnu::always_inline]] inline void Load(const void* from, V* v) {
  std::memcpy(v, from, sizeof(V));
}
template <typename V>
[[gnu::always_inline]] inline void Store(const V& v, void* to) {
  std::memcpy(to, &v, sizeof(V));
}

// a + ((b w - a w + 2^15) >> 16), the running mean's step of Rule::Take, in 32 bits: b - a
// times w stays within 31 bits where it is used (|b - a| < 2^15, w <= 2^15).
template <int N>
[[gnu::always_inline]] inline U16v<N> MeanStep(const U16v<N>& a, const U16v<N>& b, const U32v<N>& w) {
  const U32v<N> difference = __builtin_convertvector(b, U32v<N>) * w - __builtin_convertvector(a, U32v<N>) * w;
  const I32v<N> step = (reinterpret_cast<const I32v<N>&>(difference) + 32768) >> 16;
  return a + __builtin_convertvector(step, U16v<N>);
}

// Unsigned 16-bit comparisons as signed ones on values offset by 2^15: x86's baseline
// compares signed lanes only, and GCC does an unsigned compare there lane by lane.
template <int N>
[[gnu::always_inline]] inline I16v<N> Signed(const U16v<N>& a) {
  const U16v<N> flipped = a ^ 0x8000;
  return reinterpret_cast<const I16v<N>&>(flipped);
}
template <int N>
[[gnu::always_inline]] inline I16v<N> LessEqual(const U16v<N>& a, const U16v<N>& b) {
  return Signed<N>(a) <= Signed<N>(b);
}
// Lanes of a where mask (all ones or zero) is set, else of b.
template <typename V, typename M>
[[gnu::always_inline]] inline V Select(const M& mask, const V& a, const V& b) {
  const V m = reinterpret_cast<const V&>(mask);
  return (a & m) | (b & ~m);
}
template <int N>
[[gnu::always_inline]] inline U16v<N> AbsDiff(const U16v<N>& a, const U16v<N>& b) {
  return Select(Signed<N>(a) > Signed<N>(b), a - b, b - a);
}

// The three channels of N BGR pixels, as 16-bit lanes times 16: by byte shuffles where the
// target has them (SSSE3 and later), else one byte at a time (SSE2 has no byte shuffle, and
// GCC's emulation of one costs more than the loop).
template <int N, bool kByteShuffle>
[[gnu::always_inline]] inline void LoadBgr16(const std::uint8_t* bgr, std::array<U16v<N>, 3>* out) {
  if constexpr (kByteShuffle && N == 16) {
    using U8x16 = std::uint8_t __attribute__((vector_size(16)));
    U8x16 v0, v1, v2;
    Load(bgr, &v0);
    Load(bgr + 16, &v1);
    Load(bgr + 32, &v2);
    // Channel k of pixel i is byte 3 i + k of v0 | v1 | v2: first from v0 and v1 (bytes
    // 0 to 31), then the rest from v2.
    const U8x16 b01 = __builtin_shuffle(v0, v1, U8x16{0, 3, 6, 9, 12, 15, 18, 21, 24, 27, 30, 0, 0, 0, 0, 0});
    const U8x16 g01 = __builtin_shuffle(v0, v1, U8x16{1, 4, 7, 10, 13, 16, 19, 22, 25, 28, 31, 0, 0, 0, 0, 0});
    const U8x16 r01 = __builtin_shuffle(v0, v1, U8x16{2, 5, 8, 11, 14, 17, 20, 23, 26, 29, 0, 0, 0, 0, 0, 0});
    const U8x16 b = __builtin_shuffle(b01, v2, U8x16{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 17, 20, 23, 26, 29});
    const U8x16 g = __builtin_shuffle(g01, v2, U8x16{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 18, 21, 24, 27, 30});
    const U8x16 r = __builtin_shuffle(r01, v2, U8x16{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 16, 19, 22, 25, 28, 31});
    (*out)[0] = __builtin_convertvector(b, U16v<N>) << 4;
    (*out)[1] = __builtin_convertvector(g, U16v<N>) << 4;
    (*out)[2] = __builtin_convertvector(r, U16v<N>) << 4;
  } else {
    std::array<std::array<std::uint16_t, N>, 3> planes;
    for (std::size_t i = 0; i < N; ++i) {
      for (std::size_t k = 0; k < 3; ++k) planes[k][i] = static_cast<std::uint16_t>(bgr[3 * i + k] << 4);
    }
    for (std::size_t k = 0; k < 3; ++k) Load(planes[k].data(), &(*out)[k]);
  }
}

template <int N>
[[gnu::always_inline]] inline bool AllSet(const I16v<N>& mask) {
  std::array<std::uint64_t, N / 4> words;
  std::memcpy(words.data(), &mask, sizeof(mask));
  std::uint64_t all = ~std::uint64_t{0};
  for (std::uint64_t word : words) all &= word;
  return all == ~std::uint64_t{0};
}

// Rule::Take on the pixels [0, N k) of a row, N at a time. Returns the first pixel not
// done; the caller does the rest one by one.
template <int N, bool kByteShuffle>
[[gnu::always_inline]] inline int ObserveCenterLanes(const Rule& rule, const CenterRow& row, int cols, float t,
                                                     std::uint8_t center_source) {
  using U16 = U16v<N>;
  using I16 = I16v<N>;
  using U32 = U32v<N>;
  const U16 most = U16{} + static_cast<std::uint16_t>(rule.max_samples);
  const U32 most_weight = U32{} + static_cast<std::uint32_t>(rule.weight_q16[static_cast<std::size_t>(rule.max_samples)]);
  const U16 color_limit = U16{} + static_cast<std::uint16_t>(rule.color16);
  const U16 depth_floor = U16{} + static_cast<std::uint16_t>(rule.depth_floor_mm);
  const U32 depth_ratio = U32{} + static_cast<std::uint32_t>(rule.depth_ratio_q16);
  std::uint32_t now;
  std::memcpy(&now, &t, sizeof(now));
  int u = 0;
  for (; u + N <= cols; u += N) {
    std::array<U16, 3> c;
    LoadBgr16<N, kByteShuffle>(row.color + 3 * u, &c);
    U16 z{};
    if (row.depth != nullptr) Load(row.depth + u, &z);
    U8v<N> excluded8{};
    if (row.excluded != nullptr) Load(row.excluded + u, &excluded8);
    const I16 excluded = __builtin_convertvector(excluded8, U16) != 0;
    U8v<N> n8;
    Load(row.samples + u, &n8);
    const U16 n = __builtin_convertvector(n8, U16);
    std::array<U16, 3> m;
    for (std::size_t k = 0; k < 3; ++k) Load(row.mean[k] + u, &m[k]);
    U16 zm;
    Load(row.depth_memory + u, &zm);

    I16 agrees = n != 0;
    for (std::size_t k = 0; k < 3; ++k) agrees &= LessEqual<N>(AbsDiff<N>(m[k], c[k]), color_limit);
    const U16 ratio_part = __builtin_convertvector((__builtin_convertvector(zm, U32) * depth_ratio) >> 16, U16);
    const U16 tolerance = Select(LessEqual<N>(ratio_part, depth_floor), depth_floor, ratio_part);
    agrees &= (zm == 0) | (z == 0) | LessEqual<N>(AbsDiff<N>(z, zm), tolerance);
    const U16 more = n + 1;  // at most 256: signed compares hold
    const U16 taken = Select(agrees, Select(Signed<N>(more) < Signed<N>(most), more, most), U16{} + 1);
    // The weights 65536 / samples of the lanes that agree; the others are replaced.
    const U16 index = Select(agrees, taken, most);
    U32 w = most_weight;
    if (!AllSet<N>(index == most)) {
      for (int i = 0; i < N; ++i) w[i] = static_cast<std::uint32_t>(rule.weight_q16[index[i]]);
    }
    for (std::size_t k = 0; k < 3; ++k) {
      Store(Select(excluded, m[k], Select(agrees, MeanStep<N>(m[k], c[k], w), c[k])), row.mean[k] + u);
    }
    const U16 z_agreed = Select(z == 0, zm, Select(zm == 0, z, MeanStep<N>(zm, z, w)));
    Store(Select(excluded, zm, Select(agrees, z_agreed, z)), row.depth_memory + u);
    Store(__builtin_convertvector(Select(excluded, n, taken), U8v<N>), row.samples + u);
    U8v<N> changed8;
    Load(row.changed + u, &changed8);
    const I16 replaced = ~excluded & ~agrees & (n != 0);
    const U16 changed = Select(replaced, U16{} + 255, __builtin_convertvector(changed8, U16));
    Store(__builtin_convertvector(changed, U8v<N>), row.changed + u);
    U8v<N> source;
    Load(row.source + u, &source);
    const U16 source16 = Select(excluded, __builtin_convertvector(source, U16), U16{} + center_source);
    Store(__builtin_convertvector(source16, U8v<N>), row.source + u);
    U32 time;
    Load(row.time + u, &time);
    Store(Select(__builtin_convertvector(excluded, I32v<N>), time, U32{} + now), row.time + u);
  }
  return u;
}

// Whether 16-bit lanes hold the rule: at least 2 samples (the weights fit 16 bits), a
// depth ratio of at most 0.5 and a depth floor below 2^15 mm (|z - z_m| < 2^15 where
// depths agree), a color limit within 16 bits.
bool LanesHoldTheRule(const Rule& rule) {
  return rule.max_samples >= 2 && rule.depth_ratio_q16 >= 0 && rule.depth_ratio_q16 <= 32768 &&
         rule.depth_floor_mm >= 0 && rule.depth_floor_mm < 32768 && rule.color16 >= 0 && rule.color16 <= 65535;
}

int ObserveCenterBaseline(const Rule& rule, const CenterRow& row, int cols, float t, std::uint8_t center_source) {
  return ObserveCenterLanes<8, false>(rule, row, cols, t, center_source);
}

#if defined(__x86_64__)
__attribute__((target("avx2"))) int ObserveCenterAvx2(const Rule& rule, const CenterRow& row, int cols, float t,
                                                         std::uint8_t center_source) {
  return ObserveCenterLanes<16, true>(rule, row, cols, t, center_source);
}
#endif

using RowKernel = int (*)(const Rule&, const CenterRow&, int, float, std::uint8_t);

// AVX2 where the processor has it, unless HALFDR_SIMD=baseline asks for the baseline.
RowKernel ChooseRowKernel() {
  const char* simd = std::getenv("HALFDR_SIMD");
  if (simd != nullptr && std::string_view(simd) == "baseline") return &ObserveCenterBaseline;
#if defined(__x86_64__)
  if (__builtin_cpu_supports("avx2")) return &ObserveCenterAvx2;
#endif
  return &ObserveCenterBaseline;
}

}  // namespace

BackgroundMemory::BackgroundMemory(BackgroundMemoryParams params) : params_(params) {
  HALFDR_CHECK(params_.max_samples >= 1 && params_.max_samples <= 255 && params_.edge_px >= 0 && params_.change_radius_px >= 0 &&
               params_.confirm_frames >= 1);
}

void BackgroundMemory::Reset(const cv::Mat& past_bgr, cv::Size size) {
  HALFDR_CHECK(past_bgr.empty() || (past_bgr.type() == CV_8UC3 && past_bgr.size() == size));
  depth_mm_ = cv::Mat::zeros(size, CV_16UC1);
  time_s_ = cv::Mat(size, CV_32FC1, cv::Scalar(kNever));
  source_ = cv::Mat::zeros(size, CV_8UC1);
  pending_color_ = cv::Mat::zeros(size, CV_8UC3);
  pending_depth_mm_ = cv::Mat::zeros(size, CV_16UC1);
  pending_call_ = cv::Mat::zeros(size, CV_32SC1);
  pending_count_ = cv::Mat::zeros(size, CV_8UC1);
  changed_ = cv::Mat::zeros(size, CV_8UC1);
  recovered_calls_ = 0;
  last_time_s_ = -std::numeric_limits<double>::infinity();
  time_base_s_ = 0;
  if (past_bgr.empty()) {
    for (cv::Mat& plane : mean16_) plane = cv::Mat::zeros(size, CV_16UC1);
    samples_ = cv::Mat::zeros(size, CV_8UC1);
    return;
  }
  cv::Mat past16;
  past_bgr.convertTo(past16, CV_16UC3, 16.0);
  std::vector<cv::Mat> planes;
  cv::split(past16, planes);
  for (std::size_t k = 0; k < 3; ++k) mean16_[k] = planes[k];
  samples_ = cv::Mat(size, CV_8UC1, cv::Scalar(1));
  source_.setTo(static_cast<int>(MemorySource::kPast));
}

void BackgroundMemory::ObserveCenter(const cv::Mat& color_bgr, const cv::Mat& depth_mm, const cv::Mat& arm_mask,
                                     double t_s) {
  HALFDR_CHECK(started() && color_bgr.size() == size() && color_bgr.type() == CV_8UC3);
  HALFDR_CHECK(depth_mm.empty() || (depth_mm.size() == size() && depth_mm.type() == CV_16UC1));
  HALFDR_CHECK(arm_mask.empty() || (arm_mask.size() == size() && arm_mask.type() == CV_8UC1));
  if (last_time_s_ == -std::numeric_limits<double>::infinity()) time_base_s_ = t_s;
  last_time_s_ = std::max(last_time_s_, t_s);
  const float t = static_cast<float>(t_s - time_base_s_);
  // The arm area grown by edge_px, inside its bounding box only; the buffer is cleared
  // where the last frame's was set.
  const cv::Rect box = arm_mask.empty() ? cv::Rect() : cv::boundingRect(arm_mask);
  const bool has_arm = !box.empty();
  if (excluded_.size() != size()) {
    excluded_ = cv::Mat::zeros(size(), CV_8UC1);
    excluded_box_ = cv::Rect();
  }
  excluded_(excluded_box_).setTo(0);
  excluded_box_ = cv::Rect();
  if (has_arm) {
    const int r = params_.edge_px;
    excluded_box_ = cv::Rect(box.x - r, box.y - r, box.width + 2 * r, box.height + 2 * r) & cv::Rect(cv::Point(), size());
    if (r > 0) {
      cv::dilate(arm_mask(excluded_box_), excluded_(excluded_box_),
                 cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1)));
    } else {
      arm_mask(excluded_box_).copyTo(excluded_(excluded_box_));
    }
  }
  const Rule rule(params_);
  const std::uint8_t kCenter = static_cast<std::uint8_t>(MemorySource::kCenter);
  const RowKernel lanes = LanesHoldTheRule(rule) ? ChooseRowKernel() : nullptr;
  // Every pixel's memory is its own: bands of rows in parallel give the same bytes.
  cv::parallel_for_(cv::Range(0, samples_.rows), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      const CenterRow row{color_bgr.ptr<std::uint8_t>(v),
                          depth_mm.empty() ? nullptr : depth_mm.ptr<std::uint16_t>(v),
                          has_arm ? excluded_.ptr<std::uint8_t>(v) : nullptr,
                          MeanRow(v),
                          samples_.ptr<std::uint8_t>(v),
                          depth_mm_.ptr<std::uint16_t>(v),
                          time_s_.ptr<float>(v),
                          source_.ptr<std::uint8_t>(v),
                          changed_.ptr<std::uint8_t>(v)};
      int u = lanes != nullptr ? lanes(rule, row, samples_.cols, t, kCenter) : 0;
      for (; u < samples_.cols; ++u) {
        if (row.excluded != nullptr && row.excluded[u] != 0) continue;
        if (rule.Take(MeanAt(row.mean, u), row.samples + u, row.depth_memory + u, row.color + 3 * u,
                      row.depth != nullptr ? row.depth[u] : kNoDepth)) {
          row.changed[u] = 255;
        }
        row.time[u] = t;
        row.source[u] = kCenter;
      }
    }
  }, 4);
}

void BackgroundMemory::ObserveRecovered(const HiddenArea& hidden, double t_s, cv::Rect roi) {
  HALFDR_CHECK(started() && hidden.source.size() == size());
  const cv::Rect all(cv::Point(), size());
  roi = roi.empty() ? all : roi & all;
  if (last_time_s_ == -std::numeric_limits<double>::infinity()) time_base_s_ = t_s;
  last_time_s_ = std::max(last_time_s_, t_s);
  const float t = static_cast<float>(t_s - time_base_s_);
  ++recovered_calls_;
  const Rule rule(params_);
  // Where a recovered pixel may replace what the memory holds: within change_radius_px of a
  // pixel where the center saw the background change.
  // A box of side 2 radius + 1 around each pixel holds a mark when its sum in the integral
  // image of the marks, over the box grown by the radius, is not 0.
  const int radius = params_.change_radius_px;
  const cv::Rect grown =
      cv::Rect(roi.x - radius, roi.y - radius, roi.width + 2 * radius, roi.height + 2 * radius) & all;
  if (radius > 0) cv::integral(changed_(grown), change_sums_, CV_32S);
  const auto near_change = [&](int v, int u) {
    const int top = std::max(v - radius, grown.y) - grown.y, bottom = std::min(v + radius + 1, grown.y + grown.height) - grown.y;
    const int left = std::max(u - radius, grown.x) - grown.x, right = std::min(u + radius + 1, grown.x + grown.width) - grown.x;
    const auto* upper = change_sums_.ptr<std::int32_t>(top);
    const auto* lower = change_sums_.ptr<std::int32_t>(bottom);
    return lower[right] - lower[left] - upper[right] + upper[left] > 0;
  };
  for (int v = roi.y; v < roi.y + roi.height; ++v) {
    const auto* from = hidden.source.ptr<std::uint8_t>(v);
    const auto* color = hidden.cover_bgr.ptr<std::uint8_t>(v);
    const auto* depth = hidden.depth_m.ptr<float>(v);
    const std::array<std::uint16_t*, 3> mean = MeanRow(v);
    auto* n = samples_.ptr<std::uint8_t>(v);
    auto* z_memory = depth_mm_.ptr<std::uint16_t>(v);
    auto* time = time_s_.ptr<float>(v);
    auto* source = source_.ptr<std::uint8_t>(v);
    auto* pending_color = pending_color_.ptr<std::uint8_t>(v);
    auto* pending_depth = pending_depth_mm_.ptr<std::uint16_t>(v);
    auto* pending_call = pending_call_.ptr<std::int32_t>(v);
    auto* pending_count = pending_count_.ptr<std::uint8_t>(v);
    for (int u = roi.x; u < roi.x + roi.width; ++u) {
      if (from[u] == 0) continue;
      const std::uint16_t z = ToMm(depth[u]);
      if (z == kNoDepth) continue;
      const std::uint8_t* c = color + 3 * u;
      // What the center saw is trusted over one recovered match: a recovered pixel that
      // disagrees with it waits for a second one that agrees with it.
      // An agreeing match confirms the memory: its time is renewed, its color kept (the
      // center's own view, not an interpolated one). One that disagrees, a change or a
      // wrong match, replaces it only when the next frame's match agrees with it.
      if (n[u] > 0 && rule.Agrees(MeanAt(mean, u), c, z_memory[u], z)) {
        time[u] = t;
        pending_depth[u] = kNoDepth;
        continue;
      }
      if (n[u] > 0 && !params_.replace_from_sides) continue;
      if (n[u] > 0 && radius > 0 && !near_change(v, u)) continue;
      // How many frames in a row, this one included, have matched here alike.
      int in_a_row = 1;
      if (pending_depth[u] != kNoDepth && pending_call[u] == recovered_calls_ - 1) {
        const std::uint8_t* p = pending_color + 3 * u;
        const std::uint16_t pending16[3] = {static_cast<std::uint16_t>(16 * p[0]), static_cast<std::uint16_t>(16 * p[1]),
                                            static_cast<std::uint16_t>(16 * p[2])};
        if (rule.Agrees(pending16, c, pending_depth[u], z)) in_a_row = pending_count[u] + 1;
      }
      if (n[u] == 0 || in_a_row >= params_.confirm_frames) {
        n[u] = 0;  // replaced, not averaged
        rule.Take(MeanAt(mean, u), n + u, z_memory + u, c, z);
        time[u] = t;
        source[u] = static_cast<std::uint8_t>(from[u] == 1 ? MemorySource::kLeft : MemorySource::kRight);
        pending_depth[u] = kNoDepth;
      } else {
        std::copy(c, c + 3, pending_color + 3 * u);
        pending_depth[u] = z;
        pending_call[u] = recovered_calls_;
        pending_count[u] = static_cast<std::uint8_t>(std::min(in_a_row, 255));
      }
    }
  }
}

int BackgroundMemory::Steady(HiddenArea* hidden, cv::Rect roi) const {
  HALFDR_CHECK(hidden != nullptr && started() && hidden->source.size() == size());
  if (!params_.steady) return 0;
  const cv::Rect all(cv::Point(), size());
  roi = roi.empty() ? all : roi & all;
  const Rule rule(params_);
  int steadied = 0;
  for (int v = roi.y; v < roi.y + roi.height; ++v) {
    const auto* from = hidden->source.ptr<std::uint8_t>(v);
    auto* color = hidden->cover_bgr.ptr<std::uint8_t>(v);
    const auto* depth = hidden->depth_m.ptr<float>(v);
    const std::array<const std::uint16_t*, 3> mean = {mean16_[0].ptr<std::uint16_t>(v), mean16_[1].ptr<std::uint16_t>(v),
                                                      mean16_[2].ptr<std::uint16_t>(v)};
    const auto* n = samples_.ptr<std::uint8_t>(v);
    const auto* z_memory = depth_mm_.ptr<std::uint16_t>(v);
    for (int u = roi.x; u < roi.x + roi.width; ++u) {
      if (from[u] == 0 || n[u] == 0) continue;
      const std::uint16_t z = ToMm(depth[u]);
      std::uint8_t* c = color + 3 * u;
      if (z == kNoDepth || !rule.Agrees(std::array<std::uint16_t, 3>{mean[0][u], mean[1][u], mean[2][u]}, c, z_memory[u], z)) continue;
      for (std::size_t k = 0; k < 3; ++k) c[k] = static_cast<std::uint8_t>((mean[k][u] + 8) >> 4);
      ++steadied;
    }
  }
  return steadied;
}

void BackgroundMemory::Image(cv::Mat* color_bgr, cv::Mat* known, cv::Rect roi) const {
  HALFDR_CHECK(started() && color_bgr != nullptr && known != nullptr);
  const cv::Rect all(cv::Point(), size());
  roi = roi.empty() ? all : roi & all;
  if (color_bgr->size() != size() || color_bgr->type() != CV_8UC3) *color_bgr = cv::Mat::zeros(size(), CV_8UC3);
  if (known->size() != size() || known->type() != CV_8UC1) *known = cv::Mat::zeros(size(), CV_8UC1);
  std::array<cv::Mat, 3> planes;
  for (std::size_t k = 0; k < 3; ++k) mean16_[k](roi).convertTo(planes[k], CV_8UC1, 1.0 / 16);  // rounded
  cv::merge(planes.data(), 3, (*color_bgr)(roi));
  cv::compare(samples_(roi), 0, (*known)(roi), cv::CMP_GT);
}

std::array<std::uint16_t*, 3> BackgroundMemory::MeanRow(int v) {
  return {mean16_[0].ptr<std::uint16_t>(v), mean16_[1].ptr<std::uint16_t>(v), mean16_[2].ptr<std::uint16_t>(v)};
}

double BackgroundMemory::AgeAt(int v, int u, double t_s) const {
  const float seen = time_s_.at<float>(v, u);
  return seen == kNever ? kUnknownAge : std::max(0.0, t_s - (time_base_s_ + seen));
}

}  // namespace halfdr
