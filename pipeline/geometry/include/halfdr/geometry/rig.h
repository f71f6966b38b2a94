#pragma once

// The three-sensor rig: left, center and right RGB-D cameras (see camera.h for frames and
// image conventions). The paper's method assumes a parallel-view rig: same orientation,
// same height, baselines along the image rows. ParallelViewReport says how far a rig is
// from that.
//
// Rig files are plain YAML (documented in docs/formats.md, "Rig file"):
//   rig:
//     left:   { width: 640, height: 480, fx: 570.3, fy: 570.3, cx: 319.5, cy: 239.5,
//               distortion: [0, 0, 0, 0, 0],
//               pose: { xyz_m: [x, y, z], rpy_deg: [roll, pitch, yaw] },
//               uri: "...", serial: "..." }   # optional: the live sensor (openni2_source.h)
//     center: { ... }
//     right:  { ... }
// pose is X_WB, the sensor body frame (x along the optical axis, y left, z up) in the
// world; the optical frame is X_WC = X_WB * [OpticalInBody(), 0].
//
// One of the two side cameras may be left out (a one-sided rig: a stereo pair, or a rig
// whose second side sensor is not there); the center and at least one side are required.

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "halfdr/geometry/camera.h"
#include "halfdr/geometry/per_camera.h"

namespace halfdr {

namespace yaml {
class MapReader;
}

// How one side camera deviates from the ideal parallel placement beside the center.
struct SideAlignment {
  bool present = true;           // false for a side the rig does not have (all else zero)
  double baseline_mm = 0;        // distance between the optical centers
  Eigen::Vector3d offset_C_mm = Eigen::Vector3d::Zero();  // side optical center in the center optical frame
  double rotation_deg = 0;       // angle of R_CS, the side orientation relative to center
  // Largest |v_actual - v_ideal| over the center image's corners and middle for points at
  // the reference depth, where "ideal" is the same camera moved onto the center's x axis
  // with the center's orientation. This is what breaks the row-wise search of eqs. 2-6.
  double row_error_px = 0;
  double focal_mismatch = 0;  // max(|fx_S - fx_C|, |fy_S - fy_C|) / fx_C
};

struct ParallelViewTolerance {
  double reference_depth_m = 1.0;
  double max_row_error_px = 0.5;
  double max_focal_mismatch = 0.005;
};

struct ParallelViewReport {
  SideAlignment left;
  SideAlignment right;
  ParallelViewTolerance tolerance;
  // One line per deviation beyond the tolerance; empty for a parallel rig.
  std::vector<std::string> deviations;
  bool parallel() const { return deviations.empty(); }
  // Human-readable, several lines.
  std::string ToString() const;
};

// Which live device a camera is: its OpenNI2 URI or its serial number (either may be empty).
struct SensorDevice {
  std::string uri;
  std::string serial;
};

class Rig {
 public:
  Rig() = default;
  // X_WB poses of the sensor bodies.
  Rig(PerCamera<CameraIntrinsics> intrinsics, PerCamera<Eigen::Isometry3d> X_WB);

  // Reads a rig file. Throws InputError listing every problem with file and line.
  static Rig Load(const std::filesystem::path& path);
  // Reads the mapping under "rig:" (also used for rigs inline in scene files). Problems go
  // to the reader's ProblemList.
  static Rig Read(yaml::MapReader& rig);
  // Writes a rig file that Load reads back to the same cameras (every number in its
  // shortest form that reads back exactly); the file appears whole or not at all.
  void Save(const std::filesystem::path& path) const;
  std::string ToYaml() const;

  // Whether the rig has this camera (the center always; a side may be missing).
  bool has(CameraRole role) const { return present_[role]; }
  // The rig without that side camera. Throws InputError for the center or the last side.
  Rig WithoutSide(CameraRole side) const;
  // The rig of the present cameras from their intrinsics and the poses of their optical
  // frames in the world (X_WC, as calibration and other tools' formats give them); the
  // absent sides are left out, whatever their entries hold.
  static Rig FromOptical(PerCamera<CameraIntrinsics> intrinsics, const PerCamera<Eigen::Isometry3d>& X_WC,
                         const PerCamera<bool>& present);

  // A missing camera's intrinsics and pose are meaningless; check has() first.
  const PinholeCamera& camera(CameraRole role) const { return cameras_[role]; }
  const PinholeCamera& left() const { return camera(CameraRole::kLeft); }
  const PinholeCamera& center() const { return camera(CameraRole::kCenter); }
  const PinholeCamera& right() const { return camera(CameraRole::kRight); }
  const Eigen::Isometry3d& X_WB(CameraRole role) const { return X_WB_[role]; }

  const SensorDevice& device(CameraRole role) const { return devices_[role]; }
  void set_device(CameraRole role, SensorDevice device) { devices_[role] = std::move(device); }

  ParallelViewReport ParallelView(const ParallelViewTolerance& tolerance = {}) const;

 private:
  PerCamera<SensorDevice> devices_;
  PerCamera<bool> present_ = PerCamera<bool>::Filled(true);
  PerCamera<PinholeCamera> cameras_;
  PerCamera<Eigen::Isometry3d> X_WB_ = PerCamera<Eigen::Isometry3d>::Filled(Eigen::Isometry3d::Identity());
  // The pose angles of a rig that was read (degrees, as the file gave them), which Save
  // writes back: angles recomputed from X_WB read back only to rounding, and each save
  // would move the cameras by a little.
  PerCamera<std::optional<Eigen::Vector3d>> rpy_deg_;
};

// X_WC of the optical frame for a sensor body pose X_WB.
Eigen::Isometry3d OpticalPose(const Eigen::Isometry3d& X_WB);

}  // namespace halfdr
