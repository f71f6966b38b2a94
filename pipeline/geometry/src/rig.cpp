#include "halfdr/geometry/rig.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "halfdr/common/files.h"
#include "halfdr/common/error.h"
#include "halfdr/common/limits.h"
#include "halfdr/geometry/pose.h"
#include "halfdr/common/yaml_fields.h"
#include "halfdr/geometry/pose_yaml.h"

namespace halfdr {

const char* ToString(CameraRole role) { return NameOf(kCameraRoleNames, role); }

std::optional<CameraRole> ParseCameraRole(std::string_view text) { return ValueNamed(kCameraRoleNames, text); }

Eigen::Isometry3d OpticalPose(const Eigen::Isometry3d& X_WB) {
  Eigen::Isometry3d X_BC = Eigen::Isometry3d::Identity();
  X_BC.linear() = OpticalInBody();
  return X_WB * X_BC;
}

Rig::Rig(PerCamera<CameraIntrinsics> intrinsics, PerCamera<Eigen::Isometry3d> X_WB)
    : X_WB_(X_WB) {
  ProblemList problems;
  for (CameraRole role : kCameraRoles) {
    for (const std::string& problem : intrinsics[role].Problems()) {
      problems.Add(std::string("camera \"") + ToString(role) + "\": " + problem);
    }
  }
  problems.ThrowIfAny();
  for (CameraRole role : kCameraRoles) {
    cameras_[role] = PinholeCamera(std::move(intrinsics[role]), OpticalPose(X_WB_[role]));
  }
}

Rig Rig::Read(yaml::MapReader& rig) {
  PerCamera<CameraIntrinsics> intrinsics;
  PerCamera<Eigen::Isometry3d> X_WB;
  PerCamera<SensorDevice> devices;
  PerCamera<Eigen::Vector3d> rpy_deg = PerCamera<Eigen::Vector3d>::Filled(Eigen::Vector3d::Zero());
  PerCamera<bool> present = PerCamera<bool>::Filled(true);
  for (CameraRole role : kSideRoles) present[role] = rig.Has(ToString(role));
  if (!present.left() && !present.right()) {
    rig.Problem("the rig has neither a left nor a right camera; expected the center and at least one side");
  }
  for (CameraRole role : kCameraRoles) {
    if (!present[role]) continue;
    const std::string context = std::string("camera \"") + ToString(role) + "\"";
    yaml::MapReader camera = rig.Map(ToString(role), context);
    CameraIntrinsics& k = intrinsics[role];
    const std::size_t problems_before = camera.problems()->size();
    k.width = camera.Integer("width", 1, limits::kMaxImageSide);
    k.height = camera.Integer("height", 1, limits::kMaxImageSide);
    // A size that is not one (its problem already listed) leaves the principal point
    // unchecked: its range is the image's.
    if (camera.problems()->size() != problems_before) k.width = k.height = limits::kMaxImageSide;
    k.fx = camera.Number("fx");
    k.fy = camera.Number("fy");
    k.cx = camera.Number("cx");
    k.cy = camera.Number("cy");
    k.distortion = camera.OptionalNumbers("distortion").value_or(std::vector<double>{});
    yaml::MapReader pose = camera.Map("pose", context);
    X_WB[role] = yaml::ReadPose(pose, &rpy_deg[role]);
    devices[role].uri = camera.String("uri", "");
    devices[role].serial = camera.String("serial", "");
    if (camera.valid()) {
      for (const std::string& problem : k.Problems()) camera.Problem(problem);
    }
    camera.RejectUnknownKeys();
  }
  rig.RejectUnknownKeys();
  // Construct from values already validated above; invalid ones were reported there and
  // the caller throws before using this rig, so give the constructor harmless stand-ins.
  for (CameraIntrinsics& k : intrinsics) {
    if (!k.Problems().empty()) k = CameraIntrinsics{1, 1, 1, 1, 0, 0, {}};
  }
  // A missing side gets the center's camera as a stand-in that nothing reads (has() is false).
  for (CameraRole role : kSideRoles) {
    if (!present[role]) {
      intrinsics[role] = intrinsics.center();
      X_WB[role] = X_WB.center();
    }
  }
  Rig result(std::move(intrinsics), X_WB);
  for (CameraRole role : kCameraRoles) {
    result.set_device(role, devices[role]);
    if (present[role]) result.rpy_deg_[role] = rpy_deg[role];
  }
  result.present_ = present;
  return result;
}

Rig Rig::WithoutSide(CameraRole side) const {
  if (side == CameraRole::kCenter) throw InputError("rig: the center camera cannot be left out");
  if (!has(Opposite(side))) {
    throw InputError(std::string("rig: without the ") + ToString(side) +
                     " camera it would have no side camera; expected the center and at least one side");
  }
  Rig out = *this;
  out.present_[side] = false;
  out.devices_[side] = SensorDevice{};
  return out;
}

Rig Rig::FromOptical(PerCamera<CameraIntrinsics> intrinsics, const PerCamera<Eigen::Isometry3d>& X_WC,
                     const PerCamera<bool>& present) {
  PerCamera<Eigen::Isometry3d> X_WB;
  for (CameraRole role : kCameraRoles) {
    const Eigen::Isometry3d& X = present[role] ? X_WC[role] : X_WC.center();
    X_WB[role] = X;
    X_WB[role].linear() = X.linear() * OpticalInBody().transpose();  // X_WC = X_WB R_BC
    if (!present[role]) intrinsics[role] = intrinsics.center();
  }
  Rig rig(intrinsics, X_WB);
  for (CameraRole role : kSideRoles) {
    if (!present[role]) rig = rig.WithoutSide(role);
  }
  return rig;
}

Rig Rig::Load(const std::filesystem::path& path) {
  const YAML::Node root = yaml::LoadFile(path);
  ProblemList problems;
  yaml::MapReader top(root, path.string(), "", &problems);
  yaml::MapReader rig_map = top.Map("rig", "");
  Rig rig = Rig::Read(rig_map);
  top.RejectUnknownKeys();
  problems.ThrowIfAny();
  return rig;
}

std::string Rig::ToYaml() const {
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "rig" << YAML::Value << YAML::BeginMap;
  for (CameraRole role : kCameraRoles) {
    if (!has(role)) continue;
    const CameraIntrinsics& k = camera(role).intrinsics();
    out << YAML::Key << ToString(role) << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "width" << YAML::Value << k.width;
    out << YAML::Key << "height" << YAML::Value << k.height;
    out << YAML::Key << "fx" << YAML::Value << FormatNumber(k.fx);
    out << YAML::Key << "fy" << YAML::Value << FormatNumber(k.fy);
    out << YAML::Key << "cx" << YAML::Value << FormatNumber(k.cx);
    out << YAML::Key << "cy" << YAML::Value << FormatNumber(k.cy);
    out << YAML::Key << "distortion" << YAML::Value;
    yaml::EmitNumbers(out, k.distortion);
    out << YAML::Key << "pose" << YAML::Value;
    if (rpy_deg_[role]) {
      yaml::EmitPose(out, X_WB(role), *rpy_deg_[role]);
    } else {
      yaml::EmitPose(out, X_WB(role));
    }
    if (!device(role).uri.empty()) out << YAML::Key << "uri" << YAML::Value << device(role).uri;
    if (!device(role).serial.empty()) out << YAML::Key << "serial" << YAML::Value << device(role).serial;
    out << YAML::EndMap;
  }
  out << YAML::EndMap << YAML::EndMap;
  return std::string("# halfdr rig file; see README.md, \"Rig file\".\n") + out.c_str() + "\n";
}

void Rig::Save(const std::filesystem::path& path) const { WriteTextFile(path, ToYaml(), "the rig file"); }

namespace {

SideAlignment Align(const PinholeCamera& center, const PinholeCamera& side,
                    const ParallelViewTolerance& tolerance) {
  SideAlignment a;
  const Eigen::Isometry3d X_CS = center.X_WC().inverse() * side.X_WC();
  a.offset_C_mm = X_CS.translation() * 1e3;
  a.baseline_mm = a.offset_C_mm.norm();
  a.rotation_deg = RadToDeg(RotationAngle(X_CS.linear()));
  const CameraIntrinsics& kc = center.intrinsics();
  const CameraIntrinsics& ks = side.intrinsics();
  a.focal_mismatch = std::max(std::abs(ks.fx - kc.fx), std::abs(ks.fy - kc.fy)) / kc.fx;

  // The ideal partner: the side camera's intrinsics, the center's orientation, its optical
  // center moved onto the center's x axis.
  Eigen::Isometry3d X_WIdeal = center.X_WC();
  X_WIdeal.translation() = center.X_WC() * Eigen::Vector3d(X_CS.translation().x(), 0, 0);
  const PinholeCamera ideal(ks, X_WIdeal);
  const double w = kc.width - 1.0;
  const double h = kc.height - 1.0;
  const Eigen::Vector2d probes[] = {{0, 0}, {w, 0}, {0, h}, {w, h}, {w / 2, h / 2}};
  for (const Eigen::Vector2d& uv : probes) {
    const Eigen::Vector3d p_W = center.Unproject(uv, tolerance.reference_depth_m);
    double z_actual = 0;
    const Eigen::Vector2d actual = side.Project(p_W, &z_actual);
    const Eigen::Vector2d expected = ideal.Project(p_W);
    if (z_actual <= 0) {
      a.row_error_px = std::numeric_limits<double>::infinity();
      continue;
    }
    a.row_error_px = std::max(a.row_error_px, std::abs(actual.y() - expected.y()));
  }
  return a;
}

void AddDeviations(const char* name, const SideAlignment& a, const ParallelViewTolerance& t,
                   std::vector<std::string>* deviations) {
  const std::string side = std::string(name) + " camera: ";
  if (!(a.row_error_px <= t.max_row_error_px)) {
    deviations->push_back(side + "rows are off by up to " + FormatFixed(a.row_error_px, 2) +
                          " px at " + FormatFixed(t.reference_depth_m, 2) + " m (limit " +
                          FormatFixed(t.max_row_error_px, 2) + " px): rotation " +
                          FormatFixed(a.rotation_deg, 3) + " deg from the center camera, vertical offset " +
                          FormatFixed(a.offset_C_mm.y(), 1) + " mm, depth offset " +
                          FormatFixed(a.offset_C_mm.z(), 1) + " mm");
  }
  if (!(a.focal_mismatch <= t.max_focal_mismatch)) {
    deviations->push_back(side + "focal length differs from the center camera's by " +
                          FormatFixed(100 * a.focal_mismatch, 2) + "% (limit " +
                          FormatFixed(100 * t.max_focal_mismatch, 2) + "%)");
  }
}

}  // namespace

ParallelViewReport Rig::ParallelView(const ParallelViewTolerance& tolerance) const {
  ParallelViewReport report;
  report.tolerance = tolerance;
  for (CameraRole side : kSideRoles) {
    SideAlignment& a = side == CameraRole::kLeft ? report.left : report.right;
    if (!has(side)) {
      a = SideAlignment{};
      a.present = false;
      continue;
    }
    a = Align(center(), camera(side), tolerance);
    AddDeviations(ToString(side), a, tolerance, &report.deviations);
  }
  if (has(CameraRole::kLeft) && !(report.left.offset_C_mm.x() < 0)) {
    report.deviations.push_back("left camera: it is not to the left of the center camera (x = " +
                                FormatFixed(report.left.offset_C_mm.x(), 1) +
                                " mm in the center optical frame; expected negative)");
  }
  if (has(CameraRole::kRight) && !(report.right.offset_C_mm.x() > 0)) {
    report.deviations.push_back("right camera: it is not to the right of the center camera (x = " +
                                FormatFixed(report.right.offset_C_mm.x(), 1) +
                                " mm in the center optical frame; expected positive)");
  }
  return report;
}

std::string ParallelViewReport::ToString() const {
  std::ostringstream out;
  for (const auto& [name, a] : {std::pair<const char*, const SideAlignment&>{"left", left},
                                {"right", right}}) {
    if (!a.present) {
      out << name << ": none (a one-sided rig)\n";
      continue;
    }
    out << name << ": baseline " << FormatFixed(a.baseline_mm, 1) << " mm (x " << FormatFixed(a.offset_C_mm.x(), 1)
        << ", y " << FormatFixed(a.offset_C_mm.y(), 1) << ", z " << FormatFixed(a.offset_C_mm.z(), 1)
        << " mm in the center optical frame), rotation " << FormatFixed(a.rotation_deg, 3)
        << " deg, row error " << FormatFixed(a.row_error_px, 2) << " px at "
        << FormatFixed(tolerance.reference_depth_m, 2) << " m, focal mismatch "
        << FormatFixed(100 * a.focal_mismatch, 2) << "%\n";
  }
  if (parallel()) {
    out << "parallel-view: yes (within " << FormatFixed(tolerance.max_row_error_px, 2) << " px)\n";
  } else {
    out << "parallel-view: NO\n";
    for (const std::string& d : deviations) out << "  " << d << "\n";
  }
  return out.str();
}

}  // namespace halfdr
