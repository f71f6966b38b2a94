#include "halfdr/robot/robot_model.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

#include "halfdr/common/error.h"
#include "halfdr/common/version.h"
#include "halfdr/geometry/pose.h"
#include "test_support.h"

namespace halfdr {
namespace {

using testing::ScratchDir;
using testing::Degrees;
using testing::Hp3j;
using testing::SourcePath;

// Kinematic constants of robots/hp3j/hp3j.urdf (see robots/hp3j/README.md), metres.
constexpr double kShoulderX = 0.020;   // L axis forward of the S axis
constexpr double kShoulderZ = 0.292;   // L axis above the floor
constexpr double kLowerArm = 0.260;    // L axis to U axis
constexpr double kUpperArm = 0.252;    // U axis to the wrist point P (B axis)
constexpr double kWristToFlange = 0.072;
// Forward kinematics is a handful of double products: exact to far below a micrometre.
constexpr double kTolerance = 1e-12;


Eigen::Vector3d Origin(const std::vector<Eigen::Isometry3d>& X_WL, const std::string& link) {
  const int index = Hp3j().LinkIndex(link);
  EXPECT_GE(index, 0) << link;
  return X_WL[static_cast<std::size_t>(index)].translation();
}

TEST(RobotModelTest, Hp3jHasSixJointsInChainOrder) {
  const RobotModel& robot = Hp3j();
  EXPECT_EQ(robot.name(), "motoman_hp3j");
  ASSERT_EQ(robot.num_positions(), 6);
  EXPECT_EQ(robot.position_names(),
            (std::vector<std::string>{"joint_s", "joint_l", "joint_u", "joint_r", "joint_b", "joint_t"}));
  EXPECT_NEAR(RadToDeg(robot.position_joint(0).lower), -170.0, 1e-3);
  EXPECT_NEAR(RadToDeg(robot.position_joint(0).upper), 170.0, 1e-3);
  for (const Link& link : robot.links()) EXPECT_GT(link.mesh.num_triangles(), 0u) << link.name;
  // Rendered every frame: a few thousand triangles at most.
  EXPECT_LT(robot.num_triangles(), 5000u);
}

TEST(RobotModelTest, ZeroPose) {
  const auto X_WL = Hp3j().ForwardKinematics(Eigen::VectorXd::Zero(6));
  EXPECT_TRUE(Origin(X_WL, "link_l").isApprox(Eigen::Vector3d(kShoulderX, 0, kShoulderZ), kTolerance));
  const Eigen::Vector3d p_U(kShoulderX, 0, kShoulderZ + kLowerArm);
  EXPECT_NEAR((Origin(X_WL, "link_u") - p_U).norm(), 0.0, kTolerance);
  EXPECT_NEAR((Origin(X_WL, "link_b") - (p_U + Eigen::Vector3d(kUpperArm, 0, 0))).norm(), 0.0, kTolerance);
  EXPECT_NEAR((Origin(X_WL, "link_t") - (p_U + Eigen::Vector3d(kUpperArm + kWristToFlange, 0, 0))).norm(),
              0.0, kTolerance);
}

TEST(RobotModelTest, ThePackageXmlNamesThePackageTheUrdfReferences) {
  const auto read = [](const std::string& relative) {
    std::ifstream in(testing::SourcePath(relative));
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  const std::string package = read("robots/hp3j/package.xml");
  const std::string urdf = read("robots/hp3j/hp3j.urdf");
  // Between an opening and a closing text.
  const auto between = [](const std::string& text, std::size_t from, const std::string& open, const std::string& close) {
    const std::size_t begin = text.find(open, from);
    if (begin == std::string::npos) return std::pair<std::string, std::size_t>{"", std::string::npos};
    const std::size_t end = text.find(close, begin + open.size());
    return std::pair<std::string, std::size_t>{text.substr(begin + open.size(), end - begin - open.size()), end};
  };
  const std::string name = between(package, 0, "<name>", "</name>").first;
  EXPECT_EQ(name, "hp3j");
  EXPECT_NE(package.find(std::string("<version>") + Version() + "</version>"), std::string::npos);
  EXPECT_NE(package.find("<license>BSD-3-Clause</license>"), std::string::npos);
  EXPECT_NE(package.find("<package format=\"3\">"), std::string::npos);
  int meshes = 0;
  for (auto at = between(urdf, 0, "filename=\"", "\""); at.second != std::string::npos;
       at = between(urdf, at.second + 1, "filename=\"", "\""), ++meshes) {
    EXPECT_EQ(at.first.rfind("package://" + name + "/meshes/", 0), 0u) << at.first;
  }
  EXPECT_GE(meshes, 7);
}

TEST(RobotModelTest, HorizontalReachIs532mm) {
  // L leans the lower arm forward to horizontal, U raises the upper arm back into line.
  const auto X_WL = Hp3j().ForwardKinematics(Degrees({0, 90, 90, 0, 0, 0}));
  const Eigen::Vector3d p_P = Origin(X_WL, "link_b");
  EXPECT_NEAR(p_P.x(), 0.532, kTolerance);
  EXPECT_NEAR(p_P.y(), 0.0, kTolerance);
  EXPECT_NEAR(p_P.z(), kShoulderZ, kTolerance);
}

TEST(RobotModelTest, HandComputedPoses) {
  {
    // L = 30: the lower arm tilts forward by 30 deg and carries the upper arm with it.
    const double a = DegToRad(30);
    const auto X_WL = Hp3j().ForwardKinematics(Degrees({0, 30, 0, 0, 0, 0}));
    const Eigen::Vector3d p_U(kShoulderX + kLowerArm * std::sin(a), 0, kShoulderZ + kLowerArm * std::cos(a));
    const Eigen::Vector3d p_P = p_U + kUpperArm * Eigen::Vector3d(std::cos(a), 0, -std::sin(a));
    EXPECT_NEAR((Origin(X_WL, "link_u") - p_U).norm(), 0.0, kTolerance);
    EXPECT_NEAR((Origin(X_WL, "link_b") - p_P).norm(), 0.0, kTolerance);
  }
  {
    // S = 90 turns the arm to the robot's left (+y); U = 30 raises the upper arm.
    const double u = DegToRad(30);
    const auto X_WL = Hp3j().ForwardKinematics(Degrees({90, 0, 30, 0, 0, 0}));
    const Eigen::Vector3d p_U(0, kShoulderX, kShoulderZ + kLowerArm);
    const Eigen::Vector3d p_P = p_U + kUpperArm * Eigen::Vector3d(0, std::cos(u), std::sin(u));
    EXPECT_NEAR((Origin(X_WL, "link_b") - p_P).norm(), 0.0, kTolerance);
  }
  {
    // B = +90 raises the flange straight up. With the wrist straight, R spins the flange
    // about its own axis without moving it.
    const auto X_WL = Hp3j().ForwardKinematics(Degrees({0, 0, 0, 0, 90, 0}));
    const auto X_WL_straight = Hp3j().ForwardKinematics(Degrees({0, 0, 0, 0, 0, 0}));
    const auto X_WL_rolled = Hp3j().ForwardKinematics(Degrees({0, 0, 0, 70, 0, 0}));
    const Eigen::Vector3d p_P(kShoulderX + kUpperArm, 0, kShoulderZ + kLowerArm);
    EXPECT_NEAR((Origin(X_WL, "link_t") - (p_P + Eigen::Vector3d(0, 0, kWristToFlange))).norm(), 0.0,
                kTolerance);
    EXPECT_NEAR((Origin(X_WL_rolled, "link_t") - Origin(X_WL_straight, "link_t")).norm(), 0.0, kTolerance);
  }
  {
    // R = 90 turns the B axis from -y to -z, so B = +90 swings the flange from +x to -y.
    const auto X_WL = Hp3j().ForwardKinematics(Degrees({0, 0, 0, 90, 90, 0}));
    const Eigen::Vector3d p_P(kShoulderX + kUpperArm, 0, kShoulderZ + kLowerArm);
    const Eigen::Vector3d p_T = Origin(X_WL, "link_t");
    EXPECT_NEAR(p_T.y(), p_P.y() - kWristToFlange, kTolerance);
    EXPECT_NEAR(p_T.x(), p_P.x(), kTolerance);
    EXPECT_NEAR(p_T.z(), p_P.z(), kTolerance);
  }
}

TEST(RobotModelTest, BasePoseMovesEverything) {
  const Eigen::Isometry3d X_WB = PoseFromXyzRpy({1.0, -0.5, 0.2}, {0, 0, DegToRad(90)});
  const Eigen::VectorXd q = Degrees({10, 20, 30, 40, 50, 60});
  const auto at_origin = Hp3j().ForwardKinematics(q);
  const auto moved = Hp3j().ForwardKinematics(q, X_WB);
  for (std::size_t i = 0; i < moved.size(); ++i) {
    EXPECT_TRUE(moved[i].isApprox(X_WB * at_origin[i], kTolerance)) << Hp3j().links()[i].name;
  }
}

TEST(RobotModelTest, PosedMeshFollowsTheLinks) {
  const auto X_WL = Hp3j().ForwardKinematics(Degrees({0, 90, 90, 0, 0, 0}));
  const TriangleMesh mesh = Hp3j().PosedMesh(X_WL);
  EXPECT_EQ(mesh.num_triangles(), Hp3j().num_triangles());
  // Reaching forward, the arm extends past the wrist point at 0.532 m and stays above the floor.
  const Eigen::AlignedBox3d box = mesh.Bounds();
  EXPECT_GT(box.max().x(), 0.532);
  EXPECT_GE(box.min().z(), -1e-6);
}

TEST(RobotModelTest, PositionErrorsNameJointValueAndLimits) {
  EXPECT_INPUT_ERROR(Hp3j().ForwardKinematics(Degrees({0, 0, 0})),
                     "3 joint positions given; robot \"motoman_hp3j\" has 6 (joint_s, joint_l");
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  q[2] = std::nan("");
  EXPECT_INPUT_ERROR(Hp3j().ForwardKinematics(q), "joint \"joint_u\" position (nan) should be a finite number");
  EXPECT_INPUT_ERROR(Hp3j().CheckPositions(Degrees({0, 0, 0, 0, 0, 400}), "t = 1 s"),
                     "t = 1 s: joint \"joint_t\" position 400 deg is outside its limits [-360");
  try {
    Hp3j().CheckPositions(Degrees({-171, 95, 0, 0, 0, 0}));
    ADD_FAILURE() << "out-of-limit angles passed";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("joint \"joint_s\" position -171 deg"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("joint \"joint_l\" position 95 deg"));
  }
}

// A one-joint robot whose visual is `geometry`, written into dir.
std::filesystem::path WriteUrdf(const ScratchDir& dir, const std::string& name, const std::string& geometry,
                                const std::string& joint_extra = "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>") {
  return dir.Write(name, R"(<?xml version="1.0"?>
<robot name="probe">
  <link name="base"/>
  <link name="tip">
    <visual><origin xyz="0 0 0.5" rpy="0 0 0"/><geometry>)" + geometry + R"(</geometry></visual>
  </link>
  <joint name="hinge" type="revolute">
    <parent link="base"/><child link="tip"/><axis xyz="0 0 1"/>)" + joint_extra + R"(
  </joint>
</robot>
)");
}

TEST(RobotModelTest, ResolvesMeshPathsAndAppliesScale) {
  const ScratchDir dir;
  const std::filesystem::path stl = SourcePath("robots/hp3j/meshes/link_t.stl");
  std::filesystem::create_directories(dir.path() / "probe_pkg" / "meshes");
  std::filesystem::copy_file(stl, dir.path() / "probe_pkg" / "meshes" / "flange.stl");
  const TriangleMesh reference = LoadMesh(stl);
  const Eigen::Vector3d size = reference.Bounds().sizes();

  const std::vector<std::string> uris = {
      "meshes/flange.stl",                                                  // relative to the URDF
      "file://" + (dir.path() / "probe_pkg" / "meshes" / "flange.stl").string(),
      "package://probe_pkg/meshes/flange.stl"};                             // an ancestor named probe_pkg
  for (const std::string& uri : uris) {
    const auto urdf = WriteUrdf(dir, "probe_pkg/robot.urdf", "<mesh filename=\"" + uri + "\" scale=\"2 2 2\"/>");
    const RobotModel robot = RobotModel::Load(urdf);
    const TriangleMesh& mesh = robot.links()[1].mesh;
    EXPECT_EQ(mesh.num_triangles(), reference.num_triangles()) << uri;
    // Scaled by 2; STL stores floats, so compare to float precision.
    EXPECT_TRUE(mesh.Bounds().sizes().isApprox(2 * size, 1e-6)) << uri;
    EXPECT_NEAR(mesh.Bounds().center().z(), 0.5 + 2 * reference.Bounds().center().z(), 1e-6) << uri;
  }
  // ROS_PACKAGE_PATH is searched when no ancestor has the package's name.
  const auto elsewhere = WriteUrdf(dir, "other/robot.urdf", "<mesh filename=\"package://probe_pkg/meshes/flange.stl\"/>");
  ::setenv("ROS_PACKAGE_PATH", dir.path().c_str(), 1);
  EXPECT_EQ(RobotModel::Load(elsewhere).links()[1].mesh.num_triangles(), reference.num_triangles());
  ::unsetenv("ROS_PACKAGE_PATH");
}

TEST(RobotModelTest, PrimitiveVisuals) {
  const ScratchDir dir;
  const RobotModel box = RobotModel::Load(WriteUrdf(dir, "box.urdf", "<box size=\"0.1 0.2 0.3\"/>"));
  EXPECT_EQ(box.links()[1].mesh.num_triangles(), 12u);
  EXPECT_TRUE(box.links()[1].mesh.Bounds().sizes().isApprox(Eigen::Vector3d(0.1, 0.2, 0.3), 1e-6));
  const RobotModel cylinder = RobotModel::Load(WriteUrdf(dir, "cyl.urdf", "<cylinder radius=\"0.05\" length=\"0.4\"/>"));
  EXPECT_NEAR(cylinder.links()[1].mesh.Bounds().sizes().z(), 0.4, 1e-6);
  const RobotModel sphere = RobotModel::Load(WriteUrdf(dir, "sphere.urdf", "<sphere radius=\"0.05\"/>"));
  EXPECT_NEAR(sphere.links()[1].mesh.Bounds().sizes().z(), 0.1, 1e-6);
}

TEST(RobotModelTest, FileErrorsNameTheFileAndTheProblem) {
  const ScratchDir dir;
  EXPECT_INPUT_ERROR(RobotModel::Load(dir.path() / "none.urdf"), "none.urdf: cannot open the URDF");
  EXPECT_INPUT_ERROR(RobotModel::Load(dir.Write("syntax.urdf", "<robot name=\"x\">\n<link name=\"a\">\n</robot>\n")),
                     "syntax.urdf:3: not valid XML");
  EXPECT_INPUT_ERROR(RobotModel::Load(dir.Write("notrobot.urdf", "<?xml version=\"1.0\"?>\n<machine/>\n")),
                     "notrobot.urdf: not a valid URDF: ");
  EXPECT_INPUT_ERROR(RobotModel::Load(WriteUrdf(dir, "nomesh.urdf", "<mesh filename=\"meshes/absent.stl\"/>")),
                     "nomesh.urdf: link \"tip\": mesh \"meshes/absent.stl\": ");
  EXPECT_INPUT_ERROR(RobotModel::Load(WriteUrdf(dir, "nomesh.urdf", "<mesh filename=\"meshes/absent.stl\"/>")),
                     "absent.stl: mesh file not found");
  dir.Write("garbage.stl", "this is not a mesh\n");
  EXPECT_INPUT_ERROR(RobotModel::Load(WriteUrdf(dir, "garbage.urdf", "<mesh filename=\"garbage.stl\"/>")),
                     "garbage.stl: cannot read the mesh");
  EXPECT_INPUT_ERROR(RobotModel::Load(WriteUrdf(dir, "pkg.urdf", "<mesh filename=\"package://nowhere/a.stl\"/>")),
                     "package \"nowhere\" not found");
  EXPECT_INPUT_ERROR(RobotModel::Load(WriteUrdf(dir, "scheme.urdf", "<mesh filename=\"http://host/a.stl\"/>")),
                     "unsupported URI scheme");
  EXPECT_INPUT_ERROR(RobotModel::Load(WriteUrdf(dir, "limits.urdf", "<box size=\"1 1 1\"/>",
                                                "<limit lower=\"1\" upper=\"-1\" effort=\"1\" velocity=\"1\"/>")),
                     "joint \"hinge\": lower limit (1) is above the upper limit (-1)");
}

// urdfdom returns this model with links a and b each holding the other as a child; the
// model leaked (seen under the sanitizers) until Load released its links (found by
// tests/fuzz).
TEST(RobotModelTest, JointsThatMakeACycleAreAnError) {
  const ScratchDir dir;
  const auto path = dir.Write("cycle.urdf",
                              "<robot name=\"cycle\">\n"
                              "  <link name=\"r\"/>\n  <link name=\"a\"/>\n  <link name=\"b\"/>\n"
                              "  <joint name=\"j1\" type=\"fixed\"><parent link=\"r\"/><child link=\"a\"/></joint>\n"
                              "  <joint name=\"j2\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\n"
                              "  <joint name=\"j3\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint>\n"
                              "</robot>\n");
  EXPECT_EQ(testing::InputErrorOf([&] { RobotModel::Load(path); }),
            path.string() + ":7: joint \"j3\": link \"a\" already has the parent joint \"j1\"; each link has one parent "
                            "joint (a URDF robot is a tree)");
}

}  // namespace
}  // namespace halfdr
