#include "halfdr/robot/robot_model.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include "halfdr/common/error.h"
#include "halfdr/common/files.h"
#include "halfdr/common/limits.h"
#include "halfdr/geometry/pose.h"

namespace halfdr {

namespace fs = std::filesystem;

const char* ToString(JointType type) { return NameOf(kJointTypeNames, type); }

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
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) ++errors_;
  }
  // urdfdom goes on after some errors (a visual it cannot parse is left out of its link).
  bool has_errors() const { return errors_ > 0; }
  std::string Joined() const {
    std::string joined;
    for (const std::string& m : messages_) joined += (joined.empty() ? "" : "; ") + m;
    return joined;
  }

 private:
  std::vector<std::string> messages_;
  int errors_ = 0;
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

// "file:line" of the <tag name="name"> element, for messages (urdfdom keeps no lines).
std::string ElementWhere(const fs::path& file, const TiXmlDocument& document, const char* tag,
                         const std::string& name) {
  const TiXmlElement* robot = document.RootElement();
  for (const TiXmlElement* e = robot != nullptr ? robot->FirstChildElement(tag) : nullptr; e != nullptr;
       e = e->NextSiblingElement(tag)) {
    const char* attribute = e->Attribute("name");
    if (attribute != nullptr && name == attribute) return file.string() + ":" + std::to_string(e->Row());
  }
  return file.string();
}

bool Finite(const urdf::Vector3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool Finite(const urdf::Pose& pose) {
  const urdf::Rotation& r = pose.rotation;
  return Finite(pose.position) && std::isfinite(r.x) && std::isfinite(r.y) && std::isfinite(r.z) && std::isfinite(r.w);
}
std::string Format(const urdf::Vector3& v) {
  return FormatNumber(v.x) + " " + FormatNumber(v.y) + " " + FormatNumber(v.z);
}

// urdfdom accepts numbers that are not finite, sizes that are not positive and a link with
// two parent joints (a cycle, which no tree walk ends on); none of them describes a robot.
void CheckUrdfNumbers(const urdf::ModelInterface& model, const TiXmlDocument& document, const fs::path& file,
                      ProblemList* problems) {
  // In the order of the file, so that the second parent joint is the one named.
  std::vector<std::string> joint_names;
  const TiXmlElement* root = document.RootElement();
  for (const TiXmlElement* e = root != nullptr ? root->FirstChildElement("joint") : nullptr; e != nullptr;
       e = e->NextSiblingElement("joint")) {
    if (e->Attribute("name") != nullptr && model.joints_.count(e->Attribute("name")) != 0) joint_names.push_back(e->Attribute("name"));
  }
  std::map<std::string, std::string> parent_joint_of;
  for (const std::string& name : joint_names) {
    const urdf::JointSharedPtr& joint = model.joints_.at(name);
    const std::string where = ElementWhere(file, document, "joint", name) + ": joint \"" + name + "\": ";
    const auto [first, inserted] = parent_joint_of.emplace(joint->child_link_name, name);
    if (!inserted) {
      problems->Add(where + "link \"" + joint->child_link_name + "\" already has the parent joint \"" + first->second +
                    "\"; each link has one parent joint (a URDF robot is a tree)");
    }
    if (!Finite(joint->parent_to_joint_origin_transform)) problems->Add(where + "origin should be finite numbers");
    if (!Finite(joint->axis)) problems->Add(where + "axis (" + Format(joint->axis) + ") should be finite numbers");
    if (joint->limits) {
      const urdf::JointLimits& l = *joint->limits;
      for (const auto& [field, value] : {std::pair<const char*, double>{"lower", l.lower}, {"upper", l.upper},
                                         {"velocity", l.velocity}, {"effort", l.effort}}) {
        if (!std::isfinite(value)) problems->Add(where + "limit " + field + " (" + FormatNumber(value) + ") should be finite");
      }
      if (std::isfinite(l.velocity) && l.velocity < 0) {
        problems->Add(where + "limit velocity (" + FormatNumber(l.velocity) + ") should not be negative");
      }
    }
  }
  for (const auto& [name, link] : model.links_) {
    const std::string where = ElementWhere(file, document, "link", name) + ": link \"" + name + "\": ";
    for (const urdf::VisualSharedPtr& visual : link->visual_array) {
      if (!visual) continue;
      if (!Finite(visual->origin)) problems->Add(where + "visual origin should be finite numbers");
      if (!visual->geometry) continue;
      const auto positive = [&](const char* field, double value) {
        if (!(std::isfinite(value) && value > 0 && value <= limits::kMaxExtentM)) {
          problems->Add(where + field + " (" + FormatNumber(value) + ") should be a positive number of metres, at most " +
                        FormatNumber(limits::kMaxExtentM));
        }
      };
      switch (visual->geometry->type) {
        case urdf::Geometry::BOX: {
          const urdf::Vector3& d = static_cast<const urdf::Box&>(*visual->geometry).dim;
          positive("box size x", d.x);
          positive("box size y", d.y);
          positive("box size z", d.z);
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& c = static_cast<const urdf::Cylinder&>(*visual->geometry);
          positive("cylinder radius", c.radius);
          positive("cylinder length", c.length);
          break;
        }
        case urdf::Geometry::SPHERE:
          positive("sphere radius", static_cast<const urdf::Sphere&>(*visual->geometry).radius);
          break;
        case urdf::Geometry::MESH: {
          const urdf::Vector3& scale = static_cast<const urdf::Mesh&>(*visual->geometry).scale;
          if (!(Finite(scale) && scale.x != 0 && scale.y != 0 && scale.z != 0)) {
            problems->Add(where + "mesh scale (" + Format(scale) + ") should be three finite, non-zero numbers");
          }
          break;
        }
      }
    }
  }
}

}  // namespace

namespace {

// Parses the URDF text into *model (which keeps what urdfdom made even when this throws, so
// that the caller's ReleaseLinks frees it), naming the file and the line of the element
// urdfdom failed on.
void ParseUrdf(const fs::path& urdf_path, const std::string& xml, const TiXmlDocument& document,
               urdf::ModelInterfaceSharedPtr* model) {
  CapturedLog log;
  *model = urdf::parseURDF(xml);
  if (!*model || log.has_errors()) {
    // urdfdom names the element it failed on ("... for Link [base_link]"); say its line.
    const std::string text = log.Joined();
    std::string where = urdf_path.string();
    for (const auto& [tag, marker] : {std::pair<const char*, const char*>{"link", "Link ["}, {"joint", "joint ["}}) {
      const std::size_t at = text.find(marker);
      const std::size_t end = at == std::string::npos ? at : text.find(']', at);
      if (end == std::string::npos || where != urdf_path.string()) continue;
      const std::size_t begin = at + std::string(marker).size();
      where = ElementWhere(urdf_path, document, tag, text.substr(begin, end - begin));
    }
    throw InputError(where + ": not a valid URDF: " + text);
  }
}

// The joint's type, axis and limits from urdfdom's (joint's other fields are set); a problem
// for each thing halfdr cannot take. False for a type it does not support.
bool ReadJointKind(const urdf::Joint& j, const std::string& where, Joint* joint, ProblemList* problems) {
  joint->axis = Eigen::Vector3d(j.axis.x, j.axis.y, j.axis.z);
  switch (j.type) {
    case urdf::Joint::REVOLUTE:
      joint->type = JointType::kRevolute;
      break;
    case urdf::Joint::CONTINUOUS:
      joint->type = JointType::kContinuous;
      break;
    case urdf::Joint::PRISMATIC:
      joint->type = JointType::kPrismatic;
      break;
    case urdf::Joint::FIXED:
      joint->type = JointType::kFixed;
      break;
    default:
      problems->Add(where + "type is not supported; expected revolute, continuous, prismatic or fixed");
      return false;
  }
  if (j.mimic) problems->Add(where + "mimic joints are not supported");
  if (joint->type != JointType::kFixed) {
    if (!(joint->axis.norm() > 1e-9)) {
      problems->Add(where + "axis (" + FormatNumber(joint->axis.x()) + " " + FormatNumber(joint->axis.y()) + " " +
                    FormatNumber(joint->axis.z()) + ") should not be zero");
    } else {
      joint->axis.normalize();
    }
    if (joint->type == JointType::kContinuous) {
      joint->lower = -std::numeric_limits<double>::infinity();
      joint->upper = std::numeric_limits<double>::infinity();
    } else if (!j.limits) {
      problems->Add(where + "has no <limit>; a " + std::string(ToString(joint->type)) +
                    " joint needs lower and upper limits");
    } else {
      joint->lower = j.limits->lower;
      joint->upper = j.limits->upper;
      if (!(joint->lower <= joint->upper)) {
        problems->Add(where + "lower limit (" + FormatNumber(joint->lower) + ") is above the upper limit (" +
                      FormatNumber(joint->upper) + ")");
      }
    }
    if (j.limits) joint->max_velocity = j.limits->velocity;
  }
  return true;
}

// A problem when the links' meshes hold more triangles than a scene may.
void CheckTriangleCount(const std::vector<Link>& links, const fs::path& urdf_path, ProblemList* problems) {
  std::int64_t triangles = 0;
  for (const Link& link : links) triangles += static_cast<std::int64_t>(link.mesh.triangles.size());
  if (triangles > limits::kMaxTriangles) {
    problems->Add(urdf_path.string() + ": " + std::to_string(triangles) + " triangles; a scene holds at most " +
                  std::to_string(limits::kMaxTriangles) + " (docs/formats.md, \"Limits\")");
  }
}

}  // namespace

RobotModel RobotModel::Load(const fs::path& urdf_path) {
  const std::string xml = ReadTextFile(urdf_path, "the URDF");

  // urdfdom reports XML syntax errors without a line; TinyXML, which it parses with, has one.
  TiXmlDocument document;
  document.Parse(xml.c_str());
  if (document.Error()) {
    throw InputError(urdf_path.string() + ":" + std::to_string(document.ErrorRow()) +
                     ": not valid XML: " + document.ErrorDesc());
  }
  urdf::ModelInterfaceSharedPtr model;
  // urdfdom's links own their children: joints that make a cycle (which CheckUrdfNumbers
  // rejects) would keep each other alive, and the model would leak, so the links let go of
  // their children when Load is done with the model.
  const struct ReleaseLinks {
    const urdf::ModelInterfaceSharedPtr& model;
    ~ReleaseLinks() {
      if (!model) return;
      for (const auto& [name, link] : model->links_) {
        if (link) link->child_links.clear();
      }
    }
  } release_links{model};
  ParseUrdf(urdf_path, xml, document, &model);

  {
    ProblemList problems;
    CheckUrdfNumbers(*model, document, urdf_path, &problems);
    problems.ThrowIfAny();
  }
  RobotModel robot;
  robot.name_ = model->getName();
  robot.urdf_path_ = urdf_path;
  ProblemList problems;

  // Parents before children: breadth-first from the root link.
  std::map<std::string, int> link_index;
  std::vector<urdf::LinkConstSharedPtr> order = {model->getRoot()};
  for (std::size_t i = 0; i < order.size() && order.size() <= model->links_.size(); ++i) {
    for (const urdf::LinkSharedPtr& child : order[i]->child_links) order.push_back(child);
  }
  HALFDR_CHECK(order.size() <= model->links_.size());  // a tree, as CheckUrdfNumbers made sure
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
    if (!ReadJointKind(*j, urdf_path.string() + ": joint \"" + j->name + "\": ", &joint, &problems)) continue;
    if (joint.type != JointType::kFixed) {
      joint.position_index = static_cast<int>(robot.actuated_.size());
      robot.actuated_.push_back(static_cast<int>(robot.joints_.size()));
    }
    robot.links_[joint.child_link].parent_joint = static_cast<int>(robot.joints_.size());
    robot.joints_.push_back(std::move(joint));
  }
  CheckTriangleCount(robot.links_, urdf_path, &problems);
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
