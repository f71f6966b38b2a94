#pragma once

// A robot arm model: a URDF (read with urdfdom), its link meshes (read with assimp) and
// forward kinematics (Eigen). Frames follow camera.h: W the world, B the robot's base
// frame (the URDF root link), link frames as the URDF defines them. Lengths in metres,
// revolute joint positions in radians, prismatic ones in metres.
//
// Mesh file names may be package://NAME/path (NAME is found as an ancestor directory of
// the URDF named NAME, or under a directory of ROS_PACKAGE_PATH), file:///absolute/path,
// or a path relative to the URDF's directory. The <mesh scale> attribute and the visual
// <origin> are applied when loading, so a link's mesh is in the link frame.
//
// Bad files throw InputError naming the file and what is wrong; joint positions that do
// not fit the model (count, NaN, limits) throw InputError naming the joint, the value and
// the limits.

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "halfdr/common/enum_names.h"
#include "halfdr/robot/triangle_mesh.h"

namespace halfdr {

enum class JointType { kRevolute, kContinuous, kPrismatic, kFixed };
// The names of the values (enum_names.h): ToString, parsing and the listed choices.
inline constexpr std::array<EnumName<JointType>, 4> kJointTypeNames{{
    {JointType::kRevolute, "revolute"},
    {JointType::kContinuous, "continuous"},
    {JointType::kPrismatic, "prismatic"},
    {JointType::kFixed, "fixed"},
}};
const char* ToString(JointType type);

struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;
  int child_link = -1;
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  // joint frame in the parent link
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();         // unit, in the joint frame
  double lower = 0;         // rad or m; -inf for continuous joints
  double upper = 0;         // rad or m; +inf for continuous joints
  double max_velocity = 0;  // rad/s or m/s, 0 when the URDF gives none
  int position_index = -1;  // index into the joint-position vector; -1 for fixed joints
};

struct Link {
  std::string name;
  int parent_joint = -1;  // -1 for the root
  TriangleMesh mesh;      // all visuals, in the link frame
};

class RobotModel {
 public:
  // Reads a URDF and its meshes. Throws InputError on any problem.
  static RobotModel Load(const std::filesystem::path& urdf_path);

  const std::string& name() const { return name_; }
  const std::filesystem::path& urdf_path() const { return urdf_path_; }
  const std::vector<Link>& links() const { return links_; }
  // All joints, parents before children (the order forward kinematics walks).
  const std::vector<Joint>& joints() const { return joints_; }
  // The joint that q[i] drives.
  const Joint& position_joint(int i) const { return joints_[actuated_[i]]; }
  int num_positions() const { return static_cast<int>(actuated_.size()); }
  std::vector<std::string> position_names() const;
  // -1 when absent.
  int LinkIndex(const std::string& name) const;
  int JointIndex(const std::string& name) const;

  // Throws InputError naming every joint whose position is NaN or beyond its limits, or
  // the count when q has the wrong size. `what` prefixes the message (e.g. "orbit.yaml: t =
  // 1.2 s").
  void CheckPositions(const Eigen::VectorXd& q, const std::string& what = "joint positions") const;

  // X_WL for every link, indexed like links(), for joint positions q (checked) and the
  // base pose X_WB.
  std::vector<Eigen::Isometry3d> ForwardKinematics(
      const Eigen::VectorXd& q, const Eigen::Isometry3d& X_WB = Eigen::Isometry3d::Identity()) const;
  // The same without checking q: for inner loops that checked it once.
  std::vector<Eigen::Isometry3d> ForwardKinematicsUnchecked(
      const Eigen::VectorXd& q, const Eigen::Isometry3d& X_WB = Eigen::Isometry3d::Identity()) const;

  // The meshes of all links posed in the world, in one mesh.
  TriangleMesh PosedMesh(const std::vector<Eigen::Isometry3d>& X_WL) const;
  std::size_t num_triangles() const;

 private:
  std::string name_;
  std::filesystem::path urdf_path_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<int> actuated_;  // indices into joints_, in the order of q
};

}  // namespace halfdr
