// Tests of common/validate.h: the one validation helper names the field, the value, the
// accepted range (readably: no 1e308 bound) and the unit, as text and as data.

#include "common/validate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "common/errors.h"
#include "common/range.h"

namespace tricert {
namespace {

constexpr double kPi = std::numbers::pi;

template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ValidateTest, RangesPrintReadably) {
  // GIVEN ranges with infinite, open and closed ends WHEN described THEN no huge numbers
  EXPECT_EQ(DescribeRange(Range::Positive(), "s"), "> 0 s");
  EXPECT_EQ(DescribeRange(Range::NonNegative()), ">= 0");
  EXPECT_EQ(DescribeRange(Range::Any()), "finite");
  EXPECT_EQ(DescribeRange(Range::AtMost(3), "m"), "<= 3 m");
  EXPECT_EQ(DescribeRange(Range::LeftOpen(0, 3600), "s"), "(0, 3600] s");
  EXPECT_EQ(DescribeRange(Range::RightOpen(1, 2)), "[1, 2)");
  // AND radian ends that are simple multiples of pi print as such
  EXPECT_EQ(DescribeRange(Range::Open(-kPi / 2, kPi / 2), "rad"), "(-pi/2, pi/2) rad");
  EXPECT_EQ(DescribeRange(Range::Closed(0, kPi / 4), "rad"), "[0, pi/4] rad");
  EXPECT_EQ(DescribeRange(Range::Closed(-kPi, kPi), "rad"), "[-pi, pi] rad");
  EXPECT_EQ(DescribeRange(Range::Closed(kPi / 2, 3 * kPi / 4), "rad"), "[pi/2, 3 pi/4] rad");
  // (not in other units, and not for other numbers)
  EXPECT_EQ(DescribeRange(Range::Open(0, 0.1), "rad"), "(0, 0.1) rad");
  EXPECT_EQ(ExpectedValue(Range::Any()), "a finite value");
  EXPECT_EQ(ExpectedValue(Range::Above(10), "m/s", "blend_airspeed_m_s"),
            "a value > 10 m/s (bound: blend_airspeed_m_s)");
}

TEST(ValidateTest, RangeContainsRespectsItsEndsAndRejectsNonFinite) {
  EXPECT_TRUE(Range::Closed(0, 1).Contains(0.0));
  EXPECT_TRUE(Range::Closed(0, 1).Contains(1.0));
  EXPECT_FALSE(Range::Open(0, 1).Contains(0.0));
  EXPECT_FALSE(Range::Open(0, 1).Contains(1.0));
  EXPECT_FALSE(Range::Any().Contains(std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(Range::Any().Contains(std::nan("")));
  EXPECT_TRUE(Range::Any().Contains(-1e300));
}

TEST(ValidateTest, CheckThrowsWithFieldValueRangeAndUnit) {
  // GIVEN a time constant out of (0, 2) s WHEN checked THEN the doc-08 style message ...
  EXPECT_EQ(ErrorOf([] { Check("gains.roll", "tau_s", -0.1, Range::Open(0, 2), "s"); }),
            "gains.roll.tau_s = -0.1 s: expected a value in (0, 2) s");
  // ... and the same as data
  try {
    Check("gains.roll", "tau_s", -0.1, Range::Open(0, 2), "s");
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.info().field, "gains.roll.tau_s");
    EXPECT_EQ(e.info().value, "-0.1");
    EXPECT_EQ(e.info().unit, "s");
    EXPECT_EQ(e.info().expected, "a value in (0, 2) s");
    ASSERT_TRUE(e.info().range.has_value());
    EXPECT_EQ(e.info().range->hi, 2.0);
  }
  // AND a value inside is accepted; NaN never is
  EXPECT_NO_THROW(Check("g", "tau_s", 1.0, Range::Open(0, 2), "s"));
  EXPECT_EQ(ErrorOf([] { Check("", "x", std::nan(""), Range::Any()); }), "x = nan: expected a finite value");
}

TEST(ValidateTest, IntegersChoicesAndConditionsInWords) {
  EXPECT_EQ(ErrorOf([] { CheckInteger("integration", "max_steps", 0, 1, 100); }),
            "integration.max_steps = 0: expected an integer in [1, 100]");
  EXPECT_EQ(ErrorOf([] { CheckChoice("integration", "sampled_method", "rk9", {"verner", "fehlberg"}); }),
            "integration.sampled_method = \"rk9\": expected one of \"verner\", \"fehlberg\"");
  EXPECT_NO_THROW(CheckChoice("i", "m", "verner", {"verner", "fehlberg"}));
  EXPECT_EQ(ErrorOf([] { FailField("scenario", "default_gains", "\"X\"", "one of A, B"); }),
            "scenario.default_gains = \"X\": expected one of A, B");
}

TEST(ValidateTest, AFreestandingIssueBecomesTheSameError) {
  // GIVEN the first failed check of a noexcept IssueFinder (the controller step's configs)
  IssueFinder k;
  k.Check("a", 1.0, Range::Positive());
  k.Check("b_rad", 2.0, Range::Closed(0, kPi / 4), "rad");
  k.Check("c", -5.0, Range::Positive());
  ASSERT_FALSE(k.issue().ok());
  EXPECT_STREQ(k.issue().field, "b_rad");
  // WHEN thrown on the host THEN the message is the one Check gives
  EXPECT_EQ(ErrorOf([&] { ThrowIssue(k.issue(), "allocation"); }),
            "allocation.b_rad = 2 rad: expected a value in [0, pi/4] rad");
  EXPECT_NO_THROW(ThrowIfIssue(IssueFinder{}.issue(), "x"));
}

}  // namespace
}  // namespace tricert
