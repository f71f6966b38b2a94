// halfdr gate: accuracy gates on a finished evaluation (its JSON), for a CI job that runs
// eval or a sweep first (halfdr/eval/gates.h; README.md, "Accuracy gates").

#include <fstream>
#include <memory>

#include "commands.h"
#include "gate_output.h"
#include "halfdr/common/error.h"

namespace halfdr::cli {

namespace {

nlohmann::json ReadEval(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the file");
  nlohmann::json eval = nlohmann::json::parse(in, nullptr, false);
  if (eval.is_discarded() || !eval.is_object() || !eval.contains("modes")) {
    throw InputError(path + ": not an eval JSON (halfdr eval --json writes one)");
  }
  return eval;
}

}  // namespace

// What a finished evaluation was, for the checks of its gates.
RunFacts FactsOf(const nlohmann::json& eval) {
  RunFacts run;
  run.scene = eval.value("scene", "");
  for (const auto& [mode, figures] : eval["modes"].items()) run.modes.push_back(mode);
  run.changes = eval.contains("changed");
  run.sensor = eval.contains("sensor") && eval["sensor"].is_string() ? eval["sensor"].get<std::string>() : "";
  run.frames = eval.value("frames", 0);
  return run;
}

void AddGateCommand(CLI::App& app) {
  struct Options {
    std::string eval;
    GateOptions gates;
  };
  auto options = std::make_shared<Options>();
  CLI::App* gate = app.add_subcommand("gate", "Check a finished evaluation (eval's JSON) against a gate file; exit 3 when a gate fails");
  gate->add_option("--eval", options->eval, "The eval JSON to check")->required();
  AddGateOptions(gate, &options->gates, true);
  gate->callback([options] {
    const nlohmann::json eval = ReadEval(options->eval);
    const LoadedGates gates = LoadGates(options->gates, FactsOf(eval));
    ApplyGates(gates, options->gates, eval);
  });
}

}  // namespace halfdr::cli
