// The eval report: what made it, one spelling of an undefined figure, the video, the keys.

#include "halfdr/report/report.h"

#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "halfdr/eval/metrics.h"
#include "test_support.h"

namespace halfdr {
namespace {

using ::halfdr::testing::ScratchDir;

std::string Read(const std::filesystem::path& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

nlohmann::json Figures(double precision) {
  return {{"precision", precision},
          {"recall", nullptr},
          {"class_c_detection", 1.0},
          {"psnr_db", {{"pipeline", 31.25}, {"past_only", nullptr}, {"homography", 18.0}, {"inpaint", nullptr}}},
          {"color_mae", {{"pipeline", 2.0}, {"past_only", 0.0}, {"homography", 9.0}, {"inpaint", nullptr}}},
          {"confusion", {{"green_own_side", {{"both", 30}}}, {"yellow_past_image", {{"c_neither", 10}}}}},
          {"absent",
           {{"recall", "nothing to recover"}, {"psnr_db.past_only", kExact}, {"psnr_db.inpaint", "not computed"},
            {"color_mae.inpaint", "not computed"}}}};
}

TEST(ReportTest, ThePageSaysWhatMadeItAndSpellsUndefinedFiguresOneWay) {
  nlohmann::json eval = Figures(0.8);
  eval["scene"] = "probe";
  eval["mode"] = "zero-crossing";
  eval["frames"] = 2;
  eval["sensor"] = "xtion";
  eval["noise_level"] = 2;
  eval["seed"] = 7;
  eval["halfdr_version"] = "1.2.3";
  eval["modes"]["zero-crossing"] = Figures(0.8);
  eval["per_frame"] = {{{"frame", 4}, {"t_s", 0.5}, {"zero-crossing", Figures(0.76)}},
                       {{"frame", 5}, {"t_s", 0.6}, {"zero-crossing", Figures(0.87)}}};
  ReportFrame frame;
  frame.index = 4;
  frame.t_s = 0.5;
  frame.images.emplace_back("center input", ColoredMap{cv::Mat(48, 64, CV_8UC3, cv::Scalar(50, 60, 70)), {}});
  frame.images.emplace_back("true classes", ColorizeTruthClasses(cv::Mat(48, 64, CV_8UC1, cv::Scalar(4))));
  const ScratchDir dir;
  WriteReport(dir.path() / "rep", eval, {frame}, "half_dr.mp4");

  const std::string html = Read(dir.path() / "rep" / "index.html");
  for (const char* text : {"<td>xtion</td>", "<td>2</td>", "<td>7</td>", "<td>1.2.3</td>", "<td>zero-crossing</td>",
                           "<video src=\"half_dr.mp4\"", ">exact</td>", "title=\"nothing to recover\">n/a</td>",
                           "title=\"not computed\">n/a</td>", ">0.8000</td>", "data:image/png;base64,"}) {
    EXPECT_NE(html.find(text), std::string::npos) << text;
  }
  // The class plot draws in the palette's colors; the other plots in black and grey.
  EXPECT_NE(html.find(HexColor(DisplayColor(CoverClass::kOwnSide))), std::string::npos);
  EXPECT_NE(html.find("#222222"), std::string::npos);

  const std::string csv = Read(dir.path() / "rep" / "per_frame.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "frame,t_s,mode,precision,recall,class_c_detection,psnr_pipeline_db,psnr_past_only_db,psnr_homography_db,"
            "psnr_inpaint_db,green,red,blue,yellow,orange,magenta");
  EXPECT_NE(csv.find("4,0.5,zero-crossing,0.76,n/a,1,31.25,inf,18,n/a,0.75,0,0,0.25,0,0\n"), std::string::npos) << csv;
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  EXPECT_EQ(csv.find(",,"), std::string::npos);
}

}  // namespace
}  // namespace halfdr
