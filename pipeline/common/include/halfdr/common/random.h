#pragma once

// halfdr's one random generator.
//
// Every random choice in halfdr (textures, generated scenes, debris drops, sensor noise,
// sensor clock offsets) is drawn from `Random`, so that the same inputs and seed give the
// same bytes on every platform and standard library: the standard fixes the output of its
// engines but not of its distributions, so none are used here.
//
// The generator is counter-based: a stream is named by a key (derived from the user's seed
// and the ids of what is drawn, by `StreamKey`), and its n-th number is a pure function of
// key and n (a Weyl sequence through wyrand's multiply-fold mix, by Wang Yi). A thread that
// works on rows or frames opens the stream of its row or frame and gets the same numbers
// whatever the other threads do.

#include <cmath>
#include <cstdint>
#include <initializer_list>

namespace halfdr {

// Stafford's mix 13: every output bit depends on every input bit.
constexpr std::uint64_t MixBits(std::uint64_t x) {
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

inline constexpr std::uint64_t kGoldenGamma = 0x9E3779B97F4A7C15ull;

// SplitMix64's output for state x: a hash of one 64-bit number.
constexpr std::uint64_t SplitMix64(std::uint64_t x) { return MixBits(x + kGoldenGamma); }

// A hash of (key, index): the bits of one pixel, window or stream of a key.
constexpr std::uint64_t HashBits(std::uint64_t key, std::uint64_t index) { return MixBits((key ^ index) * kGoldenGamma); }

// A key from a seed and the ids of a stream (frame, camera, purpose...), in order.
constexpr std::uint64_t StreamKey(std::uint64_t seed, std::initializer_list<std::uint64_t> ids) {
  std::uint64_t key = SplitMix64(seed);
  for (std::uint64_t id : ids) key = SplitMix64(key ^ id);
  return key;
}

// What a top-level stream draws, so that one seed gives independent numbers to each user.
enum class RandomPurpose : std::uint64_t {
  kTexture = 1,
  kSceneGenerator = 2,
  kFrameOffsets = 3,
  kDebrisScatter = 4,
};

class Random {
 public:
  // Stream `index` of `key`: a row of an image, a debris drop, or 0 for a lone stream.
  constexpr explicit Random(std::uint64_t key, std::uint64_t index = 0)
      : state_(HashBits(key, index)) {}
  // The stream of a seed for one purpose.
  Random(std::uint64_t seed, RandomPurpose purpose) : Random(StreamKey(seed, {static_cast<std::uint64_t>(purpose)})) {}

  // 64 uniform bits.
  std::uint64_t Next() {
    state_ += 0xa0761d6478bd642full;
    __extension__ typedef unsigned __int128 Uint128;
    const Uint128 t = static_cast<Uint128>(state_) * (state_ ^ 0xe7037ed1a0b428dbull);
    return static_cast<std::uint64_t>(t >> 64) ^ static_cast<std::uint64_t>(t);
  }
  // Uniform in [0, 1), from the top 53 bits.
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
  // Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  bool Chance(double p) { return Uniform() < p; }
  // Approximately standard normal: the sum of four uniforms, centred and scaled to unit
  // variance (Irwin-Hall); tails end at +-3.46. Cheap, and the same everywhere.
  double Gaussian() { return (Uniform() + Uniform() + Uniform() + Uniform() - 2.0) * std::sqrt(3.0); }

 private:
  std::uint64_t state_;
};

}  // namespace halfdr
