// The center's observation of a row, N pixels at a time (memory_rule.h).

#include <cstdlib>
#include <cstring>

#include "memory_rule.h"
#include "halfdr/common/simd.h"

namespace halfdr::memory {

namespace {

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
    // 0 to 31), then the rest from v2 (GCC 12 and clang both have __builtin_shufflevector).
    const U8x16 b01 = __builtin_shufflevector(v0, v1, 0, 3, 6, 9, 12, 15, 18, 21, 24, 27, 30, 0, 0, 0, 0, 0);
    const U8x16 g01 = __builtin_shufflevector(v0, v1, 1, 4, 7, 10, 13, 16, 19, 22, 25, 28, 31, 0, 0, 0, 0, 0);
    const U8x16 r01 = __builtin_shufflevector(v0, v1, 2, 5, 8, 11, 14, 17, 20, 23, 26, 29, 0, 0, 0, 0, 0, 0);
    const U8x16 b = __builtin_shufflevector(b01, v2, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 17, 20, 23, 26, 29);
    const U8x16 g = __builtin_shufflevector(g01, v2, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 18, 21, 24, 27, 30);
    const U8x16 r = __builtin_shufflevector(r01, v2, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 16, 19, 22, 25, 28, 31);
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

// `value` into `to` unless it equals `before`, what `to` holds.
template <int N>
[[gnu::always_inline]] inline void StoreIfChanged(const U16v<N>& value, const U16v<N>& before, std::uint16_t* to) {
  if (!AllSet<N>(value == before)) Store(value, to);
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
    // What is stored only where it changes: a settled memory of a still scene rewrites
    // nothing but the time, and the stores are most of the pass's memory traffic.
    for (std::size_t k = 0; k < 3; ++k) {
      StoreIfChanged<N>(Select(excluded, m[k], Select(agrees, MeanStep<N>(m[k], c[k], w), c[k])), m[k], row.mean[k] + u);
    }
    const U16 z_agreed = Select(z == 0, zm, Select(zm == 0, z, MeanStep<N>(zm, z, w)));
    StoreIfChanged<N>(Select(excluded, zm, Select(agrees, z_agreed, z)), zm, row.depth_memory + u);
    const U16 samples = Select(excluded, n, taken);
    if (!AllSet<N>(samples == n)) Store(__builtin_convertvector(samples, U8v<N>), row.samples + u);
    // This frame's marks start cleared (ObserveCenter): only a replacement sets one.
    const I16 replaced = ~excluded & ~agrees & (n != 0);
    if (!AllSet<N>(replaced == 0)) {
      U8v<N> changed8;
      Load(row.changed + u, &changed8);
      const U16 changed = Select(replaced, U16{} + 255, __builtin_convertvector(changed8, U16));
      Store(__builtin_convertvector(changed, U8v<N>), row.changed + u);
    }
    U8v<N> source;
    Load(row.source + u, &source);
    const U16 source_before = __builtin_convertvector(source, U16);
    const U16 source16 = Select(excluded, source_before, U16{} + center_source);
    if (!AllSet<N>(source16 == source_before)) Store(__builtin_convertvector(source16, U8v<N>), row.source + u);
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

}  // namespace

RowKernel ChooseRowKernel(const Rule& rule) {
  if (!LanesHoldTheRule(rule)) return nullptr;
#if defined(__x86_64__)
  if (ChosenSimdLevel() >= SimdLevel::kAvx2) return &ObserveCenterAvx2;
#endif
  return &ObserveCenterBaseline;
}

}  // namespace halfdr::memory
