// halfdr demo: the main job. For now it shows what exists: the paper's rig, the HP3J model
// and its debris-removal orbit, with the arm's silhouette projected into the three cameras
// along the orbit (P = K [R | t], eq. 1 of the paper).

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "commands.h"
#include "halfdr/error.h"
#include "halfdr/geometry.h"
#include "halfdr/rig.h"
#include "halfdr/robot_model.h"
#include "halfdr/trajectory.h"

namespace halfdr::cli {

namespace {

// Silhouette of a posed mesh in one camera: every triangle in front of the camera filled.
// A demonstration only; the pipeline's arm area is rasterized with depth (OSMesa).
cv::Mat Silhouette(const PinholeCamera& camera, const TriangleMesh& mesh_W) {
  cv::Mat mask(camera.height(), camera.width(), CV_8UC1, cv::Scalar(0));
  std::vector<cv::Point2f> uv(mesh_W.vertices.size());
  std::vector<bool> in_front(mesh_W.vertices.size());
  for (std::size_t i = 0; i < mesh_W.vertices.size(); ++i) {
    double z = 0;
    const Eigen::Vector2d p = camera.Project(mesh_W.vertices[i].cast<double>(), &z);
    uv[i] = cv::Point2f(static_cast<float>(p.x()), static_cast<float>(p.y()));
    in_front[i] = z > 0.05;  // metres; closer vertices would project unboundedly far
  }
  constexpr int kShift = 4;  // sub-pixel vertex positions for fillConvexPoly
  for (const Eigen::Vector3i& t : mesh_W.triangles) {
    if (!in_front[t[0]] || !in_front[t[1]] || !in_front[t[2]]) continue;
    cv::Point corners[3];
    for (int k = 0; k < 3; ++k) {
      corners[k] = cv::Point(cvRound(uv[t[k]].x * (1 << kShift)), cvRound(uv[t[k]].y * (1 << kShift)));
    }
    cv::fillConvexPoly(mask, corners, 3, cv::Scalar(255), cv::LINE_8, kShift);
  }
  return mask;
}

}  // namespace

void AddDemoCommand(CLI::App& app) {
  struct Options {
    std::string out = "halfdr_demo";
    std::string rig = DataPath("scenes/rigs/paper_rig.yaml").string();
    std::string urdf = DataPath("robots/hp3j/hp3j.urdf").string();
    std::string orbit = DataPath("robots/hp3j/debris_removal_orbit.yaml").string();
  };
  auto options = std::make_shared<Options>();
  CLI::App* demo = app.add_subcommand(
      "demo", "The main job: the paper's rig, the HP3J and its orbit, projected into the cameras");
  demo->add_option("--out", options->out, "Output directory")->capture_default_str();
  demo->add_option("--rig", options->rig, "Rig file")->capture_default_str();
  demo->add_option("--urdf", options->urdf, "URDF of the robot")->capture_default_str();
  demo->add_option("--orbit", options->orbit, "Orbit file")->capture_default_str();
  demo->callback([options] {
    const auto start = std::chrono::steady_clock::now();
    const Rig rig = Rig::Load(options->rig);
    const RobotModel robot = RobotModel::Load(options->urdf);
    const JointTrajectory orbit = JointTrajectory::Load(options->orbit);
    orbit.CheckAgainst(robot, options->orbit);
    std::filesystem::create_directories(options->out);

    std::printf("rig %s\n%s", options->rig.c_str(), rig.ParallelView().ToString().c_str());
    std::printf("robot \"%s\": %zu links, %d joints, %zu triangles\n", robot.name().c_str(),
                robot.links().size(), robot.num_positions(), robot.num_triangles());
    std::printf("orbit: %d frames over %.2f s at %.0f Hz\n", orbit.num_frames(),
                orbit.end_s() - orbit.start_s(), orbit.rate_hz());

    const std::string csv_path = options->out + "/orbit.csv";
    std::ofstream csv(csv_path);
    if (!csv) throw InputError(csv_path + ": cannot open the file for writing");
    csv << "frame,t_s";
    for (const std::string& name : robot.position_names()) csv << "," << name << "_deg";
    csv << ",tool_x_m,tool_y_m,tool_z_m,arm_px_left,arm_px_center,arm_px_right\n";

    const int tool = robot.LinkIndex("tool0");
    constexpr int kSheetColumns = 4;
    constexpr int kSheetFrames = 8;
    const int every = std::max(1, orbit.num_frames() / kSheetFrames);
    std::vector<cv::Mat> tiles;
    int peak_frame = 0;
    double peak_fraction = 0;
    for (int frame = 0; frame < orbit.num_frames(); ++frame) {
      const double t = orbit.FrameTime(frame);
      const Eigen::VectorXd q = orbit.RobotPositions(robot, t);
      const std::vector<Eigen::Isometry3d> X_WL = robot.ForwardKinematics(q);
      const TriangleMesh arm_W = robot.PosedMesh(X_WL);
      int pixels[3];
      cv::Mat center_mask;
      for (CameraRole role : kCameraRoles) {
        cv::Mat mask = Silhouette(rig.camera(role), arm_W);
        pixels[static_cast<int>(role)] = cv::countNonZero(mask);
        if (role == CameraRole::kCenter) center_mask = mask;
      }
      const double fraction = pixels[1] / static_cast<double>(center_mask.total());
      if (fraction > peak_fraction) {
        peak_fraction = fraction;
        peak_frame = frame;
      }
      const Eigen::Vector3d p_tool = X_WL[tool >= 0 ? tool : X_WL.size() - 1].translation();
      csv << frame << "," << t;
      for (Eigen::Index i = 0; i < q.size(); ++i) csv << "," << RadToDeg(q[i]);
      csv << "," << p_tool.x() << "," << p_tool.y() << "," << p_tool.z() << "," << pixels[0] << ","
          << pixels[1] << "," << pixels[2] << "\n";
      if (frame % every == 0 && static_cast<int>(tiles.size()) < kSheetFrames) {
        cv::Mat tile;
        cv::cvtColor(center_mask, tile, cv::COLOR_GRAY2BGR);
        char label[64];
        std::snprintf(label, sizeof label, "t = %.2f s", t);
        cv::putText(tile, label, {12, 32}, cv::FONT_HERSHEY_SIMPLEX, 1.0, {60, 180, 255}, 2);
        tiles.push_back(tile);
      }
    }
    while (tiles.size() % kSheetColumns != 0) tiles.push_back(cv::Mat::zeros(tiles[0].size(), CV_8UC3));
    std::vector<cv::Mat> rows;
    for (std::size_t i = 0; i < tiles.size(); i += kSheetColumns) {
      cv::Mat row;
      cv::hconcat(std::vector<cv::Mat>(tiles.begin() + static_cast<long>(i),
                                       tiles.begin() + static_cast<long>(i + kSheetColumns)),
                  row);
      rows.push_back(row);
    }
    cv::Mat sheet;
    cv::vconcat(rows, sheet);
    cv::resize(sheet, sheet, {}, 0.5, 0.5, cv::INTER_AREA);
    const std::string sheet_path = options->out + "/center_arm_silhouettes.png";
    if (!cv::imwrite(sheet_path, sheet)) throw InputError(sheet_path + ": cannot write the image");

    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("the arm covers up to %.1f%% of the center image (frame %d, t = %.2f s)\n",
                100 * peak_fraction, peak_frame, orbit.FrameTime(peak_frame));
    std::printf("wrote %s and %s in %.2f s\n", csv_path.c_str(), sheet_path.c_str(), seconds);
  });
}

}  // namespace halfdr::cli
