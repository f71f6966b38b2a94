// halfdr rig check: a rig file's cameras, baselines, distance from parallel-view, and how
// the pipeline serves it (as it is, or rectified). halfdr rig export and import: the rig in
// OpenCV's and ROS's formats (halfdr/geometry/rig_formats.h).

#include <cstdio>
#include <filesystem>
#include <memory>

#include "cli_checks.h"
#include "commands.h"
#include "halfdr/common/error.h"
#include "halfdr/geometry/pose.h"
#include "halfdr/geometry/rectification.h"
#include "halfdr/geometry/rig.h"
#include "halfdr/geometry/rig_formats.h"

namespace halfdr::cli {

namespace {

struct RigCheckOptions {
  std::string file = DataPath("scenes/rigs/paper_rig.yaml").string();
  ParallelViewTolerance tolerance;
  bool strict = false;
};

// rig check: the cameras, how far the rig is from parallel-view, how the pipeline serves it.
void RunRigCheck(const RigCheckOptions& options) {
  const Rig rig = Rig::Load(options.file);
  std::printf("rig %s\n", options.file.c_str());
  for (CameraRole role : kCameraRoles) {
    if (!rig.has(role)) {
      std::printf("  %-6s none\n", ToString(role));
      continue;
    }
    const PinholeCamera& camera = rig.camera(role);
    const CameraIntrinsics& k = camera.intrinsics();
    const Eigen::Vector3d p = rig.X_WB(role).translation();
    const Eigen::Vector3d rpy = RpyFromRotation(rig.X_WB(role).linear());
    std::printf(
        "  %-6s %dx%d  fx %.2f fy %.2f cx %.2f cy %.2f  at (%.3f, %.3f, %.3f) m, rpy (%.2f, %.2f, "
        "%.2f) deg\n",
        ToString(role), k.width, k.height, k.fx, k.fy, k.cx, k.cy, p.x(), p.y(), p.z(),
        RadToDeg(rpy.x()), RadToDeg(rpy.y()), RadToDeg(rpy.z()));
  }
  const ParallelViewReport report = rig.ParallelView(options.tolerance);
  std::printf("%s", report.ToString().c_str());
  // How the pipeline will serve it; a rig no rectification can serve is an error here.
  const RigRectification plan = PlanRectification(rig, options.tolerance);
  std::printf("the pipeline serves this rig %s\n", plan.Describe().c_str());
  if (options.strict && !report.parallel()) {
    throw InputError(options.file + ": the rig is not parallel-view (see above)");
  }
}

struct Conversion {
  std::string from = DataPath("scenes/rigs/paper_rig.yaml").string();
  std::string format;
  std::string out;
  bool overwrite = false;
};

void AddRigCheck(CLI::App* rig_app) {
  auto options = std::make_shared<RigCheckOptions>();
  CLI::App* check = rig_app->add_subcommand(
      "check", "Print the cameras, the baselines, how far the rig is from parallel-view and how the pipeline serves it");
  check->add_option("file", options->file, "Rig file")->capture_default_str();
  check->add_option("--max-row-error", options->tolerance.max_row_error_px,
                    "Largest row misalignment in pixels accepted as parallel")
      ->capture_default_str();
  check->add_option("--depth", options->tolerance.reference_depth_m,
                    "Depth in metres at which row misalignment is measured")
      ->capture_default_str()->check(InRange(0.01, 1000));
  check->add_flag("--strict", options->strict, "Exit non-zero when the rig is not parallel-view");
  check->callback([options] { RunRigCheck(*options); });
}

void AddRigExport(CLI::App* rig_app) {
  auto exported = std::make_shared<Conversion>();
  CLI::App* export_app = rig_app->add_subcommand(
      "export", "Write the rig for other tools: OpenCV FileStorage YAML (K, D, R, T per camera) or ROS camera_info files "
                "and static transforms");
  export_app->add_option("file", exported->from, "Rig file")->capture_default_str();
  export_app->add_option("--format", exported->format, "opencv (one .yaml file) or ros (a directory)")
      ->required()->check(CLI::IsMember({"opencv", "ros"}));
  export_app->add_option("--out", exported->out, "The file (opencv) or directory (ros) to write")->required();
  export_app->add_flag("--overwrite", exported->overwrite, "Replace what is there");
  export_app->callback([exported] {
    const Rig rig = Rig::Load(exported->from);
    if (std::filesystem::exists(exported->out) && !exported->overwrite) {
      throw InputError("--out " + exported->out + ": exists (give --overwrite to replace it)");
    }
    if (exported->format == "opencv") {
      WriteRigOpenCv(rig, exported->out);
    } else {
      WriteRigRos(rig, exported->out);
    }
    std::printf("wrote %s\n", exported->out.c_str());
  });
}

void AddRigImport(CLI::App* rig_app) {
  auto imported = std::make_shared<Conversion>();
  CLI::App* import_app = rig_app->add_subcommand("import", "Make a rig file from what rig export writes (OpenCV or ROS)");
  import_app->add_option("from", imported->from, "The OpenCV .yaml file or the ROS directory")->required();
  import_app->add_option("--format", imported->format, "opencv or ros")->required()->check(CLI::IsMember({"opencv", "ros"}));
  import_app->add_option("--out", imported->out, "Rig file to write")->required();
  import_app->add_flag("--overwrite", imported->overwrite, "Replace the rig file if it exists");
  import_app->callback([imported] {
    if (std::filesystem::exists(imported->out) && !imported->overwrite) {
      throw InputError("--out " + imported->out + ": exists (give --overwrite to replace it)");
    }
    const Rig rig = imported->format == "opencv" ? ReadRigOpenCv(imported->from) : ReadRigRos(imported->from);
    rig.Save(imported->out);
    std::printf("wrote %s\n", imported->out.c_str());
  });
}

}  // namespace

void AddRigCommand(CLI::App& app) {
  CLI::App* rig_app = app.add_subcommand(
      "rig", "Inspect a rig file (the center RGB-D camera and one or two side cameras), or convert it for other tools");
  rig_app->require_subcommand(1);
  AddRigCheck(rig_app);
  AddRigExport(rig_app);
  AddRigImport(rig_app);
}

}  // namespace halfdr::cli
