#include "halfdr/sim/render/simulator_frame_source.h"

#include <map>
#include <memory>
#include <vector>

#include "halfdr/robot/arm_area.h"
#include "halfdr/method/half_dr.h"
#include "test_support.h"

namespace halfdr::sim {
namespace {

// The arm area rasterized from the robot model (OSMesa) against the simulator's label
// image (Embree) on the paper scene: both sample pixel centers, so they agree up to
// pixels whose center lies within floating-point error of an edge.
TEST(SimulatorFrameSourceTest, RasterizedArmAreaMatchesTheRenderedLabels) {
  SKIP_WITHOUT_OSMESA();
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
      const cv::Mat& truth = source.last().arm_mask[role];
      const double intersection = cv::countNonZero(area.mask & truth);
      const double united = cv::countNonZero(area.mask | truth);
      worst_iou = std::min(worst_iou, intersection / united);
    }
  }
  RecordProperty("worst_iou", std::to_string(worst_iou));
  EXPECT_GE(worst_iou, 0.99);
}

TEST(SimulatorFrameSourceTest, ThePipelineRunsOnSimulatedFrames) {
  SKIP_WITHOUT_OSMESA();
  const Scene scene = Scene::Load(testing::SourcePath("scenes/paper_debris.yaml"));
  SimulatorFrameSource source(scene, 135, 136);
  HalfDrPipeline pipeline(source.rig(), &scene.robot, source.X_WBase(), HalfDrParams{});
  EXPECT_TRUE(pipeline.warnings().empty());
  Triplet triplet;
  ASSERT_TRUE(source.Next(&triplet));
  HalfDrResult result;
  pipeline.Process(triplet, source.PastView(), &result);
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

namespace halfdr::sim {
namespace {

// Both modes against the simulator's ground truth on frames of the paper scene: a
// recovered pixel is correct when its depth is within half a pixel of disparity of the
// arm-free depth behind it. The zero-crossing mode must do at least as well as the paper
// mode on precision, and on the color error of the cover image over the pixels that both
// modes recovered (each mode's own mean would weigh the zero-crossing mode's extra, harder
// pixels against it).
struct ModeScore {
  double found = 0, correct = 0, color_error = 0;
  double precision() const { return found > 0 ? correct / found : 0; }
};

TEST(SimulatorFrameSourceTest, TheZeroCrossingModeBeatsThePaperModeOnTheGroundTruth) {
  SKIP_WITHOUT_OSMESA();
  const Scene scene = Scene::Load(testing::SourcePath("scenes/paper_debris.yaml"));
  constexpr HiddenAreaMode kModes[2] = {HiddenAreaMode::kPaper, HiddenAreaMode::kZeroCrossing};
  SimulatorFrameSource source(scene, 60, 211, 50);
  std::vector<std::unique_ptr<HalfDrPipeline>> pipelines;
  for (HiddenAreaMode mode : kModes) {
    HalfDrParams params;
    params.hidden.mode = mode;
    pipelines.push_back(std::make_unique<HalfDrPipeline>(source.rig(), &scene.robot, source.X_WBase(), params));
  }
  const double fb_mm = scene.rig.center().intrinsics().fx * 200.0;
  ModeScore scores[2];
  double both_found = 0;
  Triplet triplet;
  HalfDrResult results[2];
  while (source.Next(&triplet)) {
    for (int m = 0; m < 2; ++m) pipelines[static_cast<std::size_t>(m)]->Process(triplet, source.PastView(), &results[m]);
    const cv::Mat& truth_depth = source.last().arm_free.center().depth_mm;
    const cv::Mat& truth_color = source.last().arm_free.center().color_bgr;
    for (int v = 0; v < truth_depth.rows; ++v) {
      for (int u = 0; u < truth_depth.cols; ++u) {
        bool found[2];
        for (int m = 0; m < 2; ++m) {
          const int cls = results[m].class_map.at<std::uint8_t>(v, u);
          found[m] = cls != 0 && !IsFilled(static_cast<CoverClass>(cls));
          if (!found[m]) continue;
          const double z_mm = truth_depth.at<std::uint16_t>(v, u);
          const double recovered_mm = 1e3 * results[m].hidden.depth_m.at<float>(v, u);
          // Half a pixel of disparity in depth: z^2 / (2 f b).
          scores[m].found += 1;
          scores[m].correct += std::abs(recovered_mm - z_mm) < z_mm * z_mm / (2 * fb_mm);
        }
        if (!found[0] || !found[1]) continue;
        both_found += 1;
        const cv::Vec3b b = truth_color.at<cv::Vec3b>(v, u);
        for (int m = 0; m < 2; ++m) {
          const cv::Vec3b a = results[m].cover_bgr.at<cv::Vec3b>(v, u);
          scores[m].color_error += (std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2])) / 3.0;
        }
      }
    }
  }
  ASSERT_GT(both_found, 1000);
  for (int m = 0; m < 2; ++m) {
    RecordProperty(std::string(ToString(kModes[m])) + "_precision", std::to_string(scores[m].precision()));
    RecordProperty(std::string(ToString(kModes[m])) + "_color_mae", std::to_string(scores[m].color_error / both_found));
  }
  EXPECT_GE(scores[1].precision(), scores[0].precision());
  EXPECT_LT(scores[1].color_error, scores[0].color_error);
}

}  // namespace
}  // namespace halfdr::sim
