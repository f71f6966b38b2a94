#pragma once

// A rig in the formats other tools load (docs/formats.md, "Rig file"; `halfdr rig export` and
// `halfdr rig import`).
//
// OpenCV (cv::FileStorage YAML, one file), per camera present, ROLE being left, center or
// right:
//   ROLE_image_size  [width, height]
//   ROLE_K           3x3 camera matrix
//   ROLE_D           1xN distortion coefficients, OpenCV's order (k1 k2 p1 p2 k3 ...)
//   ROLE_R, ROLE_T   3x3 and 3x1: a point in the center camera's optical frame to this
//                    camera's (x_ROLE = R x_center + T, metres), as cv::stereoCalibrate
//                    gives them; the center's are I and 0
// and the center's optical frame in the world: world_R_center, world_T_center
// (x_world = R x_center + T).
//
// ROS (a directory): ROLE.yaml per camera, a camera_info file as camera_calibration_parsers
// reads it (plumb_bob distortion, the identity rectification, P = [K | 0]), and
// static_transforms.yaml: per camera the transform from the world frame to the camera's
// optical frame (frame ids `world` and `ROLE_optical`, translation in metres, rotation as
// a quaternion x, y, z, w), the arguments of tf2_ros's static_transform_publisher.

#include <filesystem>

#include "halfdr/geometry/rig.h"

namespace halfdr {

void WriteRigOpenCv(const Rig& rig, const std::filesystem::path& file);
// Throws InputError naming the file and the node that is missing or malformed.
Rig ReadRigOpenCv(const std::filesystem::path& file);

// Writes dir/ROLE.yaml per camera and dir/static_transforms.yaml (dir is created).
void WriteRigRos(const Rig& rig, const std::filesystem::path& dir);
// Reads what WriteRigRos writes. Throws InputError naming the file and the field.
Rig ReadRigRos(const std::filesystem::path& dir);

}  // namespace halfdr
