#pragma once

// Small pose helpers shared by rig, robot and scene files. Angles follow URDF: roll about
// x, pitch about y, yaw about z, fixed axes, R = Rz(yaw) * Ry(pitch) * Rx(roll).

#include <numbers>

#include <Eigen/Geometry>

namespace halfdr {

// The one pi of the project.
inline constexpr double kPi = std::numbers::pi;
inline constexpr double DegToRad(double deg) { return deg * kPi / 180.0; }
inline constexpr double RadToDeg(double rad) { return rad * 180.0 / kPi; }
// Degrees per radian, for angles shown in degrees (a product rounds unlike RadToDeg's quotient).
inline constexpr double kDegPerRad = 180.0 / kPi;

Eigen::Matrix3d RotationFromRpy(const Eigen::Vector3d& rpy_rad);
// The inverse of RotationFromRpy, with pitch in [-pi/2, pi/2].
Eigen::Vector3d RpyFromRotation(const Eigen::Matrix3d& R);
Eigen::Isometry3d PoseFromXyzRpy(const Eigen::Vector3d& xyz_m, const Eigen::Vector3d& rpy_rad);
// Angle of the rotation R in radians, in [0, pi].
double RotationAngle(const Eigen::Matrix3d& R);

}  // namespace halfdr
