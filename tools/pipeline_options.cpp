#include "pipeline_options.h"

#include "halfdr/common/error.h"
#include "halfdr/common/format.h"
#include "halfdr/method/params.h"

namespace halfdr::cli {

void AddPipelineOptions(CLI::App* command, PipelineOptions* options, const std::string& mode_help) {
  const std::vector<NumericParam>& table = NumericParams();
  options->values.assign(table.size(), std::nullopt);
  command->add_option("--params", options->params_file, "Parameters file (YAML, a params: mapping; docs/formats.md, \"Parameters file\")");
  command->add_option("--mode", options->mode, mode_help);
  for (std::size_t i = 0; i < table.size(); ++i) {
    const NumericParam& p = table[i];
    const HalfDrParams defaults;
    command->add_option(p.alias != nullptr ? p.option() + "," + p.alias : p.option(), options->values[i],
                        std::string(p.help) + "; " + p.range() + ", default " + FormatNumber(p.get(defaults)));
  }
}

ResolvedParams ResolvePipelineParams(const PipelineOptions& options) {
  ResolvedParams out;
  if (!options.params_file.empty()) out.params = LoadParams(options.params_file, out.params, &out.mode_given);
  if (!options.mode.empty() && options.mode != "all") {
    out.params.hidden.mode = ParseHiddenAreaMode(options.mode);
    out.mode_given = true;
  }
  const std::vector<NumericParam>& table = NumericParams();
  ProblemList problems;
  for (std::size_t i = 0; i < table.size() && i < options.values.size(); ++i) {
    if (!options.values[i]) continue;
    const std::string problem = table[i].Problem(*options.values[i]);
    if (problem.empty()) {
      table[i].set(&out.params, *options.values[i]);
    } else {
      problems.Add(table[i].option() + ": " + problem);
    }
  }
  problems.ThrowIfAny();
  return out;
}

}  // namespace halfdr::cli
