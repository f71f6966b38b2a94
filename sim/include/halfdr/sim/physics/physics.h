#pragma once

// Rigid-body physics for the simulator (Bullet): debris scattered and settled on the
// floor, and the arm as a kinematic body that reports where it would hit debris or the
// board, or pushes debris that then moves.
//
// Frames follow halfdr/camera.h: W is the world (REP-103, z up, metres) with the floor the
// plane z = 0. A body's pose X_WO is the pose of its center (a cuboid's centroid) in W.
//
// Determinism: one Bullet world per object, bodies added in the order given, a fixed
// internal step (kPhysicsStep_s) and no threads, so the same inputs give the same poses
// bit for bit on the same machine.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "halfdr/robot/robot_model.h"

namespace halfdr::sim {

inline constexpr double kPhysicsStep_s = 1.0 / 240.0;

// A box that never moves (the board, a shelf).
struct StaticBox {
  std::string name;
  Eigen::Vector3d size_m = Eigen::Vector3d::Ones();  // full edge lengths along its axes
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
};

// A loose cuboid (a debris block).
struct Cuboid {
  std::string name;
  Eigen::Vector3d size_m = Eigen::Vector3d(0.2, 0.2, 0.1);
  double mass_kg = 2.0;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
};

// Where and how to drop debris before it settles.
struct ScatterSpec {
  int count = 0;
  Eigen::Vector3d size_m = Eigen::Vector3d(0.2, 0.2, 0.1);
  double mass_kg = 2.0;
  // Drop area on the floor: centers are drawn uniformly in [min, max] (x, y in metres).
  Eigen::Vector2d region_min_m = Eigen::Vector2d(0.3, -0.2);
  Eigen::Vector2d region_max_m = Eigen::Vector2d(0.5, 0.2);
  double drop_height_m = 0.3;  // lowest drop height of a block's center above the floor
  std::uint64_t seed = 1;
  double max_settle_time_s = 10.0;  // simulated seconds before giving up on settling
};

// Drops spec.count cuboids from seeded poses (random yaw and a small tilt, one above the
// other so that they do not start interpenetrating) onto the floor among the static boxes
// and lets them come to rest. Returns them with their settled poses, named debris_0,
// debris_1, ... Throws InputError when the spec is invalid (count < 0, size or mass not
// positive, an empty region).
std::vector<Cuboid> ScatterDebris(const ScatterSpec& spec, const std::vector<StaticBox>& statics);

// Where an arm link touches (or penetrates) another body.
struct ArmContact {
  std::string arm_link;
  std::string body;          // a StaticBox or Cuboid name, or "floor"
  double penetration_m = 0;  // positive when the shapes overlap
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
};

// The floor, static boxes and debris, with the robot's links as kinematic convex hulls of
// their meshes.
class PhysicsWorld {
 public:
  PhysicsWorld(const std::vector<StaticBox>& statics, const std::vector<Cuboid>& debris,
               const RobotModel& robot);
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  // Places the arm links at X_WL (indexed like robot.links()) without moving anything else
  // and returns the contacts deeper than min_penetration_m between arm links and other
  // bodies (arm links touching each other and the robot's base on the floor are not
  // reported), deepest first for each pair, one entry per (link, body) pair.
  std::vector<ArmContact> ArmContacts(const std::vector<Eigen::Isometry3d>& X_WL,
                                      double min_penetration_m = 0.002);

  // Moves the arm as a kinematic body from its current pose to X_WL over duration_s
  // (interpolated per internal step) while the debris responds; the arm pushes debris.
  void Advance(const std::vector<Eigen::Isometry3d>& X_WL, double duration_s);

  // Current debris poses, in the order given to the constructor.
  std::vector<Cuboid> Debris() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace halfdr::sim
