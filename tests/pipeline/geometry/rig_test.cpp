#include "halfdr/geometry/rig.h"

#include <fstream>
#include <sstream>

#include "halfdr/common/error.h"
#include "halfdr/geometry/pose.h"
#include "test_support.h"

namespace halfdr {
namespace {

using testing::ScratchDir;
using testing::SourcePath;

constexpr char kCameraTemplate[] = R"(
  NAME:
    width: 640
    height: 480
    fx: 570.3
    fy: 570.3
    cx: 319.5
    cy: 239.5
    pose: {xyz_m: [0, Y, 1.0], rpy_deg: [0, 10, 0]}
)";

std::string Camera(const std::string& name, double y) {
  std::string text = kCameraTemplate;
  text.replace(text.find("NAME"), 4, name);
  text.replace(text.find("Y,"), 1, std::to_string(y));
  return text;
}

std::string FileText(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string RigText() { return "rig:" + Camera("left", 0.2) + Camera("center", 0.0) + Camera("right", -0.2); }

TEST(RigTest, CameraRoleNamesParseBack) {
  for (CameraRole role : kCameraRoles) EXPECT_EQ(ParseCameraRole(ToString(role)), role);
  EXPECT_FALSE(ParseCameraRole("middle"));
  EXPECT_FALSE(ParseCameraRole("Left"));
  EXPECT_FALSE(ParseCameraRole(""));
}

TEST(RigTest, ThePapersRigIsParallelWith200mmBaselines) {
  const Rig rig = Rig::Load(SourcePath("scenes/rigs/paper_rig.yaml"));
  for (CameraRole role : kCameraRoles) {
    EXPECT_EQ(rig.camera(role).width(), 640);
    EXPECT_EQ(rig.camera(role).height(), 480);
    EXPECT_NEAR(rig.camera(role).intrinsics().fx, 570.0, 1.0);
  }
  const ParallelViewReport report = rig.ParallelView();
  EXPECT_TRUE(report.parallel()) << report.ToString();
  // Baselines along the center image rows: left at -x, right at +x in the optical frame.
  EXPECT_NEAR(report.left.baseline_mm, 200.0, 1e-9);
  EXPECT_NEAR(report.right.baseline_mm, 200.0, 1e-9);
  EXPECT_NEAR(report.left.offset_C_mm.x(), -200.0, 1e-9);
  EXPECT_NEAR(report.right.offset_C_mm.x(), 200.0, 1e-9);
  EXPECT_NEAR(report.left.row_error_px, 0.0, 1e-9);
}

TEST(RigTest, SaveAndLoadRoundTrip) {
  const ScratchDir dir;
  const Rig original = Rig::Load(dir.Write("rig.yaml", RigText()));
  // Give the cameras awkward values so that precision loss would show.
  PerCamera<CameraIntrinsics> k;
  PerCamera<Eigen::Isometry3d> X_WB;
  for (CameraRole role : kCameraRoles) {
    const int i = static_cast<int>(role);
    k[role] = original.camera(role).intrinsics();
    k[role].fx += 0.123456789012345 * i;
    k[role].distortion = {0.1 / 3, -0.2 / 7, 1e-4, -2e-5, 0.01 * i};
    X_WB[role] = PoseFromXyzRpy({0.1 * i - 1.0 / 3, 0.2 - 0.2 * i, 1.0 / 7}, {0.01 * i, DegToRad(33.3), -0.2});
  }
  Rig rig(k, X_WB);
  rig.set_device(CameraRole::kLeft, {"halfdr-sim://left", ""});
  rig.set_device(CameraRole::kRight, {"", "1208120014"});
  const auto path = dir.path() / "saved.yaml";
  rig.Save(path);
  const Rig back = Rig::Load(path);
  for (CameraRole role : kCameraRoles) {
    const CameraIntrinsics& a = rig.camera(role).intrinsics();
    const CameraIntrinsics& b = back.camera(role).intrinsics();
    EXPECT_EQ(a.width, b.width);
    EXPECT_EQ(a.height, b.height);
    EXPECT_EQ(a.fx, b.fx);
    EXPECT_EQ(a.cy, b.cy);
    EXPECT_EQ(a.distortion, b.distortion);
    EXPECT_EQ(rig.device(role).uri, back.device(role).uri);
    EXPECT_EQ(rig.device(role).serial, back.device(role).serial);
    // Poses pass through roll-pitch-yaw in degrees: exact to rounding, not bit for bit.
    EXPECT_TRUE(rig.camera(role).X_WC().isApprox(back.camera(role).X_WC(), 1e-13));
  }
}

// Angles recomputed from the rotation matrix read back only to rounding: the toed-in rig
// saved as yaw -9.999999999999998 and roll -4.85e-16, and each save moved it a little more
// (found by tests/fuzz). A rig that was read is saved with its own angles.
TEST(RigTest, SavingARigThatWasReadKeepsItsAnglesAndSavingAgainChangesNothing) {
  const ScratchDir dir;
  Rig::Load(SourcePath("scenes/rigs/toed_in_rig.yaml")).Save(dir.path() / "saved.yaml");
  Rig::Load(dir.path() / "saved.yaml").Save(dir.path() / "saved_again.yaml");
  const std::string saved = FileText(dir.path() / "saved.yaml");
  EXPECT_THAT(saved, ::testing::HasSubstr("rpy_deg: [0, 35, -10]"));
  EXPECT_THAT(saved, ::testing::HasSubstr("rpy_deg: [0, 35, 10]"));
  EXPECT_EQ(FileText(dir.path() / "saved_again.yaml"), saved);
}

TEST(RigTest, AOneSidedRigReadsSavesAndReportsOnlyItsSide) {
  const ScratchDir dir;
  const Rig rig = Rig::Load(dir.Write("left.yaml", "rig:" + Camera("left", 0.2) + Camera("center", 0.0)));
  EXPECT_TRUE(rig.has(CameraRole::kLeft));
  EXPECT_TRUE(rig.has(CameraRole::kCenter));
  EXPECT_FALSE(rig.has(CameraRole::kRight));
  const ParallelViewReport report = rig.ParallelView();
  EXPECT_TRUE(report.parallel()) << report.ToString();  // the missing side is no deviation
  EXPECT_TRUE(report.left.present);
  EXPECT_FALSE(report.right.present);
  EXPECT_NEAR(report.left.baseline_mm, 200.0, 1e-9);
  EXPECT_THAT(report.ToString(), ::testing::HasSubstr("right: none"));
  // Saved, it stays one-sided.
  rig.Save(dir.path() / "saved.yaml");
  EXPECT_FALSE(Rig::Load(dir.path() / "saved.yaml").has(CameraRole::kRight));
  // A full rig without one side, and what cannot be left out.
  const Rig full = Rig::Load(dir.Write("rig.yaml", RigText()));
  EXPECT_FALSE(full.WithoutSide(CameraRole::kLeft).has(CameraRole::kLeft));
  EXPECT_INPUT_ERROR(full.WithoutSide(CameraRole::kCenter), "the center camera cannot be left out");
  EXPECT_INPUT_ERROR(rig.WithoutSide(CameraRole::kLeft), "it would have no side camera");
}

TEST(RigTest, ReportsARotatedCamera) {
  const Rig parallel = Rig::Load(SourcePath("scenes/rigs/paper_rig.yaml"));
  PerCamera<CameraIntrinsics> k;
  PerCamera<Eigen::Isometry3d> X_WB;
  for (CameraRole role : kCameraRoles) {
    k[role] = parallel.camera(role).intrinsics();
    X_WB[role] = parallel.X_WB(role);
  }
  // Turn the right camera 2 degrees about its optical axis (roll about body x).
  X_WB.right() = X_WB.right() * PoseFromXyzRpy({0, 0, 0}, {DegToRad(2.0), 0, 0});
  const ParallelViewReport report = Rig(k, X_WB).ParallelView();
  EXPECT_FALSE(report.parallel());
  EXPECT_NEAR(report.right.rotation_deg, 2.0, 1e-9);
  EXPECT_NEAR(report.left.rotation_deg, 0.0, 1e-9);
  // A roll by 2 degrees moves the image corners (about 400 px from the center) by about
  // 400 * sin(2 deg) = 14 px vertically.
  EXPECT_GT(report.right.row_error_px, 10.0);
  EXPECT_LT(report.right.row_error_px, 16.0);
  ASSERT_EQ(report.deviations.size(), 1u);
  EXPECT_THAT(report.deviations[0], ::testing::HasSubstr("right camera: rows are off by up to"));
  EXPECT_THAT(report.deviations[0], ::testing::HasSubstr("rotation 2.000 deg"));
}

TEST(RigTest, ReportsAVerticalOffsetAndAFocalMismatch) {
  PerCamera<CameraIntrinsics> k;
  k = PerCamera<CameraIntrinsics>::Filled({640, 480, 570.0, 570.0, 319.5, 239.5, {}});
  k.left().fx = k.left().fy = 580.0;
  PerCamera<Eigen::Isometry3d> X_WB = {PoseFromXyzRpy({0, 0.2, 1.01}, {0, 0, 0}),
                                           PoseFromXyzRpy({0, 0, 1.0}, {0, 0, 0}),
                                           PoseFromXyzRpy({0, -0.2, 1.0}, {0, 0, 0})};
  const ParallelViewReport report = Rig(k, X_WB).ParallelView();
  EXPECT_FALSE(report.parallel());
  // 10 mm higher: its optical frame's y (down) is -10 mm; rows move by f * 0.01 / 1 m.
  EXPECT_NEAR(report.left.offset_C_mm.y(), -10.0, 1e-9);
  EXPECT_NEAR(report.left.row_error_px, 5.8, 0.05);
  EXPECT_NEAR(report.left.focal_mismatch, 10.0 / 570.0, 1e-12);
  EXPECT_NEAR(report.right.row_error_px, 0.0, 1e-9);
  ASSERT_EQ(report.deviations.size(), 2u) << report.ToString();
  EXPECT_THAT(report.deviations[0], ::testing::HasSubstr("vertical offset -10.0 mm"));
  EXPECT_THAT(report.deviations[1], ::testing::HasSubstr("focal length differs from the center camera's by 1.75%"));
}

TEST(RigTest, ReportsSwappedSides) {
  PerCamera<CameraIntrinsics> k;
  k = PerCamera<CameraIntrinsics>::Filled({640, 480, 570.0, 570.0, 319.5, 239.5, {}});
  PerCamera<Eigen::Isometry3d> X_WB = {PoseFromXyzRpy({0, -0.2, 1}, {0, 0, 0}),
                                           PoseFromXyzRpy({0, 0, 1}, {0, 0, 0}),
                                           PoseFromXyzRpy({0, 0.2, 1}, {0, 0, 0})};
  const ParallelViewReport report = Rig(k, X_WB).ParallelView();
  ASSERT_EQ(report.deviations.size(), 2u);
  EXPECT_THAT(report.deviations[0], ::testing::HasSubstr("left camera: it is not to the left"));
}

TEST(RigTest, FileErrorsNameFileLineFieldAndValue) {
  const ScratchDir dir;
  EXPECT_INPUT_ERROR(Rig::Load(dir.path() / "missing.yaml"), "missing.yaml: cannot open the file");
  EXPECT_INPUT_ERROR(Rig::Load(dir.Write("syntax.yaml", "rig:\n  left: [1, 2\n")), "syntax.yaml:3:1: not valid YAML");
  EXPECT_INPUT_ERROR(Rig::Load(dir.Write("empty.yaml", "")), "empty.yaml: the file is empty");

  std::string text = RigText();
  text.replace(text.find("width: 640"), 10, "width: -13");
  EXPECT_INPUT_ERROR(Rig::Load(dir.Write("width.yaml", text)),
                     "width.yaml:3: camera \"left\": width (\"-13\") should be a whole number in [1, 8192]");

  text = RigText();
  text.replace(text.find("fx: 570.3"), 9, "fxx: 570.3");
  try {
    Rig::Load(dir.Write("typo.yaml", text));
    ADD_FAILURE() << "a typo passed";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("typo.yaml:5: camera \"left\": unknown key \"fxx\""));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("camera \"left\": missing \"fx\" (a number)"));
  }

  text = "rig:" + Camera("center", 0.0);
  EXPECT_INPUT_ERROR(Rig::Load(dir.Write("one.yaml", text)),
                     "one.yaml:2: the rig has neither a left nor a right camera; expected the center and at least one side");

  text = RigText();
  text.replace(text.find("cx: 319.5"), 9, "cx: middle");
  EXPECT_INPUT_ERROR(Rig::Load(dir.Write("type.yaml", text)),
                     "type.yaml:7: camera \"left\": cx (\"middle\") should be a finite number");

  text = RigText();
  text.replace(text.find("rpy_deg: [0, 10, 0]"), 19, "rpy_deg: [0, 10]");
  EXPECT_INPUT_ERROR(Rig::Load(dir.Write("pose.yaml", text)), "pose.yaml:9: camera \"left\": rpy_deg has 2 values; expected 3");

  EXPECT_INPUT_ERROR(Rig::Load(dir.Write("norig.yaml", "cameras: {}\n")), "norig.yaml:1: missing \"rig\"");
}

}  // namespace
}  // namespace halfdr
