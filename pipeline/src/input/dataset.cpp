#include "halfdr/input/dataset.h"

#include <cstdio>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "halfdr/common/error.h"
#include "halfdr/common/yaml_fields.h"

namespace halfdr {

namespace fs = std::filesystem;

namespace {

constexpr char kFormat[] = "halfdr-dataset";
constexpr int kVersion = 1;
// Fast PNG compression: datasets are large and written at the sensors' rate; the bytes
// are still the same every run.
const std::vector<int> kPngParams = {cv::IMWRITE_PNG_COMPRESSION, 1};

void WriteImage(const fs::path& path, const cv::Mat& image) {
  bool ok = false;
  try {
    ok = cv::imwrite(path.string(), image, kPngParams);
  } catch (const cv::Exception& e) {
    throw InputError(path.string() + ": cannot write the image: " + e.what());
  }
  if (!ok) throw InputError(path.string() + ": cannot write the image");
}

}  // namespace

std::string DatasetImageName(CameraRole role, CameraImage image) {
  switch (image) {
    case CameraImage::kColor:
      return std::string(ToString(role)) + "_color";
    case CameraImage::kDepth:
      return std::string(ToString(role)) + "_depth";
    case CameraImage::kArmMask:
      return std::string(ToString(role)) + "_arm_mask";
  }
  return "?";
}

std::string FrameDirectoryName(int index) {
  char name[32];
  std::snprintf(name, sizeof name, "%06d", index);
  return name;
}

DatasetWriter::DatasetWriter(const fs::path& dir, const Rig& rig, const fs::path& urdf_source,
                             DatasetInfo info, bool overwrite)
    : dir_(dir), info_(std::move(info)) {
  std::error_code error;
  if (fs::exists(dir_ / "dataset.yaml")) {
    if (!overwrite) {
      throw InputError(dir_.string() + ": already holds a dataset; choose another directory or overwrite it");
    }
    fs::remove_all(dir_ / "frames", error);
    fs::remove_all(dir_ / "robot", error);
    fs::remove(dir_ / "frames.csv", error);
    fs::remove(dir_ / "past_center_color.png", error);
  }
  fs::create_directories(dir_ / "frames", error);
  if (error) throw InputError(dir_.string() + ": cannot create the directory: " + error.message());

  rig.Save(dir_ / "rig.yaml");
  info_.urdf.clear();
  if (!urdf_source.empty()) {
    const fs::path robot_dir = dir_ / "robot" / urdf_source.parent_path().filename();
    fs::create_directories(robot_dir, error);
    fs::copy(urdf_source.parent_path(), robot_dir, fs::copy_options::recursive | fs::copy_options::overwrite_existing,
             error);
    if (error) {
      throw InputError(robot_dir.string() + ": cannot copy the robot from " + urdf_source.parent_path().string() +
                       ": " + error.message());
    }
    info_.urdf = fs::relative(robot_dir / urdf_source.filename(), dir_);
  }

  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "dataset" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "format" << YAML::Value << kFormat;
  out << YAML::Key << "version" << YAML::Value << kVersion;
  out << YAML::Key << "scene" << YAML::Value << info_.scene;
  out << YAML::Key << "rate_hz" << YAML::Value << FormatNumber(info_.rate_hz);
  out << YAML::Key << "rig" << YAML::Value << "rig.yaml";
  if (!info_.urdf.empty()) {  // data with arm masks and no robot model has no robot section
    out << YAML::Key << "robot" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "urdf" << YAML::Value << info_.urdf.string();
    out << YAML::Key << "base" << YAML::Value;
    yaml::EmitPose(out, info_.X_WBase);
    out << YAML::Key << "joints" << YAML::Value << YAML::Flow << info_.joint_names;
    out << YAML::EndMap;
  }
  out << YAML::Key << "images" << YAML::Value << YAML::Flow << info_.images;
  out << YAML::Key << "labels" << YAML::Value << YAML::BeginMap;
  for (const auto& [value, name] : info_.labels) out << YAML::Key << value << YAML::Value << name;
  out << YAML::EndMap;
  out << YAML::Key << "truth_classes" << YAML::Value << YAML::BeginMap;
  for (const auto& [value, name] : info_.truth_classes) out << YAML::Key << static_cast<int>(value) << YAML::Value << name;
  out << YAML::EndMap;
  out << YAML::EndMap << YAML::EndMap;
  std::ofstream yaml(dir_ / "dataset.yaml");
  yaml << "# halfdr dataset; see README.md, \"Dataset directory\".\n" << out.c_str() << "\n";
  if (!yaml) throw InputError((dir_ / "dataset.yaml").string() + ": cannot write the file");

  csv_.open(dir_ / "frames.csv");
  if (!csv_) throw InputError((dir_ / "frames.csv").string() + ": cannot write the file");
  csv_ << "frame,timestamp_us";
  for (const std::string& joint : info_.joint_names) csv_ << "," << joint << "_rad";
  csv_ << "\n" << std::flush;
}

void DatasetWriter::WritePastImage(const cv::Mat& center_color_bgr) {
  WriteImage(dir_ / "past_center_color.png", center_color_bgr);
}

void DatasetWriter::WriteFrame(const FrameRecord& record,
                               const std::vector<std::pair<std::string, const cv::Mat*>>& images) {
  const fs::path final_dir = dir_ / "frames" / FrameDirectoryName(record.index);
  // Hidden and suffixed while incomplete. (Built with append: GCC 12 warns falsely about
  // operator+ on a short string here, its bug 105651.)
  std::string temp_name = FrameDirectoryName(record.index);
  temp_name.append(".partial");
  const fs::path temp_dir = dir_ / "frames" / ("." + temp_name);
  std::error_code error;
  fs::remove_all(temp_dir, error);
  fs::remove_all(final_dir, error);
  fs::create_directories(temp_dir, error);
  if (error) throw InputError(temp_dir.string() + ": cannot create the directory: " + error.message());
  for (const auto& [name, image] : images) WriteImage(temp_dir / (name + ".png"), *image);
  fs::rename(temp_dir, final_dir, error);
  if (error) throw InputError(final_dir.string() + ": cannot move the frame into place: " + error.message());
  char line[64];
  std::snprintf(line, sizeof line, "%d,%lld", record.index, static_cast<long long>(record.timestamp_us));
  csv_ << line;
  for (Eigen::Index j = 0; j < record.q.size(); ++j) {
    char value[32];
    std::snprintf(value, sizeof value, ",%.17g", record.q[j]);
    csv_ << value;
  }
  csv_ << "\n" << std::flush;
  if (!csv_) throw InputError((dir_ / "frames.csv").string() + ": cannot write the file");
  ++frames_written_;
}

DatasetReader::DatasetReader(const fs::path& dir) : dir_(dir) {
  const fs::path yaml_path = dir_ / "dataset.yaml";
  if (!fs::exists(yaml_path)) {
    throw InputError(dir_.string() + ": not a halfdr dataset (no dataset.yaml; expected a directory written by halfdr render)");
  }
  const YAML::Node root = yaml::LoadFile(yaml_path);
  ProblemList problems;
  yaml::MapReader top(root, yaml_path.string(), "", &problems);
  yaml::MapReader d = top.Map("dataset", "dataset");
  const std::string format = d.String("format");
  if (d.valid() && format != kFormat) d.Problem("format", "format (\"" + format + "\") should be " + kFormat);
  const int version = d.Integer("version");
  if (d.valid() && version != kVersion) {
    d.Problem("version", "version (" + std::to_string(version) + ") is not one this halfdr reads (" +
                             std::to_string(kVersion) + ")");
  }
  info_.scene = d.String("scene", "");
  info_.rate_hz = d.Number("rate_hz", 30.0);
  const std::string rig_file = d.String("rig", "rig.yaml");
  // A dataset without a robot (e.g. recorded or imported data with arm masks) has no
  // joint angles; it runs with its masks (--use-masks).
  if (d.Has("robot")) {
    yaml::MapReader robot = d.Map("robot", "dataset robot");
    info_.urdf = robot.String("urdf");
    if (robot.Has("base")) {
      yaml::MapReader base = robot.Map("base", "dataset robot base");
      info_.X_WBase = yaml::ReadPose(base);
    }
    info_.joint_names = robot.Strings("joints");
    robot.RejectUnknownKeys();
  }
  if (d.Has("images")) info_.images = d.Strings("images");
  for (const char* table : {"labels", "truth_classes"}) {
    const YAML::Node node = d.Child(table);
    if (!node.IsDefined()) continue;
    if (!node.IsMap()) {
      d.Problem(table, std::string(table) + " should be a mapping of values to names");
      continue;
    }
    for (const auto& entry : node) {
      try {
        const int value = entry.first.as<int>();
        const std::string name = entry.second.Scalar();
        if (std::string(table) == "labels") {
          info_.labels[static_cast<std::uint16_t>(value)] = name;
        } else {
          info_.truth_classes[static_cast<std::uint8_t>(value)] = name;
        }
      } catch (const YAML::Exception&) {
        problems.Add(yaml::Where(yaml_path.string(), entry.first) + ": " + table + " keys should be integers");
      }
    }
  }
  d.RejectUnknownKeys();
  top.RejectUnknownKeys();
  problems.ThrowIfAny();
  rig_ = Rig::Load(dir_ / rig_file);

  const fs::path csv_path = dir_ / "frames.csv";
  std::ifstream csv(csv_path);
  if (!csv) throw InputError(csv_path.string() + ": cannot open the file");
  std::string line;
  std::getline(csv, line);  // header
  int line_number = 1;
  while (std::getline(csv, line)) {
    ++line_number;
    if (line.empty()) continue;
    std::stringstream fields(line);
    std::string field;
    std::vector<std::string> values;
    while (std::getline(fields, field, ',')) values.push_back(field);
    const std::size_t expected = 2 + info_.joint_names.size();
    if (values.size() != expected) {
      // A line cut short by an interruption ends the dataset; anything else is an error.
      if (csv.peek() == std::char_traits<char>::eof()) break;
      throw InputError(csv_path.string() + ":" + std::to_string(line_number) + ": " +
                       std::to_string(values.size()) + " fields; expected " + std::to_string(expected) +
                       " (frame, timestamp_us and one per joint)");
    }
    FrameRecord record;
    try {
      record.index = std::stoi(values[0]);
      record.timestamp_us = std::stoll(values[1]);
      record.q.resize(static_cast<Eigen::Index>(info_.joint_names.size()));
      for (std::size_t j = 0; j < info_.joint_names.size(); ++j) {
        record.q[static_cast<Eigen::Index>(j)] = std::stod(values[2 + j]);
      }
    } catch (const std::exception&) {
      throw InputError(csv_path.string() + ":" + std::to_string(line_number) + ": \"" + line +
                       "\" is not frame,timestamp_us,joint values");
    }
    records_.push_back(std::move(record));
  }
}

cv::Mat DatasetReader::ReadImage(int i, const std::string& name) const {
  const fs::path path = dir_ / "frames" / FrameDirectoryName(record(i).index) / (name + ".png");
  cv::Mat image = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  if (image.empty()) throw InputError(path.string() + ": cannot read the image (missing or not a PNG)");
  return image;
}

bool DatasetReader::HasImage(int i, const std::string& name) const {
  return fs::exists(dir_ / "frames" / FrameDirectoryName(record(i).index) / (name + ".png"));
}

bool DatasetReader::has_past_image() const { return fs::exists(dir_ / "past_center_color.png"); }

cv::Mat DatasetReader::ReadPastImage() const {
  const fs::path path = dir_ / "past_center_color.png";
  cv::Mat image = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  if (image.empty()) throw InputError(path.string() + ": cannot read the past image (missing or not a PNG)");
  return image;
}

}  // namespace halfdr
