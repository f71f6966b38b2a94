#include "halfdr/robot/robot_model.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include "halfdr/common/error.h"
#include "halfdr/geometry/pose.h"

namespace halfdr {

namespace fs = std::filesystem;

void TriangleMesh::Append(const TriangleMesh& other, const Eigen::Isometry3d& X) {
  const int offset = static_cast<int>(vertices.size());
  const Eigen::Isometry3f Xf = X.cast<float>();
  vertices.reserve(vertices.size() + other.vertices.size());
  for (const Eigen::Vector3f& v : other.vertices) vertices.push_back(Xf * v);
  triangles.reserve(triangles.size() + other.triangles.size());
  for (const Eigen::Vector3i& t : other.triangles) triangles.push_back(t.array() + offset);
}

TriangleMesh TriangleMesh::Transformed(const Eigen::Isometry3d& X) const {
  TriangleMesh result;
  result.Append(*this, X);
  return result;
}

Eigen::AlignedBox3d TriangleMesh::Bounds() const {
  if (vertices.empty()) return Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3f& v : vertices) box.extend(v.cast<double>());
  return box;
}

TriangleMesh BoxMesh(const Eigen::Vector3d& size) {
  TriangleMesh mesh;
  const Eigen::Vector3d h = size / 2;
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.emplace_back(static_cast<float>((i & 1) ? h.x() : -h.x()),
                               static_cast<float>((i & 2) ? h.y() : -h.y()),
                               static_cast<float>((i & 4) ? h.z() : -h.z()));
  }
  // Two counter-clockwise triangles per face, seen from outside.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    mesh.triangles.emplace_back(q[0], q[1], q[2]);
    mesh.triangles.emplace_back(q[0], q[2], q[3]);
  }
  return mesh;
}

TriangleMesh LoadMesh(const fs::path& path, const Eigen::Vector3d& scale) {
  if (!fs::is_regular_file(path)) {
    throw InputError(path.string() + ": mesh file not found");
  }
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      path.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                         aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (scene == nullptr) {
    throw InputError(path.string() + ": cannot read the mesh: " + importer.GetErrorString());
  }
  TriangleMesh mesh;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* part = scene->mMeshes[m];
    const int offset = static_cast<int>(mesh.vertices.size());
    for (unsigned v = 0; v < part->mNumVertices; ++v) {
      const aiVector3D& p = part->mVertices[v];
      mesh.vertices.emplace_back(static_cast<float>(p.x * scale.x()),
                                 static_cast<float>(p.y * scale.y()),
                                 static_cast<float>(p.z * scale.z()));
    }
    for (unsigned f = 0; f < part->mNumFaces; ++f) {
      const aiFace& face = part->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no surface
      mesh.triangles.emplace_back(offset + static_cast<int>(face.mIndices[0]),
                                  offset + static_cast<int>(face.mIndices[1]),
                                  offset + static_cast<int>(face.mIndices[2]));
    }
  }
  if (mesh.triangles.empty()) {
    throw InputError(path.string() + ": the mesh has no triangles");
  }
  // A mirroring scale turns the winding inside out; flip it back.
  if (scale.x() * scale.y() * scale.z() < 0) {
    for (Eigen::Vector3i& t : mesh.triangles) std::swap(t[1], t[2]);
  }
  return mesh;
}

const char* ToString(JointType type) {
  switch (type) {
    case JointType::kRevolute:
      return "revolute";
    case JointType::kContinuous:
      return "continuous";
    case JointType::kPrismatic:
      return "prismatic";
    case JointType::kFixed:
      return "fixed";
  }
  return "?";
}

namespace {

// Collects what urdfdom reports through console_bridge while it parses, so that the
// messages reach the user inside one InputError instead of on the console.
class CapturedLog : public console_bridge::OutputHandler {
 public:
  CapturedLog() { console_bridge::useOutputHandler(this); }
  ~CapturedLog() override { console_bridge::restorePreviousOutputHandler(); }
  CapturedLog(const CapturedLog&) = delete;
  CapturedLog& operator=(const CapturedLog&) = delete;

  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages_.push_back(text);
  }
  std::string Joined() const {
    std::string joined;
    for (const std::string& m : messages_) joined += (joined.empty() ? "" : "; ") + m;
    return joined;
  }

 private:
  std::vector<std::string> messages_;
};

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y,
                                  pose.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

fs::path FindPackage(const std::string& package, const fs::path& urdf_dir) {
  for (fs::path dir = fs::absolute(urdf_dir); !dir.empty(); dir = dir.parent_path()) {
    if (dir.filename() == package) return dir;
    if (dir == dir.parent_path()) break;
  }
  if (const char* ros_path = std::getenv("ROS_PACKAGE_PATH")) {
    std::stringstream entries(ros_path);
    std::string entry;
    while (std::getline(entries, entry, ':')) {
      if (!entry.empty() && fs::is_directory(fs::path(entry) / package)) {
        return fs::path(entry) / package;
      }
    }
  }
  return {};
}

fs::path ResolveMeshPath(const std::string& uri, const fs::path& urdf_path) {
  const fs::path urdf_dir = urdf_path.parent_path();
  const std::string kPackage = "package://";
  const std::string kFile = "file://";
  if (uri.rfind(kPackage, 0) == 0) {
    const std::string rest = uri.substr(kPackage.size());
    const std::size_t slash = rest.find('/');
    const std::string package = rest.substr(0, slash);
    const fs::path root = FindPackage(package, urdf_dir);
    if (root.empty()) {
      throw InputError(urdf_path.string() + ": mesh \"" + uri + "\": package \"" + package +
                       "\" not found: no directory of that name contains the URDF, and "
                       "ROS_PACKAGE_PATH does not list it");
    }
    return slash == std::string::npos ? root : root / rest.substr(slash + 1);
  }
  if (uri.rfind(kFile, 0) == 0) return fs::path(uri.substr(kFile.size()));
  if (uri.find("://") != std::string::npos) {
    throw InputError(urdf_path.string() + ": mesh \"" + uri +
                     "\": unsupported URI scheme; expected package://, file:// or a path");
  }
  const fs::path path(uri);
  return path.is_absolute() ? path : urdf_dir / path;
}

// Simple closed shapes for URDF <cylinder> and <sphere> visuals.
TriangleMesh CylinderMesh(double radius, double length, int segments = 32) {
  TriangleMesh mesh;
  const float half = static_cast<float>(length / 2);
  for (int i = 0; i < segments; ++i) {
    const double a = 2 * kPi * i / segments;
    const float x = static_cast<float>(radius * std::cos(a));
    const float y = static_cast<float>(radius * std::sin(a));
    mesh.vertices.emplace_back(x, y, -half);
    mesh.vertices.emplace_back(x, y, half);
  }
  const int bottom = static_cast<int>(mesh.vertices.size());
  mesh.vertices.emplace_back(0.f, 0.f, -half);
  mesh.vertices.emplace_back(0.f, 0.f, half);
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    mesh.triangles.emplace_back(2 * i, 2 * j, 2 * j + 1);
    mesh.triangles.emplace_back(2 * i, 2 * j + 1, 2 * i + 1);
    mesh.triangles.emplace_back(bottom, 2 * j, 2 * i);
    mesh.triangles.emplace_back(bottom + 1, 2 * i + 1, 2 * j + 1);
  }
  return mesh;
}

TriangleMesh SphereMesh(double radius, int rings = 12, int segments = 24) {
  TriangleMesh mesh;
  for (int r = 0; r <= rings; ++r) {
    const double polar = kPi * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double a = 2 * kPi * s / segments;
      mesh.vertices.emplace_back(static_cast<float>(radius * std::sin(polar) * std::cos(a)),
                                 static_cast<float>(radius * std::sin(polar) * std::sin(a)),
                                 static_cast<float>(radius * std::cos(polar)));
    }
  }
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const int a = r * segments + s;
      const int b = r * segments + (s + 1) % segments;
      const int c = a + segments;
      const int d = b + segments;
      if (r != 0) mesh.triangles.emplace_back(a, c, b);
      if (r != rings - 1) mesh.triangles.emplace_back(b, c, d);
    }
  }
  return mesh;
}

TriangleMesh VisualMesh(const urdf::Visual& visual, const fs::path& urdf_path,
                        const std::string& link_name) {
  if (!visual.geometry) {
    throw InputError(urdf_path.string() + ": link \"" + link_name + "\": visual has no geometry");
  }
  const urdf::Geometry& geometry = *visual.geometry;
  TriangleMesh mesh;
  switch (geometry.type) {
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(geometry);
      const fs::path file = ResolveMeshPath(m.filename, urdf_path);
      try {
        mesh = LoadMesh(file, {m.scale.x, m.scale.y, m.scale.z});
      } catch (const InputError& e) {
        throw InputError(urdf_path.string() + ": link \"" + link_name + "\": mesh \"" +
                         m.filename + "\": " + e.what());
      }
      break;
    }
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(geometry);
      mesh = BoxMesh({b.dim.x, b.dim.y, b.dim.z});
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(geometry);
      mesh = CylinderMesh(c.radius, c.length);
      break;
    }
    case urdf::Geometry::SPHERE:
      mesh = SphereMesh(static_cast<const urdf::Sphere&>(geometry).radius);
      break;
  }
  return mesh.Transformed(ToIsometry(visual.origin));
}

}  // namespace

RobotModel RobotModel::Load(const fs::path& urdf_path) {
  std::ifstream in(urdf_path);
  if (!in) throw InputError(urdf_path.string() + ": cannot open the URDF (does it exist?)");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string xml = buffer.str();

  // urdfdom reports XML syntax errors without a line; TinyXML, which it parses with, has one.
  TiXmlDocument document;
  document.Parse(xml.c_str());
  if (document.Error()) {
    throw InputError(urdf_path.string() + ":" + std::to_string(document.ErrorRow()) +
                     ": not valid XML: " + document.ErrorDesc());
  }
  urdf::ModelInterfaceSharedPtr model;
  {
    CapturedLog log;
    model = urdf::parseURDF(xml);
    if (!model) {
      throw InputError(urdf_path.string() + ": not a valid URDF: " + log.Joined());
    }
  }

  RobotModel robot;
  robot.name_ = model->getName();
  robot.urdf_path_ = urdf_path;
  ProblemList problems;

  // Parents before children: breadth-first from the root link.
  std::map<std::string, int> link_index;
  std::vector<urdf::LinkConstSharedPtr> order = {model->getRoot()};
  for (std::size_t i = 0; i < order.size(); ++i) {
    for (const urdf::LinkSharedPtr& child : order[i]->child_links) order.push_back(child);
  }
  for (const urdf::LinkConstSharedPtr& link : order) {
    link_index[link->name] = static_cast<int>(robot.links_.size());
    Link l;
    l.name = link->name;
    try {
      for (const urdf::VisualSharedPtr& visual : link->visual_array) {
        if (visual) l.mesh.Append(VisualMesh(*visual, urdf_path, link->name));
      }
    } catch (const InputError& e) {
      problems.Add(e.what());
    }
    robot.links_.push_back(std::move(l));
  }
  for (const urdf::LinkConstSharedPtr& link : order) {
    const urdf::JointConstSharedPtr& j = link->parent_joint;
    if (!j) continue;
    Joint joint;
    joint.name = j->name;
    joint.parent_link = link_index.at(j->parent_link_name);
    joint.child_link = link_index.at(j->child_link_name);
    joint.X_PJ = ToIsometry(j->parent_to_joint_origin_transform);
    joint.axis = Eigen::Vector3d(j->axis.x, j->axis.y, j->axis.z);
    const std::string where = urdf_path.string() + ": joint \"" + j->name + "\": ";
    switch (j->type) {
      case urdf::Joint::REVOLUTE:
        joint.type = JointType::kRevolute;
        break;
      case urdf::Joint::CONTINUOUS:
        joint.type = JointType::kContinuous;
        break;
      case urdf::Joint::PRISMATIC:
        joint.type = JointType::kPrismatic;
        break;
      case urdf::Joint::FIXED:
        joint.type = JointType::kFixed;
        break;
      default:
        problems.Add(where + "type is not supported; expected revolute, continuous, prismatic or fixed");
        continue;
    }
    if (j->mimic) problems.Add(where + "mimic joints are not supported");
    if (joint.type != JointType::kFixed) {
      if (!(joint.axis.norm() > 1e-9)) {
        problems.Add(where + "axis (" + FormatNumber(joint.axis.x()) + " " +
                     FormatNumber(joint.axis.y()) + " " + FormatNumber(joint.axis.z()) +
                     ") should not be zero");
      } else {
        joint.axis.normalize();
      }
      if (joint.type == JointType::kContinuous) {
        joint.lower = -std::numeric_limits<double>::infinity();
        joint.upper = std::numeric_limits<double>::infinity();
      } else if (!j->limits) {
        problems.Add(where + "has no <limit>; a " + std::string(ToString(joint.type)) +
                     " joint needs lower and upper limits");
      } else {
        joint.lower = j->limits->lower;
        joint.upper = j->limits->upper;
        if (!(joint.lower <= joint.upper)) {
          problems.Add(where + "lower limit (" + FormatNumber(joint.lower) +
                       ") is above the upper limit (" + FormatNumber(joint.upper) + ")");
        }
      }
      if (j->limits) joint.max_velocity = j->limits->velocity;
      joint.position_index = static_cast<int>(robot.actuated_.size());
      robot.actuated_.push_back(static_cast<int>(robot.joints_.size()));
    }
    robot.links_[joint.child_link].parent_joint = static_cast<int>(robot.joints_.size());
    robot.joints_.push_back(std::move(joint));
  }
  if (robot.actuated_.empty()) {
    problems.Add(urdf_path.string() + ": the robot has no movable joints");
  }
  problems.ThrowIfAny();
  return robot;
}

std::vector<std::string> RobotModel::position_names() const {
  std::vector<std::string> names;
  for (int i : actuated_) names.push_back(joints_[i].name);
  return names;
}

int RobotModel::LinkIndex(const std::string& link_name) const {
  for (std::size_t i = 0; i < links_.size(); ++i) {
    if (links_[i].name == link_name) return static_cast<int>(i);
  }
  return -1;
}

int RobotModel::JointIndex(const std::string& joint_name) const {
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    if (joints_[i].name == joint_name) return static_cast<int>(i);
  }
  return -1;
}

void RobotModel::CheckPositions(const Eigen::VectorXd& q, const std::string& what) const {
  if (q.size() != num_positions()) {
    std::string names;
    for (const std::string& n : position_names()) names += (names.empty() ? "" : ", ") + n;
    throw InputError(what + ": " + std::to_string(q.size()) + " joint positions given; robot \"" +
                     name_ + "\" has " + std::to_string(num_positions()) + " (" + names + ")");
  }
  ProblemList problems;
  for (int i = 0; i < num_positions(); ++i) {
    const Joint& joint = position_joint(i);
    const bool angular = joint.type != JointType::kPrismatic;
    // Seven digits: the degrees went through radians and back.
    const auto show = [angular](double v) {
      return angular ? FormatNumber(RadToDeg(v), 7) + " deg" : FormatNumber(v) + " m";
    };
    if (!std::isfinite(q[i])) {
      problems.Add(what + ": joint \"" + joint.name + "\" position (" + FormatNumber(q[i]) +
                   ") should be a finite number");
    } else if (q[i] < joint.lower || q[i] > joint.upper) {
      problems.Add(what + ": joint \"" + joint.name + "\" position " + show(q[i]) +
                   " is outside its limits [" + show(joint.lower) + ", " + show(joint.upper) +
                   "]");
    }
  }
  problems.ThrowIfAny();
}

std::vector<Eigen::Isometry3d> RobotModel::ForwardKinematics(const Eigen::VectorXd& q,
                                                             const Eigen::Isometry3d& X_WB) const {
  CheckPositions(q);
  return ForwardKinematicsUnchecked(q, X_WB);
}

std::vector<Eigen::Isometry3d> RobotModel::ForwardKinematicsUnchecked(
    const Eigen::VectorXd& q, const Eigen::Isometry3d& X_WB) const {
  HALFDR_CHECK(q.size() == num_positions());
  std::vector<Eigen::Isometry3d> X_WL(links_.size(), X_WB);
  for (const Joint& joint : joints_) {
    // X_WChild = X_WParent * X_PJ * (motion about the joint axis).
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    if (joint.position_index >= 0) {
      const double value = q[joint.position_index];
      if (joint.type == JointType::kPrismatic) {
        motion.translation() = joint.axis * value;
      } else {
        motion.linear() = Eigen::AngleAxisd(value, joint.axis).toRotationMatrix();
      }
    }
    X_WL[joint.child_link] = X_WL[joint.parent_link] * joint.X_PJ * motion;
  }
  return X_WL;
}

TriangleMesh RobotModel::PosedMesh(const std::vector<Eigen::Isometry3d>& X_WL) const {
  HALFDR_CHECK(X_WL.size() == links_.size());
  TriangleMesh mesh;
  for (std::size_t i = 0; i < links_.size(); ++i) mesh.Append(links_[i].mesh, X_WL[i]);
  return mesh;
}

std::size_t RobotModel::num_triangles() const {
  std::size_t n = 0;
  for (const Link& link : links_) n += link.mesh.num_triangles();
  return n;
}

}  // namespace halfdr
