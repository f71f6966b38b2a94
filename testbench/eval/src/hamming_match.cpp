// Cross-checked Hamming matching (hamming_match.h), compiled once per Highway target.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "hamming_match.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <cstdint>
#include <cstring>
#include <limits>

#include "hamming_match.h"

HWY_BEFORE_NAMESPACE();
namespace halfdr {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// For the descriptors [begin, end) of a set held as columns of words (train_words[w] holds
// word w of each, padded to whole vectors): the nearest of the row-major query descriptors
// and its distance, the first of equals.
void NearestQueriesImpl(const std::uint64_t* query_words, int num_queries, int words_per_descriptor,
                        const std::uint64_t* const* train_words, int begin, int end, std::uint64_t* best_distance,
                        std::uint64_t* best_query) {
  const hn::ScalableTag<std::uint64_t> d;
  const int lanes = static_cast<int>(hn::Lanes(d));
  for (int i = begin; i < end; i += lanes) {
    auto best = hn::Set(d, std::numeric_limits<std::uint64_t>::max());
    auto best_q = hn::Zero(d);
    for (int q = 0; q < num_queries; ++q) {
      const std::uint64_t* qw = query_words + static_cast<std::size_t>(q) * words_per_descriptor;
      auto distance = hn::Zero(d);
      for (int w = 0; w < words_per_descriptor; ++w) {
        distance = hn::Add(distance, hn::PopulationCount(hn::Xor(hn::LoadU(d, train_words[w] + i), hn::Set(d, qw[w]))));
      }
      // Strictly nearer: the first of equal distances stays, as in OpenCV.
      const auto nearer = hn::Lt(distance, best);
      best = hn::IfThenElse(nearer, distance, best);
      best_q = hn::IfThenElse(nearer, hn::Set(d, static_cast<std::uint64_t>(q)), best_q);
    }
    hn::StoreU(best, d, best_distance + i);
    hn::StoreU(best_q, d, best_query + i);
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace halfdr
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "halfdr/common/error.h"
#include "halfdr/common/simd.h"

namespace halfdr {

namespace {

// For every row of `to`, the nearest row of `from` (the first of equals) and its distance.
void NearestRows(const cv::Mat& from, const cv::Mat& to, std::vector<int>* nearest, std::vector<int>* distance) {
  const int words = from.cols / 8;
  const int num_from = from.rows;
  const int num_to = to.rows;
  // `to` in columns of words, padded so that every vector load is whole (16 lanes covers
  // every target's width).
  constexpr int kPad = 16;
  const int padded = (num_to + kPad - 1) / kPad * kPad;
  std::vector<std::uint64_t> from_words(static_cast<std::size_t>(num_from) * words);
  for (int r = 0; r < num_from; ++r) std::memcpy(&from_words[static_cast<std::size_t>(r) * words], from.ptr(r), 8 * words);
  std::vector<std::uint64_t> columns(static_cast<std::size_t>(words) * padded);
  std::vector<const std::uint64_t*> to_words(static_cast<std::size_t>(words));
  for (int w = 0; w < words; ++w) {
    std::uint64_t* column = columns.data() + static_cast<std::size_t>(w) * padded;
    for (int i = 0; i < padded; ++i) {
      std::uint64_t word = 0;
      if (i < num_to) std::memcpy(&word, to.ptr(i) + 8 * w, 8);
      column[i] = word;
    }
    to_words[static_cast<std::size_t>(w)] = column;
  }
  std::vector<std::uint64_t> best_distance(static_cast<std::size_t>(padded)), best_row(static_cast<std::size_t>(padded));
  const auto nearest_of = HALFDR_CHOOSE_HWY_BUILD(NearestQueriesImpl);
  tbb::parallel_for(tbb::blocked_range<int>(0, padded / kPad), [&](const tbb::blocked_range<int>& blocks) {
    const int begin = blocks.begin() * kPad;
    const int end = blocks.end() * kPad;
    nearest_of(from_words.data(), num_from, words, to_words.data(), begin, end, best_distance.data(), best_row.data());
  });
  nearest->resize(static_cast<std::size_t>(num_to));
  distance->resize(static_cast<std::size_t>(num_to));
  for (int i = 0; i < num_to; ++i) {
    (*nearest)[static_cast<std::size_t>(i)] = static_cast<int>(best_row[static_cast<std::size_t>(i)]);
    (*distance)[static_cast<std::size_t>(i)] = static_cast<int>(best_distance[static_cast<std::size_t>(i)]);
  }
}

}  // namespace

std::vector<cv::DMatch> CrossCheckedHammingMatches(const cv::Mat& query, const cv::Mat& train) {
  HALFDR_CHECK(query.type() == CV_8UC1 && train.type() == CV_8UC1 && query.cols == train.cols && query.cols % 8 == 0);
  std::vector<cv::DMatch> matches;
  if (query.empty() || train.empty()) return matches;
  // Mutual nearest: the query's nearest train, whose own nearest query is that query.
  std::vector<int> train_of_query, query_distance, query_of_train, train_distance;
  NearestRows(train, query, &train_of_query, &query_distance);
  NearestRows(query, train, &query_of_train, &train_distance);
  for (int q = 0; q < query.rows; ++q) {
    const int t = train_of_query[static_cast<std::size_t>(q)];
    if (query_of_train[static_cast<std::size_t>(t)] == q) {
      matches.emplace_back(q, t, 0, static_cast<float>(query_distance[static_cast<std::size_t>(q)]));
    }
  }
  return matches;
}

}  // namespace halfdr
#endif  // HWY_ONCE
