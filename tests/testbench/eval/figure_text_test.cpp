#include "halfdr/eval/figure_text.h"

#include <cmath>

#include <gtest/gtest.h>

#include "halfdr/eval/metrics.h"

namespace halfdr {
namespace {

TEST(FigureTextTest, AnUndefinedFigureIsExactOrNotAvailable) {
  const nlohmann::json figures = {
      {"precision", 0.98765},
      {"psnr_db", {{"pipeline", 38.04}, {"past_only", nullptr}, {"inpaint", nullptr}}},
      {"absent", {{"psnr_db.past_only", kExact}, {"psnr_db.inpaint", "the baselines were not computed"}}}};
  EXPECT_EQ(TableText(LookUpFigure(figures, "precision"), 4), "0.9877");
  EXPECT_EQ(TableText(LookUpFigure(figures, "psnr_db.pipeline"), 1), "38.0");
  EXPECT_EQ(TableText(LookUpFigure(figures, "psnr_db.past_only"), 1), "exact");
  EXPECT_EQ(TableText(LookUpFigure(figures, "psnr_db.inpaint"), 1), "n/a");
  EXPECT_EQ(TableText(LookUpFigure(figures, "recall"), 4), "n/a");  // missing
  EXPECT_EQ(TableText(LookUpFigure(figures, "precision.deeper"), 4), "n/a");
  EXPECT_EQ(CsvText(LookUpFigure(figures, "psnr_db.past_only")), "inf");
  EXPECT_EQ(CsvText(LookUpFigure(figures, "psnr_db.inpaint")), "n/a");
  EXPECT_EQ(CsvText(LookUpFigure(figures, "precision")), "0.98765");
  // Doubles: +infinity is a PSNR without error, NaN undefined.
  EXPECT_EQ(TableText(INFINITY, 1), "exact");
  EXPECT_EQ(TableText(NAN, 1), "n/a");
  EXPECT_EQ(CsvText(1.0 / 3), "0.3333333333333333");
  EXPECT_EQ(CsvText(NAN), "n/a");
}

}  // namespace
}  // namespace halfdr
