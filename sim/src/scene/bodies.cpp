#include "scene_file.h"

#include <optional>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "halfdr/common/error.h"
#include "halfdr/common/limits.h"
#include "halfdr/common/format.h"
#include "halfdr/geometry/pose_yaml.h"
#include "halfdr/sim/calibration/board_views.h"

namespace halfdr::sim {

namespace {

// "checkerboard: {corners: 9x6, square_mm: 40, thickness_mm: 5}": the board and the
// plate's thickness.
std::optional<std::pair<Checkerboard, double>> ReadCheckerboard(yaml::MapReader& b, const std::string& body) {
  if (!b.Has("checkerboard")) return std::nullopt;
  yaml::MapReader c = b.Map("checkerboard", "body \"" + body + "\" checkerboard");
  Checkerboard board;
  try {
    ParseBoardSize(c.String("corners"), &board);
  } catch (const InputError& e) {
    c.Problem("corners", e.what());
  }
  board.square_m = c.Number("square_mm", 40) * 1e-3;
  const double thickness_m = c.Number("thickness_mm", 5) * 1e-3;
  for (const std::string& problem : board.Problems()) c.Problem(problem);
  if (!(thickness_m > 0 && std::isfinite(thickness_m))) {
    c.Problem("thickness_mm", "thickness_mm (" + FormatNumber(thickness_m * 1e3) + ") should be positive");
  }
  c.RejectUnknownKeys();
  return std::make_pair(board, thickness_m);
}

}  // namespace

StaticBody ReadStaticBody(yaml::MapReader& b, const std::filesystem::path& base, MaterialTable& materials) {
  StaticBody body;
  body.name = b.String("name");
  const std::optional<std::vector<double>> box = b.OptionalNumbers("box_m", 3);
  body.mesh_path = RelativePath(b, "mesh", base, false);
  const std::optional<std::pair<Checkerboard, double>> board = ReadCheckerboard(b, body.name);
  if (int{box.has_value()} + int{!body.mesh_path.empty()} + int{board.has_value()} != 1) {
    b.Problem("a body needs exactly one shape: box_m: [x, y, z], mesh: FILE or checkerboard: {corners: COLSxROWS, ...}");
  }
  if (box) {
    body.box_size_m = Vector3(*box);
    if (!(body.box_size_m->minCoeff() > 0 && body.box_size_m->maxCoeff() <= limits::kMaxExtentM)) {
      b.Problem("box_m", "box_m sizes should be positive, at most " + FormatNumber(limits::kMaxExtentM) +
                             " m (docs/formats.md, \"Limits\")");
    }
  }
  if (const auto scale = b.OptionalNumbers("scale", 3)) body.mesh_scale = Vector3(*scale);
  if (!body.mesh_path.empty()) {
    try {
      body.mesh = LoadMesh(body.mesh_path, body.mesh_scale);
    } catch (const InputError& e) {
      b.Problem("mesh", e.what());
    }
  }
  if (b.Has("pose")) {
    yaml::MapReader pose = b.Map("pose", "body \"" + body.name + "\" pose");
    body.X_WO = yaml::ReadPose(pose);
  }
  if (board) {
    // A plate with the board's picture. The body's pose is the board's frame (its first
    // inner corner, x along a row of corners, y along a column, z into the plate), the
    // pose `halfdr calibrate --board-pose` takes. The plate's own frame O: x_O along the
    // board's z, so that its face at -x_O carries the picture upright (x_B = -y_O,
    // y_B = -z_O).
    const auto& [checkerboard, thickness_m] = *board;
    const double s = checkerboard.square_m;
    body.box_size_m = Eigen::Vector3d(thickness_m, (checkerboard.inner_cols + 3) * s, (checkerboard.inner_rows + 3) * s);
    Eigen::Matrix3d R_BO;
    R_BO << 0, -1, 0,  //
        0, 0, -1,      //
        1, 0, 0;
    Eigen::Isometry3d X_BO = Eigen::Isometry3d::Identity();
    X_BO.linear() = R_BO;
    X_BO.translation() = Eigen::Vector3d((checkerboard.inner_cols - 1) * s / 2, (checkerboard.inner_rows - 1) * s / 2, thickness_m / 2);
    body.X_WO = body.X_WO * X_BO;
    if (b.Has("material")) {
      b.Child("material");  // read: the problem below says what is wrong with it
      b.Problem("material", "a checkerboard body has its own material (the board's picture)");
    }
    if (checkerboard.Problems().empty()) {
      Material material;
      material.name = "checkerboard of " + body.name;
      material.texture = Texture(CheckerboardPicture(checkerboard));
      body.material = materials.Add(std::move(material));
    }
  } else {
    body.material = materials.Find(b);
  }
  b.RejectUnknownKeys();
  return body;
}

namespace {

// "scatter:", its seed the scene's unless given.
ScatterSpec ReadScatter(yaml::MapReader& sc, const Eigen::Vector3d& size_m, double mass_kg, std::uint64_t scene_seed) {
  ScatterSpec spec;
  spec.count = sc.Integer("count", 0, limits::kMaxDebris);
  spec.size_m = size_m;
  spec.mass_kg = mass_kg;
  const std::vector<double> lo = sc.Numbers("region_min_m", 2);
  const std::vector<double> hi = sc.Numbers("region_max_m", 2);
  spec.region_min_m = {lo[0], lo[1]};
  spec.region_max_m = {hi[0], hi[1]};
  spec.drop_height_m = sc.Number("drop_height_m", spec.drop_height_m);
  spec.seed = sc.Seed("seed", scene_seed);
  sc.RejectUnknownKeys();
  return spec;
}

// How deep a posed block may reach into the floor, a body or another block (rounding in the
// written poses); more is a block placed inside something, which physics would throw out.
constexpr double kOverlapToleranceM = 0.002;

// Whether two boxes (centers and axes X_WA, X_WB, full sizes) overlap by more than the
// tolerance along every separating axis of the separating-axis test: the 3 + 3 face normals
// and the 9 edge cross products.
bool BoxesOverlap(const Eigen::Isometry3d& X_WA, const Eigen::Vector3d& size_a, const Eigen::Isometry3d& X_WB,
                  const Eigen::Vector3d& size_b) {
  const Eigen::Matrix3d A = X_WA.linear();
  const Eigen::Matrix3d B = X_WB.linear();
  const Eigen::Vector3d d = X_WB.translation() - X_WA.translation();
  std::vector<Eigen::Vector3d> axes;
  for (int i = 0; i < 3; ++i) {
    axes.push_back(A.col(i));
    axes.push_back(B.col(i));
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d cross = A.col(i).cross(B.col(j));
      if (cross.norm() > 1e-9) axes.push_back(cross.normalized());
    }
  }
  for (const Eigen::Vector3d& axis : axes) {
    double reach = 0;
    for (int i = 0; i < 3; ++i) {
      reach += 0.5 * size_a[i] * std::abs(A.col(i).dot(axis)) + 0.5 * size_b[i] * std::abs(B.col(i).dot(axis));
    }
    if (std::abs(d.dot(axis)) >= reach - kOverlapToleranceM) return false;
  }
  return true;
}

// Why a posed block cannot stand where it is (empty when it can): below the floor, or inside
// a box body or a block posed before it.
std::string PlacementProblem(const Cuboid& block, const Scene& scene) {
  const Eigen::Matrix3d R = block.X_WO.linear();
  double half_height = 0;
  for (int i = 0; i < 3; ++i) half_height += 0.5 * block.size_m[i] * std::abs(R(2, i));
  const double bottom = block.X_WO.translation().z() - half_height;
  if (scene.floor_material && bottom < -kOverlapToleranceM) {
    return "its bottom is " + FormatNumber(-bottom * 1e3) + " mm below the floor (z = 0); expected it on or above it";
  }
  for (const StaticBody& body : scene.bodies) {
    if (body.box_size_m && BoxesOverlap(block.X_WO, block.size_m, body.X_WO, *body.box_size_m)) {
      return "it lies inside body \"" + body.name + "\"; expected it beside or on it";
    }
  }
  for (const Cuboid& other : scene.debris) {
    if (BoxesOverlap(block.X_WO, block.size_m, other.X_WO, other.size_m)) {
      return "it lies inside " + other.name + " (the pose listed before it); expected it beside or on it";
    }
  }
  return "";
}

}  // namespace

void ReadDebris(yaml::MapReader& d, MaterialTable& materials, Scene* scene) {
  const Eigen::Vector3d size_m = Vector3(d.OptionalNumbers("size_m", 3).value_or(std::vector<double>{0.2, 0.2, 0.1}));
  const double mass_kg = d.Number("mass_kg", 2.0);
  scene->debris_material = materials.Find(d);
  if (!(size_m.minCoeff() > 0 && size_m.maxCoeff() <= limits::kMaxExtentM)) {
    d.Problem("size_m", "size_m (" + FormatNumber(size_m.x()) + ", " + FormatNumber(size_m.y()) + ", " +
                            FormatNumber(size_m.z()) + ") should be positive, at most " + FormatNumber(limits::kMaxExtentM) +
                            " m (docs/formats.md, \"Limits\")");
  }
  const bool posed = d.Has("poses");
  if (const YAML::Node poses = d.Child("poses"); poses.IsDefined() && poses.IsSequence() && poses.size() > limits::kMaxDebris) {
    d.Problem("poses", std::to_string(poses.size()) + " debris poses; a scene holds at most " +
                           std::to_string(limits::kMaxDebris) + " debris (docs/formats.md, \"Limits\")");
    return;
  }
  const bool scattered = d.Has("scatter");
  if (posed == scattered) {
    d.Problem("debris needs exactly one of poses: [...] or scatter: {...}");
  }
  ReadSequence(d, "poses", "debris pose", [&](yaml::MapReader& pose, std::size_t i) {
    Cuboid block;
    block.name = "debris_" + std::to_string(i);
    block.size_m = size_m;
    block.mass_kg = mass_kg;
    block.X_WO = yaml::ReadPose(pose);
    const std::string problem = PlacementProblem(block, *scene);
    if (!problem.empty()) pose.Problem("xyz_m", problem);
    scene->debris.push_back(block);
  });
  if (scattered) {
    yaml::MapReader sc = d.Map("scatter", "debris scatter");
    scene->scatter = ReadScatter(sc, size_m, mass_kg, scene->seed);
  }
  d.RejectUnknownKeys();
}

}  // namespace halfdr::sim
