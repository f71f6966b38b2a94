#include "halfdr/sim/physics/physics.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "bullet_world.h"
#include "halfdr/common/error.h"

namespace halfdr::sim {
namespace {

// PhysicsWorld's first body (see PhysicsWorld::Impl::body_names_).
constexpr int kFloorBody = 0;

// The deepest point per other body that one arm link touches.
struct DeepestContacts : btCollisionWorld::ContactResultCallback {
  struct Deepest {
    double distance_m;
    Eigen::Vector3d p_W;
  };

  DeepestContacts(const btCollisionObject* link_body, std::size_t num_bodies) : link_(link_body), deepest_(num_bodies) {
    m_collisionFilterGroup = kArmGroup;
    m_collisionFilterMask = kArmQueryMask;
  }

  btScalar addSingleResult(btManifoldPoint& point, const btCollisionObjectWrapper* object0, int, int,
                           const btCollisionObjectWrapper* object1, int, int) override {
    const btCollisionObject* other =
        object0->getCollisionObject() == link_ ? object1->getCollisionObject() : object0->getCollisionObject();
    const int body = other->getUserIndex();
    if (body < 0 || body >= static_cast<int>(deepest_.size())) return 0;
    const double distance_m = point.getDistance();
    std::optional<Deepest>& best = deepest_[body];
    if (!best || distance_m < best->distance_m) {
      // Midway between the two surfaces: the same point whichever body Bullet calls A.
      best = Deepest{distance_m, FromBullet((point.getPositionWorldOnA() + point.getPositionWorldOnB()) / 2)};
    }
    return 0;
  }

  const btCollisionObject* link_;
  std::vector<std::optional<Deepest>> deepest_;  // indexed by body (PhysicsWorld::Impl::body_names_)
};

}  // namespace

struct PhysicsWorld::Impl {
  BulletWorld world_;
  // Bodies other than the arm, in report order: the floor, the static boxes, the debris.
  std::vector<std::string> body_names_;
  std::vector<btRigidBody*> debris_bodies_;
  std::vector<Cuboid> debris_;
  std::string robot_name_;
  int root_link_ = -1;
  std::vector<std::string> link_names_;
  std::vector<btRigidBody*> link_bodies_;  // nullptr for links without a mesh
  std::vector<Eigen::Isometry3d> X_WL_;    // the arm's pose, once placed
  bool arm_placed_ = false;

  void CheckLinkPoses(const std::string& what, const std::vector<Eigen::Isometry3d>& poses) const {
    ProblemList problems;
    if (poses.size() != link_names_.size()) {
      problems.Add(what + ": " + std::to_string(poses.size()) + " link poses given, robot \"" + robot_name_ +
                   "\" has " + std::to_string(link_names_.size()) + " links");
    } else {
      for (std::size_t i = 0; i < poses.size(); ++i) {
        if (!poses[i].matrix().allFinite()) {
          problems.Add(what + ": link \"" + link_names_[i] + "\": X_WL has entries that are not finite");
        }
      }
    }
    problems.ThrowIfAny();
  }

  // Moves the arm without sweeping it: the links keep no velocity from the jump, so the next
  // step does not bat debris away (debris left overlapping a link is only pushed out of it
  // by Bullet's penetration recovery).
  void PlaceArm(const std::vector<Eigen::Isometry3d>& poses) {
    X_WL_ = poses;
    for (std::size_t i = 0; i < link_bodies_.size(); ++i) {
      btRigidBody* body = link_bodies_[i];
      if (body == nullptr) continue;
      const btTransform X = ToBullet(poses[i]);
      body->getMotionState()->setWorldTransform(X);
      body->setWorldTransform(X);
      body->setInterpolationWorldTransform(X);
      body->setLinearVelocity(btVector3(0, 0, 0));
      body->setAngularVelocity(btVector3(0, 0, 0));
      body->setInterpolationLinearVelocity(btVector3(0, 0, 0));
      body->setInterpolationAngularVelocity(btVector3(0, 0, 0));
      // Links join the world only once they have a pose; until then they are nowhere.
      if (!arm_placed_) {
        world_.AddArmLink(body);
      } else {
        world_.world().updateSingleAabb(body);
      }
    }
    arm_placed_ = true;
  }
};

PhysicsWorld::PhysicsWorld(const std::vector<StaticBox>& statics, const std::vector<Cuboid>& debris,
                           const RobotModel& robot)
    : impl_(std::make_unique<Impl>()) {
  const std::string what = "physics world: ";
  ProblemList problems;
  CheckStaticBoxes(what, statics, problems);
  for (const Cuboid& cuboid : debris) {
    const std::string prefix = what + "debris \"" + cuboid.name + "\": ";
    CheckSize(prefix, cuboid.size_m, problems);
    CheckPositive(prefix, "mass_kg", cuboid.mass_kg, problems);
    CheckPose(prefix, cuboid.X_WO, problems);
  }
  for (const Link& link : robot.links()) {
    const bool finite = std::all_of(link.mesh.vertices.begin(), link.mesh.vertices.end(),
                                    [](const Eigen::Vector3f& p) { return p.allFinite(); });
    if (!finite) problems.Add(what + "link \"" + link.name + "\": mesh has vertices that are not finite");
  }
  problems.ThrowIfAny();

  Impl& impl = *impl_;
  impl.world_.AddFloor()->setUserIndex(static_cast<int>(impl.body_names_.size()));
  impl.body_names_.push_back("floor");
  for (const StaticBox& box : statics) {
    impl.world_.AddStaticBox(box)->setUserIndex(static_cast<int>(impl.body_names_.size()));
    impl.body_names_.push_back(box.name);
  }
  for (const Cuboid& cuboid : debris) {
    btRigidBody* body = impl.world_.AddCuboid(cuboid);
    // Debris at rest (as ScatterDebris leaves it) falls asleep after the first step instead
    // of after Bullet's deactivation time, so a settled scene stays still (it moves in that
    // step by float rounding only, and leaning blocks do not creep) until the arm touches
    // it; a block in the air gains speed in that step and stays awake.
    body->setDeactivationTime(gDeactivationTime);
    body->setUserIndex(static_cast<int>(impl.body_names_.size()));
    impl.body_names_.push_back(cuboid.name);
    impl.debris_bodies_.push_back(body);
  }
  impl.debris_ = debris;

  impl.robot_name_ = robot.name();
  for (std::size_t i = 0; i < robot.links().size(); ++i) {
    const Link& link = robot.links()[i];
    if (link.parent_joint < 0) impl.root_link_ = static_cast<int>(i);
    impl.link_names_.push_back(link.name);
    btRigidBody* body = impl.world_.MakeArmLink(link.mesh);
    if (body != nullptr) body->setUserIndex(-1);
    impl.link_bodies_.push_back(body);
  }
}

PhysicsWorld::~PhysicsWorld() = default;

std::vector<ArmContact> PhysicsWorld::ArmContacts(const std::vector<Eigen::Isometry3d>& X_WL,
                                                  double min_penetration_m) {
  Impl& impl = *impl_;
  impl.CheckLinkPoses("arm contacts", X_WL);
  if (!std::isfinite(min_penetration_m)) {
    throw InputError("arm contacts: min_penetration_m (" + FormatNumber(min_penetration_m) + ") should be finite");
  }
  impl.PlaceArm(X_WL);

  std::vector<ArmContact> contacts;
  for (std::size_t link = 0; link < impl.link_bodies_.size(); ++link) {
    btRigidBody* body = impl.link_bodies_[link];
    if (body == nullptr) continue;
    DeepestContacts result(body, impl.body_names_.size());
    impl.world_.world().contactTest(body, result);
    for (std::size_t other = 0; other < result.deepest_.size(); ++other) {
      const auto& deepest = result.deepest_[other];
      if (!deepest) continue;
      // The base stands on the floor.
      if (static_cast<int>(link) == impl.root_link_ && static_cast<int>(other) == kFloorBody) continue;
      const double penetration_m = -deepest->distance_m;
      if (penetration_m <= min_penetration_m) continue;
      contacts.push_back(ArmContact{impl.link_names_[link], impl.body_names_[other], penetration_m, deepest->p_W});
    }
  }
  return contacts;
}

void PhysicsWorld::Advance(const std::vector<Eigen::Isometry3d>& X_WL, double duration_s) {
  Impl& impl = *impl_;
  impl.CheckLinkPoses("advance", X_WL);
  if (!std::isfinite(duration_s) || duration_s < 0) {
    throw InputError("advance: duration_s (" + FormatNumber(duration_s) + ") should be finite and not negative");
  }
  // An arm that was never placed has no pose to move from: it appears at X_WL.
  if (!impl.arm_placed_) impl.PlaceArm(X_WL);
  const long steps = std::lround(duration_s / kPhysicsStep_s);
  if (steps == 0) {
    impl.PlaceArm(X_WL);
    return;
  }

  const std::vector<Eigen::Isometry3d> start = impl.X_WL_;
  std::vector<Eigen::Quaterniond> q_start, q_end;
  for (std::size_t i = 0; i < X_WL.size(); ++i) {
    q_start.emplace_back(start[i].linear());
    q_end.emplace_back(X_WL[i].linear());
  }
  for (long step = 1; step <= steps; ++step) {
    const double s = static_cast<double>(step) / static_cast<double>(steps);
    for (std::size_t i = 0; i < impl.link_bodies_.size(); ++i) {
      btRigidBody* body = impl.link_bodies_[i];
      if (body == nullptr) continue;
      Eigen::Isometry3d X = X_WL[i];
      if (step < steps) {
        X.linear() = q_start[i].slerp(s, q_end[i]).toRotationMatrix();
        X.translation() = start[i].translation() + s * (X_WL[i].translation() - start[i].translation());
      }
      // Bullet derives the link's velocity from the motion state's change over the step, and
      // that velocity is what pushes the debris.
      body->getMotionState()->setWorldTransform(ToBullet(X));
    }
    impl.world_.Step();
  }
  impl.X_WL_ = X_WL;
}

std::vector<Cuboid> PhysicsWorld::Debris() const {
  std::vector<Cuboid> debris = impl_->debris_;
  for (std::size_t i = 0; i < debris.size(); ++i) {
    debris[i].X_WO = FromBullet(impl_->debris_bodies_[i]->getWorldTransform());
  }
  return debris;
}

}  // namespace halfdr::sim
