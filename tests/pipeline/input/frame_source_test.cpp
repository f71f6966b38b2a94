#include "halfdr/input/frame_source.h"

#include "test_support.h"

namespace halfdr {
namespace {

using testing::SourcePath;

TEST(LoadSourceRobotTest, TheSourcesUrdfIsLoaded) {
  const std::unique_ptr<RobotModel> robot = LoadSourceRobot(SourcePath("robots/hp3j/hp3j.urdf"), false, "ds", "run");
  ASSERT_NE(robot, nullptr);
  EXPECT_EQ(robot->name(), "motoman_hp3j");
}

TEST(LoadSourceRobotTest, WithMasksNoRobotIsLoadedNorNeeded) {
  EXPECT_EQ(LoadSourceRobot({}, true, "ds", "run"), nullptr);
  EXPECT_EQ(LoadSourceRobot(SourcePath("robots/hp3j/hp3j.urdf"), true, "ds", "run"), nullptr);
}

TEST(LoadSourceRobotTest, ASourceWithoutRobotOrMasksNamesItselfAndTheWayOut) {
  EXPECT_INPUT_ERROR(LoadSourceRobot({}, false, "recordings/ds", "evaluate"),
                     "recordings/ds: the dataset has no robot (no robot: section in dataset.yaml); evaluate it with "
                     "--use-masks, on its CAMERA_arm_mask images");
}

}  // namespace
}  // namespace halfdr
