// The palette: one color per meaning, none shared between the cover and the true classes.

#include "halfdr/display/palette.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace halfdr {
namespace {

double Distance(const cv::Vec3b& a, const cv::Vec3b& b) {
  double sum = 0;
  for (int k = 0; k < 3; ++k) sum += (a[k] - b[k]) * (a[k] - b[k]);
  return std::sqrt(sum);
}

TEST(PaletteTest, EveryColorIsFarFromEveryOther) {
  std::vector<Swatch> all = CoverClassSwatches();
  for (const Swatch& s : TruthClassSwatches()) all.push_back(s);
  ASSERT_EQ(all.size(), 11u);
  for (std::size_t i = 0; i < all.size(); ++i) {
    // Black is "not arm" on every map.
    EXPECT_GE(Distance(all[i].bgr, {0, 0, 0}), 80) << all[i].name;
    for (std::size_t j = i + 1; j < all.size(); ++j) {
      EXPECT_GE(Distance(all[i].bgr, all[j].bgr), 80) << all[i].name << " and " << all[j].name;
    }
  }
}

TEST(PaletteTest, TheSwatchesAreTheDisplayColorsInCodeOrder) {
  const std::vector<Swatch> cover = CoverClassSwatches();
  ASSERT_EQ(cover.size(), 6u);
  for (int c = 1; c <= 6; ++c) EXPECT_EQ(cover[static_cast<std::size_t>(c - 1)].bgr, DisplayColor(static_cast<CoverClass>(c)));
  const std::vector<Swatch> truth = TruthClassSwatches();
  ASSERT_EQ(truth.size(), 5u);
  for (int c = 1; c <= 5; ++c) EXPECT_EQ(truth[static_cast<std::size_t>(c - 1)].bgr, DisplayColor(static_cast<OcclusionClass>(c)));
  EXPECT_EQ(DisplayColor(CoverClass::kNotArm), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(DisplayColor(OcclusionClass::kNotArm), cv::Vec3b(0, 0, 0));
  // The paper's colors: green own side, red from the right camera, blue from the left.
  EXPECT_EQ(HexColor(DisplayColor(CoverClass::kOwnSide)), "#00c800");
  EXPECT_EQ(HexColor(DisplayColor(CoverClass::kLeftFromRight)), "#e60000");
  EXPECT_EQ(HexColor(DisplayColor(CoverClass::kRightFromLeft)), "#003ce6");
  EXPECT_EQ(HexColor(DisplayColor(CoverClass::kPast)), "#f0dc00");
}

}  // namespace
}  // namespace halfdr
