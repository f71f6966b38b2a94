#pragma once

// The pipeline's parameters on the command line (halfdr/method/params.h): --params FILE,
// --mode and one option per numeric parameter (--alpha, --margin-px, --max-e-px, ...),
// shared by run, demo and eval. A flag overrides the file, the file the default.

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "halfdr/method/half_dr.h"

namespace halfdr::cli {

struct PipelineOptions {
  std::string params_file;
  std::string mode;                           // empty: the file's, else the default
  std::vector<std::optional<double>> values;  // one per NumericParams(), set when given
};

// Registers the options. `mode_help` describes --mode (eval also accepts "all").
void AddPipelineOptions(CLI::App* command, PipelineOptions* options, const std::string& mode_help);

struct ResolvedParams {
  HalfDrParams params;
  bool mode_given = false;  // by --mode or the file
};
// Defaults, then the file, then the flags. `mode` other than paper and zero-crossing (eval's
// "all") is left to the caller. Throws InputError naming the option, the value and the range.
ResolvedParams ResolvePipelineParams(const PipelineOptions& options);

}  // namespace halfdr::cli
