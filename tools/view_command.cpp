// halfdr view: halfdr's data images (depth, labels, cover classes, true classes, the fill's
// age, a cover's error) as pictures for people, each with its legend or color bar
// (halfdr/display/colorize.h), side by side in one PNG with any color images given.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "commands.h"
#include "halfdr/common/images.h"
#include "halfdr/common/error.h"
#include "halfdr/common/format.h"
#include "halfdr/display/colorize.h"
#include "halfdr/input/dataset.h"

namespace halfdr::cli {

namespace {

namespace fs = std::filesystem;

struct ViewOptions {
  std::vector<std::string> images;
  std::string out;
  std::string as;       // empty: from each file's name
  std::string range;    // LO:HI
  std::string against;  // the image an error is taken against
  std::string mask;     // where an error counts
  std::string over;     // the picture classes are drawn over
};

bool EndsWith(const std::string& text, const std::string& end) {
  return text.size() >= end.size() && text.compare(text.size() - end.size(), end.size(), end) == 0;
}

// What an image holds, from its name as halfdr writes it (README, "Dataset directory" and
// "halfdr run").
std::string KindOf(const std::string& path, const ViewOptions& options) {
  if (!options.as.empty()) return options.as;
  if (!options.against.empty()) return "error";
  const std::string name = fs::path(path).filename().string();
  if (EndsWith(name, "depth.png")) return "depth";
  if (EndsWith(name, "_label.png")) return "label";
  if (EndsWith(name, "_class_codes.png")) return "class";
  if (name == "truth_class.png") return "truth";
  if (EndsWith(name, "_age.png")) return "age";
  for (const char* color : {"_color.png", "_half_dr.png", "_cover.png", "_class.png"}) {
    if (EndsWith(name, color)) return "color";
  }
  throw InputError(path + ": cannot tell from the name what the image holds; give --as depth, label, class, truth, age, "
                   "error or color");
}

cv::Mat Read(const std::string& path, const std::string& what) {
  return ReadImage(path, cv::IMREAD_UNCHANGED, what);
}

cv::Mat ReadTyped(const std::string& path, int type, const std::string& what) {
  cv::Mat image = Read(path, what);
  if (type == CV_8UC3 && image.type() == CV_8UC1) cv::cvtColor(image, image, cv::COLOR_GRAY2BGR);
  if (type == CV_8UC3 && image.type() == CV_8UC4) cv::cvtColor(image, image, cv::COLOR_BGRA2BGR);
  if (image.type() != type) {
    throw InputError(path + ": an image of " + std::to_string(image.channels()) + " channel(s), " +
                     (image.depth() == CV_16U ? "16" : image.depth() == CV_8U ? "8" : "other") + "-bit; expected " + what);
  }
  return image;
}

// --range LO:HI, both finite, LO < HI.
void ParseRange(const std::string& text, double* lo, double* hi) {
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos || !ParseFiniteNumber(text.substr(0, colon), lo) ||
      !ParseFiniteNumber(text.substr(colon + 1), hi) || !(*lo < *hi)) {
    throw InputError("--range \"" + text + "\": expected LO:HI, two numbers with LO < HI (depth in mm, age in s, error in levels)");
  }
}

// The label names of the dataset an image belongs to (DIR/frames/NNNNNN/x.png), if any.
std::map<std::uint16_t, std::string> LabelNames(const std::string& path) {
  const fs::path dataset = fs::absolute(path).parent_path().parent_path().parent_path();
  if (!fs::exists(dataset / "dataset.yaml")) return {};
  try {
    return DatasetReader(dataset).info().labels;
  } catch (const InputError& e) {
    std::fprintf(stderr, "halfdr: warning: the labels are shown without names: %s\n", e.what());
    return {};
  }
}

cv::Mat View(const std::string& path, const ViewOptions& options) {
  const std::string kind = KindOf(path, options);
  double lo = 0, hi = 0;
  if (!options.range.empty()) ParseRange(options.range, &lo, &hi);
  if (!options.range.empty() && kind != "depth" && lo != 0) {
    throw InputError("--range " + options.range + ": the " + kind + " scale starts at 0; give 0:HI");
  }
  const cv::Mat over = options.over.empty() ? cv::Mat() : ReadTyped(options.over, CV_8UC3, "8-bit color (--over)");
  ColoredMap map;
  if (kind == "depth") {
    map = ColorizeDepth(ReadTyped(path, CV_16UC1, "16-bit depth in millimetres"), lo, hi);
  } else if (kind == "label") {
    map = ColorizeLabels(ReadTyped(path, CV_16UC1, "16-bit labels"), LabelNames(path));
  } else if (kind == "class" || kind == "truth") {
    const cv::Mat codes = ReadTyped(path, CV_8UC1, kind == "class" ? "8-bit cover-class codes" : "8-bit true-class codes");
    if (!over.empty() && over.size() != codes.size()) {
      throw InputError(options.over + ": " + std::to_string(over.cols) + " x " + std::to_string(over.rows) +
                       " pixels; expected the size of " + path);
    }
    map = kind == "class" ? ColorizeCoverClasses(codes, over) : ColorizeTruthClasses(codes, over);
  } else if (kind == "age") {
    map = ColorizeAge(AgeSecondsFromImage(ReadTyped(path, CV_16UC1, "a 16-bit age image")), hi > 0 ? hi : 5.0);
  } else if (kind == "error") {
    if (options.against.empty()) throw InputError(path + ": an error map needs --against IMAGE, the image to compare with");
    const cv::Mat a = ReadTyped(path, CV_8UC3, "8-bit color");
    const cv::Mat b = ReadTyped(options.against, CV_8UC3, "8-bit color (--against)");
    const cv::Mat mask = options.mask.empty() ? cv::Mat() : ReadTyped(options.mask, CV_8UC1, "an 8-bit mask (--mask)");
    if (a.size() != b.size() || (!mask.empty() && mask.size() != a.size())) {
      throw InputError(path + ": " + std::to_string(a.cols) + " x " + std::to_string(a.rows) +
                       " pixels; --against and --mask should be the same size");
    }
    map = ColorizeError(a, b, mask, hi > 0 ? hi : 64.0);
  } else if (kind == "color") {
    return ReadTyped(path, CV_8UC3, "8-bit color");
  } else {
    throw InputError("--as " + kind + ": expected depth, label, class, truth, age, error or color");
  }
  return WithKey(map);
}

void RunView(const ViewOptions& options) {
  if (!EndsWith(options.out, ".png")) throw InputError("--out " + options.out + ": expected a .png file");
  std::vector<std::pair<std::string, cv::Mat>> pictures;
  for (const std::string& path : options.images) pictures.emplace_back(fs::path(path).filename().string(), View(path, options));
  const cv::Mat sheet = pictures.size() == 1 ? pictures[0].second : SideBySide(pictures);
  WritePng(options.out, sheet);
  std::printf("wrote %s (%d x %d)\n", options.out.c_str(), sheet.cols, sheet.rows);
}

}  // namespace

void AddViewCommand(CLI::App& app) {
  auto options = std::make_shared<ViewOptions>();
  CLI::App* view = app.add_subcommand(
      "view", "Color halfdr's data images (depth, labels, cover classes, true classes, age, error) with a legend or color bar");
  view->add_option("images", options->images, "The images; several are drawn side by side")->required();
  view->add_option("--out", options->out, "The PNG to write")->required();
  view->add_option("--as", options->as, "What the images hold, instead of telling it from their names")
      ->check(CLI::IsMember({"depth", "label", "class", "truth", "age", "error", "color"}));
  view->add_option("--range", options->range,
                   "The color scale LO:HI: depth in mm (default: the image's), age in s (0:5), error in levels (0:64)");
  view->add_option("--against", options->against, "Color |IMAGE - this| instead: the error of a cover against its truth");
  view->add_option("--mask", options->mask, "With --against: only where this 8-bit mask is non-zero");
  view->add_option("--over", options->over, "Draw class maps over this color image, dimmed");
  view->callback([options] { RunView(*options); });
}

}  // namespace halfdr::cli
