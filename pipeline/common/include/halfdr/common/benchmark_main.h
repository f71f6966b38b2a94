#pragma once

// The main() of halfdr's Google Benchmark programs (BENCHMARK_MAIN with the version): their
// JSON and console context carry halfdr_version and, for a build from a git checkout,
// halfdr_commit, as every JSON halfdr writes does (halfdr/common/version.h).

#include <benchmark/benchmark.h>

#include "halfdr/common/version.h"

#define HALFDR_BENCHMARK_MAIN()                                                        \
  int main(int argc, char** argv) {                                                    \
    ::benchmark::AddCustomContext("halfdr_version", ::halfdr::Version());              \
    if (*::halfdr::Commit() != '\0') ::benchmark::AddCustomContext("halfdr_commit", ::halfdr::Commit()); \
    ::benchmark::Initialize(&argc, argv);                                              \
    if (::benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;                \
    ::benchmark::RunSpecifiedBenchmarks();                                             \
    ::benchmark::Shutdown();                                                           \
    return 0;                                                                          \
  }
