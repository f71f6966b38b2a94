#pragma once

// Brute-force Hamming matching of binary descriptors with cross-check (private to
// testbench/eval/src): the matches cv::BFMatcher(cv::NORM_HAMMING, true).match gives, in the
// same order with the same distances (docs/method.md, "Baselines"), computed 8 descriptors
// at a time with the popcount the processor has (Highway, chosen at run time;
// HALFDR_SIMD=baseline for the baseline build) instead of one OpenCV call per pair.

#include <vector>

#include <opencv2/core.hpp>

namespace halfdr {

// query, train: CV_8UC1, one descriptor per row, the same number of columns (a multiple of
// 8; ORB's are 32). The mutual nearest pairs: a query descriptor matches its nearest train
// descriptor (the first of equals) when that one's nearest query descriptor is it, in query
// order, as OpenCV's cross-check gives them.
std::vector<cv::DMatch> CrossCheckedHammingMatches(const cv::Mat& query, const cv::Mat& train);

}  // namespace halfdr
