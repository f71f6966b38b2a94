#pragma once

// A sweep: the evaluation over a grid of scenes, sensor presets, noise levels, modes and
// seeds, one run per point of the grid (`halfdr sweep`). Each run's figures are one JSON
// line of the sweep's output file, appended as the run ends, so that an interrupted sweep
// restarts where it stopped and the shards of a cluster array job each write their own
// file. This file owns the grid file, the runs, the shards and the output lines;
// sweep_results.h reads the lines back for the report.
//
// A grid file:
//   sweep:
//     scenes: [a.yaml, b.yaml]    # relative to the grid file; optional with generated:
//     generated:                  # optional: scenes `halfdr scene generate` writes, one
//       kinds: [tower, rods]      # per kind and seed (written once into
//       seeds: [11, 23]           # $HALFDR_GENERATED_SCENES_DIR, default the system's
//                                 # temporary directory's halfdr-generated-scenes)
//     sensors: [perfect, xtion]   # sensor presets
//     noise_levels: [0.5, 1, 2]   # optional, default [1]: the sensor model's noise scaled
//     modes: [paper, zero-crossing]  # optional, default [zero-crossing]
//     seeds: [1, 2]               # optional, default each scene's own seed
//     frames: "130:140"           # optional, as --frames takes it; default all
//     every: 2                    # optional, keep every N-th frame; default 1
//     parameters: p.yaml          # optional, the pipeline's parameters file for every run
//                                 # (relative to the grid file); default the defaults

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace halfdr::sim {

// A grid file's sweep: mapping, checked.
struct Grid {
  // One of the grid's scenes.
  struct SceneEntry {
    std::string as_written;       // the path as the grid gives it: what the run ids and lines show
    std::filesystem::path path;   // found from the grid file's directory when relative
    std::uint64_t seed = 1;       // the scene's own seed
    std::string frames;           // the frame range evaluated, normalized to "A:B"
    std::string name;             // the scene's name (its file's name:), as eval's JSON says it
    // What pooled figures group the scene by: a generated scene's kind, else its name.
    std::string group;
    bool may_change = true;       // Scene::MayChange
  };
  std::vector<SceneEntry> scenes;
  std::vector<std::string> sensors;
  std::vector<double> noise_levels = {1.0};
  std::vector<std::string> modes = {"zero-crossing"};
  std::vector<std::uint64_t> seeds;  // empty: each scene's own seed
  std::string frames;                // as `halfdr eval --frames` takes it; empty: all
  int every = 1;
  // The pipeline's parameters file of every run, as the grid gives it (empty: the
  // defaults), and where it is (found from the grid file's directory when relative).
  std::string parameters;
  std::filesystem::path parameters_path;
};

// Reads and checks a grid file. Its scenes are loaded, so that a bad scene or frame range
// stops the sweep before its first run. Throws InputError listing every problem, each
// named by the file and line: an unknown key, an empty list, a value listed twice, a
// sensor preset, mode, noise level or seed that is not one.
Grid LoadGrid(const std::filesystem::path& file);

// One run of the grid.
struct Run {
  int index = 0;  // in the full grid, the order of the nesting
  std::string id;  // "scene|sensor|noise level|mode|seed", the key of its output line
  const Grid::SceneEntry* scene = nullptr;  // in the Grid the run was listed from
  std::string sensor;
  double noise_level = 1;
  std::string mode;
  std::uint64_t seed = 0;
  std::string parameters;  // the grid's parameters file as written; empty: the defaults
};

// The runs of the grid in its nesting order: scenes, sensors, noise levels, modes, seeds.
// A sensor without noise does not depend on the noise level, nor on the seed when it is
// also synchronized: it runs at the first level and the first seed only. The runs point
// into `grid`, which must outlive them.
std::vector<Run> ListRuns(const Grid& grid);

// A cluster array job's share of the grid: task k of n does the runs whose index i has
// i % n == k.
struct Shard {
  int k = 0;
  int n = 1;
  // Whether the run is this shard's.
  bool Holds(const Run& run) const { return run.index % n == k; }
};

// The shard "K/N" names (0 <= K < N). Throws InputError, naming --shard, otherwise.
Shard ParseShard(const std::string& text);

// The line of a run in the sweep's output file: the run's id and axes, the frames and
// `every` it was made with, its parameters file when the grid gives one, and the figures
// (Figures of eval's JSON).
nlohmann::ordered_json ResultLine(const Run& run, int every, const nlohmann::json& figures);

// A result line already in the output file.
struct DoneLine {
  int line = 0;           // its line number, from 1
  std::string frames;     // the frames it was made with; empty when the line does not say
  nlohmann::json every;   // the `every` it was made with; null when the line does not say
  std::string parameters;  // the parameters file it was made with; empty: the defaults
};

// Receives what a reader tells the user without stopping (a line it dropped or skipped),
// one message at a time: the command line prints it. May be empty: nothing is told.
using Notify = std::function<void(const std::string& message)>;

// The runs already in the output file `out`, by id; none when it does not exist. A last
// line without its newline, or that is not valid JSON, was cut short by an interrupted
// run: the file is truncated before it (so that the run is done again and appended in its
// place), and `notify` is told so. A bad line before the last, or a run on two lines, is
// an InputError naming the file and line.
std::map<std::string, DoneLine> ReadDone(const std::filesystem::path& out, const Notify& notify);

// Of `mine`, the runs not yet in out_file (its lines, `done`). A run there made with other
// frames, another every or other parameters than the grid's is an InputError naming its
// line: the results would not be one sweep's.
std::vector<const Run*> RunsToDo(const Grid& grid, const std::vector<const Run*>& mine,
                                 const std::map<std::string, DoneLine>& done, const std::string& out_file);

// Whether a key of eval's JSON is about time taken, which changes from run to run: such
// figures would make two sweeps of the same grid differ.
bool IsTimingKey(const std::string& key);

// Removes the timing keys (IsTimingKey) from *j, at every depth.
void DropTiming(nlohmann::json* j);

// The figures a sweep keeps of eval's JSON: all but the per-frame and per-mode figures and
// the times, so that a line stays short and the same on every machine.
nlohmann::json Figures(nlohmann::json eval);

}  // namespace halfdr::sim
