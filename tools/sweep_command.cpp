// halfdr sweep: halfdr eval over a grid of scenes, sensor presets, noise levels, modes and
// seeds (the grid, its runs and the output lines: halfdr/sim/truth/sweep.h). One JSON line
// per run, appended and flushed as each run ends, so that an interrupted sweep restarts
// where it stopped and the shards of a cluster array job each write their own file;
// `halfdr report` reads them back.

#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "stop_signals.h"
#include "halfdr/common/error.h"
#include "halfdr/eval/figure_text.h"
#include "halfdr/sim/truth/sweep.h"

namespace halfdr::cli {

namespace {

using sim::DoneLine;
using sim::Grid;
using sim::Run;
using sim::Shard;

// A run's figure as the tables write it: "exact" or "n/a" without a value.
std::string Shown(const nlohmann::json& figures, const std::string& path, int digits) {
  return TableText(LookUpFigure(figures, path), digits);
}

std::string Runs(std::size_t n) { return std::to_string(n) + (n == 1 ? " run" : " runs"); }

void RunSweep(const std::string& grid_file, const std::string& out_file, const std::string& shard_text, bool list) {
  const Shard shard = shard_text.empty() ? Shard{} : sim::ParseShard(shard_text);
  const Grid grid = sim::LoadGrid(grid_file);
  const std::vector<Run> all = sim::ListRuns(grid);
  std::vector<const Run*> mine;
  for (const Run& run : all) {
    if (shard.Holds(run)) mine.push_back(&run);
  }
  if (list) {  // the grid and its scenes are read and checked; nothing runs
    for (const Run* run : mine) std::printf("run %d: %s\n", run->index, run->id.c_str());
    std::printf("%s: %s of %s\n", grid_file.c_str(), Runs(mine.size()).c_str(), Runs(all.size()).c_str());
    return;
  }
  if (out_file.empty()) throw InputError("sweep: give --out RESULTS.jsonl (or --list to list the runs only)");

  const std::map<std::string, DoneLine> done =
      sim::ReadDone(out_file, [](const std::string& message) { std::printf("%s\n", message.c_str()); });
  ProblemList problems;
  std::vector<const Run*> todo;
  std::set<std::string> mine_ids;
  for (const Run* run : mine) {
    mine_ids.insert(run->id);
    const auto found = done.find(run->id);
    if (found == done.end()) {
      todo.push_back(run);
      continue;
    }
    const DoneLine& line = found->second;
    if (line.frames != run->scene->frames || line.every != nlohmann::json(grid.every)) {
      problems.Add(out_file + ":" + std::to_string(line.line) + ": run \"" + run->id + "\" was made with frames " +
                   (line.frames.empty() ? "?" : line.frames) + ", every " + line.every.dump() +
                   "; the grid asks for frames " + run->scene->frames + ", every " + std::to_string(grid.every) +
                   ": write to a new --out file");
    } else if (line.parameters != grid.parameters) {
      const auto named = [](const std::string& file) {
        return file.empty() ? std::string("the default parameters") : "parameters \"" + file + "\"";
      };
      problems.Add(out_file + ":" + std::to_string(line.line) + ": run \"" + run->id + "\" was made with " +
                   named(line.parameters) + "; the grid asks for " + named(grid.parameters) +
                   ": write to a new --out file");
    }
  }
  problems.ThrowIfAny();
  int foreign = 0;
  for (const auto& [id, line] : done) foreign += mine_ids.count(id) == 0 ? 1 : 0;
  if (foreign > 0) {
    std::fprintf(stderr, "halfdr: warning: %s holds %s that are not in this grid%s\n", out_file.c_str(),
                 Runs(static_cast<std::size_t>(foreign)).c_str(), shard.n > 1 ? " and shard" : "");
  }

  std::ofstream out(out_file, std::ios::app | std::ios::binary);
  if (!out) throw InputError(out_file + ": cannot open the file for writing");
  const std::string share = shard.n > 1 ? "shard " + std::to_string(shard.k) + "/" + std::to_string(shard.n) : "the grid";
  const int skipped = static_cast<int>(mine.size() - todo.size());
  std::printf("sweep %s: %s in the grid", grid_file.c_str(), Runs(all.size()).c_str());
  if (shard.n > 1) std::printf(", %zu in %s", mine.size(), share.c_str());
  std::printf("; %d already in %s (skipped), %zu to do\n", skipped, out_file.c_str(), todo.size());
  std::fflush(stdout);

  int count = 0;
  const StopOnSignals stop_on_signals;
  for (const Run* run : todo) {
    EvalOptions options;
    options.scene = run->scene->path.string();
    options.frames = grid.frames;
    options.every = grid.every;
    options.pipeline.mode = run->mode;
    options.pipeline.params_file = grid.parameters_path.string();
    options.sensor = run->sensor;
    options.noise_level = run->noise_level;
    options.seed = run->seed;
    options.progress = false;
    nlohmann::json figures;
    try {
      figures = sim::Figures(Evaluate(options));
    } catch (const InputError& e) {
      throw InputError("sweep run \"" + run->id + "\": " + e.what());
    } catch (const Interrupted& e) {
      throw Interrupted(e.signal_number(), "sweep run \"" + run->id + "\" not finished; " + std::to_string(skipped + count) +
                                               " of " + Runs(mine.size()) + " of " + share + " in " + out_file +
                                               ", each line whole; the same command goes on from there");
    }
    out << sim::ResultLine(*run, grid.every, figures).dump() << "\n";
    out.flush();
    if (!out) throw InputError(out_file + ": cannot write the file (disk full?)");
    ++count;
    std::printf("run %d/%zu %s: precision %s recall %s PSNR %s dB\n", count, todo.size(), run->id.c_str(),
                Shown(figures, "precision", 4).c_str(), Shown(figures, "recall", 4).c_str(),
                Shown(figures, "psnr_db.pipeline", 1).c_str());
    std::fflush(stdout);
  }
  std::printf("sweep done: %s made, %d skipped; %s holds all %s of %s\n", Runs(static_cast<std::size_t>(count)).c_str(),
              skipped, out_file.c_str(), Runs(mine.size()).c_str(), share.c_str());
}

}  // namespace

void AddSweepCommand(CLI::App& app) {
  struct Options {
    std::string grid;
    std::string out;
    std::string shard;
    bool list = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* sweep = app.add_subcommand(
      "sweep",
      "Run halfdr eval over a grid of scenes, sensors, noise levels, modes and seeds; one JSON line per run");
  sweep->add_option("--grid", options->grid, "Grid file (YAML, a sweep: mapping)")->required();
  sweep->add_option("--out", options->out, "Results file (JSON lines), appended to; runs already in it are skipped");
  sweep->add_option("--shard", options->shard,
                    "K/N: only the runs whose index i in the grid has i % N == K; give each shard its own --out "
                    "(one task of a cluster array job per shard)");
  sweep->add_flag("--list", options->list, "Read the grid and its scenes, list the runs (of the shard) and stop");
  sweep->callback([options] { RunSweep(options->grid, options->out, options->shard, options->list); });
}

}  // namespace halfdr::cli
