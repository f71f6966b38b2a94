#include "halfdr/input/dataset.h"

#include <fstream>
#include <iterator>
#include <string>

#include <opencv2/core.hpp>

#include "halfdr/common/error.h"
#include "test_support.h"

namespace halfdr {
namespace {

using testing::ScratchDir;
using testing::SourcePath;

DatasetInfo Info() {
  DatasetInfo info;
  info.scene = "probe";
  info.joint_names = {"joint_s", "joint_l"};
  info.labels = {{1, "floor"}, {1000, "base_link"}};
  info.truth_classes = {{0, "not_arm"}, {4, "c_neither"}};
  info.images = {"center_color", "center_depth"};
  return info;
}

struct Images {
  cv::Mat color = cv::Mat(48, 64, CV_8UC3);
  cv::Mat depth = cv::Mat(48, 64, CV_16UC1);
  explicit Images(int seed) {
    cv::theRNG().state = static_cast<std::uint64_t>(seed);
    cv::randu(color, 0, 256);
    cv::randu(depth, 0, 65536);
  }
  std::vector<std::pair<std::string, const cv::Mat*>> Named() const {
    return {{"center_color", &color}, {"center_depth", &depth}};
  }
};

TEST(DatasetTest, WrittenFramesReadBackLosslessly) {
  const ScratchDir dir;
  const Rig rig = Rig::Load(SourcePath("scenes/rigs/paper_rig.yaml"));
  {
    DatasetWriter writer(dir.path() / "ds", rig, SourcePath("robots/hp3j/hp3j.urdf"), Info(), false);
    for (int i = 0; i < 3; ++i) {
      FrameRecord record{10 + i, 333333 * i, Eigen::Vector2d(0.1 * i, -1.0 / 3)};
      writer.WriteFrame(record, Images(i).Named());
    }
    writer.WritePastView({Images(7).color, Images(7).depth, cv::Mat()});
  }
  const DatasetReader reader(dir.path() / "ds");
  ASSERT_EQ(reader.num_frames(), 3);
  EXPECT_EQ(reader.info().scene, "probe");
  EXPECT_EQ(reader.info().joint_names, Info().joint_names);
  EXPECT_EQ(reader.info().labels.at(1000), "base_link");
  EXPECT_EQ(reader.info().truth_classes.at(4), "c_neither");
  EXPECT_TRUE(reader.rig().center().X_WC().isApprox(rig.center().X_WC(), 1e-14));
  EXPECT_TRUE(std::filesystem::exists(reader.urdf_path())) << reader.urdf_path();
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(reader.record(i).index, 10 + i);
    EXPECT_EQ(reader.record(i).timestamp_us, 333333 * i);
    EXPECT_EQ(reader.record(i).q[1], -1.0 / 3);  // 17 digits: exact
    const Images expected(i);
    EXPECT_EQ(cv::norm(reader.ReadImage(i, "center_color"), expected.color, cv::NORM_INF), 0);
    const cv::Mat depth = reader.ReadImage(i, "center_depth");
    EXPECT_EQ(depth.type(), CV_16UC1);
    EXPECT_EQ(cv::norm(depth, expected.depth, cv::NORM_INF), 0);
  }
  EXPECT_TRUE(reader.has_past_image());
  const RgbdView past = reader.ReadPastView();
  EXPECT_EQ(cv::norm(past.color_bgr, Images(7).color, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(past.depth_mm, Images(7).depth, cv::NORM_INF), 0);
}

// Recorded or imported data may come without a robot: no robot section, no joints.
TEST(DatasetTest, ADatasetWithoutARobotReads) {
  const ScratchDir dir;
  const Rig rig = Rig::Load(SourcePath("scenes/rigs/paper_rig.yaml"));
  DatasetInfo info = Info();
  info.joint_names.clear();
  {
    DatasetWriter writer(dir.path() / "ds", rig, SourcePath("robots/hp3j/hp3j.urdf"), info, false);
    writer.WriteFrame({5, 1000, Eigen::VectorXd()}, Images(1).Named());
  }
  // dataset.yaml without its robot section (the section and the lines indented under it).
  const std::filesystem::path yaml = dir.path() / "ds" / "dataset.yaml";
  std::ifstream in(yaml);
  std::string text, line;
  int section_indent = -1;
  while (std::getline(in, line)) {
    const int indent = static_cast<int>(line.find_first_not_of(' '));
    if (section_indent >= 0 && indent > section_indent) continue;
    section_indent = -1;
    if (line.find("robot:") != std::string::npos && line.find_first_not_of(' ') == line.find("robot:")) {
      section_indent = indent;
      continue;
    }
    text += line + "\n";
  }
  in.close();
  ASSERT_EQ(text.find("urdf"), std::string::npos) << text;
  std::ofstream(yaml) << text;
  const DatasetReader reader(dir.path() / "ds");
  EXPECT_TRUE(reader.urdf_path().empty());
  EXPECT_TRUE(reader.info().joint_names.empty());
  ASSERT_EQ(reader.num_frames(), 1);
  EXPECT_EQ(reader.record(0).index, 5);
  EXPECT_EQ(reader.record(0).q.size(), 0);
}

TEST(DatasetTest, WhatMadeTheFramesReadsBackAndMayBeLeftOut) {
  const ScratchDir dir;
  const Rig rig = Rig::Load(SourcePath("scenes/rigs/paper_rig.yaml"));
  DatasetInfo info = Info();
  info.source = {"xtion", 2.5, 18446744073709551615ull, "9.8.7"};
  {
    DatasetWriter writer(dir.path() / "made", rig, SourcePath("robots/hp3j/hp3j.urdf"), info, false);
    writer.WriteFrame({0, 0, Eigen::Vector2d(0, 0)}, Images(1).Named());
    DatasetWriter plain(dir.path() / "plain", rig, SourcePath("robots/hp3j/hp3j.urdf"), Info(), false);
    plain.WriteFrame({0, 0, Eigen::Vector2d(0, 0)}, Images(1).Named());
  }
  const DatasetSource made = DatasetReader(dir.path() / "made").info().source;
  EXPECT_EQ(made.sensor, "xtion");
  EXPECT_EQ(made.noise_level, 2.5);
  EXPECT_EQ(made.seed, 18446744073709551615ull);
  EXPECT_EQ(made.halfdr_version, "9.8.7");
  const DatasetSource plain = DatasetReader(dir.path() / "plain").info().source;
  EXPECT_TRUE(plain.sensor.empty());
  EXPECT_FALSE(plain.noise_level);
  EXPECT_FALSE(plain.seed);
  std::ifstream in(dir.path() / "plain" / "dataset.yaml");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text.find("source:"), std::string::npos);
}

TEST(DatasetTest, AnInterruptedDatasetKeepsItsCompleteFrames) {
  const ScratchDir dir;
  const Rig rig = Rig::Load(SourcePath("scenes/rigs/paper_rig.yaml"));
  {
    DatasetWriter writer(dir.path() / "ds", rig, SourcePath("robots/hp3j/hp3j.urdf"), Info(), false);
    writer.WriteFrame({0, 0, Eigen::Vector2d(0, 0)}, Images(0).Named());
    writer.WriteFrame({1, 33333, Eigen::Vector2d(0, 0)}, Images(1).Named());
  }
  // What a kill in the middle of frame 2 leaves: its partial directory and a cut line.
  std::filesystem::create_directories(dir.path() / "ds/frames/.000002.partial");
  std::ofstream(dir.path() / "ds/frames.csv", std::ios::app) << "2,66666,0.0";
  const DatasetReader reader(dir.path() / "ds");
  EXPECT_EQ(reader.num_frames(), 2);
  EXPECT_EQ(cv::norm(reader.ReadImage(1, "center_color"), Images(1).color, cv::NORM_INF), 0);
  // Both leftovers are reported, and a new writer says what the directory holds.
  ASSERT_EQ(reader.warnings().size(), 2u);
  EXPECT_THAT(reader.warnings()[0], ::testing::EndsWith("frames.csv:4: a last line cut short by an interruption, not read"));
  EXPECT_THAT(reader.warnings()[1], ::testing::HasSubstr("ds: 1 incomplete frame left by an interrupted run (.000002.partial), "
                                                         "not read; writing the dataset again with --overwrite removes them"));
  EXPECT_INPUT_ERROR(DatasetWriter(dir.path() / "ds", rig, SourcePath("robots/hp3j/hp3j.urdf"), Info(), false),
                     "ds: already holds a dataset (and 1 incomplete frame left by an interrupted run); choose another");
  {
    DatasetWriter writer(dir.path() / "ds", rig, SourcePath("robots/hp3j/hp3j.urdf"), Info(), true);
    writer.WriteFrame({0, 0, Eigen::Vector2d(0, 0)}, Images(0).Named());
  }
  EXPECT_TRUE(IncompleteFrames(dir.path() / "ds").empty());
  EXPECT_TRUE(DatasetReader(dir.path() / "ds").warnings().empty());
}

TEST(DatasetTest, Errors) {
  const ScratchDir dir;
  const Rig rig = Rig::Load(SourcePath("scenes/rigs/paper_rig.yaml"));
  EXPECT_INPUT_ERROR(DatasetReader(dir.path()), "not a halfdr dataset (no dataset.yaml");
  {
    DatasetWriter writer(dir.path() / "ds", rig, SourcePath("robots/hp3j/hp3j.urdf"), Info(), false);
    writer.WriteFrame({0, 0, Eigen::Vector2d(0, 0)}, Images(0).Named());
  }
  EXPECT_INPUT_ERROR(DatasetWriter(dir.path() / "ds", rig, SourcePath("robots/hp3j/hp3j.urdf"), Info(), false),
                     "ds: already holds a dataset");
  const DatasetReader reader(dir.path() / "ds");
  EXPECT_INPUT_ERROR(reader.ReadImage(0, "left_color"), "000000/left_color.png: cannot read the image");
  std::ofstream(dir.path() / "ds/frames.csv", std::ios::app) << "1,2,3\n1,2,3,4\n";
  EXPECT_INPUT_ERROR(DatasetReader(dir.path() / "ds"), "frames.csv:3: 3 fields; expected 4 (frame, timestamp_us and one per joint)");
  const std::string header = "frame,timestamp_us,joint_s_rad,joint_l_rad\n";
  const auto with_csv = [&](const std::string& text) {
    std::ofstream(dir.path() / "ds/frames.csv", std::ios::trunc) << text;
    return dir.path() / "ds";
  };
  EXPECT_INPUT_ERROR(DatasetReader(with_csv(header + "x,y,z,w\n1,2,3,4\n")),
                     "frames.csv:2: \"x,y,z,w\" is not frame,timestamp_us,joint values (whole numbers, then finite numbers)");
  EXPECT_INPUT_ERROR(DatasetReader(with_csv(header + "1,2,nan,4\n")), "frames.csv:2: \"1,2,nan,4\" is not frame,timestamp_us");
  EXPECT_INPUT_ERROR(DatasetReader(with_csv(header + "1x,2,3,4\n")), "frames.csv:2: \"1x,2,3,4\" is not frame,timestamp_us");
  EXPECT_INPUT_ERROR(DatasetReader(with_csv("frame,timestamp_us,a,b\n1,2,3,4\n")),
                     "frames.csv:1: header \"frame,timestamp_us,a,b\"; expected \"frame,timestamp_us,joint_s_rad,joint_l_rad\"");
  EXPECT_INPUT_ERROR(DatasetReader(with_csv(header)), "frames.csv: no frames; expected a line per frame after the header");
  EXPECT_INPUT_ERROR(DatasetReader(with_csv("")), "frames.csv: the file is empty; expected the header");
  EXPECT_INPUT_ERROR(DatasetReader(with_csv(header + "0,0,0,0\n1,5,0,0\n0,9,0,0\n")),
                     "frames.csv:4: frame 0 is listed again (first at line 2); expected each frame once, in increasing order");
  EXPECT_INPUT_ERROR(DatasetReader(with_csv(header + "3,0,0,0\n1,5,0,0\n")),
                     "frames.csv:3: frame 1 comes after frame 3; expected each frame once, in increasing order");
  EXPECT_INPUT_ERROR(DatasetReader(with_csv(header + "-1,0,0,0\n")), "frames.csv:2: frame -1 should be in [0, 999999]");
  // A label beyond 16 bits wrapped around onto another (70000 read as 4464).
  {
    std::ofstream(dir.path() / "ds/frames.csv", std::ios::trunc) << header << "0,0,0,0\n";
    std::ifstream in(dir.path() / "ds/dataset.yaml");
    const std::string original((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::string yaml = original;
    yaml.replace(yaml.find("1000: base_link"), 4, "70000");
    yaml.replace(yaml.find("4: c_neither"), 1, "-4");
    std::ofstream(dir.path() / "ds/dataset.yaml", std::ios::trunc) << yaml;
    const std::string error = testing::InputErrorOf([&] { DatasetReader(dir.path() / "ds"); });
    EXPECT_THAT(error, ::testing::HasSubstr(
                           "dataset.yaml:17: labels key \"70000\" should be a whole number in [0, 65535] (a value of the "
                           "16-bit label images)"));
    EXPECT_THAT(error, ::testing::HasSubstr(
                           "dataset.yaml:20: truth_classes key \"-4\" should be a whole number in [0, 255] (a value of the "
                           "8-bit truth_class images)"));
    std::ofstream(dir.path() / "ds/dataset.yaml", std::ios::trunc) << original;
  }
  std::filesystem::remove(dir.path() / "ds/frames.csv");
  std::filesystem::create_directory(dir.path() / "ds/frames.csv");
  EXPECT_INPUT_ERROR(DatasetReader(dir.path() / "ds"), "frames.csv: is a directory; expected the file");
}

}  // namespace
}  // namespace halfdr
