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

// One target measured with the vector code's dispatch free (the widest instruction set the
// processor has) and forced to AVX2: how much slower its own time is under the free one
// (negative: faster).
struct DispatchComparison {
  std::string target;
  std::string free;   // the figures, as printed
  std::string avx2;
  std::string slower = "-";  // "+3.1 %", "-12.0 %", or "-" when either was not run
  bool within = true;  // slower by no more than kDispatchTolerance
};

// How much slower than under AVX2 a target may be under the processor's widest build.
inline constexpr double kDispatchTolerance = 0.05;

// benchmark name -> real time in milliseconds, from Google Benchmark's JSON output.
using BenchmarkTimes = std::map<std::string, double>;

// Reads the times of a --benchmark_out JSON file into `times` (throws InputError naming
// the file when it is not one).
void ReadBenchmarkTimes(const std::string& json_path, BenchmarkTimes* times);

std::vector<TargetResult> EvaluateTargets(const BenchmarkTimes& times);

// The targets as a table for the terminal.
std::string FormatTargets(const std::vector<TargetResult>& results);

// The targets of two runs, the dispatch free and forced to AVX2, side by side: each compared
// by its own time, halfdr's work the figure is made of (a ratio's halfdr benchmark, not its
// reference; the noise model's time, not its share), slower by free / avx2 - 1.
std::vector<DispatchComparison> CompareDispatch(const BenchmarkTimes& free, const BenchmarkTimes& avx2);

// The comparison as a table for the terminal, and the line that says whether every target
// held.
std::string FormatDispatchComparison(const std::vector<DispatchComparison>& rows);

}  // namespace halfdr
