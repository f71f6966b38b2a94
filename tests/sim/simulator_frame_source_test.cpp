#include "halfdr/sim/simulator_frame_source.h"

#include "halfdr/arm_area.h"
#include "halfdr/half_dr.h"
#include "test_support.h"

namespace halfdr::sim {
namespace {

// The arm area rasterized from the robot model (OSMesa) against the simulator's label
// image (Embree) on the paper scene: both sample pixel centers, so they agree up to
// pixels whose center lies within floating-point error of an edge.
TEST(SimulatorFrameSourceTest, RasterizedArmAreaMatchesTheRenderedLabels) {
  const Scene scene = Scene::Load(testing::SourcePath("scenes/paper_debris.yaml"));
  SimulatorFrameSource source(scene, 0, -1, 45);
  auto rasterizer = MakeOsMesaRasterizer();
  Triplet triplet;
  double worst_iou = 1.0;
  while (source.Next(&triplet)) {
    const auto X_WL = scene.robot.ForwardKinematics(triplet.q, scene.X_WBase);
    const TriangleMesh arm_W = scene.robot.PosedMesh(X_WL);
    for (CameraRole role : kCameraRoles) {
      ArmArea area;
      rasterizer->Rasterize(scene.rig.camera(role), arm_W, &area);
      const cv::Mat& truth = source.last().arm_mask[static_cast<int>(role)];
      const double intersection = cv::countNonZero(area.mask & truth);
      const double united = cv::countNonZero(area.mask | truth);
      worst_iou = std::min(worst_iou, intersection / united);
    }
  }
  RecordProperty("worst_iou", std::to_string(worst_iou));
  EXPECT_GE(worst_iou, 0.99);
}

TEST(SimulatorFrameSourceTest, ThePipelineRunsOnSimulatedFrames) {
  const Scene scene = Scene::Load(testing::SourcePath("scenes/paper_debris.yaml"));
  SimulatorFrameSource source(scene, 135, 136);
  HalfDrPipeline pipeline(source.rig(), &scene.robot, source.X_WBase(), HalfDrParams{});
  EXPECT_TRUE(pipeline.warnings().empty());
  Triplet triplet;
  ASSERT_TRUE(source.Next(&triplet));
  HalfDrResult result;
  pipeline.Process(triplet, source.PastImage(), &result);
  const cv::Mat& truth = source.last().truth_class;
  // Every truth-class arm pixel is in the pipeline's arm area and the other way round, up
  // to the rasterizer's edge pixels.
  const cv::Mat arm = result.class_map != 0;
  const cv::Mat truth_arm = truth != 0;
  EXPECT_GE(cv::countNonZero(arm & truth_arm), 0.99 * cv::countNonZero(arm | truth_arm));
  EXPECT_FALSE(result.half_dr_bgr.empty());
}

}  // namespace
}  // namespace halfdr::sim
