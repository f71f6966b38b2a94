#include "halfdr/input/device_uri.h"

#include <gtest/gtest.h>

namespace halfdr {
namespace {

TEST(DeviceUriTest, SimulatedSensorsAreNamedByRole) {
  EXPECT_EQ(SimDeviceUri(CameraRole::kLeft), "halfdr-sim://left");
  EXPECT_EQ(SimDeviceUri(CameraRole::kCenter), "halfdr-sim://center");
  EXPECT_EQ(SimDeviceUri(CameraRole::kRight), "halfdr-sim://right");
}

TEST(DeviceUriTest, DatasetSensorUriRoundTrips) {
  for (CameraRole role : kCameraRoles) {
    const std::string uri = DatasetSensorUri(role, "/data/rec@1");
    EXPECT_EQ(uri, std::string("halfdr-dataset://") + ToString(role) + "@/data/rec@1");
    const std::optional<DatasetSensorAddress> address = ParseDatasetSensorUri(uri);
    ASSERT_TRUE(address) << uri;
    EXPECT_EQ(address->role, role);
    EXPECT_EQ(address->dataset_dir, "/data/rec@1");
  }
}

TEST(DeviceUriTest, DatasetSensorUriMakesTheDirectoryAbsolute) {
  const std::string uri = DatasetSensorUri(CameraRole::kLeft, "rec");
  const std::optional<DatasetSensorAddress> address = ParseDatasetSensorUri(uri);
  ASSERT_TRUE(address) << uri;
  EXPECT_EQ(address->dataset_dir, std::filesystem::absolute("rec"));
}

TEST(DeviceUriTest, OtherUrisAreNotDatasetSensors) {
  EXPECT_FALSE(ParseDatasetSensorUri("halfdr-sim://left"));
  EXPECT_FALSE(ParseDatasetSensorUri("halfdr-dataset://left"));          // no '@'
  EXPECT_FALSE(ParseDatasetSensorUri("halfdr-dataset://middle@/data"));  // no such role
  EXPECT_FALSE(ParseDatasetSensorUri("file://left@/data"));
  EXPECT_FALSE(ParseDatasetSensorUri(""));
}

}  // namespace
}  // namespace halfdr
