// The xtion preset against the published measurements (halfdr/sim/sensor/fidelity.h): its
// total depth sigma within 15 % of Nguyen et al.'s on frontal planes at 1 to 3 m and on the
// paper scene's smooth surfaces at 1.1 to 2.3 m, within 20 % of Nguyen's angle curve at
// 1.5 m; the stacked composition kept by name, as much noisier as it was measured.

#include "halfdr/sim/sensor/fidelity.h"

#include <cmath>

#include <gtest/gtest.h>

#include "halfdr/geometry/pose.h"

#include "halfdr/sim/render/simulator.h"
#include "halfdr/sim/scene/scene.h"
#include "test_support.h"

namespace halfdr::sim {
namespace {

// The paper rig's center camera (scenes/rigs/paper_rig.yaml).
CameraIntrinsics XtionCamera() {
  CameraIntrinsics k;
  k.width = 640;
  k.height = 480;
  k.fx = k.fy = 570.3;
  k.cx = 319.5;
  k.cy = 239.5;
  return k;
}

const PlaneFigures& At(const std::vector<PlaneFigures>& planes, double depth_m, double angle_deg) {
  for (const PlaneFigures& p : planes) {
    if (p.depth_m == depth_m && p.angle_deg == angle_deg) return p;
  }
  ADD_FAILURE() << "no plane at " << depth_m << " m, " << angle_deg << " deg";
  return planes.front();
}

TEST(FidelityTest, NguyenSigmaIsThePublishedFormula) {
  EXPECT_NEAR(NguyenSigmaM(1.2, 0), 0.0012 + 0.0019 * 0.64, 1e-12);
  EXPECT_NEAR(NguyenSigmaM(1.5, kPi / 3), 0.0012 + 0.0019 * 1.21 + 0.0001 / std::sqrt(1.5) * 4, 1e-12);
  EXPECT_NEAR(DisparityDepthStepM(2.0, 0.125, 570.3, 0.075), 4 * 0.125 / (570.3 * 0.075), 1e-15);
}

TEST(FidelityTest, XtionTotalIsNguyensOnFrontalAndTiltedPlanes) {
  const FidelityReport report = CheckFidelity(SensorPreset("xtion"), XtionCamera(), 1, 2);
  for (double z : {1.0, 1.5, 2.0, 2.5, 3.0}) {
    const PlaneFigures& p = At(report.frontal, z, 0);
    EXPECT_GT(p.measured, 70000) << z;
    EXPECT_NEAR(p.ratio(), 1.0, 0.15) << "frontal plane at " << z << " m: " << p.sigma_mm << " mm against Nguyen's "
                                      << p.published_mm << " mm";
    // The depth step seen is the 1/8-px disparity step's, to the whole mm the depth is kept in.
    if (z >= 1.5) {
      EXPECT_NEAR(p.step_mm, p.expected_step_mm, 1.0) << z;
    }
    EXPECT_LT(p.no_depth, 0.01) << z;  // a frontal plane away from edges keeps its depth
  }
  for (double angle : {0.0, 30.0, 60.0, 70.0}) {
    const PlaneFigures& p = At(report.tilted, 1.5, angle);
    EXPECT_NEAR(p.ratio(), 1.0, 0.20) << "plane at 1.5 m tilted " << angle << " deg: " << p.sigma_mm << " mm against "
                                      << p.published_mm << " mm";
  }
  // Depth is lost near a board's edges (ragged edges, the projector's shadow), not inside.
  for (const EdgeFigures& e : report.edges) {
    EXPECT_GT(e.edge_no_depth, 0.1) << e.depth_m;
    EXPECT_LT(e.interior_no_depth, 0.01) << e.depth_m;
  }
}

TEST(FidelityTest, TheStackedCompositionIsKeptByNameAndIsNoisier) {
  const FidelityReport total = CheckFidelity(SensorPreset("xtion"), XtionCamera(), 1, 1);
  const FidelityReport stacked = CheckFidelity(SensorPreset("xtion_stacked"), XtionCamera(), 1, 1);
  EXPECT_EQ(stacked.sensor, "xtion_stacked");
  // The quantization counted twice: 10 to 20 % more on frontal planes.
  for (double z : {1.5, 2.0, 2.5}) {
    EXPECT_GT(At(stacked.frontal, z, 0).sigma_mm, 1.08 * At(total.frontal, z, 0).sigma_mm) << z;
  }
  // The jitter reads the tilted plane's neighbours: far above Nguyen's at 60 and 70 degrees.
  EXPECT_GT(At(stacked.tilted, 1.5, 60).ratio(), 1.4);
  EXPECT_GT(At(stacked.tilted, 1.5, 70).ratio(), 1.6);
}

TEST(FidelityTest, XtionTotalIsNguyensOnThePaperScenesSmoothSurfaces) {
  Scene scene = Scene::Load(testing::SourcePath("scenes/paper_debris.yaml"));
  scene.sensor = SensorPreset("perfect");
  Simulator simulator(scene);
  std::vector<cv::Mat> depths;
  for (int f = 0; f < 10; ++f) depths.push_back(simulator.Render(f).views.center().depth_mm.clone());
  const std::vector<DepthBin> bins = CheckSurfaceFidelity(SensorPreset("xtion"), scene.rig.center().intrinsics(),
                                                          scene.seed, depths, {1.1, 1.3, 1.5, 1.7, 1.9, 2.1, 2.3});
  int checked = 0;
  for (const DepthBin& b : bins) {
    if (b.figures.measured < 2000) continue;  // too few pixels at that depth to say
    ++checked;
    EXPECT_NEAR(b.figures.sigma_mm / b.figures.published_mm, 1.0, 0.15)
        << b.from_m << " to " << b.to_m << " m: " << b.figures.sigma_mm << " mm against " << b.figures.published_mm;
  }
  EXPECT_GE(checked, 4);
}

}  // namespace
}  // namespace halfdr::sim
