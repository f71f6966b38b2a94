// Benchmarks of the command line end to end (Google Benchmark; run them with `halfdr
// bench`): the halfdr binary beside this one, run on the paper scene as a user runs it.
//
// BM_RunFrames: `halfdr run --scene scenes/paper_debris.yaml` over frames 100 to 130 (the
//   arm sweeping the debris), every output image written, per frame: the time of the 31
//   frames minus that of frame 100 alone (the start: loading the scene, the past image),
//   over 30.
// BM_EvaluateFrames: `halfdr eval` over the same frames, both modes and every baseline,
//   per frame in the same way; BM_EvaluateFramesNoBaselines the same with --no-baselines.

#include <benchmark/benchmark.h>

#include "halfdr/common/benchmark_main.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

extern char** environ;

namespace {

namespace fs = std::filesystem;

fs::path HalfdrBinary() { return fs::read_symlink("/proc/self/exe").parent_path() / "halfdr"; }

fs::path Scratch() {
  static const fs::path dir = fs::temp_directory_path() / ("halfdr_cli_bench_" + std::to_string(::getpid()));
  return dir;
}

// Runs halfdr with the arguments, its output discarded; the wall time in seconds, or a
// negative number when it failed.
double TimeHalfdr(std::vector<std::string> arguments) {
  const std::string binary = HalfdrBinary().string();
  arguments.insert(arguments.begin(), binary);
  std::vector<char*> argv;
  for (std::string& a : arguments) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  const auto start = std::chrono::steady_clock::now();
  pid_t child = 0;
  const int spawned = posix_spawn(&child, binary.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return -1;
  int status = 0;
  if (waitpid(child, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) return -1;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

const std::string& PaperScene() {
  static const std::string scene = (fs::path(HALFDR_SOURCE_DIR) / "scenes/paper_debris.yaml").string();
  return scene;
}

// The time per frame of a command over frames 100 to 130 beyond that of frame 100 alone.
// `command(frames, out)` gives the arguments for a frame range and an output path.
template <typename Command>
void PerFrame(benchmark::State& state, Command command) {
  fs::create_directories(Scratch());
  for (auto _ : state) {
    fs::remove_all(Scratch() / "many");
    fs::remove_all(Scratch() / "one");
    const double many = TimeHalfdr(command("100:131", (Scratch() / "many").string()));
    const double one = TimeHalfdr(command("100:101", (Scratch() / "one").string()));
    if (many < 0 || one < 0) {
      state.SkipWithError((HalfdrBinary().string() + " failed").c_str());
      break;
    }
    state.SetIterationTime((many - one) / 30.0);
  }
  fs::remove_all(Scratch());
}

void BM_RunFrames(benchmark::State& state) {
  PerFrame(state, [](const std::string& frames, const std::string& out) {
    return std::vector<std::string>{"run", "--scene", PaperScene(), "--frames", frames, "--out", out};
  });
}
BENCHMARK(BM_RunFrames)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_EvaluateFrames(benchmark::State& state) {
  PerFrame(state, [](const std::string& frames, const std::string& out) {
    return std::vector<std::string>{"eval", "--scene", PaperScene(), "--frames", frames, "--json", out + ".json"};
  });
}
BENCHMARK(BM_EvaluateFrames)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_EvaluateFramesNoBaselines(benchmark::State& state) {
  PerFrame(state, [](const std::string& frames, const std::string& out) {
    return std::vector<std::string>{"eval", "--scene", PaperScene(), "--frames", frames, "--json", out + ".json",
                                    "--no-baselines"};
  });
}
BENCHMARK(BM_EvaluateFramesNoBaselines)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

HALFDR_BENCHMARK_MAIN()
