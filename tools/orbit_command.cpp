// halfdr orbit: check an orbit file against a robot and sample it at the sensors' rate.

#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

#include "commands.h"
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
    std::ofstream file;
    if (!to_stdout) {
      file.open(options->csv);
      if (!file) throw InputError(options->csv + ": cannot open the file for writing");
    }
    std::ostream& csv = to_stdout ? std::cout : file;
    csv << "frame,t_s";
    for (const std::string& name : robot.position_names()) csv << "," << name << "_deg";
    csv << "\n";
    // Every number in its shortest form that reads back exactly: a frame's time must not
    // round to after the frame.
    for (int frame = 0; frame < orbit.num_frames(); ++frame) {
      const double t = orbit.FrameTime(frame);
      const Eigen::VectorXd q = orbit.RobotPositions(robot, t);
      csv << frame << "," << FormatNumber(t);
      for (Eigen::Index i = 0; i < q.size(); ++i) csv << "," << FormatNumber(RadToDeg(q[i]));
      csv << "\n";
    }
    csv.flush();
    if (to_stdout) return;
    std::printf("wrote %s\n", options->csv.c_str());
  });
}

}  // namespace halfdr::cli
