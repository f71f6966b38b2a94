#include "bullet_world.h"

#include <algorithm>
#include <cmath>

namespace halfdr::sim {
namespace {

constexpr double kGravity_mps2 = 9.81;

// Bullet multiplies the coefficients of the two bodies in a contact, so every body carries
// the square root of the pair value: friction 0.7 (wood or concrete on a dry floor) and
// restitution 0.1 (rubble barely bounces).
constexpr double kPairFriction = 0.7;
constexpr double kPairRestitution = 0.1;

// A block falls asleep after resting below both speeds for Bullet's deactivation time (2 s).
// Bullet's defaults (0.8 m/s, 1 rad/s) would freeze a block that is still sliding or slowly
// tipping over. Much lower ones keep a heap awake long after it has come to rest, because
// Bullet lets leaning blocks creep at a few millimetres per second.
constexpr double kSleepSpeed_mps = 0.02;
constexpr double kSleepSpin_radps = 0.1;

}  // namespace

std::string FormatVector(const Eigen::VectorXd& v) {
  std::string text = "(";
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (i > 0) text += ", ";
    text += FormatNumber(v[i]);
  }
  return text + ")";
}

void CheckSize(const std::string& what, const Eigen::Vector3d& size_m, ProblemList& problems) {
  if (!size_m.allFinite()) {
    problems.Add(what + "size_m " + FormatVector(size_m) + " should be finite");
  } else if ((size_m.array() <= 0).any()) {
    problems.Add(what + "size_m " + FormatVector(size_m) + " should be positive");
  }
}

void CheckPositive(const std::string& what, const std::string& field, double value, ProblemList& problems) {
  if (!std::isfinite(value)) {
    problems.Add(what + field + " (" + FormatNumber(value) + ") should be finite");
  } else if (value <= 0) {
    problems.Add(what + field + " (" + FormatNumber(value) + ") should be positive");
  }
}

void CheckPose(const std::string& what, const Eigen::Isometry3d& X, ProblemList& problems) {
  if (!X.matrix().allFinite()) problems.Add(what + "X_WO has entries that are not finite");
}

void CheckStaticBoxes(const std::string& what, const std::vector<StaticBox>& statics, ProblemList& problems) {
  for (const StaticBox& box : statics) {
    const std::string prefix = what + "static box \"" + box.name + "\": ";
    CheckSize(prefix, box.size_m, problems);
    CheckPose(prefix, box.X_WO, problems);
  }
}

BulletWorld::BulletWorld()
    : dispatcher_(&configuration_), world_(&dispatcher_, &broadphase_, &solver_, &configuration_) {
  // The floor plane gives a box one new contact point per step by default: a block set
  // down flat then creeps sideways (0.16 mm/s, measured) while its manifold fills up.
  // Perturbed queries find all corners of a face at once.
  configuration_.setPlaneConvexMultipointIterations(3, 3);
  world_.setGravity(btVector3(0, 0, static_cast<btScalar>(-kGravity_mps2)));
}

BulletWorld::~BulletWorld() {
  for (auto body = bodies_.rbegin(); body != bodies_.rend(); ++body) {
    if ((*body)->isInWorld()) world_.removeRigidBody(body->get());
  }
}

btRigidBody* BulletWorld::AddFloor() {
  auto& shape = Own(std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), btScalar(0)));
  btRigidBody* body = MakeBody(shape, 0, btTransform::getIdentity(), nullptr);
  world_.addRigidBody(body, kFixedGroup, kFixedMask);
  return body;
}

btRigidBody* BulletWorld::AddStaticBox(const StaticBox& box) {
  btRigidBody* body = MakeBody(BoxShape(box.size_m), 0, ToBullet(box.X_WO), nullptr);
  world_.addRigidBody(body, kFixedGroup, kFixedMask);
  return body;
}

btRigidBody* BulletWorld::AddCuboid(const Cuboid& cuboid) {
  btRigidBody* body = MakeBody(BoxShape(cuboid.size_m), cuboid.mass_kg, ToBullet(cuboid.X_WO), nullptr);
  body->setSleepingThresholds(static_cast<btScalar>(kSleepSpeed_mps), static_cast<btScalar>(kSleepSpin_radps));
  world_.addRigidBody(body, kDebrisGroup, kDebrisMask);
  return body;
}

btCollisionShape& BulletWorld::BoxShape(const Eigen::Vector3d& size_m) {
  auto shape = std::make_unique<btBoxShape>(ToBullet(Eigen::Vector3d(size_m / 2)));
  // btBoxShape keeps its outer size when the margin changes; a thin plate gets a thinner
  // margin so its core does not vanish.
  shape->setMargin(static_cast<btScalar>(std::min(kMargin_m, size_m.minCoeff() / 8)));
  return Own(std::move(shape));
}

btRigidBody* BulletWorld::MakeBody(btCollisionShape& shape, double mass_kg, const btTransform& X_WO,
                                   btMotionState* motion_state) {
  btVector3 inertia(0, 0, 0);
  if (mass_kg > 0) shape.calculateLocalInertia(static_cast<btScalar>(mass_kg), inertia);
  btRigidBody::btRigidBodyConstructionInfo info(static_cast<btScalar>(mass_kg), motion_state, &shape, inertia);
  info.m_startWorldTransform = X_WO;
  info.m_friction = static_cast<btScalar>(std::sqrt(kPairFriction));
  info.m_restitution = static_cast<btScalar>(std::sqrt(kPairRestitution));
  bodies_.push_back(std::make_unique<btRigidBody>(info));
  return bodies_.back().get();
}

}  // namespace halfdr::sim
