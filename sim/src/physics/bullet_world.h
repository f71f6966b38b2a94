#pragma once

// Bullet behind physics.h: the world that settles debris (debris_scatter.cpp) and the one
// the arm moves in (physics_world.cpp), the conversions between Eigen and Bullet, and the
// checks of the bodies given to either. Private to sim/.
//
// Frames and units follow physics.h; Bullet works in floats (btScalar).

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <btBulletDynamicsCommon.h>

#include "halfdr/common/error.h"
#include "halfdr/sim/physics/physics.h"

namespace halfdr::sim {

// Bullet keeps convex shapes this far apart (a box's margin lies inside its given size, a
// hull's is added outside, see BulletWorld::MakeArmLink). Larger margins round the corners visibly; much
// smaller ones make the narrow phase less robust.
inline constexpr double kMargin_m = 0.002;

// Collision groups. The arm links do not pair with the fixed bodies or with each other in the
// dynamics broadphase (two bodies of infinite mass exchange no impulse, so those pairs would
// only cost time); ArmContacts queries them with its own filter (kArmQueryMask).
inline constexpr int kDebrisGroup = btBroadphaseProxy::DefaultFilter;
inline constexpr int kFixedGroup = btBroadphaseProxy::StaticFilter;
inline constexpr int kArmGroup = btBroadphaseProxy::KinematicFilter;
inline constexpr int kDebrisMask = btBroadphaseProxy::AllFilter;
inline constexpr int kFixedMask = kDebrisGroup | kArmGroup;
inline constexpr int kArmMask = kDebrisGroup;
inline constexpr int kArmQueryMask = kDebrisGroup | kFixedGroup;

inline btVector3 ToBullet(const Eigen::Vector3d& v) {
  return btVector3(static_cast<btScalar>(v.x()), static_cast<btScalar>(v.y()), static_cast<btScalar>(v.z()));
}

inline Eigen::Vector3d FromBullet(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

inline btTransform ToBullet(const Eigen::Isometry3d& X) {
  // Through a normalized quaternion so that Bullet gets an orthonormal basis in floats.
  const Eigen::Quaterniond q = Eigen::Quaterniond(X.linear()).normalized();
  return btTransform(btQuaternion(static_cast<btScalar>(q.x()), static_cast<btScalar>(q.y()),
                                  static_cast<btScalar>(q.z()), static_cast<btScalar>(q.w())),
                     ToBullet(Eigen::Vector3d(X.translation())));
}

inline Eigen::Isometry3d FromBullet(const btTransform& X) {
  // Bullet works in floats: renormalizing in double gives a rotation orthonormal to double
  // precision instead of to 1e-7.
  const btQuaternion q = X.getRotation();
  Eigen::Isometry3d result = Eigen::Isometry3d::Identity();
  result.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized().toRotationMatrix();
  result.translation() = FromBullet(X.getOrigin());
  return result;
}

// Checks of the bodies given to ScatterDebris or PhysicsWorld; `what` prefixes each problem.
// "(x, y, z)", each number in its shortest form.
std::string FormatVector(const Eigen::VectorXd& v);
void CheckSize(const std::string& what, const Eigen::Vector3d& size_m, ProblemList& problems);
void CheckPositive(const std::string& what, const std::string& field, double value, ProblemList& problems);
void CheckPose(const std::string& what, const Eigen::Isometry3d& X, ProblemList& problems);
void CheckStaticBoxes(const std::string& what, const std::vector<StaticBox>& statics, ProblemList& problems);

// One Bullet world with its bodies. Members are declared in the order Bullet needs them
// built; bodies are taken out of the world before anything is destroyed.
class BulletWorld {
 public:
  BulletWorld();
  ~BulletWorld();
  BulletWorld(const BulletWorld&) = delete;
  BulletWorld& operator=(const BulletWorld&) = delete;

  btRigidBody* AddFloor();
  btRigidBody* AddStaticBox(const StaticBox& box);
  btRigidBody* AddCuboid(const Cuboid& cuboid);

  // A kinematic body for a link mesh, not yet in the world (see PhysicsWorld::Impl::PlaceArm);
  // nullptr for an empty mesh. In arm_links.cpp.
  btRigidBody* MakeArmLink(const TriangleMesh& mesh);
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

  btCollisionShape& BoxShape(const Eigen::Vector3d& size_m);
  btRigidBody* MakeBody(btCollisionShape& shape, double mass_kg, const btTransform& X_WO,
                        btMotionState* motion_state);

  btDefaultCollisionConfiguration configuration_;
  btCollisionDispatcher dispatcher_;
  btDbvtBroadphase broadphase_;
  btSequentialImpulseConstraintSolver solver_;
  btDiscreteDynamicsWorld world_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btDefaultMotionState>> motion_states_;
  std::vector<std::unique_ptr<btRigidBody>> bodies_;
};

}  // namespace halfdr::sim
