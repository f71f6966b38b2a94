#include "bullet_world.h"

#include <algorithm>
#include <cmath>

#include "halfdr/common/limits.h"
#include "halfdr/common/random.h"
#include "halfdr/geometry/pose.h"

namespace halfdr::sim {
namespace {

// Drop poses: a small tilt so the blocks do not land perfectly flat (which never happens),
// and a gap between a released block's bounding sphere and whatever lies below it.
constexpr double kMaxDropTilt_rad = DegToRad(5.0);
constexpr double kDropGap_m = 0.01;
// Blocks are released one at a time, this long apart (see ScatterDebris).
constexpr double kReleaseInterval_s = 0.25;

void CheckScatterSpec(const ScatterSpec& spec, const std::vector<StaticBox>& statics) {
  const std::string what = "debris scatter: ";
  ProblemList problems;
  if (spec.count < 0 || spec.count > limits::kMaxDebris) {
    problems.Add(what + "count (" + std::to_string(spec.count) + ") should be in [0, " + std::to_string(limits::kMaxDebris) +
                 "] (the most debris a scene holds; docs/formats.md, \"Limits\")");
  }
  CheckSize(what, spec.size_m, problems);
  CheckPositive(what, "mass_kg", spec.mass_kg, problems);
  for (const auto& [field, corner] : {std::pair{"region_min_m", &spec.region_min_m}, {"region_max_m", &spec.region_max_m}}) {
    if (!corner->allFinite()) problems.Add(what + field + " " + FormatVector(*corner) + " should be finite");
  }
  if (spec.region_min_m.allFinite() && spec.region_max_m.allFinite() &&
      (spec.region_min_m.array() > spec.region_max_m.array()).any()) {
    problems.Add(what + "region_min_m " + FormatVector(spec.region_min_m) + " should not exceed region_max_m " +
                 FormatVector(spec.region_max_m));
  }
  if (!std::isfinite(spec.drop_height_m)) {
    problems.Add(what + "drop_height_m (" + FormatNumber(spec.drop_height_m) + ") should be finite");
  } else if (spec.drop_height_m < 0) {
    problems.Add(what + "drop_height_m (" + FormatNumber(spec.drop_height_m) + ") should not be negative");
  }
  CheckPositive(what, "max_settle_time_s", spec.max_settle_time_s, problems);
  CheckStaticBoxes(what, statics, problems);
  problems.ThrowIfAny();
}

// The height of a block's center when it is released at p_W (x, y): the requested one, or
// higher so that its bounding sphere clears the floor and everything already there (static
// boxes, blocks released before it).
double ReleaseHeight_m(btDiscreteDynamicsWorld& world, const Eigen::Vector2d& p_W, double drop_height_m,
                       double radius_m) {
  double height_m = std::max(drop_height_m, radius_m + kDropGap_m);
  const btCollisionObjectArray& objects = world.getCollisionObjectArray();
  for (int i = 0; i < objects.size(); ++i) {
    if (objects[i]->getCollisionShape()->getShapeType() == STATIC_PLANE_PROXYTYPE) continue;
    btVector3 min_W, max_W;
    objects[i]->getCollisionShape()->getAabb(objects[i]->getWorldTransform(), min_W, max_W);
    const bool under = min_W.x() <= p_W.x() + radius_m && max_W.x() >= p_W.x() - radius_m &&
                       min_W.y() <= p_W.y() + radius_m && max_W.y() >= p_W.y() - radius_m;
    if (under) height_m = std::max(height_m, max_W.z() + radius_m + kDropGap_m);
  }
  return height_m;
}

}  // namespace

std::vector<Cuboid> ScatterDebris(const ScatterSpec& spec, const std::vector<StaticBox>& statics) {
  CheckScatterSpec(spec, statics);
  if (spec.count == 0) return {};

  BulletWorld world;
  world.AddFloor();
  for (const StaticBox& box : statics) world.AddStaticBox(box);

  // The blocks are released one after the other from about the same height, as if tipped
  // out of a bucket: released all at once from a stack they would land ever faster and
  // scatter far beyond the region.
  const double radius_m = spec.size_m.norm() / 2;
  const auto release_steps = static_cast<long>(std::lround(kReleaseInterval_s / kPhysicsStep_s));
  Random random(spec.seed, RandomPurpose::kDebrisScatter);

  std::vector<Cuboid> debris(static_cast<std::size_t>(spec.count));
  std::vector<btRigidBody*> bodies;
  for (int i = 0; i < spec.count; ++i) {
    Cuboid& cuboid = debris[i];
    cuboid.name = "debris_" + std::to_string(i);
    cuboid.size_m = spec.size_m;
    cuboid.mass_kg = spec.mass_kg;
    // One draw per statement: the order of evaluation of function arguments is unspecified,
    // and the draws must come in a fixed order for the poses to repeat.
    const double x = random.Uniform(spec.region_min_m.x(), spec.region_max_m.x());
    const double y = random.Uniform(spec.region_min_m.y(), spec.region_max_m.y());
    const double yaw = random.Uniform(-kPi, kPi);
    const double tilt_axis = random.Uniform(-kPi, kPi);
    const double tilt = random.Uniform(0, kMaxDropTilt_rad);
    const double z = ReleaseHeight_m(world.world(), Eigen::Vector2d(x, y), spec.drop_height_m, radius_m);
    cuboid.X_WO = Eigen::Isometry3d::Identity();
    cuboid.X_WO.translation() = Eigen::Vector3d(x, y, z);
    cuboid.X_WO.linear() =
        (Eigen::AngleAxisd(tilt, Eigen::Vector3d(std::cos(tilt_axis), std::sin(tilt_axis), 0)) *
         Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()))
            .toRotationMatrix();
    bodies.push_back(world.AddCuboid(cuboid));
    if (i + 1 < spec.count) {
      for (long step = 0; step < release_steps; ++step) world.Step();
    }
  }

  const auto max_steps = static_cast<long>(std::ceil(spec.max_settle_time_s / kPhysicsStep_s));
  for (long step = 0; step < max_steps; ++step) {
    world.Step();
    if (std::none_of(bodies.begin(), bodies.end(), [](const btRigidBody* b) { return b->isActive(); })) break;
  }
  for (std::size_t i = 0; i < debris.size(); ++i) debris[i].X_WO = FromBullet(bodies[i]->getWorldTransform());
  return debris;
}

}  // namespace halfdr::sim
