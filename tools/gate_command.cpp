// halfdr gate: accuracy gates on a finished evaluation (its JSON), for a CI job that runs
// eval or a sweep first (halfdr/eval/gates.h; docs/commands.md, "halfdr gate").

#include <memory>

#include "commands.h"
#include "gate_output.h"

namespace halfdr::cli {

void AddGateCommand(CLI::App& app) {
  struct Options {
    std::string eval;
    GateOptions gates;
  };
  auto options = std::make_shared<Options>();
  CLI::App* gate = app.add_subcommand("gate", "Check a finished evaluation (eval's JSON) against a gate file; exit 3 when a gate fails");
  gate->add_option("--eval", options->eval, "The eval JSON to check")->required();
  AddGateOptions(gate, &options->gates, true, kEvalBaselineHelp);
  gate->callback([options] {
    const nlohmann::json eval = ReadEvalJson(options->eval, "--eval ");
    const EvalGates gates = LoadEvalGates(options->gates, FactsOf(eval, ""));
    ApplyEvalGates(gates, options->gates, eval);
  });
}

}  // namespace halfdr::cli
