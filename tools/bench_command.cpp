// halfdr bench: runs the benchmark programs built beside this binary (Google Benchmark),
// passing every further argument on (for example --benchmark_filter=RenderSet), then prints
// the table of speed targets (halfdr/report/speed_targets.h) from their results.

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <sys/wait.h>

#include "commands.h"
#include "halfdr/common/error.h"
#include "halfdr/report/speed_targets.h"

namespace halfdr::cli {

namespace {

// The benchmark programs, in the order they run.
const std::vector<std::string>& BenchmarkPrograms() {
  static const std::vector<std::string> programs = {"sim_bench", "pipeline_bench", "cli_bench", "serve_bench"};
  return programs;
}

int RunProgram(const std::filesystem::path& program, const std::vector<std::string>& arguments) {
  std::vector<char*> argv;
  std::string name = program.string();
  argv.push_back(name.data());
  std::vector<std::string> copies = arguments;
  for (std::string& a : copies) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(nullptr);
  const pid_t child = fork();
  if (child == 0) {
    execv(name.c_str(), argv.data());
    std::perror(name.c_str());
    std::_Exit(127);
  }
  int status = 0;
  if (child < 0 || waitpid(child, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

void AddBenchCommand(CLI::App& app) {
  auto arguments = std::make_shared<std::vector<std::string>>();
  CLI::App* bench = app.add_subcommand(
      "bench", "Run the benchmarks (Google Benchmark); further arguments go to them, e.g. --benchmark_filter=RenderSet");
  bench->allow_extras();
  bench->prefix_command();
  bench->callback([bench, arguments] {
    *arguments = bench->remaining();
    // Each program's results also go to a JSON file of ours, from which the table of
    // targets is made, unless the caller sends them somewhere of their own.
    const bool own_out = std::any_of(arguments->begin(), arguments->end(),
                                     [](const std::string& a) { return a.rfind("--benchmark_out", 0) == 0; });
    const std::filesystem::path scratch =
        std::filesystem::temp_directory_path() / ("halfdr_bench_" + std::to_string(::getpid()));
    std::filesystem::create_directories(scratch);
    const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe");
    BenchmarkTimes times;
    for (const std::string& name : BenchmarkPrograms()) {
      const std::filesystem::path program = self.parent_path() / name;
      if (!std::filesystem::exists(program)) {
        throw InputError(program.string() + ": benchmark program not found; the benchmarks run from a build tree "
                         "configured with -DHALFDR_BUILD_BENCHMARKS=ON and libbenchmark-dev installed "
                         "(they are not installed)");
      }
      std::printf("== %s\n", name.c_str());
      std::vector<std::string> program_arguments = *arguments;
      const std::filesystem::path json = scratch / (name + ".json");
      if (!own_out) program_arguments.push_back("--benchmark_out=" + json.string());
      const int status = RunProgram(program, program_arguments);
      if (status != 0) throw InputError(program.string() + ": exited with status " + std::to_string(status));
      // A program none of whose benchmarks matched the filter leaves its file empty.
      if (!own_out && std::filesystem::exists(json) && std::filesystem::file_size(json) > 0) {
        ReadBenchmarkTimes(json.string(), &times);
      }
    }
    std::filesystem::remove_all(scratch);
    if (!own_out) std::printf("\n== targets\n%s", FormatTargets(EvaluateTargets(times)).c_str());
  });
}

}  // namespace halfdr::cli
