#include "halfdr/common/random.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include <gtest/gtest.h>

namespace halfdr {
namespace {

TEST(RandomTest, SplitMix64MatchesItsReferenceOutput) {
  // The first output of Vigna's splitmix64.c seeded with 0.
  EXPECT_EQ(SplitMix64(0), 0xE220A8397B1DCDAFull);
}

TEST(RandomTest, SameKeySameNumbers) {
  Random a(42), b(42);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.Next(), b.Next());
}

TEST(RandomTest, StreamsAreIndependentOfTheOrderTheyAreDrawnIn) {
  // Counter-based: row 7's numbers are the same whether or not rows 0-6 were drawn first.
  const std::uint64_t key = StreamKey(1, {3, 2});
  std::vector<std::uint64_t> alone;
  Random row7(key, 7);
  for (int i = 0; i < 16; ++i) alone.push_back(row7.Next());
  for (std::uint64_t row = 0; row < 7; ++row) {
    Random other(key, row);
    for (int i = 0; i < 100; ++i) other.Next();
  }
  Random again(key, 7);
  for (int i = 0; i < 16; ++i) EXPECT_EQ(again.Next(), alone[static_cast<std::size_t>(i)]);
}

TEST(RandomTest, KeysDifferInEveryId) {
  std::set<std::uint64_t> keys;
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    for (std::uint64_t frame = 0; frame < 4; ++frame) {
      for (std::uint64_t camera = 0; camera < 3; ++camera) keys.insert(StreamKey(seed, {frame, camera}));
    }
  }
  EXPECT_EQ(keys.size(), 4u * 4u * 3u);
  // Ids are ordered: (1, 2) is not (2, 1).
  EXPECT_NE(StreamKey(0, {1, 2}), StreamKey(0, {2, 1}));
  EXPECT_NE(Random(5, RandomPurpose::kTexture).Next(), Random(5, RandomPurpose::kSceneGenerator).Next());
}

TEST(RandomTest, UniformIsInItsRangeWithTheRightMoments) {
  Random random(2026);
  constexpr int kDraws = 200000;
  double sum = 0, sum_sq = 0, lo = 1, hi = 0;
  for (int i = 0; i < kDraws; ++i) {
    const double u = random.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum_sq += u * u;
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  const double mean = sum / kDraws;
  const double variance = sum_sq / kDraws - mean * mean;
  // Five standard errors of the mean (sqrt(1/12 / n) = 6.5e-4) and of the variance.
  EXPECT_NEAR(mean, 0.5, 5 * 6.5e-4);
  EXPECT_NEAR(variance, 1.0 / 12, 5 * 1.9e-4);
  EXPECT_LT(lo, 1e-4);
  EXPECT_GT(hi, 1 - 1e-4);
  for (int i = 0; i < 1000; ++i) {
    const double x = random.Uniform(-3.0, 5.0);
    ASSERT_GE(x, -3.0);
    ASSERT_LT(x, 5.0);
  }
}

TEST(RandomTest, GaussianHasUnitVarianceAndBoundedTails) {
  Random random(11);
  constexpr int kDraws = 200000;
  double sum = 0, sum_sq = 0;
  for (int i = 0; i < kDraws; ++i) {
    const double g = random.Gaussian();
    ASSERT_LE(std::abs(g), 2 * std::sqrt(3.0));
    sum += g;
    sum_sq += g * g;
  }
  // Five standard errors: sqrt(1 / n) = 2.2e-3 for the mean, about 3e-3 for the variance.
  EXPECT_NEAR(sum / kDraws, 0.0, 5 * 2.2e-3);
  EXPECT_NEAR(sum_sq / kDraws, 1.0, 5 * 3e-3);
}

TEST(RandomTest, ChanceFollowsItsProbability) {
  Random random(3);
  int hits = 0;
  constexpr int kDraws = 100000;
  for (int i = 0; i < kDraws; ++i) hits += random.Chance(0.25) ? 1 : 0;
  // Five standard errors of a binomial proportion: sqrt(0.25 * 0.75 / n) = 1.4e-3.
  EXPECT_NEAR(static_cast<double>(hits) / kDraws, 0.25, 5 * 1.4e-3);
}

}  // namespace
}  // namespace halfdr
