// halfdr: the command line of the half-diminished reality library and test-bench.
// Run `halfdr --help` or `halfdr COMMAND --help`.

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string_view>

#include <CLI/CLI.hpp>

#include "cli_checks.h"
#include "commands.h"
#include "gate_output.h"
#include "stop_signals.h"
#include "halfdr/common/data_path.h"
#include "halfdr/common/error.h"
#include "halfdr/common/portable_libm.h"
#include "halfdr/common/version.h"
#include "halfdr/common/worker_threads.h"

namespace halfdr::cli {

// The shipped data: HALFDR_DATA_DIR when set; else, for an installed halfdr, the data
// installed beside it (<prefix>/bin/halfdr -> <prefix>/share/halfdr, HALFDR_DATA_FROM_BIN)
// when that directory exists; else the source tree this binary was built from.
std::filesystem::path DataPath(const std::string& relative) { return halfdr::DataDirectory() / relative; }

// The shipped data for this binary: the installed share/halfdr beside its bin/
// (HALFDR_DATA_FROM_BIN, relative to its directory) when it exists, else the source tree
// it was built from; HALFDR_DATA_DIR, when set, goes before both (data_path.h).
std::filesystem::path BinaryDataDirectory() {
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    const std::filesystem::path data = (self.parent_path() / HALFDR_DATA_FROM_BIN).lexically_normal();
    if (std::filesystem::is_directory(data, error)) return data;
  }
  return HALFDR_SOURCE_DIR;
}

}  // namespace halfdr::cli

namespace {

// The command line: every command, the version, --threads.
std::unique_ptr<CLI::App> MakeApp() {
  auto app = std::make_unique<CLI::App>(
      "halfdr: half-diminished reality for robot teleoperation with three RGB-D sensors.\n"
      "Draws the robot arm translucent over the background it hides, recovered from the\n"
      "left and right sensors' depth and color, and simulates the rig to validate it.");
  app->name("halfdr");
  app->require_subcommand(1);
  app->set_version_flag("--version", "halfdr " + halfdr::VersionText());
  // Before any command runs: the limit holds for all its parallel loops.
  app->add_option_function<int>("--threads", [](int threads) { halfdr::LimitWorkerThreads(threads); },
                               "At most N threads for the parallel loops (0: one per processor, the default); "
                               "the results are the same for any N")
      ->check(halfdr::cli::InRange(0, 1024, true));
  halfdr::cli::AddRobotCommand(*app);
  halfdr::cli::AddRigCommand(*app);
  halfdr::cli::AddOrbitCommand(*app);
  halfdr::cli::AddDemoCommand(*app);
  halfdr::cli::AddRenderCommand(*app);
  halfdr::cli::AddRunCommand(*app);
  halfdr::cli::AddServeCommand(*app);
  halfdr::cli::AddViewCommand(*app);
  halfdr::cli::AddGateCommand(*app);
  halfdr::cli::AddRecordCommand(*app);
  halfdr::cli::AddEvalCommand(*app);
  halfdr::cli::AddSweepCommand(*app);
  halfdr::cli::AddReportCommand(*app);
  halfdr::cli::AddImportCommand(*app);
  halfdr::cli::AddCalibrateCommand(*app);
  halfdr::cli::AddSceneCommand(*app);
  halfdr::cli::AddSensorCommand(*app);
  halfdr::cli::AddTextureCommand(*app);
  halfdr::cli::AddBenchCommand(*app);
  halfdr::cli::RejectNonFiniteNumbers(*app);
  return app;
}

// "halfdr COMMAND SUBCOMMAND" as far as argv names commands, for the usage error's pointer.
std::string CommandNamed(const CLI::App& app, int argc, char** argv) {
  std::string command = "halfdr";
  const CLI::App* at = &app;
  for (int i = 1; i < argc; ++i) {
    const CLI::App* sub = nullptr;
    for (const CLI::App* candidate : at->get_subcommands({})) {
      if (candidate->get_name() == argv[i]) sub = candidate;
    }
    if (sub == nullptr) break;
    command += " " + sub->get_name();
    at = sub;
  }
  return command;
}

int Run(int argc, char** argv) {
  halfdr::SetDataDirectory(halfdr::cli::BinaryDataDirectory());
  const std::unique_ptr<CLI::App> made = MakeApp();
  CLI::App& app = *made;
  // Bare `halfdr`: what it does and its commands, as --help gives them.
  if (argc == 1) {
    std::cout << app.help();
    return 0;
  }
  if (argc > 1 && argv[1][0] != '-') {
    std::string known;
    bool found = false;
    for (const CLI::App* command : app.get_subcommands({})) {
      known += (known.empty() ? "" : ", ") + command->get_name();
      found = found || command->get_name() == argv[1];
    }
    if (!found) {
      std::cerr << "halfdr: error: unknown command \"" << argv[1] << "\"; expected one of: " << known
                << " (see halfdr --help)\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line in halfdr's own form, and the exit status of a usage error.
    const std::string command = CommandNamed(app, argc, argv);
    std::cerr << "halfdr: error: " << e.what() << " (see " << command << " --help)\n";
    return 2;
  } catch (const halfdr::cli::GatesFailed& e) {
    std::cerr << "halfdr: " << e.what() << "\n";
    return halfdr::kGateFailedStatus;
  } catch (const halfdr::cli::Interrupted& e) {
    std::cerr << "halfdr: " << e.what() << "\n";
    return 128 + e.signal_number();
  } catch (const halfdr::InputError& e) {
    std::istringstream lines(e.what());
    for (std::string line; std::getline(lines, line);) std::cerr << "halfdr: error: " << line << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "halfdr: internal error: " << e.what() << "\n";
    return 70;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // The calibration iterates on libm's values: the same bytes on every processor need the
  // same libm variants (halfdr/common/portable_libm.h). Any argument "calibrate" asks for
  // it; for another command that happens to take such an argument, the restart only costs
  // the time of starting again.
  for (int i = 1; i < argc; ++i) {
    if (std::string_view(argv[i]) == "calibrate") {
      halfdr::RestartWithPortableLibm(argv);
      break;
    }
  }
  const int status = Run(argc, argv);
  // No thread of the parallel loops left running at the exit (halfdr/common/worker_threads.h).
  halfdr::JoinWorkerThreads();
  return status;
}
