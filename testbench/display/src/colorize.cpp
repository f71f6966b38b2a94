// Pictures with their keys (colorize.h, docs/method.md "Pictures").

#include "halfdr/display/colorize.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "halfdr/common/error.h"
#include "halfdr/common/format.h"
#include "halfdr/display/ticks.h"

namespace halfdr {

namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kFontScale = 0.45;
constexpr int kLine = 18;  // pixels per line of text
constexpr int kMargin = 8;
constexpr int kBarWidth = 16;
constexpr int kMinBar = 100;  // the shortest color bar

int TextWidth(const std::string& text) {
  int baseline = 0;
  return cv::getTextSize(text, kFont, kFontScale, 1, &baseline).width;
}

void Text(cv::Mat* image, const std::string& text, int x, int y) {
  cv::putText(*image, text, {x, y}, kFont, kFontScale, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
}

void CheckType(const cv::Mat& image, int type, const char* what) {
  if (image.empty() || image.type() != type) {
    throw InputError(std::string("colorize: expected ") + what + ", got " +
                     (image.empty() ? std::string("an empty image") : "an image of type " + cv::typeToString(image.type())));
  }
}

// Codes in the colors `color(code)` gives, over the background dimmed to a third.
template <typename Color>
cv::Mat ClassImage(const cv::Mat& codes, const cv::Mat& background_bgr, int max_code, const char* what, Color color) {
  CheckType(codes, CV_8UC1, what);
  if (!background_bgr.empty() && (background_bgr.type() != CV_8UC3 || background_bgr.size() != codes.size())) {
    throw InputError(std::string("colorize: the background of ") + what + " should be 8-bit color of the same size");
  }
  cv::Mat out(codes.size(), CV_8UC3, cv::Scalar(0, 0, 0));
  for (int v = 0; v < codes.rows; ++v) {
    const auto* code = codes.ptr<std::uint8_t>(v);
    const auto* back = background_bgr.empty() ? nullptr : background_bgr.ptr<cv::Vec3b>(v);
    auto* pixel = out.ptr<cv::Vec3b>(v);
    for (int u = 0; u < codes.cols; ++u) {
      if (code[u] != 0) {
        pixel[u] = code[u] <= max_code ? color(code[u]) : cv::Vec3b(128, 128, 128);
      } else if (back != nullptr) {
        pixel[u] = back[u] / 3;
      }
    }
  }
  return out;
}

ColorKey Bar(const std::string& title, int colormap, double lo, double hi, const std::string& hi_note) {
  ColorKey key;
  key.title = title;
  key.colormap = colormap;
  key.lo = lo;
  key.hi = hi;
  key.hi_note = hi_note;
  return key;
}

}  // namespace

ColoredMap ColorizeDepth(const cv::Mat& depth_mm, double lo_mm, double hi_mm) {
  CheckType(depth_mm, CV_16UC1, "16-bit depth in millimetres");
  if (!(lo_mm < hi_mm)) {
    double lo = 0, hi = 0;
    cv::minMaxLoc(depth_mm, &lo, &hi, nullptr, nullptr, depth_mm > 0);
    const Ticks ticks = RoundTicks(lo, hi > lo ? hi : lo + 1, true);
    lo_mm = ticks.min, hi_mm = ticks.max;
  }
  cv::Mat level;
  depth_mm.convertTo(level, CV_8U, 255.0 / (hi_mm - lo_mm), -255.0 * lo_mm / (hi_mm - lo_mm));
  ColoredMap out;
  cv::applyColorMap(level, out.bgr, cv::COLORMAP_TURBO);
  out.bgr.setTo(cv::Scalar(0, 0, 0), depth_mm == 0);
  out.key = Bar("depth (mm)", cv::COLORMAP_TURBO, lo_mm, hi_mm, "");
  out.key.swatches = {{"no return", "", {0, 0, 0}}};
  return out;
}

ColoredMap ColorizeLabels(const cv::Mat& label, const std::map<std::uint16_t, std::string>& names) {
  CheckType(label, CV_16UC1, "16-bit labels");
  const auto color = [](int value) {
    // Hues a golden-ratio step apart: neighbouring values differ.
    const double hue = std::fmod(static_cast<double>(value) * 0.6180339887, 1.0) * 180.0;
    cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue, value % 2 == 0 ? 200 : 140, 230)), bgr;
    cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
    return bgr.at<cv::Vec3b>(0, 0);
  };
  ColoredMap out;
  out.bgr.create(label.size(), CV_8UC3);
  std::map<std::uint16_t, cv::Vec3b> present;
  for (int v = 0; v < label.rows; ++v) {
    const auto* in = label.ptr<std::uint16_t>(v);
    auto* pixel = out.bgr.ptr<cv::Vec3b>(v);
    for (int u = 0; u < label.cols; ++u) {
      auto [at, added] = present.try_emplace(in[u]);
      if (added) at->second = in[u] == 0 ? cv::Vec3b(0, 0, 0) : color(in[u]);
      pixel[u] = at->second;
    }
  }
  out.key.title = "labels";
  constexpr std::size_t kMaxLines = 12;
  for (const auto& [value, bgr] : present) {
    if (out.key.swatches.size() + 1 == kMaxLines && present.size() > kMaxLines) {
      std::string more = "+";
      more += std::to_string(present.size() - out.key.swatches.size());
      more += " more";
      out.key.swatches.push_back({more, "", {255, 255, 255}});
      break;
    }
    const auto name = names.find(value);
    std::string text = std::to_string(value);
    if (name != names.end()) {
      text += ' ';
      text += name->second;
    } else if (value == 0) {
      text += " nothing";
    }
    out.key.swatches.push_back({text, "", bgr});
  }
  return out;
}

ColoredMap ColorizeCoverClasses(const cv::Mat& codes, const cv::Mat& background_bgr) {
  ColoredMap out;
  out.bgr = ClassImage(codes, background_bgr, static_cast<int>(CoverClass::kStale), "8-bit cover-class codes",
                       [](std::uint8_t c) { return DisplayColor(static_cast<CoverClass>(c)); });
  out.key.title = "cover class";
  out.key.swatches = CoverClassSwatches();
  return out;
}

ColoredMap ColorizeTruthClasses(const cv::Mat& codes, const cv::Mat& background_bgr) {
  ColoredMap out;
  out.bgr = ClassImage(codes, background_bgr, static_cast<int>(OcclusionClass::kNoBackground), "8-bit true-class codes",
                       [](std::uint8_t c) { return DisplayColor(static_cast<OcclusionClass>(c)); });
  out.key.title = "true class";
  out.key.swatches = TruthClassSwatches();
  return out;
}

ColoredMap ColorizeAge(const cv::Mat& age_s, double full_scale_s) {
  CheckType(age_s, CV_32FC1, "ages in seconds (32-bit float)");
  HALFDR_CHECK(full_scale_s > 0);
  cv::Mat level(age_s.size(), CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < age_s.rows; ++v) {
    const float* age = age_s.ptr<float>(v);
    auto* out = level.ptr<std::uint8_t>(v);
    for (int u = 0; u < age_s.cols; ++u) {
      if (age[u] >= 0) out[u] = static_cast<std::uint8_t>(std::lround(255.0 * std::min(1.0, age[u] / full_scale_s)));
    }
  }
  ColoredMap out;
  cv::applyColorMap(level, out.bgr, cv::COLORMAP_VIRIDIS);
  out.bgr.setTo(cv::Scalar(0, 0, 0), ~(age_s >= 0));
  out.key = Bar("age of the fill (s)", cv::COLORMAP_VIRIDIS, 0, full_scale_s, "+, past image");
  out.key.swatches = {{"not filled", "", {0, 0, 0}}};
  return out;
}

cv::Mat AgeSecondsFromImage(const cv::Mat& age_image) {
  CheckType(age_image, CV_16UC1, "a 16-bit age image (0 none, 1 + milliseconds, 65535 the past image)");
  cv::Mat age_s(age_image.size(), CV_32FC1);
  for (int v = 0; v < age_image.rows; ++v) {
    const auto* in = age_image.ptr<std::uint16_t>(v);
    float* out = age_s.ptr<float>(v);
    for (int u = 0; u < age_image.cols; ++u) {
      out[u] = in[u] == 0 ? -1.0f : in[u] == 65535 ? std::numeric_limits<float>::infinity() : static_cast<float>(in[u] - 1) * 1e-3f;
    }
  }
  return age_s;
}

ColoredMap ColorizeError(const cv::Mat& a_bgr, const cv::Mat& b_bgr, const cv::Mat& mask, double full_scale) {
  CheckType(a_bgr, CV_8UC3, "an 8-bit color image");
  CheckType(b_bgr, CV_8UC3, "an 8-bit color image to compare with");
  if (a_bgr.size() != b_bgr.size() || (!mask.empty() && (mask.size() != a_bgr.size() || mask.type() != CV_8UC1))) {
    throw InputError("colorize: the error's two images (and its 8-bit mask) should be the same size");
  }
  HALFDR_CHECK(full_scale > 0);
  cv::Mat difference, gray, level;
  cv::absdiff(a_bgr, b_bgr, difference);
  cv::transform(difference, gray, cv::Matx13f(1.0f / 3, 1.0f / 3, 1.0f / 3));
  gray.convertTo(level, CV_8U, 255.0 / full_scale);
  ColoredMap out;
  cv::applyColorMap(level, out.bgr, cv::COLORMAP_INFERNO);
  if (!mask.empty()) out.bgr.setTo(cv::Scalar(0, 0, 0), mask == 0);
  out.key = Bar("|error| (levels)", cv::COLORMAP_INFERNO, 0, full_scale, "+");
  return out;
}

cv::Mat WithKey(const ColoredMap& map) {
  HALFDR_CHECK(map.bgr.type() == CV_8UC3);
  const ColorKey& key = map.key;
  const bool bar = key.colormap >= 0;
  const Ticks ticks = bar ? RoundTicks(key.lo, key.hi, false) : Ticks{};
  std::vector<std::pair<double, std::string>> labels;
  int width = TextWidth(key.title);
  if (bar) {
    for (double v = std::ceil(ticks.min / ticks.step - 1e-9) * ticks.step; v <= ticks.max + ticks.step * 1e-6; v += ticks.step) {
      labels.emplace_back(v, TickLabel(v, ticks.step));
    }
    // The top of the bar is labelled, with its note ("+": and more): on the last tick when
    // it is one, else beside it, or in its place when the two would overlap.
    if (labels.empty() || std::abs(labels.back().first - key.hi) > ticks.step * 1e-6) {
      const bool overlap = !labels.empty() && (key.hi - labels.back().first) / (key.hi - key.lo) * kMinBar < kLine;
      if (overlap) labels.pop_back();
      labels.emplace_back(key.hi, TickLabel(key.hi, ticks.step));
    }
    labels.back().second += key.hi_note;
    for (const auto& [v, text] : labels) width = std::max(width, kBarWidth + 6 + TextWidth(text));
  }
  for (const Swatch& s : key.swatches) width = std::max(width, 20 + TextWidth(s.name));
  const int strip = width + 2 * kMargin;
  const int swatch_h = static_cast<int>(key.swatches.size()) * kLine;
  const int bar_h = bar ? std::clamp(map.bgr.rows - 2 * kLine - swatch_h - 3 * kMargin, kMinBar, 240) : 0;
  const int needed = kMargin + kLine + (bar ? bar_h + kMargin + kLine / 2 : 0) + swatch_h + kMargin;
  cv::Mat out(std::max(map.bgr.rows, needed), map.bgr.cols + strip, CV_8UC3, cv::Scalar(255, 255, 255));
  map.bgr.copyTo(out(cv::Rect(0, 0, map.bgr.cols, map.bgr.rows)));
  const int x0 = map.bgr.cols + kMargin;
  int y = kMargin + kLine - 5;
  Text(&out, key.title, x0, y);
  y += kMargin;
  if (bar) {
    cv::Mat ramp(bar_h, 1, CV_8UC1), colors;
    for (int r = 0; r < bar_h; ++r) ramp.at<std::uint8_t>(r) = static_cast<std::uint8_t>(std::lround(255.0 * (bar_h - 1 - r) / (bar_h - 1)));
    cv::applyColorMap(ramp, colors, key.colormap);
    cv::resize(colors, colors, {kBarWidth, bar_h}, 0, 0, cv::INTER_NEAREST);
    colors.copyTo(out(cv::Rect(x0, y, kBarWidth, bar_h)));
    cv::rectangle(out, cv::Rect(x0 - 1, y - 1, kBarWidth + 2, bar_h + 2), cv::Scalar(0, 0, 0));
    for (const auto& [v, text] : labels) {
      const int ty = y + static_cast<int>(std::lround((key.hi - v) / (key.hi - key.lo) * (bar_h - 1)));
      cv::line(out, {x0 + kBarWidth + 1, ty}, {x0 + kBarWidth + 4, ty}, cv::Scalar(0, 0, 0));
      Text(&out, text, x0 + kBarWidth + 6, ty + 4);
    }
    y += bar_h + kMargin + kLine / 2;
  }
  for (const Swatch& s : key.swatches) {
    cv::rectangle(out, cv::Rect(x0, y, 14, 14), cv::Scalar(s.bgr[0], s.bgr[1], s.bgr[2]), cv::FILLED);
    cv::rectangle(out, cv::Rect(x0, y, 14, 14), cv::Scalar(0, 0, 0));
    Text(&out, s.name, x0 + 20, y + 12);
    y += kLine;
  }
  return out;
}

cv::Mat SideBySide(const std::vector<std::pair<std::string, cv::Mat>>& pictures) {
  HALFDR_CHECK(!pictures.empty());
  int width = 0, height = 0;
  for (const auto& [caption, image] : pictures) {
    HALFDR_CHECK(image.type() == CV_8UC3);
    width += image.cols + (width > 0 ? kMargin : 0);
    height = std::max(height, image.rows);
  }
  cv::Mat out(height + kLine + kMargin, width, CV_8UC3, cv::Scalar(255, 255, 255));
  int x = 0;
  for (const auto& [caption, image] : pictures) {
    Text(&out, caption, x + 2, kLine - 4);
    image.copyTo(out(cv::Rect(x, kLine + kMargin / 2, image.cols, image.rows)));
    x += image.cols + kMargin;
  }
  return out;
}

}  // namespace halfdr
