#include "gate_output.h"

#include <cstdio>
#include <fstream>

#include "halfdr/common/files.h"
#include "halfdr/common/error.h"

namespace halfdr::cli {

namespace {

void WriteText(const std::string& path, const std::string& text, const char* option) {
  WriteTextFile(path, text, std::string("the ") + option + " file");
}

}  // namespace

void AddGateOptions(CLI::App* command, GateOptions* options, bool required, const std::string& baseline_help) {
  auto* gate = command->add_option("--gate", options->gate,
                                   "Check the figures against this gate file (YAML); exit 3 when a gate fails");
  if (required) gate->required();
  command->add_option("--baseline", options->baseline, baseline_help)->needs(gate);
  command->add_option("--junit", options->junit, "Write the gates' results as JUnit XML (one test case per gate)")->needs(gate);
  command->add_option("--summary", options->summary, "Write the gates' results as a Markdown table")->needs(gate);
}

nlohmann::json ReadEvalJson(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw InputError(what + path + ": cannot open the file");
  nlohmann::json eval = nlohmann::json::parse(in, nullptr, false);
  if (eval.is_discarded() || !eval.is_object() || !eval.contains("modes") || !eval["modes"].is_object()) {
    throw InputError(what + path + ": not an eval JSON (halfdr eval --json writes one)");
  }
  return eval;
}

RunFacts FactsOf(const nlohmann::json& eval, const std::string& id) {
  RunFacts run;
  run.id = id;
  run.scene = eval.value("scene", "");
  if (eval.contains("modes") && eval["modes"].is_object()) {
    for (const auto& [mode, figures] : eval["modes"].items()) run.modes.push_back(mode);
  }
  run.changes = eval.contains("changed");
  run.sensor = eval.contains("sensor") && eval["sensor"].is_string() ? eval["sensor"].get<std::string>() : "";
  run.frames = eval.contains("frames") && eval["frames"].is_number_integer() ? eval["frames"].get<int>() : 0;
  return run;
}

EvalGates LoadEvalGates(const GateOptions& options, RunFacts run) {
  EvalGates out;
  out.file = GateFile::Load(options.gate);
  if (!options.baseline.empty()) {
    out.baseline = ReadEvalJson(options.baseline, "--baseline ");
    run.baseline = &out.baseline;
  }
  CheckGatesFit(out.file, {run}, options.baseline);
  return out;
}

void ApplyEvalGates(const EvalGates& gates, const GateOptions& options, const nlohmann::json& eval) {
  ApplyGates(gates.file, options, {{"", eval, gates.baseline.is_null() ? nullptr : &gates.baseline}});
}

void ApplyGates(const GateFile& file, const GateOptions& options, const std::vector<GatedRun>& runs) {
  std::vector<GateSuite> suites;
  std::size_t total = 0, failed = 0;
  for (const GatedRun& run : runs) {
    GateSuite suite;
    suite.name = run.id.empty() ? "halfdr gates: " + run.eval.value("scene", std::string("?")) : run.id;
    suite.results = CheckGates(file, run.eval, run.baseline);
    for (const GateResult& r : suite.results) {
      std::printf("gate: %s%s\n", run.id.empty() ? "" : (run.id + ": ").c_str(), r.message.c_str());
      failed += r.passed ? 0 : 1;
    }
    total += suite.results.size();
    suites.push_back(std::move(suite));
  }
  const std::string title = (runs.size() == 1 && runs[0].id.empty() ? suites[0].name : "halfdr gates") + " (" + file.file + ")";
  if (!options.junit.empty()) WriteText(options.junit, GatesJUnitXml(suites), "--junit");
  if (!options.summary.empty()) WriteText(options.summary, GatesMarkdown(suites, title), "--summary");
  if (total == 0) throw InputError(file.file + ": no gate applies to the runs' figures");
  if (failed > 0) {
    throw GatesFailed(std::to_string(failed) + " of " + std::to_string(total) + " gates failed (" + file.file + ")");
  }
  std::printf("gates: all %zu hold (%s)\n", total, file.file.c_str());
}

}  // namespace halfdr::cli
