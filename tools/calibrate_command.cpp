// halfdr calibrate: a rig file from checkerboard images of the three cameras
// (halfdr/geometry/calibration.h), and `halfdr calibrate render`, such image sets from the
// simulator with the true rig beside them (halfdr/sim/calibration/board_views.h).

#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include <opencv2/imgcodecs.hpp>

#include "cli_checks.h"
#include "commands.h"
#include "halfdr/common/images.h"
#include "halfdr/common/files.h"
#include "halfdr/common/error.h"
#include "halfdr/common/version.h"
#include "halfdr/geometry/calibration.h"
#include "halfdr/geometry/pose.h"
#include "halfdr/sim/calibration/board_views.h"
#include "halfdr/sim/sensor/sensor_model.h"

namespace halfdr::cli {

namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

struct CalibrateOptions {
  std::string images;
  std::string out;
  std::string board = "9x6";
  double square_mm = 40;
  std::string keep_world;
  std::string world_view;
  std::vector<double> board_pose;  // x y z (m), roll pitch yaw (deg)
  std::string truth;
  std::string report;
  bool overwrite = false;
};

struct RenderOptions {
  std::string rig = DataPath("scenes/rigs/paper_rig.yaml").string();
  std::string out;
  std::string board = "9x6";
  double square_mm = 40;
  sim::BoardPoseOptions poses;
  std::string sensor = "perfect";
  bool overwrite = false;
};

Checkerboard Board(const std::string& size, double square_mm) {
  Checkerboard board;
  ParseBoardSize(size, &board);
  board.square_m = square_mm * 1e-3;
  ProblemList problems;
  for (std::string& problem : board.Problems()) problems.Add(std::move(problem));
  problems.ThrowIfAny();
  return board;
}

// The report as JSON (docs/calibration.md, "Calibration report"), with the errors against a true rig
// when one is given.
nlohmann::json ReportJson(const CalibrationReport& report, const RigErrors* errors) {
  nlohmann::json out;
  StampVersion(&out);
  for (CameraRole role : kCameraRoles) {
    if (!report.rig.has(role)) continue;
    const CameraIntrinsics& k = report.rig.camera(role).intrinsics();
    out["cameras"][ToString(role)] = {{"views", report.views_used[role]}, {"rms_px", report.rms_px[role]},
                                      {"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy}, {"distortion", k.distortion}};
    if (errors != nullptr) {
      out["errors"]["cameras"][ToString(role)] = {{"focal_percent", errors->focal_rel[role] * 100},
                                                  {"principal_point_px", errors->principal_px[role]}};
    }
  }
  for (std::size_t s = 0; s < 2; ++s) {
    if (!report.rig.has(kSideRoles[s])) continue;
    const std::string name = ToString(kSideRoles[s]);
    out["pairs"][name] = {{"views", report.pair_views[s]}, {"rms_px", report.pair_rms_px[s]}};
    if (errors != nullptr) {
      out["errors"]["pairs"][name] = {{"rotation_deg", errors->rotation_deg[s]}, {"translation_mm", errors->translation_mm[s]}};
    }
  }
  out["world_pose"] = report.world_from;
  if (errors != nullptr) {
    out["errors"]["world"] = {{"rotation_deg", errors->world_rotation_deg}, {"translation_mm", errors->world_translation_mm}};
  }
  out["lens"] = report.lens_notes;
  out["skipped"] = report.skipped;
  out["warnings"] = report.warnings;
  return out;
}

void RunCalibrate(const CalibrateOptions& o) {
  if (o.images.empty() || o.out.empty()) throw InputError("calibrate: give --images DIR and --out RIG.yaml");
  if (!o.overwrite && std::filesystem::exists(o.out)) {
    throw InputError(o.out + ": exists; give --overwrite to replace it");
  }
  CalibrationOptions options;
  options.board = Board(o.board, o.square_mm);
  if (!o.keep_world.empty()) options.keep_world_from = Rig::Load(o.keep_world);
  if (!o.world_view.empty() || !o.board_pose.empty()) {
    if (o.world_view.empty() || o.board_pose.size() != 6) {
      throw InputError("calibrate: --world-view NAME and --board-pose X,Y,Z,ROLL,PITCH,YAW (m, deg) go together");
    }
    options.world_view = o.world_view;
    options.X_WBoard = PoseFromXyzRpy({o.board_pose[0], o.board_pose[1], o.board_pose[2]},
                                      {o.board_pose[3] * kDegToRad, o.board_pose[4] * kDegToRad, o.board_pose[5] * kDegToRad});
  }
  const CalibrationReport report = CalibrateRig(FindCalibrationViews(o.images), options);
  std::printf("%s", report.ToString().c_str());
  std::optional<RigErrors> errors;
  if (!o.truth.empty()) {
    errors = CompareRigs(report.rig, Rig::Load(o.truth));
    std::printf("against %s:\n%s", o.truth.c_str(), errors->ToString().c_str());
  }
  if (!o.report.empty()) {
    WriteTextFile(o.report, ReportJson(report, errors ? &*errors : nullptr).dump(2) + "\n", "the calibration report");
  }
  report.rig.Save(o.out);
  std::printf("wrote %s\n", o.out.c_str());
}

void RunRender(const RenderOptions& o) {
  const std::filesystem::path out(o.out);
  if (std::filesystem::exists(out) && !o.overwrite) throw InputError(o.out + ": exists; give --overwrite to replace it");
  const Rig rig = Rig::Load(o.rig);
  const Checkerboard board = Board(o.board, o.square_mm);
  const std::vector<Eigen::Isometry3d> poses = sim::CalibrationBoardPoses(rig, board, o.poses);
  // The sensor's color noise (gains per sensor and channel, noise per pixel); the board is
  // found in the color images, so the depth noise has nothing to act on.
  sim::SensorNoise noise;
  {
    const sim::SensorNoise preset = sim::SensorPreset(o.sensor).noise;
    noise.color_noise_sigma = preset.color_noise_sigma;
    noise.color_gain_sigma = preset.color_gain_sigma;
  }
  // Written beside and renamed into place: the set appears whole or not at all.
  const std::filesystem::path temp = o.out + ".partial";
  std::filesystem::remove_all(temp);
  MakeOutputDirectory(temp.string(), "--out");
  PerCamera<std::unique_ptr<sim::BoardRenderer>> renderers;
  for (CameraRole role : kCameraRoles) {
    if (rig.has(role)) renderers[role] = std::make_unique<sim::BoardRenderer>(rig.camera(role));
  }
  for (std::size_t i = 0; i < poses.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "view_%03zu", i);
    const std::filesystem::path dir = temp / name;
    MakeOutputDirectory(dir.string(), "--out");
    PerCamera<cv::Mat> images;
    sim::SensorImages noisy;
    for (CameraRole role : kCameraRoles) {
      if (!renderers[role]) continue;
      images[role] = renderers[role]->Render(board, poses[i]);
      noisy.camera[role] = &rig.camera(role);
      noisy.color_bgr[role] = &images[role];
    }
    sim::ApplySensorNoise(noise, o.poses.seed, static_cast<int>(i), noisy);
    for (CameraRole role : kCameraRoles) {
      if (!renderers[role]) continue;
      const std::filesystem::path file = dir / (std::string(ToString(role)) + ".png");
      WritePng(file, images[role]);
    }
  }
  rig.Save(temp / "true_rig.yaml");
  std::filesystem::remove_all(out);
  std::filesystem::rename(temp, out);
  std::printf("wrote %zu views of a %dx%d board (%.1f mm squares) and true_rig.yaml to %s\n", poses.size(),
              board.inner_cols, board.inner_rows, board.square_m * 1e3, o.out.c_str());
}

}  // namespace

void AddCalibrateCommand(CLI::App& app) {
  auto options = std::make_shared<CalibrateOptions>();
  CLI::App* calibrate = app.add_subcommand(
      "calibrate", "Calibrate the rig from checkerboard images of its cameras: intrinsics, lens, poses; writes a rig file");
  calibrate->add_option("--images", options->images, "A directory with one subdirectory per view: left.png, center.png, right.png");
  calibrate->add_option("--out", options->out, "The rig file to write");
  calibrate->add_option("--board", options->board, "The board's inner corners, COLSxROWS")->capture_default_str();
  calibrate->add_option("--square-mm", options->square_mm, "The side of a square in millimetres")->capture_default_str();
  calibrate->add_option("--keep-world", options->keep_world, "Keep the world pose of this rig file's center camera");
  calibrate->add_option("--world-view", options->world_view, "The view in which the board lies at --board-pose in the world");
  calibrate->add_option("--board-pose", options->board_pose, "The board's pose in the world: X,Y,Z (m),ROLL,PITCH,YAW (deg)")
      ->delimiter(',')
      ->expected(6);
  calibrate->add_option("--truth", options->truth, "A rig file to compare the calibration with (such as calibrate render's true_rig.yaml)");
  calibrate->add_option("--report", options->report, "Write the report (and the errors against --truth) to this JSON file");
  calibrate->add_flag("--overwrite", options->overwrite, "Replace an existing rig file");
  calibrate->callback([options, calibrate] {
    if (calibrate->get_subcommands().empty()) RunCalibrate(*options);
  });

  auto render = std::make_shared<RenderOptions>();
  CLI::App* render_app = calibrate->add_subcommand(
      "render", "Render calibration image sets from the simulator: the board at varied poses, the true rig beside");
  render_app->add_option("--rig", render->rig, "Rig file")->capture_default_str();
  render_app->add_option("--out", render->out, "The directory to write")->required();
  render_app->add_option("--views", render->poses.views, "How many views")->capture_default_str()->check(InRange(1, 1000, true));
  render_app->add_option("--seed", render->poses.seed, "Seed of the board poses")->capture_default_str();
  render_app->add_option("--max-tilt-deg", render->poses.max_tilt_deg, "Largest tilt of the board")
      ->capture_default_str()
      ->check(InRange(0, 70));
  render_app->add_option("--sensor", render->sensor, "The sensors' color noise: perfect, xtion or xtion_stacked")->capture_default_str();
  render_app->add_option("--board", render->board, "The board's inner corners, COLSxROWS")->capture_default_str();
  render_app->add_option("--square-mm", render->square_mm, "The side of a square in millimetres")->capture_default_str();
  render_app->add_flag("--overwrite", render->overwrite, "Replace an existing directory");
  render_app->callback([render] { RunRender(*render); });
}

}  // namespace halfdr::cli
