#include "halfdr/common/csv.h"

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

namespace halfdr {
namespace {

TEST(CsvTest, AFieldIsQuotedOnlyWhenItHoldsACommaQuoteOrLineBreak) {
  EXPECT_EQ(CsvField("plain text"), "plain text");
  EXPECT_EQ(CsvField("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvField("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(CsvField("cr\r"), "\"cr\r\"");
  EXPECT_EQ(CsvField(""), "");
}

TEST(CsvTest, ANumberIsTheShortestTextThatReadsBackToIt) {
  for (double value : {0.0, 1.0, 0.1, 1.0 / 3, -0.78539816339744828, 4.5e-300, 123456789.125, 0.99909}) {
    const std::string text = CsvNumber(value);
    EXPECT_EQ(std::stod(text), value) << text;
  }
  EXPECT_EQ(CsvNumber(0.1), "0.1");
  EXPECT_EQ(CsvNumber(-0.78539816339744828), "-0.7853981633974483");
  EXPECT_EQ(CsvNumber(-0.0), "0");
  EXPECT_EQ(CsvNumber(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(CsvNumber(std::nan("")), "nan");
}

TEST(CsvTest, ARowJoinsItsFieldsAndEndsTheLine) {
  EXPECT_EQ(CsvRow({"frame", "a,b"}).Line(), "frame,\"a,b\"\n");
  CsvRow row;
  row.Integer(-12).Number(0.25).Text("x");
  EXPECT_EQ(row.Line(), "-12,0.25,x\n");
  EXPECT_EQ(CsvRow().Line(), "\n");
  EXPECT_EQ(CsvRow().Text("").Text("").Line(), ",\n");
}

}  // namespace
}  // namespace halfdr
