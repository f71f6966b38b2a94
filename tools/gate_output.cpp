#include "gate_output.h"

#include <cstdio>
#include <fstream>

#include "halfdr/common/error.h"

namespace halfdr::cli {

namespace {

void WriteText(const std::string& path, const std::string& text, const char* option) {
  std::ofstream out(path, std::ios::binary);
  if (!out || !(out << text)) throw InputError(std::string(option) + " " + path + ": cannot write the file");
}

}  // namespace

void AddGateOptions(CLI::App* command, GateOptions* options, bool required) {
  auto* gate = command->add_option("--gate", options->gate,
                                   "Check the figures against this gate file (YAML); exit 3 when a gate fails");
  if (required) gate->required();
  command->add_option("--baseline", options->baseline, "An earlier eval JSON the gates' max_drop compares with")
      ->needs(gate);
  command->add_option("--junit", options->junit, "Write the gates' results as JUnit XML (one test case per gate)")->needs(gate);
  command->add_option("--summary", options->summary, "Write the gates' results as a Markdown table")->needs(gate);
}

LoadedGates LoadGates(const GateOptions& options, const RunFacts& run) {
  LoadedGates out;
  out.file = GateFile::Load(options.gate);
  if (!options.baseline.empty()) {
    std::ifstream in(options.baseline);
    if (!in) throw InputError("--baseline " + options.baseline + ": cannot open the file");
    out.baseline = nlohmann::json::parse(in, nullptr, false);
    if (out.baseline.is_discarded() || !out.baseline.is_object() || !out.baseline.contains("modes")) {
      throw InputError("--baseline " + options.baseline + ": not an eval JSON (halfdr eval --json writes one)");
    }
  }
  CheckGatesFit(out.file, run, out.has_baseline() ? &out.baseline : nullptr);
  return out;
}

void ApplyGates(const LoadedGates& gates, const GateOptions& options, const nlohmann::json& eval) {
  const std::vector<GateResult> results = CheckGates(gates.file, eval, gates.has_baseline() ? &gates.baseline : nullptr);
  int failed = 0;
  for (const GateResult& r : results) {
    std::printf("gate: %s\n", r.message.c_str());
    failed += r.passed ? 0 : 1;
  }
  const std::string title = "halfdr gates: " + eval.value("scene", std::string("?")) + " (" + gates.file.file + ")";
  if (!options.junit.empty()) WriteText(options.junit, GatesJUnitXml(results, title), "--junit");
  if (!options.summary.empty()) WriteText(options.summary, GatesMarkdown(results, title), "--summary");
  if (results.empty()) throw InputError(gates.file.file + ": no gate applies to scene \"" + eval.value("scene", "") + "\"");
  if (failed > 0) {
    throw GatesFailed(std::to_string(failed) + " of " + std::to_string(results.size()) + " gates failed (" + gates.file.file + ")");
  }
  std::printf("gates: all %zu hold (%s)\n", results.size(), gates.file.file.c_str());
}

}  // namespace halfdr::cli
