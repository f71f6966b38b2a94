#include "halfdr/input/device_uri.h"

namespace halfdr {

std::string SimDeviceUri(CameraRole role) { return std::string(kSimUriScheme) + ToString(role); }

std::string DatasetSensorUri(CameraRole role, const std::filesystem::path& dataset_dir) {
  return std::string(kDatasetUriScheme) + ToString(role) + "@" + std::filesystem::absolute(dataset_dir).string();
}

std::optional<DatasetSensorAddress> ParseDatasetSensorUri(std::string_view uri) {
  const std::size_t at = uri.find('@');
  if (!uri.starts_with(kDatasetUriScheme) || at == std::string_view::npos) return std::nullopt;
  const std::optional<CameraRole> role =
      ParseCameraRole(uri.substr(kDatasetUriScheme.size(), at - kDatasetUriScheme.size()));
  if (!role) return std::nullopt;
  return DatasetSensorAddress{*role, std::filesystem::path(uri.substr(at + 1))};
}

}  // namespace halfdr
