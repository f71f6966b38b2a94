#include "test_support.h"

#include <fstream>
#include <random>

#include "halfdr/geometry/pose.h"
#include "halfdr/robot/robot_model.h"

namespace halfdr::testing {

std::filesystem::path SourcePath(const std::string& relative) {
  return std::filesystem::path(HALFDR_SOURCE_DIR) / relative;
}

const RobotModel& Hp3j() {
  static const RobotModel robot = RobotModel::Load(SourcePath("robots/hp3j/hp3j.urdf"));
  return robot;
}

Eigen::VectorXd Degrees(std::initializer_list<double> values) {
  Eigen::VectorXd q(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double v : values) q[i++] = DegToRad(v);
  return q;
}

ScratchDir::ScratchDir() {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = "halfdr_test";
  if (info != nullptr) name += std::string("_") + info->test_suite_name() + "_" + info->name();
  std::random_device entropy;
  path_ = std::filesystem::temp_directory_path() / (name + "_" + std::to_string(entropy()));
  std::filesystem::create_directories(path_);
}

ScratchDir::~ScratchDir() {
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

std::filesystem::path ScratchDir::Write(const std::string& name, const std::string& text) const {
  const std::filesystem::path file = path_ / name;
  std::filesystem::create_directories(file.parent_path());
  std::ofstream(file) << text;
  return file;
}

}  // namespace halfdr::testing
