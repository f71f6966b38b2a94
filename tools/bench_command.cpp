// halfdr bench: runs the benchmark programs built beside this binary (Google Benchmark),
// passing every further argument on (for example --benchmark_filter=RenderSet).

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <sys/wait.h>

#include "commands.h"
#include "halfdr/common/error.h"

namespace halfdr::cli {

namespace {

// The benchmark programs, in the order they run.
const std::vector<std::string>& BenchmarkPrograms() {
  static const std::vector<std::string> programs = {"sim_bench", "pipeline_bench"};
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
    const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe");
    for (const std::string& name : BenchmarkPrograms()) {
      const std::filesystem::path program = self.parent_path() / name;
      if (!std::filesystem::exists(program)) {
        throw InputError(program.string() + ": benchmark program not found; the benchmarks run from a build tree "
                         "configured with -DHALFDR_BUILD_BENCHMARKS=ON and libbenchmark-dev installed "
                         "(they are not installed)");
      }
      std::printf("== %s\n", name.c_str());
      const int status = RunProgram(program, *arguments);
      if (status != 0) throw InputError(program.string() + ": exited with status " + std::to_string(status));
    }
  });
}

}  // namespace halfdr::cli
