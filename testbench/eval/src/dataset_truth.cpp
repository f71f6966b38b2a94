#include "halfdr/eval/dataset_truth.h"

#include "halfdr/common/error.h"
#include "halfdr/eval/reprojection.h"

namespace halfdr {

namespace {

// "DIR/frames/NNNNNN/NAME.png" for messages.
std::string ImagePath(const DatasetReader& reader, int i, const std::string& name) {
  return (reader.dir() / "frames" / FrameDirectoryName(reader.record(i).index) / (name + ".png")).string();
}

// The image when the frame has it, else empty; its type and size checked.
cv::Mat ReadChecked(const DatasetReader& reader, int i, const std::string& name, int type, const char* type_text,
                    const cv::Size& size, bool required, const std::string& why_required) {
  if (!reader.HasImage(i, name)) {
    if (required) throw InputError(ImagePath(reader, i, name) + ": missing; " + why_required);
    return cv::Mat();
  }
  const cv::Mat image = reader.ReadImage(i, name);
  if (image.type() != type || image.size() != size) {
    throw InputError(ImagePath(reader, i, name) + ": " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                     " with " + std::to_string(image.channels()) + " channel(s) of " +
                     (image.depth() == CV_16U ? "16" : "8") + " bits; expected " + type_text + " of " +
                     std::to_string(size.width) + "x" + std::to_string(size.height) + " (the center camera's size)");
  }
  return image;
}

}  // namespace

DatasetTruthSource::DatasetTruthSource(const std::filesystem::path& dir, DatasetTruthOptions options)
    : frames_(dir, options.use_masks), options_(options) {
  if (!(options_.tolerance_px > 0 && options_.tolerance_px <= 100)) {
    throw InputError("truth tolerance (" + FormatNumber(options_.tolerance_px) +
                     " px): expected a number in (0, 100] pixels of disparity");
  }
}

std::string DatasetTruthSource::name() const {
  const std::string& scene = frames_.reader().info().scene;
  return scene.empty() ? frames_.reader().dir().filename().string() : scene;
}

nlohmann::json DatasetTruthSource::Describe() const {
  nlohmann::json out = {{"dataset", frames_.reader().dir().string()},
                        {"recompute_classes", options_.recompute_classes},
                        {"truth_tolerance_px", options_.tolerance_px}};
  // What made the frames, as far as dataset.yaml says.
  const DatasetSource& source = frames_.reader().info().source;
  const std::string unknown = "the dataset does not say (no source: in its dataset.yaml)";
  out["sensor"] = source.sensor.empty() ? nlohmann::json(nullptr) : nlohmann::json(source.sensor);
  out["noise_level"] = source.noise_level ? nlohmann::json(*source.noise_level) : nlohmann::json(nullptr);
  out["seed"] = source.seed ? nlohmann::json(*source.seed) : nlohmann::json(nullptr);
  for (const char* key : {"sensor", "noise_level", "seed"}) {
    if (out[key].is_null()) out["absent"][key] = unknown;
  }
  return out;
}

bool DatasetTruthSource::MayChange() const {
  for (int i = 0; i < num_frames(); ++i) {
    if (frames_.reader().HasImage(i, kChangedImage)) return true;
  }
  return false;
}

bool DatasetTruthSource::Next(Triplet* triplet, TruthFrame* truth) {
  HALFDR_CHECK(triplet != nullptr && truth != nullptr);
  if (!frames_.Next(triplet)) return false;
  const DatasetReader& reader = frames_.reader();
  const int i = next_++;
  const CameraIntrinsics& k = rig().center().intrinsics();
  const cv::Size size(k.width, k.height);
  truth->index = triplet->index;
  truth->t_s = static_cast<double>(triplet->timestamp_us) * 1e-6;
  const std::string needs = "eval --dataset needs each frame's true arm area and the center view without the arm";
  for (CameraRole role : kCameraRoles) {
    truth->arm_mask[role] = cv::Mat();
    if (!rig().has(role)) continue;
    const CameraIntrinsics& kr = rig().camera(role).intrinsics();
    truth->arm_mask[role] = ReadChecked(reader, i, DatasetImageName(role, CameraImage::kArmMask), CV_8UC1,
                                        "an 8-bit mask", cv::Size(kr.width, kr.height), role == CameraRole::kCenter, needs);
  }
  truth->arm_free_bgr = ReadChecked(reader, i, ArmFreeImageName(CameraRole::kCenter, CameraImage::kColor), CV_8UC3,
                                    "an 8-bit color image", size, true, needs);
  truth->arm_free_depth_mm = ReadChecked(reader, i, ArmFreeImageName(CameraRole::kCenter, CameraImage::kDepth),
                                         CV_16UC1, "a 16-bit depth image (mm)", size, false, "");
  truth->changed = ReadChecked(reader, i, kChangedImage, CV_8UC1, "an 8-bit mask", size, false, "");
  if (!truth->changed.empty() && cv::countNonZero(truth->changed) == 0) truth->changed.release();
  truth->truth_class.release();
  truth->classes_absent.clear();
  if (!options_.recompute_classes) {
    truth->truth_class = ReadChecked(reader, i, kTruthClassImage, CV_8UC1, "8-bit class codes", size, false, "");
    if (!truth->truth_class.empty()) {
      double max_code = 0;
      cv::minMaxLoc(truth->truth_class, nullptr, &max_code);
      if (max_code > static_cast<double>(OcclusionClass::kNoBackground)) {
        throw InputError(ImagePath(reader, i, kTruthClassImage) + ": class code " + FormatNumber(max_code) +
                         "; expected 0 to 5 (docs/your_data.md, \"Your own data\")");
      }
      if (truth->arm_free_depth_mm.empty()) {
        throw InputError(ImagePath(reader, i, kTruthClassImage) + ": true classes without " +
                         ArmFreeImageName(CameraRole::kCenter, CameraImage::kDepth) +
                         ".png; a recovered pixel is judged by its depth");
      }
    }
  }
  if (truth->truth_class.empty()) {
    if (truth->arm_free_depth_mm.empty()) {
      truth->classes_absent = "the dataset has neither truth_class nor armfree_center_depth images";
    } else {
      truth->truth_class = ClassesByReprojection(rig(), truth->arm_mask.center(), truth->arm_free_depth_mm,
                                                 triplet->views, truth->arm_mask, options_.tolerance_px);
    }
  }
  return true;
}

}  // namespace halfdr
