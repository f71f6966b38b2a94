#include "halfdr/sim/truth/open_truth.h"

#include "halfdr/common/data_path.h"
#include "test_support.h"

namespace halfdr::sim {
namespace {

const std::string kScene = (DataDirectory() / "scenes/paper_debris.yaml").string();

TEST(OpenTruthTest, AScenesFramesAndVariationAreTheSourcesOwn) {
  TruthRequest request;
  request.scene = kScene;
  request.frames = "100:110";
  request.every = 5;
  request.variation.sensor = "xtion";
  const std::unique_ptr<TruthSource> source = OpenTruthSource(request, nullptr);
  EXPECT_EQ(source->num_frames(), 2);
  EXPECT_EQ(source->name(), "paper_debris");
  EXPECT_EQ(source->Describe()["sensor"], "xtion");
  ASSERT_NE(source->robot(), nullptr);  // the scene's robot, no URDF to load
  EXPECT_EQ(source->robot()->name(), "motoman_hp3j");
}

TEST(OpenTruthTest, OptionsThatDoNotGoTogetherAreNamed) {
  TruthRequest neither;
  EXPECT_INPUT_ERROR(OpenTruthSource(neither, nullptr), "give --scene FILE or --dataset DIR");
  TruthRequest both;
  both.scene = kScene;
  both.dataset = "ds";
  EXPECT_INPUT_ERROR(OpenTruthSource(both, nullptr), "give --scene FILE or --dataset DIR");
  TruthRequest seeded_dataset;
  seeded_dataset.dataset = "ds";
  seeded_dataset.variation.seed = 3;
  EXPECT_INPUT_ERROR(OpenTruthSource(seeded_dataset, nullptr), "change a simulated scene");
  TruthRequest sampled_dataset;
  sampled_dataset.dataset = "ds";
  sampled_dataset.every = 2;
  EXPECT_INPUT_ERROR(OpenTruthSource(sampled_dataset, nullptr), "evaluates every frame of the dataset");
  TruthRequest masked_scene;
  masked_scene.scene = kScene;
  masked_scene.use_masks = true;
  EXPECT_INPUT_ERROR(OpenTruthSource(masked_scene, nullptr), "go with --dataset");
}

}  // namespace
}  // namespace halfdr::sim
