#pragma once

// The accuracy gates of `halfdr eval --gate`, `halfdr sweep --gate` and `halfdr gate`
// (halfdr/eval/gates.h): the options, the files they read, and after the runs one line
// per gate, JUnit XML, a Markdown summary and the exit status.

#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "halfdr/eval/gates.h"

namespace halfdr::cli {

struct GateOptions {
  std::string gate;      // the gate file; empty: no gates
  std::string baseline;  // an earlier eval JSON (a sweep's results file for sweep) for max_drop gates
  std::string junit;     // JUnit XML to write
  std::string summary;   // a Markdown table to write
};

// What --baseline takes for eval and gate.
inline constexpr const char* kEvalBaselineHelp =
    "An earlier eval JSON of the same scene, sensor and frames, for the gates' max_drop";
// baseline_help says what --baseline takes.
void AddGateOptions(CLI::App* command, GateOptions* options, bool required, const std::string& baseline_help);

// Thrown when a gate failed; main exits with kGateFailedStatus.
class GatesFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An eval JSON file (eval --json writes one). Throws InputError naming `what` and the path
// when it cannot be read or is not one.
nlohmann::json ReadEvalJson(const std::string& path, const std::string& what);

// What a finished evaluation was (its JSON), for the checks of its gates; `id` names the run.
RunFacts FactsOf(const nlohmann::json& eval, const std::string& id);

// The gates of one evaluation (eval --gate, halfdr gate): the gate file and the baseline.
struct EvalGates {
  GateFile file;
  nlohmann::json baseline;  // null without one
};
// Reads the gate file and the baseline and fits them to the run (CheckGatesFit). Throws
// InputError naming the file.
EvalGates LoadEvalGates(const GateOptions& options, RunFacts run);
// ApplyGates on the one evaluation.
void ApplyEvalGates(const EvalGates& gates, const GateOptions& options, const nlohmann::json& eval);

// One run's evaluation for the gates: its name (empty for a lone eval), eval's JSON (at
// least its "scene", "sensor" and "modes") and its baseline's (null: none).
struct GatedRun {
  std::string id;
  nlohmann::json eval;
  const nlohmann::json* baseline = nullptr;
};

// Checks the gates on each run, prints a line per gate, writes the JUnit and Markdown
// files; throws GatesFailed when a gate failed.
void ApplyGates(const GateFile& file, const GateOptions& options, const std::vector<GatedRun>& runs);

}  // namespace halfdr::cli
