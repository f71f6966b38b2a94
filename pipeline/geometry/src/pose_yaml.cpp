#include "halfdr/geometry/pose_yaml.h"

#include <algorithm>
#include <cmath>

#include "halfdr/common/format.h"
#include "halfdr/common/limits.h"
#include "halfdr/geometry/pose.h"

namespace halfdr::yaml {

Eigen::Isometry3d ReadPose(MapReader& pose, Eigen::Vector3d* rpy_deg) {
  const std::vector<double> xyz = pose.OptionalNumbers("xyz_m", 3).value_or(std::vector<double>(3, 0.0));
  const std::vector<double> rpy = pose.OptionalNumbers("rpy_deg", 3).value_or(std::vector<double>(3, 0.0));
  if (std::max({std::abs(xyz[0]), std::abs(xyz[1]), std::abs(xyz[2])}) > limits::kMaxExtentM) {
    pose.Problem("xyz_m", "xyz_m (" + FormatNumber(xyz[0]) + ", " + FormatNumber(xyz[1]) + ", " + FormatNumber(xyz[2]) +
                              ") should lie within " + FormatNumber(limits::kMaxExtentM) +
                              " m of the origin on each axis (docs/formats.md, \"Limits\")");
  }
  // Any rotation is three angles within a turn; beyond that the sines lose their digits.
  if (std::max({std::abs(rpy[0]), std::abs(rpy[1]), std::abs(rpy[2])}) > 360 ||
      !std::isfinite(rpy[0] + rpy[1] + rpy[2])) {
    pose.Problem("rpy_deg", "rpy_deg (" + FormatNumber(rpy[0]) + ", " + FormatNumber(rpy[1]) + ", " + FormatNumber(rpy[2]) +
                                ") should each be a number of degrees in [-360, 360]");
  }
  pose.RejectUnknownKeys();
  if (rpy_deg != nullptr) *rpy_deg = {rpy[0], rpy[1], rpy[2]};
  return PoseFromXyzRpy({xyz[0], xyz[1], xyz[2]},
                        {DegToRad(rpy[0]), DegToRad(rpy[1]), DegToRad(rpy[2])});
}

void EmitPose(YAML::Emitter& out, const Eigen::Isometry3d& X) {
  const Eigen::Vector3d rpy = RpyFromRotation(X.linear());
  EmitPose(out, X, {RadToDeg(rpy.x()), RadToDeg(rpy.y()), RadToDeg(rpy.z())});
}

void EmitPose(YAML::Emitter& out, const Eigen::Isometry3d& X, const Eigen::Vector3d& rpy_deg) {
  const Eigen::Vector3d xyz = X.translation();
  out << YAML::BeginMap;
  out << YAML::Key << "xyz_m" << YAML::Value;
  EmitNumbers(out, {xyz.x(), xyz.y(), xyz.z()});
  out << YAML::Key << "rpy_deg" << YAML::Value;
  EmitNumbers(out, {rpy_deg.x(), rpy_deg.y(), rpy_deg.z()});
  out << YAML::EndMap;
}

}  // namespace halfdr::yaml
