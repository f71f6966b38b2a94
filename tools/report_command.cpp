// halfdr report: the results of one or more sweeps (halfdr sweep's JSON lines, e.g. one
// file per shard) as tables, CSV files and plots against each axis of the grid (the
// reading and averaging: halfdr/sim/truth/sweep_results.h; the page and its CSV files:
// halfdr/sim/truth/sweep_report.h).

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "halfdr/sim/truth/sweep_report.h"
#include "halfdr/sim/truth/sweep_results.h"

namespace halfdr::cli {

namespace {

using sim::kAxes;
using sim::kNumAxes;
using sim::Result;

void RunReport(const std::vector<std::string>& files, const std::string& out_dir) {
  const std::vector<Result> results = sim::ReadAllResults(
      files, [](const std::string& message) { std::fprintf(stderr, "halfdr: warning: %s\n", message.c_str()); });
  sim::WriteSweepReport(results, files, out_dir);
  std::printf("report: %zu run%s from %zu file(s); values per axis:", results.size(), results.size() == 1 ? "" : "s",
              files.size());
  for (std::size_t a = 0; a < kNumAxes; ++a) {
    std::printf("%s %s %zu", a > 0 ? "," : "", kAxes[a].key, sim::AxisValues(results, a).size());
  }
  std::printf("\nwrote %s/index.html, results.csv and by_<axis>.csv\n", out_dir.c_str());
}

}  // namespace

void AddReportCommand(CLI::App& app) {
  struct Options {
    std::vector<std::string> results;
    std::string out;
  };
  auto options = std::make_shared<Options>();
  CLI::App* report = app.add_subcommand(
      "report", "Tables, CSV files and plots of halfdr sweep results (one or more files, e.g. one per shard)");
  report->add_option("results", options->results, "Sweep results files (JSON lines)")->required();
  report->add_option("--out", options->out, "Output directory: index.html, results.csv, by_<axis>.csv")->required();
  report->callback([options] { RunReport(options->results, options->out); });
}

}  // namespace halfdr::cli
