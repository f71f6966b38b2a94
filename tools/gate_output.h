#pragma once

// The accuracy gates of `halfdr eval --gate` and `halfdr gate` (halfdr/eval/gates.h): the
// options, the checks before the run, and after it one line per gate, JUnit XML, a Markdown
// summary and the exit status.

#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "halfdr/eval/gates.h"

namespace halfdr::cli {

struct GateOptions {
  std::string gate;      // the gate file; empty: no gates
  std::string baseline;  // an earlier eval JSON for max_drop gates
  std::string junit;     // JUnit XML to write
  std::string summary;   // a Markdown table to write
};

void AddGateOptions(CLI::App* command, GateOptions* options, bool required);

// Thrown when a gate failed; main exits with kGateFailedStatus.
class GatesFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The gate file and the baseline, read and checked against the run before it starts.
struct LoadedGates {
  GateFile file;
  nlohmann::json baseline;  // null without one
  bool has_baseline() const { return !baseline.is_null(); }
};
// Throws InputError naming the file for a bad gate file or baseline, or a gate that does not
// fit the run (gates.h, CheckGatesFit).
LoadedGates LoadGates(const GateOptions& options, const RunFacts& run);

// Checks the gates on eval's JSON, prints a line per gate, writes the JUnit and Markdown
// files; throws GatesFailed when a gate failed.
void ApplyGates(const LoadedGates& gates, const GateOptions& options, const nlohmann::json& eval);

}  // namespace halfdr::cli
