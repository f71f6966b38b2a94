// halfdr orbit: check an orbit file against a robot and sample it at the sensors' rate.

#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.h"
#include "halfdr/common/csv.h"
#include "halfdr/common/files.h"
#include "halfdr/common/format.h"
#include "halfdr/common/error.h"
#include "halfdr/geometry/pose.h"
#include "halfdr/robot/robot_model.h"
#include "halfdr/robot/trajectory.h"

namespace halfdr::cli {

void AddOrbitCommand(CLI::App& app) {
  struct Options {
    std::string orbit = DataPath("robots/hp3j/debris_removal_orbit.yaml").string();
    std::string urdf = DataPath("robots/hp3j/hp3j.urdf").string();
    std::string csv;
  };
  auto options = std::make_shared<Options>();
  CLI::App* command = app.add_subcommand(
      "orbit", "Check an orbit file (timed joint keyframes) against a robot and sample it");
  command->add_option("file", options->orbit, "Orbit file")->capture_default_str();
  command->add_option("--urdf", options->urdf, "URDF of the robot")->capture_default_str();
  command->add_option("--csv", options->csv,
                      "Write every sample: frame, t_s, one column per joint in degrees; - for standard output, "
                      "which halfdr run --joints - reads");
  command->callback([options] {
    const RobotModel robot = RobotModel::Load(options->urdf);
    const JointTrajectory orbit = JointTrajectory::Load(options->orbit);
    orbit.CheckAgainst(robot, options->orbit);
    // With --csv -, standard output carries the samples alone.
    const bool to_stdout = options->csv == "-";
    std::fprintf(to_stdout ? stderr : stdout, "orbit %s: %zu keyframes, %.3f s to %.3f s, %d frames at %.1f Hz\n",
                 options->orbit.c_str(), orbit.keyframes().size(), orbit.start_s(), orbit.end_s(), orbit.num_frames(),
                 orbit.rate_hz());
    if (options->csv.empty()) return;
    // To standard output a line at a time (a pipe's reader starts on the first), to a file
    // whole (WriteTextFile). Every number reads back exactly (CsvNumber): a frame's time
    // must not round to after the frame.
    std::string text;
    const auto emit = [&](const CsvRow& row) {
      if (to_stdout) {
        std::cout << row.Line();
      } else {
        text += row.Line();
      }
    };
    CsvRow header({"frame", "t_s"});
    for (const std::string& name : robot.position_names()) header.Text(name + "_deg");
    emit(header);
    for (int frame = 0; frame < orbit.num_frames(); ++frame) {
      const double t = orbit.FrameTime(frame);
      const Eigen::VectorXd q = orbit.RobotPositions(robot, t);
      CsvRow row;
      row.Integer(frame).Number(t);
      for (Eigen::Index i = 0; i < q.size(); ++i) row.Number(RadToDeg(q[i]));
      emit(row);
    }
    if (to_stdout) {
      std::cout.flush();
      return;
    }
    WriteTextFile(options->csv, text, "the orbit CSV");
    std::printf("wrote %s\n", options->csv.c_str());
  });
}

}  // namespace halfdr::cli
