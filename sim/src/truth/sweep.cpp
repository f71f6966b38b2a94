#include "halfdr/sim/truth/sweep.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <optional>
#include <set>

#include <unistd.h>

#include "halfdr/common/data_path.h"
#include "halfdr/common/error.h"
#include "halfdr/common/json_lines.h"
#include "halfdr/common/limits.h"
#include "halfdr/common/format.h"
#include "halfdr/common/yaml_fields.h"
#include "halfdr/method/hidden_area.h"
#include "halfdr/method/params.h"
#include "halfdr/sim/scene/frame_range.h"
#include "halfdr/sim/scene/scene.h"
#include "halfdr/sim/scene/scene_generator.h"
#include "halfdr/sim/sensor/sensor_model.h"

namespace halfdr::sim {

namespace fs = std::filesystem;

namespace {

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

// Adds a problem about each element of the sequence under `key` (read as `values`) that
// `parse` rejects, with the message of the InputError it throws.
void CheckEach(yaml::MapReader& map, const std::string& key, const std::vector<std::string>& values,
               const std::function<void(const std::string&)>& parse) {
  const YAML::Node node = map.Child(key);
  for (std::size_t i = 0; i < values.size(); ++i) {
    try {
      parse(values[i]);
    } catch (const InputError& e) {
      ElementProblem(map, node, i, key, e.what());
    }
  }
}

// The sequence of seeds under `key` of `map` into *seeds (integers >= 0, each once).
void ReadSeeds(yaml::MapReader& map, const std::string& key, std::vector<std::uint64_t>* seeds) {
  const YAML::Node node = map.Child(key);
  if (!node.IsSequence()) {
    map.Problem(key, key + " (" + yaml::Describe(node) + ") should be a sequence of integers >= 0");
    return;
  }
  if (!CheckList(map, key, "seed (an integer >= 0)")) return;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string text = node[i].IsScalar() ? node[i].Scalar() : "";
    const bool digits = !text.empty() && text.size() <= 19 &&
                        std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
    if (!digits) {
      ElementProblem(map, node, i, key, "expected an integer seed >= 0 (at most 19 digits)");
      continue;
    }
    seeds->push_back(std::stoull(text));
  }
}

// Where the scenes of a grid's generated: section are written: the same kind and seed give
// the same files, so every sweep shares them (HALFDR_GENERATED_SCENES_DIR, else a
// directory in the system's temporary one).
fs::path GeneratedScenesDir() {
  const char* dir = std::getenv("HALFDR_GENERATED_SCENES_DIR");
  return dir != nullptr && *dir != '\0' ? fs::path(dir) : fs::temp_directory_path() / "halfdr-generated-scenes";
}

// Writes the scene of `kind` and `seed` (with the shipped rig, robot, orbit and board) into
// the generated scenes' directory, unless it is there; returns its path. Written in a
// directory of its own, then moved in file by file (meshes first): sweeps running side by
// side (a cluster's shards) each see the whole scene or none.
fs::path GeneratedScene(const std::string& kind, std::uint64_t seed) {
  const fs::path dir = GeneratedScenesDir();
  const std::string stem = kind + "_" + std::to_string(seed);
  const fs::path scene = dir / (stem + ".yaml");
  if (fs::exists(scene)) return scene;
  std::error_code error;
  fs::create_directories(dir, error);
  if (error) throw InputError(dir.string() + ": cannot create the generated scenes' directory: " + error.message());
  const fs::path work = dir / (".partial_" + stem + "_" + std::to_string(static_cast<unsigned long>(::getpid())));
  fs::create_directories(work, error);
  if (error) throw InputError(work.string() + ": cannot create the directory: " + error.message());
  SceneAssets assets;
  assets.rig = "halfdr://scenes/rigs/paper_rig.yaml";
  assets.urdf = "halfdr://robots/hp3j/hp3j.urdf";
  assets.orbit = "halfdr://robots/hp3j/debris_removal_orbit.yaml";
  assets.texture = "halfdr://scenes/textures/brick_wall.png";
  std::vector<fs::path> written;
  try {
    written = GenerateScene(kind, seed, work / (stem + ".yaml"), assets);
  } catch (...) {
    fs::remove_all(work, error);
    throw;
  }
  // The scene file is written first; moved in last, after the meshes it names.
  std::rotate(written.begin(), written.begin() + 1, written.end());
  for (const fs::path& file : written) fs::rename(file, dir / file.filename(), error);
  fs::remove_all(work, error);
  if (!fs::exists(scene)) throw InputError(scene.string() + ": cannot write the generated scene");
  return scene;
}

// A path as the grid file gives it: halfdr:// for the shipped data, else found from the
// grid file's directory when relative (ResolvePath, as every file's paths are).
fs::path FromGridFile(const fs::path& file, const std::string& as_written) { return ResolvePath(as_written, file.parent_path()); }

}  // namespace

namespace {

// The grid's scenes: the files it lists and the generated ones. Each scene is loaded now,
// so that a bad scene or frame range stops the sweep before its first run.
void ReadGridScenes(yaml::MapReader& s, const fs::path& file, const std::string& frames, const ProblemList& problems,
                    Grid* out) {
  Grid& grid = *out;
  // `problem` reports what is wrong with a scene where the grid names it.
  const auto add_scene = [&](Grid::SceneEntry entry, const std::function<void(const std::string&)>& problem) {
    std::optional<Scene> scene;
    try {
      scene.emplace(Scene::Load(entry.path));
      entry.seed = scene->seed;
      entry.name = scene->name;
      if (entry.group.empty()) entry.group = scene->name;
      entry.may_change = scene->MayChange();
    } catch (const InputError& e) {
      problem(e.what());
    }
    if (scene) {
      try {
        const FrameRange range = ParseFrames(frames, scene->orbit.num_frames());
        entry.frames = std::to_string(range.begin) + ":" + std::to_string(range.end);
      } catch (const InputError& e) {
        s.Problem("frames", "scene \"" + entry.as_written + "\" (" + std::to_string(scene->orbit.num_frames()) +
                                " frames): " + e.what());
      }
    }
    grid.scenes.push_back(entry);
  };
  const bool generated = s.Has("generated");
  if (!generated || s.Has("scenes")) {
    const std::vector<std::string> scenes = s.Strings("scenes");
    if (CheckList(s, "scenes", "scene file (relative to the grid file)") && scenes.size() == s.Child("scenes").size()) {
      const YAML::Node node = s.Child("scenes");
      for (std::size_t i = 0; i < scenes.size(); ++i) {
        Grid::SceneEntry entry;
        entry.as_written = scenes[i];
        entry.path = FromGridFile(file, scenes[i]);
        add_scene(entry, [&](const std::string& message) { ElementProblem(s, node, i, "scenes", message); });
      }
    }
  }
  if (generated) {
    yaml::MapReader g = s.Map("generated", "generated");
    const std::vector<std::string> kinds = g.Strings("kinds");
    std::vector<std::uint64_t> seeds;
    ReadSeeds(g, "seeds", &seeds);
    if (CheckList(g, "kinds", "scene kind (halfdr scene kinds)")) {
      CheckEach(g, "kinds", kinds, [](const std::string& kind) { KindDescription(kind); });
    }
    g.RejectUnknownKeys();
    if (problems.empty()) {
      for (const std::string& kind : kinds) {
        for (std::uint64_t seed : seeds) {
          Grid::SceneEntry entry;
          entry.as_written = "generated:" + kind + ":" + std::to_string(seed);
          entry.group = kind;
          entry.path = GeneratedScene(kind, seed);
          add_scene(entry, [&](const std::string& message) { g.Problem("kinds", entry.as_written + ": " + message); });
        }
      }
    }
  }

}

// The grid's other axes: sensors, noise levels, modes and seeds.
void ReadGridAxes(yaml::MapReader& s, Grid* out) {
  Grid& grid = *out;
  grid.sensors = s.Strings("sensors");
  if (CheckList(s, "sensors", "sensor preset (perfect, xtion or xtion_stacked)")) {
    CheckEach(s, "sensors", grid.sensors, [](const std::string& sensor) { SensorPreset(sensor); });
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
      CheckEach(s, "modes", grid.modes, [](const std::string& mode) { ParseHiddenAreaMode(mode); });
    }
  }

  if (s.Has("seeds")) ReadSeeds(s, "seeds", &grid.seeds);

}

}  // namespace

Grid LoadGrid(const fs::path& file) {
  const YAML::Node root = yaml::LoadFile(file);
  ProblemList problems;
  yaml::MapReader top(root, file.string(), "", &problems);
  yaml::MapReader s = top.Map("sweep", "sweep");
  top.RejectUnknownKeys();
  Grid grid;

  const std::string frames = s.String("frames", "");
  ReadGridScenes(s, file, frames, problems, &grid);
  ReadGridAxes(s, &grid);
  grid.frames = frames;
  grid.every = s.Integer("every", 1, 1, static_cast<int>(limits::kMaxFrames));
  grid.parameters = s.String("parameters", "");
  if (!grid.parameters.empty()) {
    grid.parameters_path = FromGridFile(file, grid.parameters);
    try {
      LoadParams(grid.parameters_path, HalfDrParams{});
    } catch (const InputError& e) {
      s.Problem("parameters", "parameters file \"" + grid.parameters + "\": " + e.what());
    }
  }
  s.RejectUnknownKeys();
  problems.ThrowIfAny();
  return grid;
}

std::vector<Run> ListRuns(const Grid& grid) {
  std::vector<Run> runs;
  for (const Grid::SceneEntry& scene : grid.scenes) {
    for (const std::string& sensor : grid.sensors) {
      const SensorModel model = SensorPreset(sensor);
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
            run.parameters = grid.parameters;
            run.id = scene.as_written + "|" + sensor + "|" + FormatNumber(level) + "|" + mode + "|" + std::to_string(seed);
            runs.push_back(run);
          }
        }
      }
    }
  }
  return runs;
}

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

nlohmann::ordered_json ResultLine(const Run& run, int every, const nlohmann::json& figures) {
  nlohmann::ordered_json line;
  line["run"] = run.id;
  line["scene"] = run.scene->as_written;
  line["sensor"] = run.sensor;
  line["noise_level"] = run.noise_level;
  line["mode"] = run.mode;
  line["seed"] = run.seed;
  line["frames"] = run.scene->frames;
  line["every"] = every;
  if (!run.parameters.empty()) line["parameters"] = run.parameters;
  // json and ordered_json do not convert into each other: through text.
  line["figures"] = nlohmann::ordered_json::parse(figures.dump());
  return line;
}

std::vector<const Run*> RunsToDo(const Grid& grid, const std::vector<const Run*>& mine,
                                 const std::map<std::string, DoneLine>& done, const std::string& out_file) {
  ProblemList problems;
  std::vector<const Run*> todo;
  for (const Run* run : mine) {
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
  return todo;
}

std::map<std::string, DoneLine> ReadDone(const fs::path& out, const Notify& notify) {
  std::map<std::string, DoneLine> done;
  std::error_code error;
  if (!fs::exists(out, error)) return done;
  std::ifstream in(out, std::ios::binary);
  if (!in) throw InputError(out.string() + ": cannot read the file");
  const std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  ProblemList problems;
  std::optional<std::size_t> cut;  // where the cut last line starts
  ForEachJsonLine(content, [&](const JsonLine& entry) {
    const nlohmann::json& line = entry.value;
    const std::string where = out.string() + ":" + std::to_string(entry.number);
    const bool valid = line.is_object() && line.contains("run") && line["run"].is_string() && line.contains("figures");
    if (entry.last && (!entry.terminated || line.is_discarded())) {
      cut = entry.start;
      return false;
    }
    if (!valid) {
      problems.Add(where + ": not a sweep result line (expected a JSON object with \"run\" and \"figures\"); "
                   "is this file a halfdr sweep output?");
      return true;
    }
    const std::string id = line["run"].get<std::string>();
    DoneLine done_line;
    done_line.line = entry.number;
    if (line.contains("frames") && line["frames"].is_string()) done_line.frames = line["frames"].get<std::string>();
    if (line.contains("every")) done_line.every = line["every"];
    if (line.contains("parameters") && line["parameters"].is_string()) done_line.parameters = line["parameters"].get<std::string>();
    const auto [it, inserted] = done.emplace(id, done_line);
    if (!inserted) {
      problems.Add(where + ": run \"" + id + "\" is also on line " + std::to_string(it->second.line) +
                   "; did two sweeps write to this file?");
    }
    return true;
  });
  problems.ThrowIfAny();
  if (cut) {
    fs::resize_file(out, *cut, error);
    if (error) throw InputError(out.string() + ": cannot drop its cut last line: " + error.message());
    if (notify) {
      notify(out.string() + ":" + std::to_string(done.size() + 1) +
             ": dropped a cut last line (an interrupted run); that run is done again");
    }
  }
  return done;
}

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

nlohmann::json Figures(nlohmann::json eval) {
  eval.erase("per_frame");
  eval.erase("modes");
  DropTiming(&eval);
  return eval;
}

}  // namespace halfdr::sim
