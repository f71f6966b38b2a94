// halfdr bench: runs the benchmark programs built beside this binary (Google Benchmark),
// passing every further argument on (for example --benchmark_filter=RenderSet), then prints
// the table of speed targets (halfdr/report/speed_targets.h) from their results. On a
// processor with AVX-512 it runs every program twice, the vector code's dispatch free and
// forced to AVX2 (halfdr's own builds and Embree's), and compares the targets.

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <sys/wait.h>

#include "commands.h"
#include "halfdr/common/error.h"
#include "halfdr/common/simd.h"
#include "halfdr/report/speed_targets.h"

extern char** environ;

namespace halfdr::cli {

namespace {

// The benchmark programs, in the order they run.
const std::vector<std::string>& BenchmarkPrograms() {
  static const std::vector<std::string> programs = {"sim_bench", "pipeline_bench", "cli_bench", "serve_bench"};
  return programs;
}

// The environment of a run with the dispatch forced to AVX2 (halfdr/common/simd.h, and
// Embree's device configuration, sim/src/render/embree_scene.cpp).
const std::vector<std::pair<const char*, const char*>>& Avx2Environment() {
  static const std::vector<std::pair<const char*, const char*>> env = {{"HALFDR_SIMD", "avx2"},
                                                                        {"HALFDR_EMBREE_CONFIG", "isa=avx2"}};
  return env;
}

int RunProgram(const std::filesystem::path& program, const std::vector<std::string>& arguments,
               const std::vector<std::pair<const char*, const char*>>& environment) {
  std::vector<char*> argv;
  std::string name = program.string();
  argv.push_back(name.data());
  std::vector<std::string> copies = arguments;
  for (std::string& a : copies) argv.push_back(a.data());
  argv.push_back(nullptr);
  // This process's environment with `environment`'s variables set, built before the fork.
  std::vector<std::string> variables;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string variable = *e;
    const bool replaced = std::any_of(environment.begin(), environment.end(), [&](const auto& kv) {
      return variable.rfind(std::string(kv.first) + "=", 0) == 0;
    });
    if (!replaced) variables.push_back(variable);
  }
  for (const auto& [key, value] : environment) variables.push_back(std::string(key) + "=" + value);
  std::vector<char*> envp;
  for (std::string& v : variables) envp.push_back(v.data());
  envp.push_back(nullptr);
  std::fflush(nullptr);
  const pid_t child = fork();
  if (child == 0) {
    execve(name.c_str(), argv.data(), envp.data());
    std::perror(name.c_str());
    std::_Exit(127);
  }
  int status = 0;
  if (child < 0 || waitpid(child, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// A way to run the programs: its name and the environment it adds.
struct Dispatch {
  std::string name;
  std::vector<std::pair<const char*, const char*>> environment;
  BenchmarkTimes times;  // what its runs measured
};

// Each program in each dispatch, the dispatches in turn program by program (so that the
// machine's drift falls on both alike); the times read from their JSON output (none when
// the caller sends the output elsewhere).
void RunPrograms(const std::vector<std::string>& arguments, bool own_out, std::vector<Dispatch>* dispatches) {
  const std::filesystem::path scratch =
      std::filesystem::temp_directory_path() / ("halfdr_bench_" + std::to_string(::getpid()));
  std::filesystem::create_directories(scratch);
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe");
  for (const std::string& name : BenchmarkPrograms()) {
    const std::filesystem::path program = self.parent_path() / name;
    if (!std::filesystem::exists(program)) {
      throw InputError(program.string() + ": benchmark program not found; the benchmarks run from a build tree "
                       "configured with -DHALFDR_BUILD_BENCHMARKS=ON and libbenchmark-dev installed "
                       "(they are not installed)");
    }
    for (Dispatch& dispatch : *dispatches) {
      std::printf("== %s (dispatch: %s)\n", name.c_str(), dispatch.name.c_str());
      std::vector<std::string> program_arguments = arguments;
      const std::filesystem::path json = scratch / (name + ".json");
      std::filesystem::remove(json);
      if (!own_out) program_arguments.push_back("--benchmark_out=" + json.string());
      const int status = RunProgram(program, program_arguments, dispatch.environment);
      if (status != 0) throw InputError(program.string() + ": exited with status " + std::to_string(status));
      // A program none of whose benchmarks matched the filter leaves its file empty.
      if (!own_out && std::filesystem::exists(json) && std::filesystem::file_size(json) > 0) {
        ReadBenchmarkTimes(json.string(), &dispatch.times);
      }
    }
  }
  std::filesystem::remove_all(scratch);
}

}  // namespace

void AddBenchCommand(CLI::App& app) {
  auto arguments = std::make_shared<std::vector<std::string>>();
  auto simd = std::make_shared<std::string>("both");
  CLI::App* bench = app.add_subcommand(
      "bench", "Run the benchmarks (Google Benchmark); further arguments go to them, e.g. --benchmark_filter=RenderSet");
  bench->add_option("--simd", *simd,
                    "both: on a processor with AVX-512, every program with the vector code's dispatch free and again "
                    "forced to AVX2, the targets compared; free or avx2: one of them")
      ->check(CLI::IsMember({"both", "free", "avx2"}))
      ->capture_default_str();
  bench->allow_extras();
  bench->prefix_command();
  bench->callback([bench, arguments, simd] {
    *arguments = bench->remaining();
    // Each program's results also go to a JSON file of ours, from which the table of
    // targets is made, unless the caller sends them somewhere of their own.
    const bool own_out = std::any_of(arguments->begin(), arguments->end(),
                                     [](const std::string& a) { return a.rfind("--benchmark_out", 0) == 0; });
    // The widest build the processor runs, as the free dispatch chooses it (HALFDR_SIMD, when
    // the caller set it, still counts).
    const SimdLevel widest = ChosenSimdLevel();
    const bool wider_than_avx2 = widest > SimdLevel::kAvx2;
    const bool run_free = *simd != "avx2";
    // Results sent to the caller's own file come from one dispatch (a second would overwrite them).
    const bool run_avx2 = *simd == "avx2" || (*simd == "both" && wider_than_avx2 && !own_out);
    if (*simd == "both" && !wider_than_avx2) {
      std::printf("the processor's widest vector build is %s: one run, the dispatch free\n", ToString(widest));
    }
    std::vector<Dispatch> dispatches;
    if (run_free) dispatches.push_back({std::string("free, ") + ToString(widest), {}, {}});
    if (run_avx2) dispatches.push_back({"avx2", Avx2Environment(), {}});
    RunPrograms(*arguments, own_out, &dispatches);
    if (own_out) return;
    for (const Dispatch& d : dispatches) {
      std::printf("\n== targets (dispatch: %s)\n%s", d.name.c_str(), FormatTargets(EvaluateTargets(d.times)).c_str());
    }
    if (dispatches.size() == 2) {
      std::printf("\n== %s against avx2: each target's own time\n%s", ToString(widest),
                  FormatDispatchComparison(CompareDispatch(dispatches[0].times, dispatches[1].times)).c_str());
    }
  });
}

}  // namespace halfdr::cli
