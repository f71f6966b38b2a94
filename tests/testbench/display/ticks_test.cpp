#include "halfdr/display/ticks.h"

#include <cmath>

#include <gtest/gtest.h>

namespace halfdr {
namespace {

TEST(TicksTest, StepsAreOneTwoOrFiveTimesAPowerOfTen) {
  const Ticks a = RoundTicks(0.76, 0.87, true);
  EXPECT_DOUBLE_EQ(a.step, 0.05);
  EXPECT_NEAR(a.min, 0.75, 1e-12);
  EXPECT_NEAR(a.max, 0.9, 1e-12);
  const Ticks b = RoundTicks(912, 3870, true);
  EXPECT_DOUBLE_EQ(b.step, 1000);
  EXPECT_DOUBLE_EQ(b.min, 0);
  EXPECT_DOUBLE_EQ(b.max, 4000);
  const Ticks c = RoundTicks(0, 64, false);  // not widened: the range as given
  EXPECT_DOUBLE_EQ(c.step, 20);
  EXPECT_DOUBLE_EQ(c.max, 64);
}

TEST(TicksTest, AFlatOrReversedOrNonFiniteRangeStillHasTicks) {
  const Ticks flat = RoundTicks(5, 5, true);
  EXPECT_LT(flat.min, 5);
  EXPECT_GT(flat.max, 5);
  const Ticks reversed = RoundTicks(10, 0, true);
  EXPECT_DOUBLE_EQ(reversed.min, 0);
  EXPECT_DOUBLE_EQ(reversed.max, 10);
  const Ticks none = RoundTicks(NAN, INFINITY, true);
  EXPECT_DOUBLE_EQ(none.min, 0);
  EXPECT_DOUBLE_EQ(none.max, 1);
  EXPECT_EQ(TickLabel(1e-17, 0.1), "0");
  EXPECT_EQ(TickLabel(0.30000000000000004, 0.1), "0.3");
}

}  // namespace
}  // namespace halfdr
