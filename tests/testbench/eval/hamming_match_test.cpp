// The baselines' Hamming matcher (testbench/eval/src/hamming_match.h) against OpenCV's
// cross-checked brute-force matcher, with the best instruction set and the baseline build.

#include "hamming_match.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include <opencv2/features2d.hpp>

#include "halfdr/common/random.h"

namespace halfdr {
namespace {

// Descriptors with few set bits, so that many distances are equal and the order of equals
// is tested too.
cv::Mat SparseDescriptors(int rows, int cols, Random& random) {
  cv::Mat d(rows, cols, CV_8UC1);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const std::uint64_t x = random.Next();
      d.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>((x & 0xFF) & ((x >> 8) & 0xFF) & ((x >> 16) & 0xFF));
    }
  }
  return d;
}

TEST(HammingMatchTest, GivesTheMatchesOfOpenCvsCrossCheckedBruteForce) {
  for (const char* simd : {"", "baseline"}) {
    SCOPED_TRACE(std::string("HALFDR_SIMD=") + simd);
    ::setenv("HALFDR_SIMD", simd, 1);
    Random random(11);
    for (const auto& [queries, trains, cols] : {std::tuple{300, 500, 32}, std::tuple{37, 5, 32}, std::tuple{1, 1, 8},
                                                 std::tuple{130, 70, 64}}) {
      const cv::Mat query = SparseDescriptors(queries, cols, random);
      const cv::Mat train = SparseDescriptors(trains, cols, random);
      std::vector<cv::DMatch> expected;
      cv::BFMatcher(cv::NORM_HAMMING, true).match(query, train, expected);
      const std::vector<cv::DMatch> matches = CrossCheckedHammingMatches(query, train);
      ASSERT_EQ(matches.size(), expected.size()) << queries << " x " << trains;
      for (std::size_t k = 0; k < matches.size(); ++k) {
        ASSERT_EQ(matches[k].queryIdx, expected[k].queryIdx) << k;
        ASSERT_EQ(matches[k].trainIdx, expected[k].trainIdx) << k;
        ASSERT_EQ(matches[k].distance, expected[k].distance) << k;
      }
    }
  }
  ::unsetenv("HALFDR_SIMD");
}

}  // namespace
}  // namespace halfdr
