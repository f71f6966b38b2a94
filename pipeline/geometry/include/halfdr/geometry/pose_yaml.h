#pragma once

// A pose in halfdr's YAML files ({xyz_m: [x, y, z], rpy_deg: [r, p, y]}), read with the
// field readers of yaml_fields.h and written back exactly.

#include <Eigen/Geometry>
#include <yaml-cpp/yaml.h>

#include "halfdr/common/yaml_fields.h"

namespace halfdr::yaml {

// A pose written as {xyz_m: [x, y, z], rpy_deg: [roll, pitch, yaw]} (see pose.h for
// the angle convention); both keys default to zero. The angles as written go to *rpy_deg
// when given.
Eigen::Isometry3d ReadPose(MapReader& pose, Eigen::Vector3d* rpy_deg = nullptr);
// Writes a pose in the form ReadPose reads, with enough digits to read back exactly.
// Angles computed from a rotation matrix read back to that matrix only to rounding; a pose
// that was read is written with its own angles (rpy_deg, from ReadPose) so that writing it
// again gives the same text.
void EmitPose(YAML::Emitter& out, const Eigen::Isometry3d& X);
void EmitPose(YAML::Emitter& out, const Eigen::Isometry3d& X, const Eigen::Vector3d& rpy_deg);

}  // namespace halfdr::yaml
