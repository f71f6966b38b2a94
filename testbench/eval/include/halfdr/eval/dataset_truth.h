#pragma once

// A dataset directory as a truth source: a dataset rendered by `halfdr render` (which has
// every truth image), or recorded and imported data that has some (docs/your_data.md, "Your
// own data"). Each frame needs the center arm mask and the arm-free center color; the true
// classes are read from truth_class, or computed by reprojection (reprojection.h) from
// the arm-free center depth when truth_class is absent or recompute_classes is set;
// without either they are absent, and so are the figures that need them.

#include <filesystem>
#include <string>

#include "halfdr/eval/truth.h"
#include "halfdr/input/frame_source.h"

namespace halfdr {

struct DatasetTruthOptions {
  bool use_masks = false;          // hand the dataset's arm masks to the pipeline (--use-masks)
  bool recompute_classes = false;  // ignore truth_class and reproject
  double tolerance_px = 1.0;       // of reprojection: pixels of disparity
};

class DatasetTruthSource final : public TruthSource {
 public:
  // Throws InputError naming the file when the directory is not a readable dataset.
  DatasetTruthSource(const std::filesystem::path& dir, DatasetTruthOptions options);

  const Rig& rig() const override { return frames_.rig(); }
  Eigen::Isometry3d X_WBase() const override { return frames_.X_WBase(); }
  RgbdView PastView() const override { return frames_.PastView(); }
  int num_frames() const override { return frames_.num_frames(); }
  std::string name() const override;
  nlohmann::json Describe() const override;
  // Whether any frame has a changed-region image (kChangedImage).
  bool MayChange() const override;
  bool Next(Triplet* triplet, TruthFrame* truth) override;

  std::filesystem::path urdf_path() const { return frames_.urdf_path(); }
  std::filesystem::path robot_urdf() const override { return urdf_path(); }
  const DatasetReader& reader() const { return frames_.reader(); }

 private:
  DatasetFrameSource frames_;
  DatasetTruthOptions options_;
  int next_ = 0;
};

}  // namespace halfdr
