#include "halfdr/common/format.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "halfdr/common/random.h"

namespace halfdr {
namespace {

TEST(FormatTest, NumbersAreShortest) {
  EXPECT_EQ(FormatNumber(570.3), "570.3");
  EXPECT_EQ(FormatNumber(570.29999999999995), "570.3");  // the same double
  EXPECT_EQ(FormatNumber(-13), "-13");
  EXPECT_EQ(FormatNumber(0.1), "0.1");
  EXPECT_EQ(FormatNumber(1e-7), "1e-07");
  EXPECT_EQ(FormatNumber(-0.0), "0");
  EXPECT_EQ(FormatNumber(std::nan("")), "nan");
  EXPECT_EQ(FormatNumber(-std::numeric_limits<double>::infinity()), "-inf");
}

TEST(FormatTest, SignificantDigitsHideConversionNoise) {
  EXPECT_EQ(FormatNumber(119.99999999999999, 7), "120");
  EXPECT_EQ(FormatNumber(-85.00000778104301, 7), "-85.00001");
  EXPECT_EQ(FormatNumber(1234567.8, 3), "1.23e+06");
  EXPECT_EQ(FormatNumber(-0.0, 3), "0");
}

TEST(FormatTest, NumbersReadBackExactly) {
  Random random(99);
  for (int i = 0; i < 10000; ++i) {
    const double value = std::ldexp(random.Uniform(-1, 1), static_cast<int>(random.Uniform(-60, 60)));
    const std::string text = FormatNumber(value);
    double back = 0;
    std::from_chars(text.data(), text.data() + text.size(), back);
    ASSERT_EQ(back, value) << text;
  }
}

TEST(FormatTest, FixedRoundsAndNeverShowsMinusZero) {
  EXPECT_EQ(FormatFixed(2.345, 1), "2.3");
  EXPECT_EQ(FormatFixed(0.9953, 4), "0.9953");
  EXPECT_EQ(FormatFixed(40.15, 0), "40");
  EXPECT_EQ(FormatFixed(-0.0001, 3), "0.000");
  EXPECT_EQ(FormatFixed(-0.0, 1), "0.0");
  EXPECT_EQ(FormatFixed(-1.25, 1), "-1.2");  // round half to even, as printf does
  EXPECT_EQ(FormatFixed(1e300, 2).size(), 304u);
  EXPECT_EQ(FormatFixed(std::nan(""), 2), "nan");
}

TEST(FormatTest, ParseTakesTheWholeTextAsOneNumber) {
  double value = 0;
  EXPECT_TRUE(ParseNumber("570.3", &value));
  EXPECT_EQ(value, 570.3);
  EXPECT_TRUE(ParseNumber("-1e-07", &value));
  EXPECT_EQ(value, -1e-07);
  for (const char* text : {"", "1.5x", " 2", "2 ", "2.5.5", "1e", "one"}) EXPECT_FALSE(ParseNumber(text, &value)) << text;
  EXPECT_TRUE(ParseNumber("nan", &value));
  EXPECT_TRUE(std::isnan(value));
  EXPECT_TRUE(ParseNumber("-inf", &value));
  EXPECT_FALSE(ParseFiniteNumber("nan", &value));
  EXPECT_FALSE(ParseFiniteNumber("inf", &value));
  EXPECT_FALSE(ParseFiniteNumber("1e400", &value));  // overflows to inf
  EXPECT_TRUE(ParseFiniteNumber("2.5", &value));
  EXPECT_EQ(value, 2.5);
}

}  // namespace
}  // namespace halfdr
