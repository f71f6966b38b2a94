// halfdr robot check | pose: inspect a URDF and its forward kinematics.

#include <cstdio>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "halfdr/common/error.h"
#include "halfdr/common/version.h"
#include "halfdr/geometry/pose.h"
#include "halfdr/robot/robot_model.h"
#include "halfdr/robot/trajectory.h"

namespace halfdr::cli {

namespace {

std::string Degrees(double rad) {
  if (!std::isfinite(rad)) return rad > 0 ? "+inf" : "-inf";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f", RadToDeg(rad));
  return buffer;
}

void PrintCheck(const RobotModel& robot) {
  std::printf("robot \"%s\" from %s\n", robot.name().c_str(), robot.urdf_path().c_str());
  std::printf("%zu links, %zu joints (%d movable), %zu triangles\n", robot.links().size(),
              robot.joints().size(), robot.num_positions(), robot.num_triangles());
  std::printf("\nlinks:\n");
  for (const Link& link : robot.links()) {
    const Eigen::AlignedBox3d box = link.mesh.Bounds();
    const Eigen::Vector3d size = box.sizes();
    std::printf("  %-12s %6zu triangles, extent %.3f x %.3f x %.3f m\n", link.name.c_str(),
                link.mesh.num_triangles(), size.x(), size.y(), size.z());
  }
  std::printf("\njoints (q order, angles in degrees):\n");
  for (int i = 0; i < robot.num_positions(); ++i) {
    const Joint& j = robot.position_joint(i);
    const bool prismatic = j.type == JointType::kPrismatic;
    std::printf("  q[%d] %-10s %-10s axis (%g %g %g)  limits [%s, %s]%s  max speed %s%s\n", i,
                j.name.c_str(), ToString(j.type), j.axis.x(), j.axis.y(), j.axis.z(),
                prismatic ? std::to_string(j.lower).c_str() : Degrees(j.lower).c_str(),
                prismatic ? std::to_string(j.upper).c_str() : Degrees(j.upper).c_str(),
                prismatic ? " m" : "", prismatic ? std::to_string(j.max_velocity).c_str()
                                                  : Degrees(j.max_velocity).c_str(),
                prismatic ? " m/s" : " deg/s");
  }
  for (const Joint& j : robot.joints()) {
    if (j.type == JointType::kFixed) {
      std::printf("  fixed %-10s %s -> %s\n", j.name.c_str(),
                  robot.links()[j.parent_link].name.c_str(),
                  robot.links()[j.child_link].name.c_str());
    }
  }
}

}  // namespace

namespace {

struct RobotOptions {
  std::string urdf = DataPath("robots/hp3j/hp3j.urdf").string();
  std::vector<double> q_deg;
  std::string orbit;
  double t_s = 0;
  std::vector<double> base_xyz_m = {0, 0, 0};
  std::vector<double> base_rpy_deg = {0, 0, 0};
  bool json = false;
};

// The joint positions robot pose asks for: an orbit's at --t, or --q-deg; *source says which.
Eigen::VectorXd PosePositions(const RobotModel& robot, const RobotOptions& options, std::string* source) {
  if (!options.orbit.empty()) {
    const JointTrajectory orbit = JointTrajectory::Load(options.orbit);
    orbit.CheckAgainst(robot, options.orbit);
    if (!(options.t_s >= orbit.start_s() && options.t_s <= orbit.end_s())) {
      throw InputError("--t: " + FormatNumber(options.t_s) + " s is not on the orbit " + options.orbit +
                       "; expected a time in [" + FormatNumber(orbit.start_s()) + ", " + FormatNumber(orbit.end_s()) +
                       "] s");
    }
    *source = options.orbit + " at t = " + std::to_string(options.t_s) + " s";
    return orbit.RobotPositions(robot, options.t_s);
  }
  if (options.q_deg.empty()) {
    throw InputError("robot pose: give joint angles with --q-deg (" + std::to_string(robot.num_positions()) +
                     " values) or a time on an orbit with --orbit FILE --t SEC");
  }
  Eigen::VectorXd q(static_cast<Eigen::Index>(options.q_deg.size()));
  for (std::size_t i = 0; i < options.q_deg.size(); ++i) q[static_cast<Eigen::Index>(i)] = DegToRad(options.q_deg[i]);
  *source = "--q-deg";
  return q;
}

// robot pose: every link's pose in the world, as a table or JSON.
void RunPose(const RobotOptions& options) {
  const RobotModel robot = RobotModel::Load(options.urdf);
  std::string source;
  const Eigen::VectorXd q = PosePositions(robot, options, &source);
  robot.CheckPositions(q, source);
  const Eigen::Isometry3d X_WB = PoseFromXyzRpy(
      {options.base_xyz_m[0], options.base_xyz_m[1], options.base_xyz_m[2]},
      {DegToRad(options.base_rpy_deg[0]), DegToRad(options.base_rpy_deg[1]),
       DegToRad(options.base_rpy_deg[2])});
  const std::vector<Eigen::Isometry3d> X_WL = robot.ForwardKinematics(q, X_WB);
  if (options.json) {
    nlohmann::json out;
    StampVersion(&out);
    out["robot"] = robot.name();
    for (int i = 0; i < robot.num_positions(); ++i) {
      out["q_deg"][robot.position_joint(i).name] = RadToDeg(q[i]);
    }
    for (std::size_t i = 0; i < X_WL.size(); ++i) {
      const Eigen::Vector3d p = X_WL[i].translation();
      const Eigen::Vector3d rpy = RpyFromRotation(X_WL[i].linear());
      out["links"][robot.links()[i].name] = {
          {"xyz_m", {p.x(), p.y(), p.z()}},
          {"rpy_deg", {RadToDeg(rpy.x()), RadToDeg(rpy.y()), RadToDeg(rpy.z())}}};
    }
    std::cout << out.dump(2) << "\n";
    return;
  }
  std::printf("robot \"%s\", %s\n", robot.name().c_str(), source.c_str());
  std::printf("  %-12s %9s %9s %9s   %8s %8s %8s\n", "link", "x m", "y m", "z m", "roll", "pitch",
              "yaw");
  for (std::size_t i = 0; i < X_WL.size(); ++i) {
    const Eigen::Vector3d p = X_WL[i].translation();
    const Eigen::Vector3d rpy = RpyFromRotation(X_WL[i].linear());
    std::printf("  %-12s %9.4f %9.4f %9.4f   %8.2f %8.2f %8.2f\n", robot.links()[i].name.c_str(),
                p.x(), p.y(), p.z(), RadToDeg(rpy.x()), RadToDeg(rpy.y()), RadToDeg(rpy.z()));
  }
}

}  // namespace

void AddRobotCommand(CLI::App& app) {
  CLI::App* robot_app = app.add_subcommand("robot", "Inspect a robot model (URDF) and its kinematics");
  robot_app->require_subcommand(1);

  auto options = std::make_shared<RobotOptions>();

  CLI::App* check = robot_app->add_subcommand(
      "check", "Load a URDF with its meshes and report its links, joints and limits");
  check->add_option("--urdf", options->urdf, "URDF file")->capture_default_str();
  check->callback([options] { PrintCheck(RobotModel::Load(options->urdf)); });

  CLI::App* pose = robot_app->add_subcommand(
      "pose", "Print every link's pose in the world for given joint angles or an orbit time");
  pose->add_option("--urdf", options->urdf, "URDF file")->capture_default_str();
  auto* q_option = pose->add_option("--q-deg", options->q_deg,
                                    "Joint angles in degrees, comma separated, in q order (see robot check)")
                       ->delimiter(',');
  auto* orbit_option = pose->add_option("--orbit", options->orbit, "Orbit file to sample instead of --q-deg");
  pose->add_option("--t", options->t_s, "Time on the orbit in seconds")->needs(orbit_option);
  orbit_option->excludes(q_option);
  pose->add_option("--base-xyz", options->base_xyz_m, "Robot base position in the world, metres")
      ->delimiter(',')
      ->expected(3);
  pose->add_option("--base-rpy", options->base_rpy_deg, "Robot base roll,pitch,yaw in degrees")
      ->delimiter(',')
      ->expected(3);
  pose->add_flag("--json", options->json, "Print JSON instead of a table");
  pose->callback([options] {
    RunPose(*options);
  });
}

}  // namespace halfdr::cli
