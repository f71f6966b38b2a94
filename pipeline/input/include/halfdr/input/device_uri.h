#pragma once

// The URIs of the devices halfdr's simulated-sensor OpenNI2 driver (sim/openni2_driver)
// serves, written once for both sides: the pipeline, which opens such devices, and the
// driver, which offers them.
//
//   halfdr-sim://ROLE          one of the simulator's three sensors (ROLE: left, center,
//                              right; docs/live.md, "Simulated sensors")
//   halfdr-dataset://ROLE@DIR  the sensor ROLE of the dataset directory DIR (dataset.h),
//                              an absolute path; how `halfdr record --oni` hands a dataset
//                              to OpenNI2's recorder (openni2_recorder.h)

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "halfdr/geometry/per_camera.h"

namespace halfdr {

inline constexpr std::string_view kSimUriScheme = "halfdr-sim://";
inline constexpr std::string_view kDatasetUriScheme = "halfdr-dataset://";

// "halfdr-sim://left".
std::string SimDeviceUri(CameraRole role);

// "halfdr-dataset://left@/absolute/dir". A relative `dataset_dir` is made absolute here:
// the driver does not share the caller's idea of the working directory.
std::string DatasetSensorUri(CameraRole role, const std::filesystem::path& dataset_dir);

// What a halfdr-dataset:// URI names.
struct DatasetSensorAddress {
  CameraRole role = CameraRole::kCenter;
  std::filesystem::path dataset_dir;  // as written in the URI, everything after the first '@'
};

// The sensor and directory of a halfdr-dataset:// URI; none for another scheme, a URI
// without '@' or a role other than left, center and right.
std::optional<DatasetSensorAddress> ParseDatasetSensorUri(std::string_view uri);

}  // namespace halfdr
