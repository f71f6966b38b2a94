#include "halfdr/sim/truth/simulated_dataset.h"

#include <algorithm>

#include <opencv2/core.hpp>

#include "halfdr/common/error.h"
#include "halfdr/eval/dataset_truth.h"
#include "halfdr/input/frame_source.h"
#include "halfdr/sim/scene/scene.h"
#include "test_support.h"

namespace halfdr::sim {
namespace {

using testing::ScratchDir;

bool Same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && (a.empty() || cv::norm(a, b, cv::NORM_INF) == 0);
}

// A frame of the paper scene written the way `halfdr render` writes it and read back the
// way `halfdr eval --dataset` reads it (DatasetTruthSource): the ground truth is the one
// the simulator made.
// Frame 135 of the paper scene, rendered and written as `halfdr render` writes it into
// DIR/ds.
struct WrittenFrame {
  Scene scene = Scene::Load(testing::SourcePath("scenes/paper_debris.yaml"));
  Simulator simulator{scene};
  SimulatedFrame rendered = simulator.Render(135);
  ScratchDir dir;
  WrittenFrame() {
    DatasetWriter writer(dir.path() / "ds", scene.rig, scene.robot.urdf_path(), SimulatedDatasetInfo(simulator), false);
    WriteSimulatedFrame(rendered, &writer);
  }
};

TEST(SimulatedDatasetTest, AFrameReadsBackAsItWasRendered) {
  const WrittenFrame written;
  const Simulator& simulator = written.simulator;
  const SimulatedFrame& rendered = written.rendered;
  DatasetFrameSource source(written.dir.path() / "ds");
  const DatasetInfo& info = source.reader().info();
  for (const char* name : {"center_color", "left_label", "right_arm_mask", "armfree_center_depth", "truth_class",
                           "changed_center"}) {
    EXPECT_NE(std::find(info.images.begin(), info.images.end(), name), info.images.end()) << name;
  }
  EXPECT_EQ(info.labels, simulator.labels());
  EXPECT_EQ(info.truth_classes.at(static_cast<std::uint8_t>(OcclusionClass::kNoBackground)),
            ToString(OcclusionClass::kNoBackground));

  DatasetTruthSource truth_source(written.dir.path() / "ds", {});
  Triplet triplet;
  TruthFrame read;
  ASSERT_TRUE(truth_source.Next(&triplet, &read));
  EXPECT_EQ(read.index, rendered.index);
  EXPECT_EQ(triplet.timestamp_us, rendered.timestamp_us);
  EXPECT_TRUE(triplet.q.isApprox(rendered.q, 1e-12));
  for (CameraRole role : kCameraRoles) {
    EXPECT_TRUE(Same(triplet.views[role].color_bgr, rendered.views[role].color_bgr)) << ToString(role);
    EXPECT_TRUE(Same(triplet.views[role].depth_mm, rendered.views[role].depth_mm)) << ToString(role);
    EXPECT_TRUE(Same(read.arm_mask[role], rendered.arm_mask[role])) << ToString(role);
  }
  EXPECT_TRUE(Same(read.arm_free_bgr, rendered.arm_free.center().color_bgr));
  EXPECT_TRUE(Same(read.arm_free_depth_mm, rendered.arm_free.center().depth_mm));
  EXPECT_TRUE(Same(read.truth_class, rendered.truth_class));
  // Nothing moves in the paper scene: no changed region, written as zeros, read as none.
  EXPECT_TRUE(rendered.changed.empty());
  EXPECT_TRUE(read.changed.empty());
  EXPECT_GT(cv::countNonZero(read.truth_class), 1000);
}

TEST(SimulatedDatasetTest, WithoutTruthClassesTheyAreRecomputedByReprojection) {
  const WrittenFrame written;
  std::filesystem::remove(written.dir.path() / "ds" / "frames" / FrameDirectoryName(135) / "truth_class.png");
  DatasetTruthSource source(written.dir.path() / "ds", {});
  Triplet triplet;
  TruthFrame read;
  ASSERT_TRUE(source.Next(&triplet, &read));
  ASSERT_FALSE(read.truth_class.empty());
  // The reprojected classes against the ray-cast ones, over the arm pixels.
  int arm = 0;
  int same = 0;
  for (int v = 0; v < read.truth_class.rows; ++v) {
    for (int u = 0; u < read.truth_class.cols; ++u) {
      const int want = written.rendered.truth_class.at<std::uint8_t>(v, u);
      if (want == 0) continue;
      ++arm;
      same += read.truth_class.at<std::uint8_t>(v, u) == want;
    }
  }
  ASSERT_GT(arm, 1000);
  EXPECT_GT(static_cast<double>(same) / arm, 0.99) << same << " of " << arm;
}

TEST(SimulatedDatasetTest, AMissingArmFreeImageIsNamed) {
  const WrittenFrame written;
  std::filesystem::remove(written.dir.path() / "ds" / "frames" / FrameDirectoryName(135) / "armfree_center_color.png");
  DatasetTruthSource source(written.dir.path() / "ds", {});
  Triplet triplet;
  TruthFrame read;
  EXPECT_INPUT_ERROR(source.Next(&triplet, &read), "armfree_center_color.png: missing");
}

}  // namespace
}  // namespace halfdr::sim
