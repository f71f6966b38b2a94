#include "halfdr/sim/physics/physics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "halfdr/common/error.h"
#include "halfdr/geometry/pose.h"
#include "test_support.h"

namespace halfdr::sim {
namespace {

using testing::Degrees;
using testing::Hp3j;
using testing::SourcePath;

// Bullet resolves resting contacts to within a fraction of a millimetre (its solver leaves a
// small residual penetration, and box corners are rounded by the 2 mm collision margin).
constexpr double kRestTolerance_m = 0.002;
// Stacked and leaning blocks settle with somewhat more residual overlap between them.
constexpr double kOverlapTolerance_m = 0.004;


Eigen::Isometry3d Translation(double x, double y, double z) {
  return Eigen::Isometry3d(Eigen::Translation3d(x, y, z));
}

Cuboid Block(const std::string& name, const Eigen::Vector3d& p_W, const Eigen::Vector3d& size_m) {
  Cuboid block;
  block.name = name;
  block.size_m = size_m;
  block.X_WO = Eigen::Isometry3d(Eigen::Translation3d(p_W));
  return block;
}

std::array<Eigen::Vector3d, 8> Corners_W(const Cuboid& block) {
  std::array<Eigen::Vector3d, 8> corners;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d sign(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1);
    corners[i] = block.X_WO * Eigen::Vector3d(sign.cwiseProduct(block.size_m / 2));
  }
  return corners;
}

double LowestZ_m(const Cuboid& block) {
  double z = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& corner : Corners_W(block)) z = std::min(z, corner.z());
  return z;
}

// How deep two boxes overlap along the axis where they overlap least (the separating axis
// test over the 15 candidate axes); negative when they are apart.
double OverlapDepth_m(const Cuboid& a, const Cuboid& b) {
  const Eigen::Matrix3d R_a = a.X_WO.linear();
  const Eigen::Matrix3d R_b = b.X_WO.linear();
  std::vector<Eigen::Vector3d> axes;
  for (int i = 0; i < 3; ++i) {
    axes.push_back(R_a.col(i));
    axes.push_back(R_b.col(i));
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d cross = R_a.col(i).cross(R_b.col(j));
      if (cross.norm() > 1e-6) axes.push_back(cross.normalized());
    }
  }
  const Eigen::Vector3d d_W = b.X_WO.translation() - a.X_WO.translation();
  double depth = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& axis : axes) {
    const double r_a = (R_a.transpose() * axis).cwiseAbs().dot(a.size_m / 2);
    const double r_b = (R_b.transpose() * axis).cwiseAbs().dot(b.size_m / 2);
    depth = std::min(depth, r_a + r_b - std::abs(d_W.dot(axis)));
  }
  return depth;
}

// One of the block's axes within max_angle of vertical, and the center at that axis's
// half-length above the floor.
void ExpectLyingFlatOnFloor(const Cuboid& block, double max_angle_rad) {
  int vertical = -1;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(block.X_WO.linear().col(i).z()) > std::cos(max_angle_rad)) vertical = i;
  }
  ASSERT_GE(vertical, 0) << block.name << " is not lying on a face:\n" << block.X_WO.linear();
  EXPECT_NEAR(block.X_WO.translation().z(), block.size_m[vertical] / 2, kRestTolerance_m) << block.name;
}

// The arm at the given joint positions, so far away that it touches nothing.
std::vector<Eigen::Isometry3d> ArmFarAway() {
  return Hp3j().ForwardKinematics(Eigen::VectorXd::Zero(6), Translation(-10, 0, 0));
}

TEST(ScatterDebrisTest, SingleBlockRestsFlatOnTheFloor) {
  ScatterSpec spec;
  spec.count = 1;
  spec.size_m = Eigen::Vector3d(0.2, 0.2, 0.1);
  const std::vector<Cuboid> debris = ScatterDebris(spec, {});
  ASSERT_EQ(debris.size(), 1u);
  const Cuboid& block = debris[0];
  EXPECT_EQ(block.name, "debris_0");
  EXPECT_EQ(block.size_m, spec.size_m);
  EXPECT_EQ(block.mass_kg, spec.mass_kg);
  // Dropped with at most 5 deg of tilt, a block half as high as it is wide lands on its
  // big face; 2 deg leaves room for the rounded corners it may rest on.
  EXPECT_GT(std::abs(block.X_WO.linear()(2, 2)), std::cos(DegToRad(2)));
  EXPECT_NEAR(block.X_WO.translation().z(), 0.05, kRestTolerance_m);
  // Alone, it lands where it was dropped; the tilt makes it skid a few centimetres at most.
  constexpr double kSkid_m = 0.05;
  EXPECT_GE(block.X_WO.translation().x(), spec.region_min_m.x() - kSkid_m);
  EXPECT_LE(block.X_WO.translation().x(), spec.region_max_m.x() + kSkid_m);
  EXPECT_GE(block.X_WO.translation().y(), spec.region_min_m.y() - kSkid_m);
  EXPECT_LE(block.X_WO.translation().y(), spec.region_max_m.y() + kSkid_m);

  // At rest: simulated on for half a second with nothing touching it, it falls asleep in
  // the first step and moves only by that step's float rounding (Bullet works in floats).
  PhysicsWorld world({}, debris, Hp3j());
  world.Advance(ArmFarAway(), 0.5);
  const Cuboid later = world.Debris()[0];
  EXPECT_LT((later.X_WO.translation() - block.X_WO.translation()).norm(), 1e-5);
  EXPECT_LT(RotationAngle(later.X_WO.linear().transpose() * block.X_WO.linear()), 1e-4);
}

TEST(ScatterDebrisTest, SeveralBlocksSettleNearTheRegionWithoutOverlapping) {
  ScatterSpec spec;
  spec.count = 6;
  spec.seed = 3;
  const std::vector<Cuboid> debris = ScatterDebris(spec, {});
  ASSERT_EQ(debris.size(), 6u);
  // Six blocks do not fit in the region side by side: those landing on others tip or slide
  // off, up to about their own diagonal (0.3 m) beyond where they were dropped.
  const double spill_m = spec.size_m.norm();
  // A heap of six blocks is at most six blocks high.
  const double max_height_m = spec.count * spec.size_m.maxCoeff();
  for (std::size_t i = 0; i < debris.size(); ++i) {
    const Cuboid& block = debris[i];
    EXPECT_EQ(block.name, "debris_" + std::to_string(i));
    const Eigen::Vector3d p_W = block.X_WO.translation();
    EXPECT_GE(p_W.x(), spec.region_min_m.x() - spill_m) << block.name;
    EXPECT_LE(p_W.x(), spec.region_max_m.x() + spill_m) << block.name;
    EXPECT_GE(p_W.y(), spec.region_min_m.y() - spill_m) << block.name;
    EXPECT_LE(p_W.y(), spec.region_max_m.y() + spill_m) << block.name;
    EXPECT_GE(LowestZ_m(block), -kRestTolerance_m) << block.name;
    EXPECT_LE(p_W.z(), max_height_m) << block.name;
    for (std::size_t j = 0; j < i; ++j) {
      EXPECT_LT(OverlapDepth_m(block, debris[j]), kOverlapTolerance_m) << block.name << " and " << debris[j].name;
    }
  }
}

TEST(ScatterDebrisTest, SameSeedSamePosesBitForBit) {
  ScatterSpec spec;
  spec.count = 4;
  spec.seed = 42;
  const std::vector<Cuboid> first = ScatterDebris(spec, {});
  const std::vector<Cuboid> second = ScatterDebris(spec, {});
  spec.seed = 43;
  const std::vector<Cuboid> other = ScatterDebris(spec, {});
  ASSERT_EQ(first.size(), 4u);
  ASSERT_EQ(second.size(), 4u);
  ASSERT_EQ(other.size(), 4u);
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_TRUE(first[i].X_WO.matrix() == second[i].X_WO.matrix()) << first[i].name;
    EXPECT_FALSE(first[i].X_WO.matrix() == other[i].X_WO.matrix()) << first[i].name;
  }
}

TEST(ScatterDebrisTest, NoBlocksNoSimulation) {
  ScatterSpec spec;
  spec.count = 0;
  EXPECT_TRUE(ScatterDebris(spec, {}).empty());
}

TEST(ScatterDebrisTest, BoardBesideTheRegionStopsDebris) {
  // Ten blocks heaped in a small region spill far beyond the line where a wall stands when
  // it is not there, and stay on their side of it when it is. The region keeps the blocks'
  // bounding spheres off the wall, so none is released above it.
  ScatterSpec spec;
  spec.count = 10;
  spec.seed = 3;
  spec.region_min_m = Eigen::Vector2d(0.15, -0.2);
  spec.region_max_m = Eigen::Vector2d(0.30, 0.2);
  StaticBox board;
  board.name = "board";
  board.size_m = Eigen::Vector3d(0.02, 1.2, 0.5);
  board.X_WO = Translation(0.47, 0, 0.25);
  const double face_x_m = 0.46;
  ASSERT_LT(spec.region_max_m.x() + spec.size_m.norm() / 2, face_x_m);

  const auto farthest_x_m = [](const std::vector<Cuboid>& debris) {
    double x = -std::numeric_limits<double>::infinity();
    for (const Cuboid& block : debris) {
      for (const Eigen::Vector3d& corner : Corners_W(block)) x = std::max(x, corner.x());
    }
    return x;
  };
  // Without the wall the farthest corner ends 0.56 m past its face (measured).
  EXPECT_GT(farthest_x_m(ScatterDebris(spec, {})), face_x_m + 0.2);
  EXPECT_LT(farthest_x_m(ScatterDebris(spec, {board})), face_x_m + kRestTolerance_m);
}

TEST(ScatterDebrisTest, ShelfCarriesDebris) {
  // A block dropped over a shelf ends on it, not on the floor below.
  ScatterSpec spec;
  spec.count = 1;
  StaticBox shelf;
  shelf.name = "shelf";
  shelf.size_m = Eigen::Vector3d(1.0, 1.0, 0.02);
  shelf.X_WO = Translation(0.4, 0, 0.39);  // top at z = 0.4, above the drop height
  const std::vector<Cuboid> debris = ScatterDebris(spec, {shelf});
  ASSERT_EQ(debris.size(), 1u);
  EXPECT_NEAR(debris[0].X_WO.translation().z(), 0.4 + 0.05, kRestTolerance_m);
}

TEST(ScatterDebrisTest, InvalidSpecsNameTheFieldAndValue) {
  const auto with = [](auto change) {
    ScatterSpec spec;
    spec.count = 1;
    change(spec);
    return spec;
  };
  EXPECT_INPUT_ERROR(ScatterDebris(with([](ScatterSpec& s) { s.count = -1; }), {}),
                     "debris scatter: count (-1) should be in [0, 200] (the most debris a scene holds");
  EXPECT_INPUT_ERROR(ScatterDebris(with([](ScatterSpec& s) { s.count = 201; }), {}),
                     "debris scatter: count (201) should be in [0, 200]");
  EXPECT_INPUT_ERROR(ScatterDebris(with([](ScatterSpec& s) { s.size_m.y() = -0.2; }), {}),
                     "debris scatter: size_m (0.2, -0.2, 0.1) should be positive");
  EXPECT_INPUT_ERROR(
      ScatterDebris(with([](ScatterSpec& s) { s.size_m.x() = std::numeric_limits<double>::infinity(); }), {}),
      "debris scatter: size_m (inf, 0.2, 0.1) should be finite");
  EXPECT_INPUT_ERROR(ScatterDebris(with([](ScatterSpec& s) { s.mass_kg = 0; }), {}),
                     "debris scatter: mass_kg (0) should be positive");
  EXPECT_INPUT_ERROR(ScatterDebris(with([](ScatterSpec& s) { s.region_min_m.x() = 0.6; }), {}),
                     "debris scatter: region_min_m (0.6, -0.2) should not exceed region_max_m (0.5, 0.2)");
  EXPECT_INPUT_ERROR(ScatterDebris(with([](ScatterSpec& s) { s.region_max_m.y() = std::nan(""); }), {}),
                     "region_max_m (0.5, nan) should be finite");
  EXPECT_INPUT_ERROR(ScatterDebris(with([](ScatterSpec& s) { s.drop_height_m = -1; }), {}),
                     "debris scatter: drop_height_m (-1) should not be negative");
  EXPECT_INPUT_ERROR(ScatterDebris(with([](ScatterSpec& s) { s.max_settle_time_s = 0; }), {}),
                     "debris scatter: max_settle_time_s (0) should be positive");
  StaticBox flat;
  flat.name = "board";
  flat.size_m = Eigen::Vector3d(0, 1, 1);
  EXPECT_INPUT_ERROR(ScatterDebris(with([](ScatterSpec&) {}), {flat}),
                     "debris scatter: static box \"board\": size_m (0, 1, 1) should be positive");
  // Every problem at once, one per line.
  EXPECT_INPUT_ERROR(ScatterDebris(with([](ScatterSpec& s) {
                       s.count = -2;
                       s.mass_kg = -1;
                     }),
                                   {}),
                     "count (-2) should be in [0, 200] (the most debris a scene holds; docs/formats.md, \"Limits\")\ndebris scatter: mass_kg (-1) should be positive");
}

// The gripper at the zero pose points along +x with its finger tips at x = 0.444 m, z =
// 0.552 m (robots/hp3j/README.md); its fingers are 10 mm thick, 24 mm high and 30 mm apart.
constexpr double kTipX_m = 0.444;
constexpr double kToolZ_m = 0.552;

TEST(PhysicsWorldTest, GripperInBlockIsReportedWithItsDepth) {
  constexpr double kDepth_m = 0.020;
  const Eigen::Vector3d size_m(0.2, 0.2, 0.1);
  const Cuboid hit = Block("hit", Eigen::Vector3d(kTipX_m - kDepth_m + size_m.x() / 2, 0, kToolZ_m), size_m);
  const Cuboid far = Block("far", Eigen::Vector3d(2, 2, 0.05), size_m);
  PhysicsWorld world({}, {hit, far}, Hp3j());
  const std::vector<ArmContact> contacts = world.ArmContacts(Hp3j().ForwardKinematics(Eigen::VectorXd::Zero(6)));
  // Only the fingers reach the block, and nothing reaches the far block or the floor: the
  // base stands on the floor, which is not a collision.
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_EQ(contacts[0].arm_link, "tool0");
  EXPECT_EQ(contacts[0].body, "hit");
  // Flat finger tips against a flat face: the depth is the overlap, up to the rounding of
  // the shapes' edges by their margins and float arithmetic (well under a millimetre).
  EXPECT_NEAR(contacts[0].penetration_m, kDepth_m, 0.001);
  // The deepest point lies in the slab where the fingers overlap the block, on a finger.
  EXPECT_NEAR(contacts[0].p_W.x(), kTipX_m - kDepth_m / 2, kDepth_m / 2 + 0.001);
  EXPECT_NEAR(std::abs(contacts[0].p_W.y()), 0.020, 0.005 + 0.001);
  EXPECT_NEAR(contacts[0].p_W.z(), kToolZ_m, 0.012 + 0.001);

  // Below the threshold: a 20 mm deep contact is not reported when 25 mm are required.
  EXPECT_TRUE(world.ArmContacts(Hp3j().ForwardKinematics(Eigen::VectorXd::Zero(6)), 0.025).empty());
}

TEST(PhysicsWorldTest, PlateBetweenTheOpenFingersIsNotTouched) {
  // 20 mm thick between fingers 30 mm apart, and 6 mm in front of the palm: a single convex
  // hull of the gripper would swallow it.
  const Cuboid plate = Block("plate", Eigen::Vector3d(0.4325, 0, kToolZ_m), Eigen::Vector3d(0.075, 0.02, 0.02));
  PhysicsWorld world({}, {plate}, Hp3j());
  EXPECT_TRUE(world.ArmContacts(Hp3j().ForwardKinematics(Eigen::VectorXd::Zero(6)), 0.0).empty());
}

TEST(PhysicsWorldTest, LinksInTheFloorAndBoardAreReportedButNotTheBase) {
  StaticBox board;
  board.name = "board";
  board.size_m = Eigen::Vector3d(0.02, 0.6, 0.6);
  board.X_WO = Translation(kTipX_m - 0.010 + 0.01, 0, 0.3);  // finger tips 10 mm past its face
  PhysicsWorld world({board}, {}, Hp3j());
  std::vector<ArmContact> contacts = world.ArmContacts(Hp3j().ForwardKinematics(Eigen::VectorXd::Zero(6)));
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_EQ(contacts[0].arm_link, "tool0");
  EXPECT_EQ(contacts[0].body, "board");
  EXPECT_NEAR(contacts[0].penetration_m, 0.010, 0.001);

  // Sunk 0.55 m, the base is deep in the floor, and the horizontal forearm and the gripper
  // (its axis at z = 0.002 m) dip into it too.
  contacts = world.ArmContacts(Hp3j().ForwardKinematics(Eigen::VectorXd::Zero(6), Translation(0, 0, -0.55)));
  std::vector<std::string> in_floor;
  for (const ArmContact& contact : contacts) {
    if (contact.body == "floor") in_floor.push_back(contact.arm_link);
  }
  EXPECT_THAT(in_floor, ::testing::Contains("tool0"));
  EXPECT_THAT(in_floor, ::testing::Contains("link_l"));
  EXPECT_THAT(in_floor, ::testing::Not(::testing::Contains("base_link")));
  // Sorted by link (in the robot's link order), then body (floor, static boxes, debris).
  for (std::size_t i = 1; i < contacts.size(); ++i) {
    EXPECT_LE(Hp3j().LinkIndex(contacts[i - 1].arm_link), Hp3j().LinkIndex(contacts[i].arm_link));
  }
  for (const ArmContact& contact : contacts) {
    if (contact.arm_link == "tool0" && contact.body == "floor") {
      // The gripper's deepest part is its adapter plate, 25 mm in radius.
      EXPECT_NEAR(contact.penetration_m, 0.025 - 0.002, 0.001);
    }
  }
}

// The gripper pointing straight down with its finger tips 32 mm above the floor, swept by
// the S axis from -45 to +45 deg in 5 deg steps over 1.5 s. At S = 0 the tool is at
// x = 0.371 m (L = 60 deg tilts the lower arm forward and the upper arm 60 deg down; B = -30
// deg turns the wrist the rest of the way down).
std::vector<std::vector<Eigen::Isometry3d>> SweepPoses() {
  std::vector<std::vector<Eigen::Isometry3d>> poses;
  for (int s_deg = -45; s_deg <= 45; s_deg += 5) {
    poses.push_back(Hp3j().ForwardKinematics(Degrees({static_cast<double>(s_deg), 60, 0, 0, -30, 0})));
  }
  return poses;
}

std::vector<Cuboid> Sweep(const std::vector<Cuboid>& debris) {
  const auto poses = SweepPoses();
  PhysicsWorld world({}, debris, Hp3j());
  EXPECT_TRUE(world.ArmContacts(poses.front()).empty()) << "the sweep should start clear of the debris";
  for (std::size_t i = 1; i < poses.size(); ++i) world.Advance(poses[i], 1.5 / static_cast<double>(poses.size() - 1));
  return world.Debris();
}

TEST(PhysicsWorldTest, SweptGripperPushesTheBlockInItsWay) {
  const Eigen::Vector3d size_m(0.2, 0.2, 0.1);
  const std::vector<Cuboid> before = {Block("in_the_way", Eigen::Vector3d(0.371, 0, 0.05), size_m),
                                      Block("aside", Eigen::Vector3d(-0.6, 0.5, 0.05), size_m)};
  const std::vector<Cuboid> after = Sweep(before);
  ASSERT_EQ(after.size(), 2u);
  EXPECT_EQ(after[0].name, "in_the_way");
  EXPECT_EQ(after[1].name, "aside");
  // The gripper moves along +y where it crosses the block, and passes its center: the block
  // goes with it by a good part of its width.
  const Eigen::Vector3d moved_m = after[0].X_WO.translation() - before[0].X_WO.translation();
  EXPECT_GT(moved_m.y(), 0.05) << moved_m.transpose();
  // Nothing touches the other block: at rest from the start, it sleeps after the first step
  // and moves only by that step's float rounding.
  EXPECT_LT((after[1].X_WO.translation() - before[1].X_WO.translation()).norm(), 1e-5);
}

TEST(PhysicsWorldTest, SameInputsSameDebrisBitForBit) {
  const std::vector<Cuboid> before = {Block("a", Eigen::Vector3d(0.371, 0, 0.05), Eigen::Vector3d(0.2, 0.2, 0.1)),
                                      Block("b", Eigen::Vector3d(0.3, 0.25, 0.05), Eigen::Vector3d(0.1, 0.1, 0.1))};
  const std::vector<Cuboid> first = Sweep(before);
  const std::vector<Cuboid> second = Sweep(before);
  ASSERT_EQ(first.size(), second.size());
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_TRUE(first[i].X_WO.matrix() == second[i].X_WO.matrix()) << first[i].name;
  }
}

TEST(PhysicsWorldTest, DebrisInTheAirFallsAndSettles) {
  PhysicsWorld world({}, {Block("dropped", Eigen::Vector3d(0.4, 0, 0.3), Eigen::Vector3d(0.2, 0.2, 0.1))}, Hp3j());
  world.Advance(ArmFarAway(), 1.0);
  ExpectLyingFlatOnFloor(world.Debris()[0], DegToRad(1));
}

TEST(PhysicsWorldTest, InvalidInputsNameTheProblem) {
  Cuboid heavy = Block("debris_3", Eigen::Vector3d(0, 0, 0.05), Eigen::Vector3d(0.2, 0.2, 0.1));
  heavy.mass_kg = -2;
  EXPECT_INPUT_ERROR(PhysicsWorld({}, {heavy}, Hp3j()),
                     "physics world: debris \"debris_3\": mass_kg (-2) should be positive");
  PhysicsWorld world({}, {}, Hp3j());
  EXPECT_INPUT_ERROR(world.ArmContacts({Eigen::Isometry3d::Identity()}),
                     "arm contacts: 1 link poses given, robot \"motoman_hp3j\" has 8 links");
  EXPECT_INPUT_ERROR(world.Advance(ArmFarAway(), -1), "advance: duration_s (-1) should be finite and not negative");
}

}  // namespace
}  // namespace halfdr::sim
