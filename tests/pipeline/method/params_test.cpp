// Pins the parameter table (params.h): every default passes its own range check; values
// just outside a range, NaN and a fractional margin_px are problems that name the
// parameter, the value and the range; LoadParams reads a file over the defaults (the mode
// included) and rejects unknown keys, values out of range and non-numbers with file:line;
// ParamsToJson lists every parameter and the mode.
#include "halfdr/method/params.h"

#include <cmath>
#include <limits>

#include "halfdr/common/error.h"
#include "halfdr/common/format.h"
#include "test_support.h"

namespace halfdr {
namespace {

using ::testing::HasSubstr;
using testing::ScratchDir;

const NumericParam& Param(const std::string& name) {
  for (const NumericParam& p : NumericParams()) {
    if (name == p.name) return p;
  }
  ADD_FAILURE() << "no parameter " << name;
  return NumericParams().front();
}

TEST(ParamsTest, EveryDefaultPassesItsOwnRange) {
  const HalfDrParams defaults;
  ASSERT_FALSE(NumericParams().empty());
  for (const NumericParam& p : NumericParams()) {
    EXPECT_EQ(p.Problem(p.get(defaults)), "") << p.name;
  }
  EXPECT_TRUE(ParamProblems(defaults).empty());
}

TEST(ParamsTest, ValuesJustOutsideTheRangeAreProblemsNamingNameValueAndRange) {
  for (const NumericParam& p : NumericParams()) {
    // The bounds themselves: max is always accepted, min when inclusive.
    EXPECT_EQ(p.Problem(p.max), "") << p.name;
    EXPECT_EQ(p.Problem(p.min).empty(), p.min_inclusive) << p.name;
    const double step = p.integer ? 1.0 : 1e-6 * std::max(1.0, std::abs(p.max));
    const double above = p.max + step;
    const double below = p.min_inclusive ? p.min - step : p.min;
    for (const double value : {above, below}) {
      const std::string problem = p.Problem(value);
      EXPECT_THAT(problem, HasSubstr(std::string(p.name) + " (" + FormatNumber(value) + ")")) << p.name;
      EXPECT_THAT(problem, HasSubstr(p.range())) << p.name;
    }
    const std::string nan = p.Problem(std::numeric_limits<double>::quiet_NaN());
    EXPECT_THAT(nan, HasSubstr(std::string(p.name) + " (nan)"));
    EXPECT_THAT(nan, HasSubstr(p.range()));
  }
}

TEST(ParamsTest, MessagesAndRangesReadAsDocumented) {
  const NumericParam& max_e = Param("max_e_px");
  EXPECT_EQ(max_e.range(), "(0, 100]");
  EXPECT_EQ(max_e.Problem(-1), "max_e_px (-1): expected a number in (0, 100]");
  EXPECT_EQ(max_e.Problem(0), "max_e_px (0): expected a number in (0, 100]");
  EXPECT_EQ(max_e.option(), "--max-e-px");
  const NumericParam& alpha = Param("alpha");
  EXPECT_EQ(alpha.Problem(1.5), "alpha (1.5): expected a number in [0, 1]");
  EXPECT_EQ(alpha.Problem(0), "");
  EXPECT_EQ(alpha.Problem(1), "");
}

TEST(ParamsTest, MarginMustBeAWholeNumber) {
  const NumericParam& margin = Param("margin_px");
  EXPECT_TRUE(margin.integer);
  EXPECT_EQ(margin.Problem(2.5), "margin_px (2.5): expected a whole number in [0, 200]");
  EXPECT_EQ(margin.Problem(3), "");
  EXPECT_EQ(margin.Problem(201), "margin_px (201): expected a whole number in [0, 200]");
  EXPECT_STREQ(margin.alias, "--margin");
}

TEST(ParamsTest, ParamProblemsListsEveryBadParameter) {
  HalfDrParams params;
  params.alpha = 2;
  params.margin_px = -1;
  params.hidden.max_step_px = 0;
  const std::vector<std::string> problems = ParamProblems(params);
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_EQ(problems[0], "alpha (2): expected a number in [0, 1]");
  EXPECT_EQ(problems[1], "margin_px (-1): expected a whole number in [0, 200]");
  EXPECT_EQ(problems[2], "max_step_px (0): expected a number in (0, 100]");
}

TEST(ParamsTest, GetAndSetAreTheSameField) {
  for (const NumericParam& p : NumericParams()) {
    HalfDrParams params;
    // Inside every range, and not the default.
    const double value = !p.integer ? (p.min + p.max) / 2 : p.get(params) != p.max ? p.max : p.min;
    ASSERT_EQ(p.Problem(value), "") << p.name;
    p.set(&params, value);
    EXPECT_EQ(p.get(params), value) << p.name;
    // No other parameter moved.
    const HalfDrParams defaults;
    for (const NumericParam& q : NumericParams()) {
      if (&q != &p) {
        EXPECT_EQ(q.get(params), q.get(defaults)) << p.name << " moved " << q.name;
      }
    }
  }
}

TEST(ParamsTest, LoadParamsReadsAFileOverTheDefaults) {
  const ScratchDir dir;
  const auto path = dir.Write("params.yaml",
                              "params:\n"
                              "  mode: paper\n"
                              "  alpha: 0.25\n"
                              "  margin_px: 3\n"
                              "  max_e_px: 2\n");
  HalfDrParams defaults;
  defaults.hidden.max_step_px = 2.5;  // not in the file: stays
  bool mode_given = false;
  const HalfDrParams p = LoadParams(path, defaults, &mode_given);
  EXPECT_TRUE(mode_given);
  EXPECT_EQ(p.hidden.mode, HiddenAreaMode::kPaper);
  EXPECT_EQ(p.alpha, 0.25);
  EXPECT_EQ(p.margin_px, 3);
  EXPECT_EQ(p.hidden.max_e_px, 2.0);
  EXPECT_EQ(p.hidden.max_step_px, 2.5);
  EXPECT_EQ(p.hidden.max_e_prime_px, HalfDrParams{}.hidden.max_e_prime_px);

  // Without a mode the defaults' stays and mode_given says so.
  defaults.hidden.mode = HiddenAreaMode::kPaper;
  const auto no_mode = dir.Write("no_mode.yaml", "params:\n  alpha: 1\n");
  mode_given = true;
  const HalfDrParams q = LoadParams(no_mode, defaults, &mode_given);
  EXPECT_FALSE(mode_given);
  EXPECT_EQ(q.hidden.mode, HiddenAreaMode::kPaper);
  EXPECT_EQ(q.alpha, 1.0);
  EXPECT_EQ(LoadParams(dir.Write("zc.yaml", "params:\n  mode: zero-crossing\n"), defaults).hidden.mode,
            HiddenAreaMode::kZeroCrossing);
}

TEST(ParamsTest, LoadParamsRejectsBadFilesWithFileAndLine) {
  struct Case {
    const char* text;
    const char* message;  // after "<file>:"
  };
  const Case cases[] = {
      {"params:\n  alpha: 0.5\n  max_e: 2\n", "3: params: unknown key \"max_e\""},
      {"params:\n  alpha: 0.5\nparameters:\n  alpha: 1\n", "3: unknown key \"parameters\""},
      {"params:\n  alpha: 2\n", "2: params: alpha (2): expected a number in [0, 1]"},
      {"params:\n  max_e_px: 0\n", "2: params: max_e_px (0): expected a number in (0, 100]"},
      {"params:\n  alpha: 0.5\n  margin_px: 2.5\n", "3: params: margin_px (2.5): expected a whole number in [0, 200]"},
      {"params:\n  max_step_px: wide\n", "2: params: max_step_px (\"wide\") should be a finite number"},
      {"params:\n  alpha: .nan\n", "2: params: alpha (\".nan\") should be a finite number"},
      {"params:\n  mode: fast\n", "2: params: "},
  };
  const ScratchDir dir;
  for (const Case& c : cases) {
    const auto path = dir.Write("params.yaml", c.text);
    EXPECT_INPUT_ERROR(LoadParams(path, {}), path.string() + ":" + c.message);
  }
  EXPECT_INPUT_ERROR(LoadParams(dir.Write("mode.yaml", "params:\n  mode: fast\n"), {}), "fast");
  // Every problem is listed, each with its line.
  const auto two = dir.Write("two.yaml", "params:\n  margin_px: 2.5\n  max_e_px: 101\n");
  EXPECT_INPUT_ERROR(LoadParams(two, {}), two.string() + ":2: params: margin_px (2.5)");
  EXPECT_INPUT_ERROR(LoadParams(two, {}), two.string() + ":3: params: max_e_px (101): expected a number in (0, 100]");
}

TEST(ParamsTest, ParamsToJsonHasEveryNameAndTheMode) {
  HalfDrParams params;
  params.hidden.mode = HiddenAreaMode::kPaper;
  params.alpha = 0.75;
  const nlohmann::json j = ParamsToJson(params);
  EXPECT_EQ(j["mode"], "paper");
  EXPECT_EQ(j.size(), NumericParams().size() + 1);
  for (const NumericParam& p : NumericParams()) {
    ASSERT_TRUE(j.contains(p.name)) << p.name;
    EXPECT_EQ(j[p.name].get<double>(), p.get(params)) << p.name;
  }
  EXPECT_EQ(j["alpha"], 0.75);
  EXPECT_EQ(ParamsToJson(HalfDrParams{})["mode"], "zero-crossing");
}

}  // namespace
}  // namespace halfdr
