#pragma once

// The speed targets halfdr's benchmarks measure (docs/speed.md#speed-targets; `halfdr
// bench`): each a figure computed
// from the real times of one or two benchmarks run together (a speed beside its reference
// from the same run), its goal, and whether it was met.

#include <map>
#include <string>
#include <vector>

namespace halfdr {

struct TargetResult {
  std::string target;
  std::string measured;  // the figure, or "not run" when a benchmark it needs did not run
  std::string goal;
  std::string met;       // "yes", "no", or "-" when not run
};

// benchmark name -> real time in milliseconds, from Google Benchmark's JSON output.
using BenchmarkTimes = std::map<std::string, double>;

// Reads the times of a --benchmark_out JSON file into `times` (throws InputError naming
// the file when it is not one).
void ReadBenchmarkTimes(const std::string& json_path, BenchmarkTimes* times);

std::vector<TargetResult> EvaluateTargets(const BenchmarkTimes& times);

// The targets as a table for the terminal.
std::string FormatTargets(const std::vector<TargetResult>& results);

}  // namespace halfdr
