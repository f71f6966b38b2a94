#include "halfdr/geometry/rig_formats.h"

#include <fstream>

#include <opencv2/core.hpp>

#include "halfdr/common/error.h"
#include "test_support.h"

namespace halfdr {
namespace {

namespace fs = std::filesystem;

// The shipped rigs (paper, misaligned, toed in, with lenses) and a one-sided one.
std::vector<std::pair<std::string, Rig>> Rigs() {
  std::vector<std::pair<std::string, Rig>> rigs;
  for (const char* name : {"paper_rig", "misaligned_rig", "toed_in_rig", "distorted_rig"}) {
    rigs.emplace_back(name, Rig::Load(fs::path(HALFDR_SOURCE_DIR) / "scenes/rigs" / (std::string(name) + ".yaml")));
  }
  rigs.emplace_back("one_sided", rigs.front().second.WithoutSide(CameraRole::kRight));
  return rigs;
}


void ExpectSameRig(const Rig& expected, const Rig& got, const std::string& what) {
  for (CameraRole role : kCameraRoles) {
    ASSERT_EQ(expected.has(role), got.has(role)) << what << " " << ToString(role);
    if (!expected.has(role)) continue;
    const CameraIntrinsics& a = expected.camera(role).intrinsics();
    const CameraIntrinsics& b = got.camera(role).intrinsics();
    EXPECT_EQ(a.width, b.width) << what;
    EXPECT_EQ(a.height, b.height) << what;
    EXPECT_DOUBLE_EQ(a.fx, b.fx) << what;
    EXPECT_DOUBLE_EQ(a.fy, b.fy) << what;
    EXPECT_DOUBLE_EQ(a.cx, b.cx) << what;
    EXPECT_DOUBLE_EQ(a.cy, b.cy) << what;
    ASSERT_EQ(a.distorted(), b.distorted()) << what;
    if (a.distorted()) {
      EXPECT_EQ(a.distortion, b.distortion) << what;
    }
    const Eigen::Isometry3d error = expected.camera(role).X_WC().inverse() * got.camera(role).X_WC();
    EXPECT_LT(error.translation().norm(), 1e-9) << what << " " << ToString(role);
    EXPECT_LT(Eigen::AngleAxisd(error.linear()).angle(), 1e-9) << what << " " << ToString(role);
  }
}

TEST(RigFormatsTest, OpenCvFileLoadsInFileStorageAndReadsBackToTheRig) {
  for (const auto& [name, rig] : Rigs()) {
    const testing::ScratchDir scratch;
    const fs::path file = scratch.path() / (name + ".yaml");
    WriteRigOpenCv(rig, file);
    cv::FileStorage storage(file.string(), cv::FileStorage::READ);
    ASSERT_TRUE(storage.isOpened()) << name;
    for (CameraRole role : kCameraRoles) {
      const std::string r = ToString(role);
      ASSERT_EQ(storage[r + "_K"].empty(), !rig.has(role)) << name << " " << r;
      if (!rig.has(role)) continue;
      cv::Mat K, R, T;
      storage[r + "_K"] >> K;
      storage[r + "_R"] >> R;
      storage[r + "_T"] >> T;
      EXPECT_DOUBLE_EQ(K.at<double>(0, 0), rig.camera(role).intrinsics().fx) << name;
      EXPECT_DOUBLE_EQ(K.at<double>(1, 2), rig.camera(role).intrinsics().cy) << name;
      // R, T take the center's optical frame to this camera's: the center's own are I, 0,
      // and a side camera's T is minus its baseline along its x.
      const Eigen::Isometry3d X_KC = rig.camera(role).X_WC().inverse() * rig.center().X_WC();
      EXPECT_NEAR(T.at<double>(0), X_KC.translation().x(), 1e-12) << name;
      EXPECT_NEAR(R.at<double>(1, 1), X_KC.linear()(1, 1), 1e-12) << name;
      if (role == CameraRole::kCenter) {
        EXPECT_NEAR(cv::norm(T), 0, 1e-12) << name;
      }
    }
    ExpectSameRig(rig, ReadRigOpenCv(file), name + " (OpenCV)");
  }
}

TEST(RigFormatsTest, RosCameraInfoLoadsInFileStorageAndReadsBackToTheRig) {
  for (const auto& [name, rig] : Rigs()) {
    const testing::ScratchDir scratch;
    const fs::path dir = scratch.path() / name;
    WriteRigRos(rig, dir);
    for (CameraRole role : kCameraRoles) {
      const fs::path info = dir / (std::string(ToString(role)) + ".yaml");
      ASSERT_EQ(fs::exists(info), rig.has(role)) << info;
      if (!rig.has(role)) continue;
      cv::FileStorage storage(info.string(), cv::FileStorage::READ);
      ASSERT_TRUE(storage.isOpened()) << info;
      EXPECT_EQ(static_cast<int>(storage["image_width"]), rig.camera(role).intrinsics().width) << info;
      std::vector<double> K;
      storage["camera_matrix"]["data"] >> K;
      ASSERT_EQ(K.size(), 9u) << info;
      EXPECT_DOUBLE_EQ(K[0], rig.camera(role).intrinsics().fx) << info;
      EXPECT_DOUBLE_EQ(K[5], rig.camera(role).intrinsics().cy) << info;
      EXPECT_EQ(static_cast<std::string>(storage["distortion_model"]), "plumb_bob") << info;
    }
    cv::FileStorage transforms((dir / "static_transforms.yaml").string(), cv::FileStorage::READ);
    ASSERT_TRUE(transforms.isOpened()) << name;
    EXPECT_EQ(static_cast<int>(transforms["transforms"].size()), rig.has(CameraRole::kLeft) + 1 + rig.has(CameraRole::kRight));
    ExpectSameRig(rig, ReadRigRos(dir), name + " (ROS)");
  }
}

TEST(RigFormatsTest, WhatIsMissingIsNamed) {
  const testing::ScratchDir scratch;
  const fs::path& dir = scratch.path();
  const fs::path file = dir / "no_center.yaml";
  {
    cv::FileStorage storage(file.string(), cv::FileStorage::WRITE);
    storage << "world_R_center" << cv::Mat::eye(3, 3, CV_64F) << "world_T_center" << cv::Mat::zeros(3, 1, CV_64F);
  }
  EXPECT_INPUT_ERROR(ReadRigOpenCv(file), "center_K: missing");
  EXPECT_INPUT_ERROR(ReadRigOpenCv(dir / "nothing.yaml"), "nothing.yaml: cannot read it (no such file)");
  std::ofstream(dir / "static_transforms.yaml") << "transforms: []\n";
  EXPECT_INPUT_ERROR(ReadRigRos(dir), "center.yaml: missing");
}

}  // namespace
}  // namespace halfdr
