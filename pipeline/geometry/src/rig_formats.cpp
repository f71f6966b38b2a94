#include "halfdr/geometry/rig_formats.h"

#include <fstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>
#include <yaml-cpp/yaml.h>

#include "halfdr/common/files.h"
#include "halfdr/common/error.h"
#include "halfdr/common/format.h"

namespace halfdr {

namespace {

// The center's optical frame to a camera's: X_KC = X_WK^-1 X_WC.
Eigen::Isometry3d FromCenter(const Rig& rig, CameraRole role) {
  return rig.camera(role).X_WC().inverse() * rig.center().X_WC();
}

// Re-orthonormalized: a rotation read from text is one only to its digits.
Eigen::Matrix3d Orthonormal(const Eigen::Matrix3d& R) {
  return Eigen::Quaterniond(R).normalized().toRotationMatrix();
}

std::string Name(CameraRole role) { return ToString(role); }

// --- OpenCV -------------------------------------------------------------------------

cv::Mat ReadMat(const cv::FileStorage& fs, const std::string& name, int rows, int cols, const std::string& file) {
  const cv::FileNode node = fs[name];
  if (node.empty()) throw InputError(file + ": " + name + ": missing");
  cv::Mat m;
  try {
    node >> m;
  } catch (const cv::Exception&) {
    throw InputError(file + ": " + name + ": expected an OpenCV matrix (!!opencv-matrix)");
  }
  m.convertTo(m, CV_64F);
  if ((rows > 0 && m.rows != rows) || (cols > 0 && m.cols != cols)) {
    throw InputError(file + ": " + name + ": expected " + (rows > 0 ? std::to_string(rows) : "N") + "x" +
                     (cols > 0 ? std::to_string(cols) : "N") + ", got " + std::to_string(m.rows) + "x" +
                     std::to_string(m.cols));
  }
  return m;
}

Eigen::Matrix3d ToEigen3(const cv::Mat& m) {
  Eigen::Matrix3d e;
  cv::cv2eigen(m, e);
  return e;
}

// --- ROS ----------------------------------------------------------------------------

void EmitMatrix(YAML::Emitter& out, const char* key, int rows, int cols, const std::vector<double>& data) {
  out << YAML::Key << key << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "rows" << YAML::Value << rows << YAML::Key << "cols" << YAML::Value << cols;
  out << YAML::Key << "data" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const double v : data) out << FormatNumber(v);
  out << YAML::EndSeq << YAML::EndMap;
}

// With the YAML directive, which both yaml-cpp (ROS) and cv::FileStorage read.
void WriteText(const std::filesystem::path& path, const std::string& text) {
  WriteTextFile(path, "%YAML 1.2\n---\n" + text + "\n");
}

std::vector<double> Numbers(const YAML::Node& node, std::size_t count, const std::string& where) {
  if (!node || !node.IsSequence() || (count > 0 && node.size() != count)) {
    throw InputError(where + ": expected a list of " + (count > 0 ? std::to_string(count) : "N") + " numbers");
  }
  std::vector<double> values;
  for (const YAML::Node& item : node) {
    double v = 0;
    if (!item.IsScalar() || !ParseFiniteNumber(item.Scalar(), &v)) {
      throw InputError(where + ": expected finite numbers, got \"" + (item.IsScalar() ? item.Scalar() : "?") + "\"");
    }
    values.push_back(v);
  }
  return values;
}

YAML::Node LoadYaml(const std::filesystem::path& path) {
  try {
    return YAML::LoadFile(path.string());
  } catch (const YAML::BadFile&) {
    throw InputError(path.string() + ": cannot read it");
  } catch (const YAML::Exception& e) {
    throw InputError(path.string() + ": not YAML (" + e.msg + ", line " + std::to_string(e.mark.line + 1) + ")");
  }
}

}  // namespace

void WriteRigOpenCv(const Rig& rig, const std::filesystem::path& file) {
  cv::FileStorage fs;
  try {
    if (!fs.open(file.string(), cv::FileStorage::WRITE)) throw InputError(file.string() + ": cannot write it");
  } catch (const cv::Exception&) {
    throw InputError(file.string() + ": cannot write it (expected a .yaml or .yml file)");
  }
  fs.writeComment("halfdr rig: per camera K, D, and R, T from the center camera's optical frame (x = R x_center + T)");
  for (CameraRole role : kCameraRoles) {
    if (!rig.has(role)) continue;
    const PinholeCamera& camera = rig.camera(role);
    const CameraIntrinsics& k = camera.intrinsics();
    const Eigen::Isometry3d X_KC = FromCenter(rig, role);
    cv::Mat K, R, T;
    cv::eigen2cv(k.K(), K);
    cv::eigen2cv(Eigen::Matrix3d(X_KC.linear()), R);
    cv::eigen2cv(Eigen::Vector3d(X_KC.translation()), T);
    std::vector<double> d = k.distortion;
    if (d.empty()) d.assign(5, 0.0);
    fs << Name(role) + "_image_size" << std::vector<int>{k.width, k.height};
    fs << Name(role) + "_K" << K;
    fs << Name(role) + "_D" << cv::Mat(d).reshape(1, 1);
    fs << Name(role) + "_R" << R;
    fs << Name(role) + "_T" << T;
  }
  cv::Mat R, T;
  cv::eigen2cv(Eigen::Matrix3d(rig.center().X_WC().linear()), R);
  cv::eigen2cv(Eigen::Vector3d(rig.center().X_WC().translation()), T);
  fs << "world_R_center" << R << "world_T_center" << T;
  fs.release();
}

Rig ReadRigOpenCv(const std::filesystem::path& path) {
  const std::string file = path.string();
  // Checked first: OpenCV would also log its own message about it.
  if (!std::filesystem::is_regular_file(path)) throw InputError(file + ": cannot read it (no such file)");
  cv::FileStorage fs;
  try {
    fs.open(file, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    throw InputError(file + ": not an OpenCV FileStorage file (" + e.msg + ")");
  }
  if (!fs.isOpened()) throw InputError(file + ": cannot read it as an OpenCV FileStorage file");
  Eigen::Isometry3d X_WCc = Eigen::Isometry3d::Identity();
  X_WCc.linear() = Orthonormal(ToEigen3(ReadMat(fs, "world_R_center", 3, 3, file)));
  cv::Mat t = ReadMat(fs, "world_T_center", 3, 1, file);
  X_WCc.translation() = Eigen::Vector3d(t.at<double>(0), t.at<double>(1), t.at<double>(2));
  PerCamera<CameraIntrinsics> intrinsics;
  PerCamera<Eigen::Isometry3d> X_WC;
  PerCamera<bool> present{};
  for (CameraRole role : kCameraRoles) {
    const std::string name = Name(role);
    present[role] = !fs[name + "_K"].empty();
    if (!present[role]) {
      if (role == CameraRole::kCenter) throw InputError(file + ": center_K: missing (the center camera is needed)");
      continue;
    }
    std::vector<int> size;
    fs[name + "_image_size"] >> size;
    if (size.size() != 2) throw InputError(file + ": " + name + "_image_size: expected [width, height]");
    const cv::Mat K = ReadMat(fs, name + "_K", 3, 3, file);
    const cv::Mat D = ReadMat(fs, name + "_D", 1, 0, file);
    CameraIntrinsics& k = intrinsics[role];
    k.width = size[0];
    k.height = size[1];
    k.fx = K.at<double>(0, 0);
    k.fy = K.at<double>(1, 1);
    k.cx = K.at<double>(0, 2);
    k.cy = K.at<double>(1, 2);
    k.distortion.assign(D.begin<double>(), D.end<double>());
    if (!k.distorted()) k.distortion.clear();
    Eigen::Isometry3d X_KC = Eigen::Isometry3d::Identity();
    X_KC.linear() = Orthonormal(ToEigen3(ReadMat(fs, name + "_R", 3, 3, file)));
    const cv::Mat T = ReadMat(fs, name + "_T", 3, 1, file);
    X_KC.translation() = Eigen::Vector3d(T.at<double>(0), T.at<double>(1), T.at<double>(2));
    X_WC[role] = X_WCc * X_KC.inverse();
    for (const std::string& problem : k.Problems()) throw InputError(file + ": " + name + ": " + problem);
  }
  return Rig::FromOptical(intrinsics, X_WC, present);
}

void WriteRigRos(const Rig& rig, const std::filesystem::path& dir) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw InputError(dir.string() + ": cannot create the directory (" + error.message() + ")");
  YAML::Emitter transforms;
  transforms << YAML::BeginMap << YAML::Key << "transforms" << YAML::Value << YAML::BeginSeq;
  for (CameraRole role : kCameraRoles) {
    if (!rig.has(role)) continue;
    const CameraIntrinsics& k = rig.camera(role).intrinsics();
    std::vector<double> d = k.distortion;
    if (d.size() > 8) {
      throw InputError(Name(role) + " camera: " + std::to_string(d.size()) +
                       " distortion coefficients; ROS camera_info takes 5 (plumb_bob) or 8 (rational_polynomial)");
    }
    const bool rational = d.size() > 5;
    d.resize(rational ? 8 : 5, 0.0);
    YAML::Emitter out;
    out << YAML::BeginMap;
    out << YAML::Key << "image_width" << YAML::Value << k.width;
    out << YAML::Key << "image_height" << YAML::Value << k.height;
    out << YAML::Key << "camera_name" << YAML::Value << Name(role);
    EmitMatrix(out, "camera_matrix", 3, 3, {k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1});
    out << YAML::Key << "distortion_model" << YAML::Value << (rational ? "rational_polynomial" : "plumb_bob");
    EmitMatrix(out, "distortion_coefficients", 1, static_cast<int>(d.size()), d);
    EmitMatrix(out, "rectification_matrix", 3, 3, {1, 0, 0, 0, 1, 0, 0, 0, 1});
    EmitMatrix(out, "projection_matrix", 3, 4, {k.fx, 0, k.cx, 0, 0, k.fy, k.cy, 0, 0, 0, 1, 0});
    out << YAML::EndMap;
    WriteText(dir / (Name(role) + ".yaml"), out.c_str());

    const Eigen::Isometry3d& X_WC = rig.camera(role).X_WC();
    const Eigen::Quaterniond q(X_WC.linear());
    const Eigen::Vector3d p = X_WC.translation();
    transforms << YAML::BeginMap;
    transforms << YAML::Key << "parent" << YAML::Value << "world";
    transforms << YAML::Key << "child" << YAML::Value << Name(role) + "_optical";
    transforms << YAML::Key << "translation" << YAML::Value << YAML::Flow << YAML::BeginSeq << FormatNumber(p.x())
               << FormatNumber(p.y()) << FormatNumber(p.z()) << YAML::EndSeq;
    transforms << YAML::Key << "rotation" << YAML::Value << YAML::Flow << YAML::BeginSeq << FormatNumber(q.x())
               << FormatNumber(q.y()) << FormatNumber(q.z()) << FormatNumber(q.w()) << YAML::EndSeq;
    transforms << YAML::EndMap;
  }
  transforms << YAML::EndSeq << YAML::EndMap;
  WriteText(dir / "static_transforms.yaml", transforms.c_str());
}

Rig ReadRigRos(const std::filesystem::path& dir) {
  const std::filesystem::path transforms_path = dir / "static_transforms.yaml";
  const YAML::Node transforms = LoadYaml(transforms_path)["transforms"];
  if (!transforms || !transforms.IsSequence()) {
    throw InputError(transforms_path.string() + ": transforms: expected a list of {parent, child, translation, rotation}");
  }
  PerCamera<CameraIntrinsics> intrinsics;
  PerCamera<Eigen::Isometry3d> X_WC;
  PerCamera<bool> present{};
  for (CameraRole role : kCameraRoles) {
    const std::filesystem::path info_path = dir / (Name(role) + ".yaml");
    present[role] = std::filesystem::exists(info_path);
    if (!present[role]) {
      if (role == CameraRole::kCenter) throw InputError(info_path.string() + ": missing (the center camera is needed)");
      continue;
    }
    const std::string where = info_path.string();
    const YAML::Node info = LoadYaml(info_path);
    CameraIntrinsics& k = intrinsics[role];
    k.width = info["image_width"] ? info["image_width"].as<int>(0) : 0;
    k.height = info["image_height"] ? info["image_height"].as<int>(0) : 0;
    const std::vector<double> K = Numbers(info["camera_matrix"]["data"], 9, where + ": camera_matrix: data");
    k.fx = K[0];
    k.cx = K[2];
    k.fy = K[4];
    k.cy = K[5];
    k.distortion = Numbers(info["distortion_coefficients"]["data"], 0, where + ": distortion_coefficients: data");
    if (!k.distorted()) k.distortion.clear();
    for (const std::string& problem : k.Problems()) throw InputError(where + ": " + problem);
    bool found = false;
    for (const YAML::Node& t : transforms) {
      if (!t["child"] || t["child"].as<std::string>("") != Name(role) + "_optical") continue;
      const std::string at = transforms_path.string() + ": " + Name(role) + "_optical";
      const std::vector<double> p = Numbers(t["translation"], 3, at + ": translation");
      const std::vector<double> q = Numbers(t["rotation"], 4, at + ": rotation");
      X_WC[role] = Eigen::Isometry3d::Identity();
      X_WC[role].linear() = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized().toRotationMatrix();
      X_WC[role].translation() = Eigen::Vector3d(p[0], p[1], p[2]);
      found = true;
    }
    if (!found) throw InputError(transforms_path.string() + ": no transform to " + Name(role) + "_optical");
  }
  return Rig::FromOptical(intrinsics, X_WC, present);
}

}  // namespace halfdr
