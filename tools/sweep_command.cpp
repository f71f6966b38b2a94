// halfdr sweep: halfdr eval over a grid of scenes, sensor presets, noise levels, modes and
// seeds (the grid, its runs and the output lines: halfdr/sim/truth/sweep.h). One JSON line
// per run, appended and flushed as each run ends, so that an interrupted sweep restarts
// where it stopped and the shards of a cluster array job each write their own file;
// `halfdr report` reads them back. With --gate, every run of the grid (or the shard) is
// checked against a gate file once the sweep is done, also the runs it found already done.

#include <array>
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "gate_output.h"
#include "stop_signals.h"
#include "halfdr/common/error.h"
#include "halfdr/eval/figure_text.h"
#include "halfdr/sim/truth/sweep.h"
#include "halfdr/sim/truth/sweep_results.h"
#include "halfdr/sim/truth/sweep_run.h"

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

// A result line as the gates read an evaluation: its figures, which are its mode's.
nlohmann::json EvalOfLine(const sim::Result& line) {
  nlohmann::json eval = line.figures;
  const std::string mode = line.figures.value("mode", line.axis[3]);
  eval["modes"] = {{mode, line.figures}};
  return eval;
}

// The gates of a sweep: the gate file and the baseline sweep's lines (by run id) as evaluations.
struct SweepGates {
  GateFile file;
  std::map<std::string, nlohmann::json> baseline;
};

// Reads the gate file and the baseline results and fits them to the runs before any starts:
// each gate's scene, sensor and mode must be the grid's, and a baseline line of a run must
// have been made with the grid's frames and every.
SweepGates LoadSweepGates(const GateOptions& options, const Grid& grid, const std::vector<Run>& runs, const Shard& shard) {
  SweepGates out;
  out.file = GateFile::Load(options.gate);
  ProblemList problems;
  const auto check = [&](const Gate& g, const char* what, const std::string& value, const std::vector<std::string>& grid_values) {
    if (value.empty() || std::find(grid_values.begin(), grid_values.end(), value) != grid_values.end()) return;
    std::string listed;
    for (const std::string& v : grid_values) listed += (listed.empty() ? "" : ", ") + v;
    problems.Add(g.where + ": the gate is on " + what + " \"" + value + "\", which is not in the grid (" + what + "s: " +
                 listed + ")");
  };
  std::vector<std::string> scene_names, groups = {"all"};
  for (const Grid::SceneEntry& scene : grid.scenes) {
    scene_names.push_back(scene.name);
    if (std::find(groups.begin(), groups.end(), scene.group) == groups.end()) groups.push_back(scene.group);
  }
  for (const Gate& g : out.file.gates) {
    check(g, "scene", g.scene, scene_names);
    check(g, "pool", g.pool, groups);
    check(g, "sensor", g.sensor, grid.sensors);
    check(g, "mode", g.mode, grid.modes);
  }
  problems.ThrowIfAny();
  std::map<std::string, sim::Result> lines;
  if (!options.baseline.empty()) {
    for (sim::Result& r : sim::ReadAllResults({options.baseline}, {})) lines.emplace(r.run, std::move(r));
  }
  std::vector<RunFacts> facts;
  for (const Run& r : runs) {
    const Run* run = &r;
    RunFacts f;
    f.checked = shard.Holds(r);
    f.id = run->id;
    f.scene = run->scene->name;
    f.modes = {run->mode};
    f.changes = run->scene->may_change;
    f.sensor = run->sensor;
    const auto found = lines.find(run->id);
    if (f.checked && found != lines.end()) {
      const sim::Result& line = found->second;
      if (line.frames != run->scene->frames || line.every != std::to_string(grid.every)) {
        problems.Add(line.where + ": the baseline's run \"" + run->id + "\" was made with frames " + line.frames + ", every " +
                     line.every + "; this sweep evaluates frames " + run->scene->frames + ", every " +
                     std::to_string(grid.every));
      }
      f.baseline = &(out.baseline[run->id] = EvalOfLine(line));
    }
    facts.push_back(f);
  }
  problems.ThrowIfAny();
  CheckGatesFit(out.file, facts, options.baseline);
  return out;
}

// The gates on every run of the grid (or shard) in the results file, once the sweep is done.
void ApplySweepGates(const SweepGates& gates, const GateOptions& options, const std::string& out_file,
                     const std::vector<const Run*>& runs) {
  std::map<std::string, sim::Result> lines;
  for (sim::Result& r : sim::ReadAllResults({out_file}, {})) lines.emplace(r.run, std::move(r));
  std::vector<GatedRun> gated;
  for (const Run* run : runs) {
    const auto line = lines.find(run->id);
    if (line == lines.end()) throw InputError(out_file + ": run \"" + run->id + "\" is missing; run the sweep again");
    const auto base = gates.baseline.find(run->id);
    gated.push_back({run->id, EvalOfLine(line->second), base == gates.baseline.end() ? nullptr : &base->second});
  }
  // The pooled gates' figures: per group (a generated scene's kind, a scene), sensor and
  // mode, and over every run of a sensor and mode ("all").
  if (std::any_of(gates.file.gates.begin(), gates.file.gates.end(), [](const Gate& g) { return !g.pool.empty(); })) {
    std::map<std::array<std::string, 3>, std::vector<const sim::Result*>> pools;
    for (const Run* run : runs) {
      const sim::Result* line = &lines.at(run->id);
      pools[{run->scene->group, run->sensor, run->mode}].push_back(line);
      pools[{"all", run->sensor, run->mode}].push_back(line);
    }
    for (const auto& [key, pooled] : pools) {
      const std::string id = "pool " + key[0] + "|" + key[1] + "|" + key[2] + " (" + Runs(pooled.size()) + ")";
      gated.push_back({id, sim::PooledEval(pooled, key[0], key[1], key[2]), nullptr});
    }
  }
  ApplyGates(gates.file, options, gated);
}

void RunSweep(const std::string& grid_file, const std::string& out_file, const std::string& shard_text, bool list,
              const GateOptions& gate_options) {
  const Shard shard = shard_text.empty() ? Shard{} : sim::ParseShard(shard_text);
  const Grid grid = sim::LoadGrid(grid_file);
  const std::vector<Run> all = sim::ListRuns(grid);
  std::vector<const Run*> mine;
  for (const Run& run : all) {
    if (shard.Holds(run)) mine.push_back(&run);
  }
  // The gates are read and fitted to the runs before any starts.
  std::optional<SweepGates> gates;
  if (!gate_options.gate.empty()) gates = LoadSweepGates(gate_options, grid, all, shard);
  if (list) {  // the grid, its scenes and the gates are read and checked; nothing runs
    for (const Run* run : mine) std::printf("run %d: %s\n", run->index, run->id.c_str());
    std::printf("%s: %s of %s\n", grid_file.c_str(), Runs(mine.size()).c_str(), Runs(all.size()).c_str());
    return;
  }
  if (out_file.empty()) throw InputError("sweep: give --out RESULTS.jsonl (or --list to list the runs only)");

  const std::map<std::string, DoneLine> done =
      sim::ReadDone(out_file, [](const std::string& message) { std::printf("%s\n", message.c_str()); });
  const std::vector<const Run*> todo = sim::RunsToDo(grid, mine, done, out_file);
  std::set<std::string> mine_ids;
  for (const Run* run : mine) mine_ids.insert(run->id);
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
    nlohmann::json figures;
    try {
      std::vector<std::string> warnings;
      figures = sim::EvaluateRun(*run, grid, [](int) { ThrowIfStopped("nothing of the run written"); }, &warnings);
      for (const std::string& warning : warnings) std::fprintf(stderr, "halfdr: warning: %s\n", warning.c_str());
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
  out.close();
  if (gates) ApplySweepGates(*gates, gate_options, out_file, mine);
}

}  // namespace

void AddSweepCommand(CLI::App& app) {
  struct Options {
    std::string grid;
    std::string out;
    std::string shard;
    bool list = false;
    GateOptions gates;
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
  AddGateOptions(sweep, &options->gates, false,
                 "An earlier sweep's results file: each run's max_drop gates compare with its line there");
  sweep->callback([options] { RunSweep(options->grid, options->out, options->shard, options->list, options->gates); });
}

}  // namespace halfdr::cli
