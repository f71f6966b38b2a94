#include "halfdr/input/dataset.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "halfdr/common/images.h"
#include "halfdr/common/csv.h"
#include "halfdr/common/error.h"
#include "halfdr/common/files.h"
#include "halfdr/common/format.h"
#include "halfdr/common/limits.h"
#include "halfdr/common/yaml_fields.h"
#include "halfdr/geometry/pose_yaml.h"

namespace halfdr {

namespace fs = std::filesystem;

namespace {

// The whole text as a number, or false.
bool ParseWhole(const std::string& text, long long* value) {
  const char* end = text.data() + text.size();
  const auto [ptr, error] = std::from_chars(text.data(), end, *value);
  return error == std::errc() && ptr == end && !text.empty();
}
constexpr char kFormat[] = "halfdr-dataset";
constexpr int kVersion = 1;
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

std::vector<fs::path> IncompleteFrames(const fs::path& dataset_dir) {
  std::vector<fs::path> found;
  std::error_code error;
  for (fs::directory_iterator it(dataset_dir / "frames", error), end; !error && it != end; it.increment(error)) {
    const std::string name = it->path().filename().string();
    if (name.size() > 9 && name.front() == '.' && name.substr(name.size() - 8) == ".partial") found.push_back(it->path());
  }
  std::sort(found.begin(), found.end());
  return found;
}

DatasetWriter::DatasetWriter(const fs::path& dir, const Rig& rig, const fs::path& urdf_source,
                             DatasetInfo info, bool overwrite)
    : dir_(dir), info_(std::move(info)) {
  std::error_code error;
  if (fs::exists(dir_, error) && !fs::is_directory(dir_, error)) {
    throw InputError(dir_.string() + ": is a file; expected a directory for the dataset (a new one, or a dataset to replace "
                     "with --overwrite)");
  }
  if (fs::exists(dir_ / "dataset.yaml")) {
    if (!overwrite) {
      const std::size_t incomplete = IncompleteFrames(dir_).size();
      throw InputError(dir_.string() + ": already holds a dataset" +
                       (incomplete == 0 ? std::string()
                                        : " (and " + std::to_string(incomplete) + " incomplete frame" +
                                              (incomplete == 1 ? "" : "s") + " left by an interrupted run)") +
                       "; choose another directory or overwrite it");
    }
    fs::remove_all(dir_ / "frames", error);
    fs::remove_all(dir_ / "robot", error);
    fs::remove(dir_ / "frames.csv", error);
    fs::remove(dir_ / "past_center_color.png", error);
    fs::remove(dir_ / "past_center_depth.png", error);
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
  const DatasetSource& source = info_.source;
  if (!source.sensor.empty() || source.noise_level || source.seed || !source.halfdr_version.empty()) {
    out << YAML::Key << "source" << YAML::Value << YAML::BeginMap;
    if (!source.sensor.empty()) out << YAML::Key << "sensor" << YAML::Value << source.sensor;
    if (source.noise_level) out << YAML::Key << "noise_level" << YAML::Value << FormatNumber(*source.noise_level);
    if (source.seed) out << YAML::Key << "seed" << YAML::Value << *source.seed;
    if (!source.halfdr_version.empty()) out << YAML::Key << "halfdr_version" << YAML::Value << source.halfdr_version;
    out << YAML::EndMap;
  }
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
  WriteTextFile(dir_ / "dataset.yaml", std::string("# halfdr dataset; see README.md, \"Dataset directory\".\n") + out.c_str() + "\n");

  csv_.open(dir_ / "frames.csv");
  if (!csv_) throw InputError((dir_ / "frames.csv").string() + ": cannot write the file");
  CsvRow header({"frame", "timestamp_us"});
  for (const std::string& joint : info_.joint_names) header.Text(joint + "_rad");
  csv_ << header.Line() << std::flush;
}

void DatasetWriter::WritePastView(const RgbdView& past) {
  WritePng(dir_ / "past_center_color.png", past.color_bgr);
  if (!past.depth_mm.empty()) WritePng(dir_ / "past_center_depth.png", past.depth_mm);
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
  for (const auto& [name, image] : images) WritePng(temp_dir / (name + ".png"), *image);
  fs::rename(temp_dir, final_dir, error);
  if (error) throw InputError(final_dir.string() + ": cannot move the frame into place: " + error.message());
  CsvRow line;
  line.Integer(record.index).Integer(record.timestamp_us);
  for (Eigen::Index j = 0; j < record.q.size(); ++j) line.Number(record.q[j]);
  csv_ << line.Line() << std::flush;
  if (!csv_) throw InputError((dir_ / "frames.csv").string() + ": cannot write the file");
  ++frames_written_;
}

namespace {

// The labels: and truth_classes: tables of dataset.yaml (pixel values to names) into info.
void ReadValueNames(yaml::MapReader& d, const fs::path& yaml_path, DatasetInfo* info, ProblemList* problems) {
  for (const char* table : {"labels", "truth_classes"}) {
    const YAML::Node node = d.Child(table);
    if (!node.IsDefined()) continue;
    if (!node.IsMap()) {
      d.Problem(table, std::string(table) + " should be a mapping of values to names");
      continue;
    }
    // The keys are pixel values of 16-bit label or 8-bit truth_class images; one beyond
    // that would wrap around onto another key.
    const bool labels = std::string(table) == "labels";
    const long long max = labels ? 65535 : 255;
    for (const auto& entry : node) {
      long long value = -1;
      try {
        value = entry.first.as<long long>();
      } catch (const YAML::Exception&) {
      }
      if (value < 0 || value > max) {
        problems->Add(yaml::Where(yaml_path.string(), entry.first) + ": " + table + " key " + yaml::Describe(entry.first) +
                     " should be a whole number in [0, " + std::to_string(max) + "] (a value of the " +
                     (labels ? "16-bit label" : "8-bit truth_class") + " images)");
        continue;
      }
      const std::string name = entry.second.Scalar();
      if (labels) {
        info->labels[static_cast<std::uint16_t>(value)] = name;
      } else {
        info->truth_classes[static_cast<std::uint8_t>(value)] = name;
      }
    }
  }
}

}  // namespace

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
  const int version = d.Integer("version", 0, 1000000);
  if (d.valid() && version != kVersion) {
    d.Problem("version", "version (" + std::to_string(version) + ") is not one this halfdr reads (" +
                             std::to_string(kVersion) + ")");
  }
  info_.scene = d.String("scene", "");
  info_.rate_hz = d.Number("rate_hz", 30.0);
  if (!(info_.rate_hz > 0 && info_.rate_hz <= limits::kMaxRateHz)) {
    d.Problem("rate_hz", "rate_hz (" + FormatNumber(info_.rate_hz) + ") should be a positive number of frames per second, at most " +
                             FormatNumber(limits::kMaxRateHz));
  }
  const std::string rig_file = d.String("rig", "rig.yaml");
  if (d.Has("source")) {
    yaml::MapReader source = d.Map("source", "dataset source");
    info_.source.sensor = source.String("sensor", "");
    if (source.Has("noise_level")) info_.source.noise_level = source.Number("noise_level");
    if (source.Has("seed")) info_.source.seed = source.Seed("seed", 0);
    info_.source.halfdr_version = source.String("halfdr_version", "");
    source.RejectUnknownKeys();
  }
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
  ReadValueNames(d, yaml_path, &info_, &problems);
  d.RejectUnknownKeys();
  top.RejectUnknownKeys();
  problems.ThrowIfAny();
  rig_ = Rig::Load(dir_ / rig_file);

  ReadFramesCsv(dir_ / "frames.csv");
  const std::vector<fs::path> partial = IncompleteFrames(dir_);
  if (!partial.empty()) {
    warnings_.push_back(dir_.string() + ": " + std::to_string(partial.size()) + " incomplete frame" +
                        (partial.size() == 1 ? "" : "s") + " left by an interrupted run (" + partial.front().filename().string() +
                        (partial.size() == 1 ? "" : ", ...") + "), not read; writing the dataset again with --overwrite removes them");
  }
}

void DatasetReader::ReadFramesCsv(const fs::path& csv_path) {
  const std::string text = ReadTextFile(csv_path);
  std::string header = "frame,timestamp_us";
  for (const std::string& joint : info_.joint_names) header += "," + joint + "_rad";
  const std::size_t expected = 2 + info_.joint_names.size();
  std::size_t begin = 0;
  int line_number = 0;
  std::map<int, int> line_of_frame;
  while (begin < text.size()) {
    const std::size_t end = text.find('\n', begin);
    ++line_number;
    const std::string where = csv_path.string() + ":" + std::to_string(line_number) + ": ";
    if (end == std::string::npos) {
      // halfdr ends every line it writes; a last line without its end was cut by an
      // interruption, and the frame it describes may be incomplete.
      warnings_.push_back(where + "a last line cut short by an interruption, not read");
      break;
    }
    std::string line = text.substr(begin, end - begin);
    begin = end + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_number == 1) {
      if (line != header) throw InputError(where + "header \"" + line + "\"; expected \"" + header + "\"");
      continue;
    }
    if (line.empty()) continue;
    std::vector<std::string> values;
    std::stringstream fields(line);
    for (std::string field; std::getline(fields, field, ',');) values.push_back(field);
    if (line.back() == ',') values.emplace_back();
    if (values.size() != expected) {
      throw InputError(where + std::to_string(values.size()) + " fields; expected " + std::to_string(expected) +
                       " (frame, timestamp_us and one per joint)");
    }
    FrameRecord record;
    long long index = -1;
    long long timestamp_us = -1;
    bool ok = ParseWhole(values[0], &index) && ParseWhole(values[1], &timestamp_us);
    record.q.resize(static_cast<Eigen::Index>(info_.joint_names.size()));
    for (std::size_t j = 0; ok && j < info_.joint_names.size(); ++j) {
      ok = ParseFiniteNumber(values[2 + j], &record.q[static_cast<Eigen::Index>(j)]);
    }
    if (!ok) {
      throw InputError(where + "\"" + line + "\" is not frame,timestamp_us,joint values (whole numbers, then finite numbers)");
    }
    if (index < 0 || index >= limits::kMaxFrames) {
      throw InputError(where + "frame " + values[0] + " should be in [0, " + std::to_string(limits::kMaxFrames - 1) + "]");
    }
    if (timestamp_us < 0) throw InputError(where + "timestamp_us " + values[1] + " should not be negative");
    record.index = static_cast<int>(index);
    record.timestamp_us = timestamp_us;
    if (!records_.empty() && record.index <= records_.back().index) {
      const auto earlier = line_of_frame.find(record.index);
      throw InputError(where + "frame " + std::to_string(record.index) +
                       (earlier != line_of_frame.end() ? " is listed again (first at line " + std::to_string(earlier->second) + ")"
                                                       : " comes after frame " + std::to_string(records_.back().index)) +
                       "; expected each frame once, in increasing order");
    }
    line_of_frame[record.index] = line_number;
    records_.push_back(std::move(record));
  }
  if (line_number == 0) throw InputError(csv_path.string() + ": the file is empty; expected the header \"" + header + "\"");
  if (records_.empty()) throw InputError(csv_path.string() + ": no frames; expected a line per frame after the header");
}

cv::Mat DatasetReader::ReadImage(int i, const std::string& name) const {
  const fs::path path = dir_ / "frames" / FrameDirectoryName(record(i).index) / (name + ".png");
  return halfdr::ReadImage(path, cv::IMREAD_UNCHANGED, "a PNG of the dataset");
}

bool DatasetReader::HasImage(int i, const std::string& name) const {
  return fs::exists(dir_ / "frames" / FrameDirectoryName(record(i).index) / (name + ".png"));
}

bool DatasetReader::has_past_image() const { return fs::exists(dir_ / "past_center_color.png"); }

RgbdView ReadPastView(const fs::path& color_path, const fs::path& depth_path) {
  RgbdView past;
  past.color_bgr = ReadImage(color_path, cv::IMREAD_COLOR, "the past color image (PNG or JPEG)");
  if (depth_path.empty()) return past;
  past.depth_mm = ReadImage(depth_path, cv::IMREAD_UNCHANGED, "the past depth (a 16-bit PNG)");
  const std::string where = depth_path.string() + ": the past depth ";
  if (past.depth_mm.type() != CV_16UC1) {
    throw InputError(where + "has " + std::to_string(past.depth_mm.channels()) + " channel(s) of " +
                     std::to_string(8 * past.depth_mm.elemSize1()) + " bits; expected one 16-bit channel in millimetres");
  }
  if (past.depth_mm.size() != past.color_bgr.size()) {
    throw InputError(where + "is " + std::to_string(past.depth_mm.cols) + "x" + std::to_string(past.depth_mm.rows) +
                     "; expected the past image's " + std::to_string(past.color_bgr.cols) + "x" +
                     std::to_string(past.color_bgr.rows));
  }
  return past;
}

RgbdView DatasetReader::ReadPastView() const {
  const fs::path depth = dir_ / "past_center_depth.png";
  return halfdr::ReadPastView(dir_ / "past_center_color.png", fs::exists(depth) ? depth : fs::path());
}

}  // namespace halfdr
