// halfdr sweep: halfdr eval over a grid of scenes, sensor presets, noise levels, modes and
// seeds. One JSON line per run, appended and flushed as each run ends, so that an
// interrupted sweep restarts where it stopped and the shards of a cluster array job each
// write their own file; `halfdr report` reads them back.

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "frame_range.h"
#include "report.h"
#include "halfdr/common/error.h"
#include "halfdr/method/hidden_area.h"
#include "halfdr/sim/scene/scene.h"
#include "halfdr/common/yaml_fields.h"

namespace halfdr::cli {

namespace {

namespace fs = std::filesystem;

// A grid file's sweep: mapping, checked.
struct Grid {
  struct SceneEntry {
    std::string as_written;  // the path as the grid gives it: what the run ids and lines show
    fs::path path;           // found from the grid file's directory when relative
    std::uint64_t seed = 1;  // the scene's own seed
    std::string frames;      // the frame range evaluated, normalized to "A:B"
  };
  std::vector<SceneEntry> scenes;
  std::vector<std::string> sensors;
  std::vector<double> noise_levels = {1.0};
  std::vector<std::string> modes = {"zero-crossing"};
  std::vector<std::uint64_t> seeds;  // empty: each scene's own seed
  std::string frames;                // as `halfdr eval --frames` takes it; empty: all
  int every = 1;
};

// One run of the grid.
struct Run {
  int index = 0;  // in the full grid, the order of the nesting
  std::string id;
  const Grid::SceneEntry* scene = nullptr;
  std::string sensor;
  double noise_level = 1;
  std::string mode;
  std::uint64_t seed = 0;
};

// Adds a problem about element i of the sequence under `key`, located at that element.
void ElementProblem(yaml::MapReader& map, const YAML::Node& sequence, std::size_t i, const std::string& key,
                    const std::string& message) {
  map.problems()->Add(yaml::Where(map.file(), sequence[i]) + ": " + map.context() + ": " + key + "[" +
                      std::to_string(i) + "] (" + yaml::Describe(sequence[i]) + "): " + message);
}

// The value of a list element as the run ids show it: numbers in one form, so that 1, 01
// and 1.0 are the same value (integers exactly, whatever their size).
std::string Canonical(const YAML::Node& element) {
  const std::string text = element.Scalar();
  if (!text.empty() && std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    const std::size_t first = text.find_first_not_of('0');
    return first == std::string::npos ? "0" : text.substr(first);
  }
  char* end = nullptr;
  const double number = std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0' ? FormatNumber(number) : text;
}

// The sequence under `key`, which must not be empty, nor list a value twice.
bool CheckList(yaml::MapReader& map, const std::string& key, const std::string& what) {
  const YAML::Node node = map.Child(key);
  if (!node.IsDefined() || !node.IsSequence()) return false;  // the typed readers say so
  if (node.size() == 0) {
    map.Problem(key, key + " is empty; expected a sequence of at least one " + what);
    return false;
  }
  std::set<std::string> seen;
  for (std::size_t i = 0; i < node.size(); ++i) {
    if (node[i].IsScalar() && !seen.insert(Canonical(node[i])).second) {
      ElementProblem(map, node, i, key, "listed twice; give each value once");
    }
  }
  return true;
}

Grid LoadGrid(const fs::path& file) {
  const YAML::Node root = yaml::LoadFile(file);
  ProblemList problems;
  yaml::MapReader top(root, file.string(), "", &problems);
  yaml::MapReader s = top.Map("sweep", "sweep");
  top.RejectUnknownKeys();
  Grid grid;

  const std::string frames = s.String("frames", "");
  const std::vector<std::string> scenes = s.Strings("scenes");
  if (CheckList(s, "scenes", "scene file (relative to the grid file)") && scenes.size() == s.Child("scenes").size()) {
    const YAML::Node node = s.Child("scenes");
    for (std::size_t i = 0; i < scenes.size(); ++i) {
      Grid::SceneEntry entry;
      entry.as_written = scenes[i];
      const fs::path path(scenes[i]);
      entry.path = path.is_absolute() ? path : file.parent_path() / path;
      // Loaded now, so that a bad scene or frame range stops the sweep before its first run.
      std::optional<sim::Scene> scene;
      try {
        scene.emplace(sim::Scene::Load(entry.path));
        entry.seed = scene->seed;
      } catch (const InputError& e) {
        ElementProblem(s, node, i, "scenes", e.what());
      }
      if (scene) {
        try {
          const FrameRange range = ParseFrames(frames, scene->orbit.num_frames());
          entry.frames = std::to_string(range.begin) + ":" + std::to_string(range.end);
        } catch (const InputError& e) {
          s.Problem("frames", "scene \"" + scenes[i] + "\" (" + std::to_string(scene->orbit.num_frames()) +
                                  " frames): " + e.what());
        }
      }
      grid.scenes.push_back(entry);
    }
  }

  grid.sensors = s.Strings("sensors");
  if (CheckList(s, "sensors", "sensor preset (perfect or xtion)")) {
    const YAML::Node node = s.Child("sensors");
    for (std::size_t i = 0; i < grid.sensors.size(); ++i) {
      try {
        sim::SensorPreset(grid.sensors[i]);
      } catch (const InputError& e) {
        ElementProblem(s, node, i, "sensors", e.what());
      }
    }
  }

  if (const auto levels = s.OptionalNumbers("noise_levels")) {
    grid.noise_levels = *levels;
    if (CheckList(s, "noise_levels", "noise level (a number in [0, 100], 1: as the model says)")) {
      const YAML::Node node = s.Child("noise_levels");
      for (std::size_t i = 0; i < levels->size(); ++i) {
        const double level = (*levels)[i];
        if (!(level >= 0 && level <= 100)) {
          ElementProblem(s, node, i, "noise_levels", "expected a noise level in [0, 100] (1: as the model says)");
        }
      }
    }
  }

  if (s.Has("modes")) {
    grid.modes = s.Strings("modes");
    if (CheckList(s, "modes", "mode (paper or zero-crossing)")) {
      const YAML::Node node = s.Child("modes");
      for (std::size_t i = 0; i < grid.modes.size(); ++i) {
        try {
          ParseHiddenAreaMode(grid.modes[i]);
        } catch (const InputError& e) {
          ElementProblem(s, node, i, "modes", e.what());
        }
      }
    }
  }

  if (s.Has("seeds")) {
    const YAML::Node node = s.Child("seeds");
    if (!node.IsSequence()) {
      s.Problem("seeds", "seeds (" + yaml::Describe(node) + ") should be a sequence of integers >= 0");
    } else if (CheckList(s, "seeds", "seed (an integer >= 0)")) {
      for (std::size_t i = 0; i < node.size(); ++i) {
        const std::string text = node[i].IsScalar() ? node[i].Scalar() : "";
        const bool digits = !text.empty() && text.size() <= 19 &&
                            std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
        if (!digits) {
          ElementProblem(s, node, i, "seeds", "expected an integer seed >= 0 (at most 19 digits)");
          continue;
        }
        grid.seeds.push_back(std::stoull(text));
      }
    }
  }

  grid.frames = frames;
  grid.every = s.Integer("every", 1);
  if (grid.every < 1) s.Problem("every", "every (" + std::to_string(grid.every) + ") should be >= 1 (keep every N-th frame)");
  s.RejectUnknownKeys();
  problems.ThrowIfAny();
  return grid;
}

// The runs of the grid in its nesting order: scenes, sensors, noise levels, modes, seeds.
// A sensor without noise does not depend on the noise level, nor on the seed when it is
// also synchronized: it runs at the first level and the first seed only.
std::vector<Run> ListRuns(const Grid& grid) {
  std::vector<Run> runs;
  for (const Grid::SceneEntry& scene : grid.scenes) {
    for (const std::string& sensor : grid.sensors) {
      const sim::SensorModel model = sim::SensorPreset(sensor);
      const bool by_level = model.noise.any();
      const bool by_seed = model.noise.any() || model.unsynchronized;
      std::vector<double> levels = grid.noise_levels;
      if (!by_level) levels.resize(1);
      std::vector<std::uint64_t> seeds = grid.seeds.empty() ? std::vector<std::uint64_t>{scene.seed} : grid.seeds;
      if (!by_seed) seeds.resize(1);
      for (double level : levels) {
        for (const std::string& mode : grid.modes) {
          for (std::uint64_t seed : seeds) {
            Run run;
            run.index = static_cast<int>(runs.size());
            run.scene = &scene;
            run.sensor = sensor;
            run.noise_level = level;
            run.mode = mode;
            run.seed = seed;
            run.id = scene.as_written + "|" + sensor + "|" + FormatNumber(level) + "|" + mode + "|" + std::to_string(seed);
            runs.push_back(run);
          }
        }
      }
    }
  }
  return runs;
}

struct Shard {
  int k = 0;
  int n = 1;
};

Shard ParseShard(const std::string& text) {
  const auto bad = [&] {
    return InputError("--shard \"" + text + "\": expected K/N with 0 <= K < N (this task's share K of N, e.g. 0/8)");
  };
  const std::size_t slash = text.find('/');
  const std::string k = slash == std::string::npos ? "" : text.substr(0, slash);
  const std::string n = slash == std::string::npos ? "" : text.substr(slash + 1);
  const auto digits = [](const std::string& t) {
    return !t.empty() && t.size() <= 9 && std::all_of(t.begin(), t.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  if (!digits(k) || !digits(n)) throw bad();
  Shard shard{std::stoi(k), std::stoi(n)};
  if (!(shard.n >= 1 && shard.k < shard.n)) throw bad();
  return shard;
}

// A result line already in the output file.
struct DoneLine {
  int line = 0;
  std::string frames;
  nlohmann::json every;
};

// The runs already in `out`, by id. A last line without its newline, or that is not valid
// JSON, was cut short by an interrupted run: the file is truncated before it, and
// that run is done again. A bad line before the last is an error.
std::map<std::string, DoneLine> ReadDone(const fs::path& out) {
  std::map<std::string, DoneLine> done;
  std::error_code error;
  if (!fs::exists(out, error)) return done;
  std::ifstream in(out, std::ios::binary);
  if (!in) throw InputError(out.string() + ": cannot read the file");
  const std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  ProblemList problems;
  std::optional<std::size_t> cut;  // where the cut last line starts
  std::size_t start = 0;
  for (int number = 1; start < content.size(); ++number) {
    const std::size_t end = content.find('\n', start);
    const bool terminated = end != std::string::npos;
    const std::string text = content.substr(start, terminated ? end - start : std::string::npos);
    const bool last = !terminated || end + 1 == content.size();
    const std::string where = out.string() + ":" + std::to_string(number);
    nlohmann::json line = nlohmann::json::parse(text, nullptr, false);
    const bool valid = line.is_object() && line.contains("run") && line["run"].is_string() && line.contains("figures");
    if (last && (!terminated || line.is_discarded())) {
      cut = start;
      break;
    }
    if (!valid) {
      problems.Add(where + ": not a sweep result line (expected a JSON object with \"run\" and \"figures\"); "
                   "is this file a halfdr sweep output?");
    } else {
      const std::string id = line["run"].get<std::string>();
      DoneLine entry;
      entry.line = number;
      if (line.contains("frames") && line["frames"].is_string()) entry.frames = line["frames"].get<std::string>();
      if (line.contains("every")) entry.every = line["every"];
      const auto [it, inserted] = done.emplace(id, entry);
      if (!inserted) {
        problems.Add(where + ": run \"" + id + "\" is also on line " + std::to_string(it->second.line) +
                     "; did two sweeps write to this file?");
      }
    }
    if (!terminated) break;
    start = end + 1;
  }
  problems.ThrowIfAny();
  if (cut) {
    fs::resize_file(out, *cut, error);
    if (error) throw InputError(out.string() + ": cannot drop its cut last line: " + error.message());
    std::printf("%s: dropped a cut last line (an interrupted run); that run is done again\n",
                (out.string() + ":" + std::to_string(done.size() + 1)).c_str());
  }
  return done;
}

// Whether a key of eval's JSON is about time taken, which changes from run to run.
bool IsTimingKey(const std::string& key) {
  const auto ends_with = [&](const std::string& suffix) {
    return key.size() >= suffix.size() && key.compare(key.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  return key == "times" || key == "timing" || key == "fps" || key.rfind("ms_", 0) == 0 || ends_with("_ms") ||
         key.find("seconds") != std::string::npos || key.find("elapsed") != std::string::npos ||
         key.find("wall") != std::string::npos;
}

void DropTiming(nlohmann::json* j) {
  if (!j->is_object()) return;
  for (auto it = j->begin(); it != j->end();) {
    if (IsTimingKey(it.key())) {
      it = j->erase(it);
    } else {
      DropTiming(&it.value());
      ++it;
    }
  }
}

// Eval's JSON without the per-frame and per-mode figures and the times.
nlohmann::json Figures(nlohmann::json eval) {
  eval.erase("per_frame");
  eval.erase("modes");
  DropTiming(&eval);
  return eval;
}

std::string Fixed(const nlohmann::json& value, int digits) {
  return value.is_number() ? FormatFixed(value.get<double>(), digits) : "n/a";
}

std::string Runs(std::size_t n) { return std::to_string(n) + (n == 1 ? " run" : " runs"); }

void RunSweep(const std::string& grid_file, const std::string& out_file, const std::string& shard_text) {
  const Shard shard = shard_text.empty() ? Shard{} : ParseShard(shard_text);
  const Grid grid = LoadGrid(grid_file);
  const std::vector<Run> all = ListRuns(grid);
  std::vector<const Run*> mine;
  for (const Run& run : all) {
    if (run.index % shard.n == shard.k) mine.push_back(&run);
  }

  const std::map<std::string, DoneLine> done = ReadDone(out_file);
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
  for (const Run* run : todo) {
    EvalOptions options;
    options.scene = run->scene->path.string();
    options.frames = grid.frames;
    options.every = grid.every;
    options.pipeline.mode = run->mode;
    options.sensor = run->sensor;
    options.noise_level = run->noise_level;
    options.seed = run->seed;
    options.progress = false;
    nlohmann::json figures;
    try {
      figures = Figures(Evaluate(options));
    } catch (const InputError& e) {
      throw InputError("sweep run \"" + run->id + "\": " + e.what());
    }
    nlohmann::ordered_json line;
    line["run"] = run->id;
    line["scene"] = run->scene->as_written;
    line["sensor"] = run->sensor;
    line["noise_level"] = run->noise_level;
    line["mode"] = run->mode;
    line["seed"] = run->seed;
    line["frames"] = run->scene->frames;
    line["every"] = grid.every;
    line["figures"] = nlohmann::ordered_json::parse(figures.dump());
    out << line.dump() << "\n";
    out.flush();
    if (!out) throw InputError(out_file + ": cannot write the file (disk full?)");
    ++count;
    const nlohmann::json psnr = figures.contains("psnr_db") ? figures["psnr_db"].value("pipeline", nlohmann::json()) : nlohmann::json();
    std::printf("run %d/%zu %s: precision %s recall %s PSNR %s dB\n", count, todo.size(), run->id.c_str(),
                Fixed(figures.value("precision", nlohmann::json()), 4).c_str(),
                Fixed(figures.value("recall", nlohmann::json()), 4).c_str(), Fixed(psnr, 1).c_str());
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
  };
  auto options = std::make_shared<Options>();
  CLI::App* sweep = app.add_subcommand(
      "sweep",
      "Run halfdr eval over a grid of scenes, sensors, noise levels, modes and seeds; one JSON line per run");
  sweep->add_option("--grid", options->grid, "Grid file (YAML, a sweep: mapping)")->required();
  sweep->add_option("--out", options->out,
                    "Results file (JSON lines), appended to; runs already in it are skipped")
      ->required();
  sweep->add_option("--shard", options->shard,
                    "K/N: only the runs whose index i in the grid has i % N == K; give each shard its own --out "
                    "(one task of a cluster array job per shard)");
  sweep->callback([options] { RunSweep(options->grid, options->out, options->shard); });
}

}  // namespace halfdr::cli
