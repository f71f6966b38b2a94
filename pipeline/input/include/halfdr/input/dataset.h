#pragma once

// A dataset directory: synchronized RGB-D triplets with joint angles and timestamps,
// written by `halfdr render` (and by recordings of real sensors) and read back by the
// pipeline. Layout (docs/formats.md, "Dataset directory"):
//
//   DIR/dataset.yaml          what the dataset is: scene, rate, robot, labels, images
//   DIR/rig.yaml              the rig (a rig file)
//   DIR/robot/NAME/...        a copy of the robot's URDF directory (meshes included)
//   DIR/frames.csv            one line per complete frame: frame, timestamp_us, joints (rad)
//   DIR/past_center_color.png the past image (center camera, no arm), when there is one
//   DIR/past_center_depth.png its depth (16-bit, millimetres), when the past view has one
//   DIR/frames/NNNNNN/*.png   the frame's images, e.g. center_color.png (8-bit BGR in
//                             OpenCV, RGB in the file as PNG stores it), center_depth.png
//                             (16-bit, millimetres, 0 = no return)
//
// A frame's images are written into a temporary directory that is renamed into place, and
// only then is its line appended to frames.csv (and flushed): a dataset whose writing was
// interrupted holds only complete frames and stays readable.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "halfdr/geometry/rig.h"
#include "halfdr/input/rgbd_view.h"

namespace halfdr {

// What made a dataset's frames, when halfdr simulated them (dataset.yaml's source:);
// empty and unset for data from elsewhere.
struct DatasetSource {
  std::string sensor;                  // the sensor model: perfect, xtion
  std::optional<double> noise_level;   // the scale of its noise's random parts
  std::optional<std::uint64_t> seed;   // the scene's seed
  std::string halfdr_version;          // of the halfdr that wrote it
};

struct DatasetInfo {
  std::string scene;  // a name for people
  DatasetSource source;
  double rate_hz = 30;
  std::vector<std::string> joint_names;
  std::filesystem::path urdf;  // relative to the dataset directory once written
  Eigen::Isometry3d X_WBase = Eigen::Isometry3d::Identity();
  std::map<std::uint16_t, std::string> labels;       // label image values
  std::map<std::uint8_t, std::string> truth_classes;  // truth_class image values
  std::vector<std::string> images;  // the image names every frame has, e.g. "center_color"
};

struct FrameRecord {
  int index = 0;
  std::int64_t timestamp_us = 0;
  Eigen::VectorXd q;  // radians (metres for prismatic joints), order of joint_names
};

class DatasetWriter {
 public:
  // Creates `dir` (which must not hold a dataset unless `overwrite`), writes rig.yaml and
  // dataset.yaml and copies the URDF's directory into robot/ (none for an empty
  // urdf_source: data that brings its arm masks). Throws InputError when the directory
  // cannot be written.
  DatasetWriter(const std::filesystem::path& dir, const Rig& rig,
                const std::filesystem::path& urdf_source, DatasetInfo info, bool overwrite);

  // The past view (center camera, no arm): its color, and its depth when it has one.
  void WritePastView(const RgbdView& past);
  // Writes the frame's images (names without ".png") and appends its line to frames.csv.
  void WriteFrame(const FrameRecord& record,
                  const std::vector<std::pair<std::string, const cv::Mat*>>& images);

  const std::filesystem::path& dir() const { return dir_; }
  int frames_written() const { return frames_written_; }

 private:
  std::filesystem::path dir_;
  DatasetInfo info_;
  std::ofstream csv_;
  int frames_written_ = 0;
};

class DatasetReader {
 public:
  // Throws InputError naming the file when the directory is not a readable dataset.
  explicit DatasetReader(const std::filesystem::path& dir);

  const std::filesystem::path& dir() const { return dir_; }
  const DatasetInfo& info() const { return info_; }
  const Rig& rig() const { return rig_; }
  // Empty when the dataset has no robot section.
  std::filesystem::path urdf_path() const { return info_.urdf.empty() ? std::filesystem::path() : dir_ / info_.urdf; }
  int num_frames() const { return static_cast<int>(records_.size()); }
  const FrameRecord& record(int i) const { return records_.at(static_cast<std::size_t>(i)); }

  // An image of frame i (i counts the frames in frames.csv), read unchanged (8-bit color as
  // BGR, 16-bit depth as CV_16UC1). Throws InputError naming the file when it is missing
  // or unreadable.
  cv::Mat ReadImage(int i, const std::string& name) const;
  // Whether frame i has that image (its file exists).
  bool HasImage(int i, const std::string& name) const;
  bool has_past_image() const;
  // The past view: color, and depth when the dataset has past_center_depth.png (empty
  // otherwise); see the free ReadPastView.
  RgbdView ReadPastView() const;
  // What was read but is worth telling the user: the incomplete frames an interrupted run
  // left, a last line of frames.csv cut short. One line each.
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  void ReadFramesCsv(const std::filesystem::path& csv_path);

  std::filesystem::path dir_;
  DatasetInfo info_;
  Rig rig_;
  std::vector<FrameRecord> records_;
  std::vector<std::string> warnings_;
};

// A past view from its files: the color (PNG or JPEG, read as BGR) and, unless depth_path
// is empty, the depth (a 16-bit PNG in millimetres of the color's size). Throws InputError
// naming the file that cannot be read or does not fit.
RgbdView ReadPastView(const std::filesystem::path& color_path, const std::filesystem::path& depth_path);

// The hidden frames/.NNNNNN.partial directories of frames a run did not finish (it was
// killed while writing them), sorted.
std::vector<std::filesystem::path> IncompleteFrames(const std::filesystem::path& dataset_dir);

// frames/NNNNNN for a frame index.
std::string FrameDirectoryName(int index);

// The per-camera images every dataset has (the arm mask only when masks are given, e.g.
// for `halfdr run --use-masks`), by name: "left_color", "center_depth", "right_arm_mask".
enum class CameraImage { kColor, kDepth, kArmMask };
std::string DatasetImageName(CameraRole role, CameraImage image);

}  // namespace halfdr
