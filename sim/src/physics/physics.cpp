#include "halfdr/sim/physics/physics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <optional>

#include <LinearMath/btConvexHullComputer.h>
#include <btBulletDynamicsCommon.h>

#include "halfdr/common/random.h"
#include "halfdr/common/error.h"
#include "halfdr/geometry/pose.h"

namespace halfdr::sim {
namespace {

constexpr double kGravity_mps2 = 9.81;

// Bullet multiplies the coefficients of the two bodies in a contact, so every body carries
// the square root of the pair value: friction 0.7 (wood or concrete on a dry floor) and
// restitution 0.1 (rubble barely bounces).
constexpr double kPairFriction = 0.7;
constexpr double kPairRestitution = 0.1;

// Bullet keeps convex shapes this far apart (a box's margin lies inside its given size, a
// hull's is added outside, see BulletWorld::MakeArmLink). Larger margins round the corners visibly; much
// smaller ones make the narrow phase less robust.
constexpr double kMargin_m = 0.002;

// A block falls asleep after resting below both speeds for Bullet's deactivation time (2 s).
// Bullet's defaults (0.8 m/s, 1 rad/s) would freeze a block that is still sliding or slowly
// tipping over. Much lower ones keep a heap awake long after it has come to rest, because
// Bullet lets leaning blocks creep at a few millimetres per second.
constexpr double kSleepSpeed_mps = 0.02;
constexpr double kSleepSpin_radps = 0.1;

// Drop poses: a small tilt so the blocks do not land perfectly flat (which never happens),
// and a gap between a released block's bounding sphere and whatever lies below it.
constexpr double kMaxDropTilt_rad = DegToRad(5.0);
constexpr double kDropGap_m = 0.01;
// Blocks are released one at a time, this long apart (see ScatterDebris).
constexpr double kReleaseInterval_s = 0.25;

// Collision groups. The arm links do not pair with the fixed bodies or with each other in the
// dynamics broadphase (two bodies of infinite mass exchange no impulse, so those pairs would
// only cost time); ArmContacts queries them with its own filter (kArmQueryMask).
constexpr int kDebrisGroup = btBroadphaseProxy::DefaultFilter;
constexpr int kFixedGroup = btBroadphaseProxy::StaticFilter;
constexpr int kArmGroup = btBroadphaseProxy::KinematicFilter;
constexpr int kDebrisMask = btBroadphaseProxy::AllFilter;
constexpr int kFixedMask = kDebrisGroup | kArmGroup;
constexpr int kArmMask = kDebrisGroup;
constexpr int kArmQueryMask = kDebrisGroup | kFixedGroup;
// PhysicsWorld's first body (see PhysicsWorld::Impl::body_names_).
constexpr int kFloorBody = 0;

btVector3 ToBullet(const Eigen::Vector3d& v) {
  return btVector3(static_cast<btScalar>(v.x()), static_cast<btScalar>(v.y()), static_cast<btScalar>(v.z()));
}

Eigen::Vector3d FromBullet(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

btTransform ToBullet(const Eigen::Isometry3d& X) {
  // Through a normalized quaternion so that Bullet gets an orthonormal basis in floats.
  const Eigen::Quaterniond q = Eigen::Quaterniond(X.linear()).normalized();
  return btTransform(btQuaternion(static_cast<btScalar>(q.x()), static_cast<btScalar>(q.y()),
                                  static_cast<btScalar>(q.z()), static_cast<btScalar>(q.w())),
                     ToBullet(Eigen::Vector3d(X.translation())));
}

Eigen::Isometry3d FromBullet(const btTransform& X) {
  // Bullet works in floats: renormalizing in double gives a rotation orthonormal to double
  // precision instead of to 1e-7.
  const btQuaternion q = X.getRotation();
  Eigen::Isometry3d result = Eigen::Isometry3d::Identity();
  result.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized().toRotationMatrix();
  result.translation() = FromBullet(X.getOrigin());
  return result;
}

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

// The connected pieces of a mesh, each as the positions of its vertices, in the order of
// their first vertex. The link meshes are unions of closed boxes and cylinders
// (robots/hp3j/README.md), so hulling each piece keeps the arm's concave outline, such as
// the gap between the gripper's open fingers, which one hull of the whole link would fill.
// Vertices are joined by exact position: STL files repeat a corner once per facet (and
// assimp keeps facets with different normals apart), while the copies of a corner agree bit
// for bit. A mesh whose copies do not agree only falls into more, smaller hulls.
std::vector<std::vector<Eigen::Vector3f>> ConnectedPieces(const TriangleMesh& mesh) {
  std::map<std::array<float, 3>, int> index_of_position;
  std::vector<int> joined(mesh.vertices.size());
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    const Eigen::Vector3f& p = mesh.vertices[v];
    joined[v] = index_of_position.try_emplace({p.x(), p.y(), p.z()}, static_cast<int>(v)).first->second;
  }
  std::vector<int> parent(mesh.vertices.size());
  std::iota(parent.begin(), parent.end(), 0);
  const auto root = [&parent](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  std::vector<bool> used(mesh.vertices.size(), false);
  for (const Eigen::Vector3i& triangle : mesh.triangles) {
    for (int corner = 0; corner < 3; ++corner) {
      used[joined[triangle[corner]]] = true;
      const int a = root(joined[triangle[0]]);
      const int b = root(joined[triangle[corner]]);
      parent[std::max(a, b)] = std::min(a, b);
    }
  }
  std::vector<std::vector<Eigen::Vector3f>> pieces;
  std::vector<int> piece_of_root(mesh.vertices.size(), -1);
  for (int v = 0; v < static_cast<int>(mesh.vertices.size()); ++v) {
    if (!used[v]) continue;
    const int r = root(v);
    if (piece_of_root[r] < 0) {
      piece_of_root[r] = static_cast<int>(pieces.size());
      pieces.emplace_back();
    }
    pieces[piece_of_root[r]].push_back(mesh.vertices[v]);
  }
  return pieces;
}

// One Bullet world with its bodies. Members are declared in the order Bullet needs them
// built; bodies are taken out of the world before anything is destroyed.
class BulletWorld {
 public:
  BulletWorld() : dispatcher_(&configuration_), world_(&dispatcher_, &broadphase_, &solver_, &configuration_) {
    // The floor plane gives a box one new contact point per step by default: a block set
    // down flat then creeps sideways (0.16 mm/s, measured) while its manifold fills up.
    // Perturbed queries find all corners of a face at once.
    configuration_.setPlaneConvexMultipointIterations(3, 3);
    world_.setGravity(btVector3(0, 0, static_cast<btScalar>(-kGravity_mps2)));
  }

  ~BulletWorld() {
    for (auto body = bodies_.rbegin(); body != bodies_.rend(); ++body) {
      if ((*body)->isInWorld()) world_.removeRigidBody(body->get());
    }
  }

  BulletWorld(const BulletWorld&) = delete;
  BulletWorld& operator=(const BulletWorld&) = delete;

  btRigidBody* AddFloor() {
    auto& shape = Own(std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), btScalar(0)));
    btRigidBody* body = MakeBody(shape, 0, btTransform::getIdentity(), nullptr);
    world_.addRigidBody(body, kFixedGroup, kFixedMask);
    return body;
  }

  btRigidBody* AddStaticBox(const StaticBox& box) {
    btRigidBody* body = MakeBody(BoxShape(box.size_m), 0, ToBullet(box.X_WO), nullptr);
    world_.addRigidBody(body, kFixedGroup, kFixedMask);
    return body;
  }

  btRigidBody* AddCuboid(const Cuboid& cuboid) {
    btRigidBody* body = MakeBody(BoxShape(cuboid.size_m), cuboid.mass_kg, ToBullet(cuboid.X_WO), nullptr);
    body->setSleepingThresholds(static_cast<btScalar>(kSleepSpeed_mps), static_cast<btScalar>(kSleepSpin_radps));
    world_.addRigidBody(body, kDebrisGroup, kDebrisMask);
    return body;
  }

  // A kinematic body for a link mesh, not yet in the world (see PhysicsWorld::Impl::PlaceArm);
  // nullptr for an empty mesh.
  btRigidBody* MakeArmLink(const TriangleMesh& mesh) {
    auto compound = std::make_unique<btCompoundShape>();
    for (const std::vector<Eigen::Vector3f>& piece : ConnectedPieces(mesh)) {
      // Shrunk by the margin that Bullet then adds back, so that the collision surface is the
      // mesh's (with its edges rounded by the margin) and not a margin larger.
      const auto count = static_cast<int>(piece.size());
      btConvexHullComputer hull;
      btScalar margin_m = hull.compute(piece[0].data(), static_cast<int>(sizeof(Eigen::Vector3f)), count,
                                       static_cast<btScalar>(kMargin_m), btScalar(0.25));
      if (margin_m <= 0) {
        // A flat piece cannot shrink: it becomes a plate one margin thick on each side.
        margin_m = static_cast<btScalar>(kMargin_m);
        hull.compute(piece[0].data(), static_cast<int>(sizeof(Eigen::Vector3f)), count, 0, 0);
      }
      if (hull.vertices.size() < 3) continue;
      auto shape = std::make_unique<btConvexHullShape>(&hull.vertices[0].getX(), hull.vertices.size(),
                                                       static_cast<int>(sizeof(btVector3)));
      shape->setMargin(margin_m);
      compound->addChildShape(btTransform::getIdentity(), shape.get());
      Own(std::move(shape));
    }
    if (compound->getNumChildShapes() == 0) return nullptr;
    btCollisionShape& shape = Own(std::move(compound));
    motion_states_.push_back(std::make_unique<btDefaultMotionState>());
    btRigidBody* body = MakeBody(shape, 0, btTransform::getIdentity(), motion_states_.back().get());
    body->setCollisionFlags(body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    body->setActivationState(DISABLE_DEACTIVATION);
    return body;
  }

  void AddArmLink(btRigidBody* body) { world_.addRigidBody(body, kArmGroup, kArmMask); }

  void Step() { world_.stepSimulation(static_cast<btScalar>(kPhysicsStep_s), 0); }

  btDiscreteDynamicsWorld& world() { return world_; }

 private:
  template <typename Shape>
  Shape& Own(std::unique_ptr<Shape> shape) {
    Shape& result = *shape;
    shapes_.push_back(std::move(shape));
    return result;
  }

  btCollisionShape& BoxShape(const Eigen::Vector3d& size_m) {
    auto shape = std::make_unique<btBoxShape>(ToBullet(Eigen::Vector3d(size_m / 2)));
    // btBoxShape keeps its outer size when the margin changes; a thin plate gets a thinner
    // margin so its core does not vanish.
    shape->setMargin(static_cast<btScalar>(std::min(kMargin_m, size_m.minCoeff() / 8)));
    return Own(std::move(shape));
  }

  btRigidBody* MakeBody(btCollisionShape& shape, double mass_kg, const btTransform& X_WO,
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

  btDefaultCollisionConfiguration configuration_;
  btCollisionDispatcher dispatcher_;
  btDbvtBroadphase broadphase_;
  btSequentialImpulseConstraintSolver solver_;
  btDiscreteDynamicsWorld world_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btDefaultMotionState>> motion_states_;
  std::vector<std::unique_ptr<btRigidBody>> bodies_;
};

void CheckScatterSpec(const ScatterSpec& spec, const std::vector<StaticBox>& statics) {
  const std::string what = "debris scatter: ";
  ProblemList problems;
  if (spec.count < 0) problems.Add(what + "count (" + std::to_string(spec.count) + ") should not be negative");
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

namespace {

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
