#include "halfdr/sim/scene/scene_generator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <Eigen/Geometry>

#include "halfdr/common/files.h"
#include "halfdr/common/random.h"
#include "halfdr/common/data_path.h"
#include "halfdr/common/error.h"
#include "halfdr/geometry/pose.h"
#include "halfdr/sim/scene/scene.h"

namespace fs = std::filesystem;

namespace halfdr::sim {

namespace {


struct Kind {
  const char* name;
  const char* hard;
};

const std::vector<Kind>& Kinds() {
  static const std::vector<Kind> kinds = {
      {"u_channel", "a U-channel open toward the sensors: its side walls hide the floor inside from one side sensor each, "
                    "so class c grows where the arm reaches in"},
      {"bin", "a bin open at the top: its four walls hide the bottom's edges from the side sensors, a concave "
              "background with depth jumps all round"},
      {"stairs", "steps rising toward the board: many depth discontinuities behind the arm, each a place where the side "
                 "views disagree"},
      {"pipes", "pipes across the work area, one raised: curved surfaces at grazing angles and a gap under a pipe that "
                "only some views see into"},
      {"debris_pile", "seven blocks dropped into one pile: clutter, self-occlusion and small gaps between blocks"},
      {"overhang", "a shelf over the work area: a surface in front of the background that hides it from the sensors "
                   "above, and a second depth layer"},
      {"arm_close", "a tall block right under the gripper's lowest point: the arm works a few centimetres above a surface, "
                    "where class c grows"},
      {"debris_near_board", "debris a few centimetres in front of the board: two background layers close together, where "
                            "a small depth error picks the wrong one"},
      {"tower", "4 to 12 blocks dropped onto one spot before the board, stacked or toppled: block faces no side sensor "
                "sees, with the floor and the board far behind them"},
      {"pile", "6 to 12 blocks dropped over a patch of the work area: a wide heap with gaps, ledges and faces hidden "
               "from one side or both"},
      {"rods", "a comb of thin upright rods behind the working point: surfaces a few pixels wide, each hiding a strip "
               "of the board from one side sensor"},
      {"plates", "thin plates standing on edge at several yaws, and one raised on posts: edges a few pixels thick "
                 "and surfaces seen at grazing angles"},
  };
  return kinds;
}

// A uniform number in [lo, hi) from the seed's stream, the same on every platform.
class Draw {
 public:
  explicit Draw(std::uint64_t seed) : random_(seed, RandomPurpose::kSceneGenerator) {}
  double operator()(double lo, double hi) { return random_.Uniform(lo, hi); }
  // A value jittered by up to +-fraction of itself.
  double Jitter(double value, double fraction) { return value * (1.0 + (*this)(-fraction, fraction)); }

 private:
  Random random_;
};

std::string Vec(const Eigen::Vector3d& v, int digits = 3) {
  std::ostringstream text;
  text << "[" << FormatFixed(v.x(), digits) << ", " << FormatFixed(v.y(), digits) << ", " << FormatFixed(v.z(), digits) << "]";
  return text.str();
}

// The body lines of a scene file.
class Bodies {
 public:
  // A box of `size_m` whose center is `p` in the frame of a group at `origin` turned by
  // `yaw_deg` about z.
  void Box(const std::string& name, const Eigen::Vector3d& size_m, const Eigen::Vector3d& p, const Eigen::Vector3d& origin,
           double yaw_deg, const std::string& material) {
    const Eigen::Vector3d center = origin + Eigen::AngleAxisd(DegToRad(yaw_deg), Eigen::Vector3d::UnitZ()) * p;
    text_ << "    - name: " << name << "\n      box_m: " << Vec(size_m) << "\n      pose: {xyz_m: " << Vec(center)
          << ", rpy_deg: [0, 0, " << FormatFixed(yaw_deg, 1) << "]}\n      material: " << material << "\n";
  }
  void Mesh(const std::string& name, const std::string& mesh, const Eigen::Vector3d& scale, const Eigen::Vector3d& center,
            double yaw_deg, const std::string& material) {
    text_ << "    - name: " << name << "\n      mesh: " << mesh << "\n      scale: " << Vec(scale, 4)
          << "\n      pose: {xyz_m: " << Vec(center) << ", rpy_deg: [0, 0, " << FormatFixed(yaw_deg, 1) << "]}\n      material: "
          << material << "\n";
  }
  std::string str() const { return text_.str(); }

 private:
  std::ostringstream text_;
};

struct Scatter {
  int count = 0;
  Eigen::Vector3d size_m = Eigen::Vector3d(0.2, 0.2, 0.1);
  Eigen::Vector2d min_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d max_m = Eigen::Vector2d::Zero();
  double drop_height_m = 0.06;
  std::uint64_t seed = 0;  // 0: the scene's seed
};

// Where a settled block may lie: in front of the robot's base (about 0.15 m deep) and
// before the board, within the views. A block that tumbles out of it (off a step or a
// shelf, toward the robot) would stand inside the robot, which the drop does not model.
bool InWorkArea(const Cuboid& block) {
  const Eigen::Vector3d p = block.X_WO.translation();
  return p.x() > 0.15 && p.x() < 0.7 && std::abs(p.y()) < 0.45 && p.z() > 0;
}

// A cylinder of radius 1 and length 1 along y, centered, as OBJ text: 32 sides, capped.
std::string UnitCylinderObj() {
  constexpr int kSides = 32;
  std::ostringstream obj;
  obj << "# A cylinder of radius 1 and length 1 along y (halfdr scene generate).\n";
  for (int end = 0; end < 2; ++end) {
    for (int i = 0; i < kSides; ++i) {
      const double a = 2 * kPi * i / kSides;
      obj << "v " << FormatFixed(std::cos(a), 6) << " " << (end == 0 ? "-0.5" : "0.5") << " " << FormatFixed(std::sin(a), 6) << "\n";
    }
  }
  obj << "v 0 -0.5 0\nv 0 0.5 0\n";
  for (int i = 0; i < kSides; ++i) {
    const int a = i + 1, b = (i + 1) % kSides + 1;  // OBJ indices start at 1
    obj << "f " << a << " " << b << " " << b + kSides << "\n" << "f " << a << " " << b + kSides << " " << a + kSides << "\n";
    obj << "f " << 2 * kSides + 1 << " " << b << " " << a << "\n" << "f " << 2 * kSides + 2 << " " << a + kSides << " "
        << b + kSides << "\n";
  }
  return obj.str();
}


// A halfdr:// name as it is; a file path relative to the scene's directory.
std::string Relative(const fs::path& target, const fs::path& dir) {
  if (target.string().rfind(kDataScheme, 0) == 0) return target.string();
  return fs::relative(fs::absolute(target), fs::absolute(dir)).generic_string();
}

std::string SceneYaml(const std::string& kind, std::uint64_t seed, const std::string& hard, const SceneAssets& assets,
                      const fs::path& dir, const Bodies& bodies, const Scatter& scatter) {
  std::ostringstream yaml;
  yaml << "# Generated by `halfdr scene generate --kind " << kind << " --seed " << seed << "`.\n"
       << "# Hard because: " << hard << ".\n"
       << "# The paper's rig, robot, orbit and board (scenes/paper_debris.yaml); halfdr:// names the shipped data.\n"
       << "scene:\n"
       << "  name: " << kind << "_" << seed << "\n"
       << "  seed: " << seed << "\n"
       << "  rig: " << Relative(assets.rig, dir) << "\n"
       << "  robot:\n"
       << "    urdf: " << Relative(assets.urdf, dir) << "\n"
       << "    base: {xyz_m: [0, 0, 0], rpy_deg: [0, 0, 0]}\n"
       << "    orbit: " << Relative(assets.orbit, dir) << "\n"
       << "    material: motoman_blue\n"
       << "  materials:\n"
       << "    motoman_blue: {rgb: [0.10, 0.25, 0.60]}\n"
       << "    brick_picture: {texture: " << Relative(assets.texture, dir) << "}\n"
       << "    concrete: {rgb: [0.45, 0.45, 0.43]}\n"
       << "    debris: {rgb: [0.70, 0.66, 0.58]}\n"
       << "    steel: {rgb: [0.52, 0.54, 0.56]}\n"
       << "  floor: {material: concrete, half_size_m: 3.0}\n"
       << "  bodies:\n"
       << "    - name: board\n"
       << "      box_m: [0.02, 1.0, 0.8]\n"
       << "      pose: {xyz_m: [0.71, 0, 0.4]}\n"
       << "      material: brick_picture\n"
       << bodies.str();
  if (scatter.count > 0) {
    yaml << "  debris:\n"
         << "    size_m: " << Vec(scatter.size_m) << "\n"
         << "    mass_kg: 1.0\n"
         << "    material: debris\n"
         << "    scatter:\n"
         << "      count: " << scatter.count << "\n"
         << "      region_min_m: [" << FormatFixed(scatter.min_m.x(), 3) << ", " << FormatFixed(scatter.min_m.y(), 3) << "]\n"
         << "      region_max_m: [" << FormatFixed(scatter.max_m.x(), 3) << ", " << FormatFixed(scatter.max_m.y(), 3) << "]\n"
         << "      drop_height_m: " << FormatFixed(scatter.drop_height_m, 3) << "\n";
    if (scatter.seed != 0) yaml << "      seed: " << scatter.seed << "\n";
  }
  yaml << "  lights:\n"
       << "    - {direction: [0.4, -0.3, -1.0], intensity: 0.6}\n"
       << "    - {direction: [-0.6, 0.5, -0.4], intensity: 0.25}\n"
       << "  ambient: 0.3\n"
       << "  sensor: {model: perfect}\n";
  return yaml.str();
}

}  // namespace

const std::vector<std::string>& SceneKinds() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const Kind& k : Kinds()) n.emplace_back(k.name);
    return n;
  }();
  return names;
}

std::string KindDescription(const std::string& kind) {
  std::string known;
  for (const Kind& k : Kinds()) {
    if (kind == k.name) return k.hard;
    known += (known.empty() ? "" : ", ") + std::string(k.name);
  }
  throw InputError("scene kind \"" + kind + "\": expected one of " + known);
}

namespace {

// One generated scene's bodies and scatter, kind by kind. Each kind draws its numbers from
// the scene's stream in its own order: the same kind and seed give the same scene.
class KindBuilder {
 public:
  KindBuilder(std::uint64_t seed, const fs::path& out) : draw_(seed), out_(out) {}

  void Build(const std::string& kind) {
    if (kind == "u_channel") {
      UChannel();
    } else if (kind == "bin") {
      Bin();
    } else if (kind == "stairs") {
      Stairs();
    } else if (kind == "pipes") {
      Pipes();
    } else if (kind == "debris_pile") {
      DebrisPile();
    } else if (kind == "overhang") {
      Overhang();
    } else if (kind == "arm_close") {
      ArmClose();
    } else if (kind == "debris_near_board") {
      DebrisNearBoard();
    } else if (kind == "tower") {
      Tower();
    } else if (kind == "pile") {
      Pile();
    } else if (kind == "rods") {
      Rods();
    } else {  // plates
      Plates();
    }
  }

  Bodies bodies_;
  Scatter scatter_;
  std::vector<fs::path> written_;

 private:
  void UChannel() {
    const double length = draw_.Jitter(0.34, 0.1), width = draw_.Jitter(0.26, 0.1), height = draw_.Jitter(0.22, 0.15);
    const double t = 0.02;
    const Eigen::Vector3d origin(draw_.Jitter(0.42, 0.05), draw_(-0.03, 0.03), 0);
    const double yaw = draw_(-8, 8);
    bodies_.Box("wall_left", {length, t, height}, {0, width / 2 + t / 2, height / 2}, origin, yaw, "steel");
    bodies_.Box("wall_right", {length, t, height}, {0, -width / 2 - t / 2, height / 2}, origin, yaw, "steel");
    bodies_.Box("wall_back", {t, width + 2 * t, height}, {length / 2 + t / 2, 0, height / 2}, origin, yaw, "steel");
    scatter_ = {2, kSmallBlock, {origin.x() - 0.08, origin.y() - 0.04}, {origin.x() + 0.08, origin.y() + 0.04}, 0.05};
  }

  void Bin() {
    const double side = draw_.Jitter(0.32, 0.08), height = draw_.Jitter(0.17, 0.15), t = 0.02;
    const Eigen::Vector3d origin(draw_.Jitter(0.42, 0.05), draw_(-0.03, 0.03), 0);
    const double yaw = draw_(-10, 10);
    bodies_.Box("bin_left", {side + 2 * t, t, height}, {0, side / 2 + t / 2, height / 2}, origin, yaw, "steel");
    bodies_.Box("bin_right", {side + 2 * t, t, height}, {0, -side / 2 - t / 2, height / 2}, origin, yaw, "steel");
    bodies_.Box("bin_front", {t, side, height}, {-side / 2 - t / 2, 0, height / 2}, origin, yaw, "steel");
    bodies_.Box("bin_back", {t, side, height}, {side / 2 + t / 2, 0, height / 2}, origin, yaw, "steel");
    scatter_ = {3, kSmallBlock, {origin.x() - 0.07, origin.y() - 0.07}, {origin.x() + 0.07, origin.y() + 0.07}, 0.05};
  }

  void Stairs() {
    const double depth = draw_.Jitter(0.08, 0.1), rise = draw_.Jitter(0.07, 0.15), width = draw_.Jitter(0.55, 0.1);
    const double x0 = draw_.Jitter(0.32, 0.05);
    const double yaw = draw_(-6, 6);
    for (int k = 0; k < 4; ++k) {
      const double h = rise * (k + 1);
      bodies_.Box("step_" + std::to_string(k), {depth, width, h}, {x0 + (k + 0.5) * depth, 0, h / 2}, kOrigin, yaw, "steel");
    }
    scatter_ = {2, kSmallBlock, {x0, -0.15}, {x0 + 3 * depth, 0.15}, 0.3};
  }

  void Pipes() {
    const fs::path mesh = out_.parent_path() / (out_.stem().string() + "_pipe.obj");
    WriteTextFile(mesh, UnitCylinderObj());
    written_.push_back(mesh);
    const std::string mesh_name = mesh.filename().string();
    const double length = 0.7;
    const double yaw = draw_(-10, 10);
    const double xs[3] = {0.30, 0.43, 0.57};
    for (int k = 0; k < 3; ++k) {
      const double r = draw_(0.035, 0.06);
      const double raised = k == 1 ? draw_(0.12, 0.18) : 0.0;
      const Eigen::Vector3d center(draw_.Jitter(xs[k], 0.03), draw_(-0.03, 0.03), r + raised);
      bodies_.Mesh("pipe_" + std::to_string(k), mesh_name, {r, length, r}, center, yaw, "steel");
      if (raised > 0) {
        for (double y : {-0.25, 0.25}) {
          bodies_.Box("support_" + std::to_string(y > 0 ? 1 : 0), {0.06, 0.04, raised}, {center.x(), y, raised / 2}, kOrigin, yaw, "steel");
        }
      }
    }
    scatter_ = {2, kSmallBlock, {0.34, -0.2}, {0.52, 0.2}, 0.3};
  }

  void DebrisPile() {
    const double x0 = draw_.Jitter(0.37, 0.05), y0 = draw_(-0.03, 0.03);
    scatter_ = {7, Eigen::Vector3d(draw_.Jitter(0.14, 0.1), draw_.Jitter(0.11, 0.1), draw_.Jitter(0.07, 0.1)),
               {x0 - 0.04, y0 - 0.05}, {x0 + 0.04, y0 + 0.05}, 0.02};
  }

  void Overhang() {
    const double height = draw_(0.40, 0.46), depth = draw_.Jitter(0.28, 0.1), x0 = draw_.Jitter(0.53, 0.04);
    const double yaw = draw_(-6, 6);
    bodies_.Box("shelf", {depth, 0.70, 0.02}, {x0, 0, height + 0.01}, kOrigin, yaw, "steel");
    for (double y : {-0.34, 0.34}) {
      bodies_.Box(y < 0 ? "post_right" : "post_left", {0.03, 0.03, height}, {x0, y, height / 2}, kOrigin, yaw, "steel");
    }
    scatter_ = {3, Eigen::Vector3d(0.2, 0.2, 0.1), {0.34, -0.2}, {0.55, 0.2}, 0.06};
  }

  void ArmClose() {
    // The orbit's gripper comes down to about z = 0.3 m at x = 0.34 m (tool0): a block whose
    // top is 10-14 cm below it.
    const double top = draw_(0.16, 0.20);
    const Eigen::Vector3d size(draw_.Jitter(0.16, 0.1), draw_.Jitter(0.30, 0.1), top);
    bodies_.Box("pedestal", size, {draw_.Jitter(0.36, 0.03), draw_(-0.02, 0.02), top / 2}, kOrigin, draw_(-8, 8), "debris");
    scatter_ = {2, kSmallBlock, {0.45, -0.25}, {0.55, 0.25}, 0.06};
  }

  void DebrisNearBoard() {
    scatter_ = {5, Eigen::Vector3d(0.2, 0.2, 0.1), {0.50, -0.3}, {draw_(0.54, 0.57), 0.3}, 0.06};
  }

  void Tower() {
    const int count = 4 + static_cast<int>(draw_(0, 9));  // 4 to 12
    const double x0 = draw_(0.45, 0.58), y0 = draw_(-0.06, 0.06);
    scatter_ = {count, Eigen::Vector3d(draw_.Jitter(0.12, 0.15), draw_.Jitter(0.10, 0.15), draw_.Jitter(0.07, 0.15)),
               {x0 - 0.015, y0 - 0.015}, {x0 + 0.015, y0 + 0.015}, 0.02};
  }

  void Pile() {
    const int count = 6 + static_cast<int>(draw_(0, 7));  // 6 to 12
    const double x0 = draw_(0.38, 0.50), y0 = draw_(-0.05, 0.05);
    scatter_ = {count, Eigen::Vector3d(draw_.Jitter(0.11, 0.15), draw_.Jitter(0.09, 0.15), draw_.Jitter(0.06, 0.15)),
               {x0 - 0.09, y0 - 0.14}, {x0 + 0.09, y0 + 0.14}, 0.03};
  }

  void Rods() {
    const int count = 6 + static_cast<int>(draw_(0, 5));  // 6 to 10
    const double x0 = draw_(0.45, 0.56), spacing = draw_(0.045, 0.07), yaw = draw_(-10, 10);
    for (int k = 0; k < count; ++k) {
      const double side = draw_(0.010, 0.018), height = draw_(0.18, 0.38);
      const double y = (k - 0.5 * (count - 1)) * spacing;
      bodies_.Box("rod_" + std::to_string(k), {side, side, height}, {draw_(-0.01, 0.01), y, height / 2},
                 Eigen::Vector3d(x0, 0, 0), yaw, "steel");
    }
  }

  void Plates() {
    const int count = 3 + static_cast<int>(draw_(0, 3));  // 3 to 5 on edge
    for (int k = 0; k < count; ++k) {
      const double length = draw_(0.16, 0.28), thickness = draw_(0.006, 0.012), height = draw_(0.10, 0.26);
      const Eigen::Vector3d at(draw_(0.36, 0.60), draw_(-0.28, 0.28), 0);
      bodies_.Box("plate_" + std::to_string(k), {length, thickness, height}, {0, 0, height / 2}, at, draw_(-80, 80), "steel");
    }
    const double top = draw_(0.12, 0.2), x0 = draw_(0.42, 0.52);
    bodies_.Box("table_top", {draw_(0.16, 0.22), draw_(0.22, 0.32), 0.008}, {0, 0, top + 0.004}, Eigen::Vector3d(x0, 0, 0),
               draw_(-15, 15), "debris");
    for (double y : {-0.09, 0.09}) {
      bodies_.Box(y < 0 ? "table_post_right" : "table_post_left", {0.012, 0.012, top}, {0, y, top / 2},
                 Eigen::Vector3d(x0, 0, 0), 0, "steel");
    }
  }

  inline static const Eigen::Vector3d kOrigin = Eigen::Vector3d::Zero();
  inline static const Eigen::Vector3d kSmallBlock{0.12, 0.12, 0.08};
  Draw draw_;
  const fs::path& out_;
};

}  // namespace

std::vector<fs::path> GenerateScene(const std::string& kind, std::uint64_t seed, const fs::path& out,
                                    const SceneAssets& assets) {
  const std::string hard = KindDescription(kind);
  const fs::path dir = out.has_parent_path() ? out.parent_path() : fs::path(".");
  if (!fs::is_directory(dir)) throw InputError(out.string() + ": the directory " + dir.string() + " does not exist");
  KindBuilder builder(seed, out);
  builder.Build(kind);
  std::vector<fs::path> written = std::move(builder.written_);
  Bodies& bodies = builder.bodies_;
  Scatter& scatter = builder.scatter_;

  // Drops whose blocks all settle in the work area: another scatter stream of the same
  // seed for each retry, so the same kind and seed still give the same file.
  constexpr int kMaxDrops = 32;
  for (int drop = 0;; ++drop) {
    WriteTextFile(out, SceneYaml(kind, seed, hard, assets, dir, bodies, scatter));
    if (scatter.count == 0) break;
    const Scene scene = Scene::Load(out);
    if (std::all_of(scene.debris.begin(), scene.debris.end(), InWorkArea)) break;
    if (drop + 1 == kMaxDrops) {
      throw std::logic_error("scene kind \"" + kind + "\": no drop of " + std::to_string(kMaxDrops) +
                             " kept every block in the work area");
    }
    scatter.seed = StreamKey(seed, {static_cast<std::uint64_t>(drop + 1)}) & 0x7fffffff;
  }
  written.insert(written.begin(), out);
  return written;
}


}  // namespace halfdr::sim
