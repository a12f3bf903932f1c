// Tests of controller/gains.h: channel-gain validation and the paper's decay rate
// rho = min(c_a, c_b - 1/2, l - 1, 1/(2 tau) - 1/4) (doc 01 s5).

#include "controller/gains.h"

#include <gtest/gtest.h>

#include <cmath>
#include <ostream>
#include <string>

#include "common/errors.h"
#include "controller/allocation.h"
#include "controller/blf_controller.h"
#include "tests/common/compare.h"

namespace tricert::controller {
namespace {

using ::tricert::testing::CompareNear;
using ::tricert::testing::Tolerance;

std::string ErrorOf(const ChannelGains& g, std::string_view where) {
  try {
    ValidateOrThrow(g, where);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

template <typename F>
std::string ErrorText(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(AnalyzeGainsTest, IaobsRollGainsAreBoundByTheObserver) {
  // GIVEN the paper's tuned roll gains (Table 3 "after")
  const ChannelGains g{7.4261, 4.2764, 1.3285, 0.2265};
  // WHEN analysed
  const GainAnalysis a = AnalyzeGains(g);
  // THEN rho = l - 1 = 0.3285 (one rounding of the subtraction) and it is "l - 1"
  EXPECT_TRUE(CompareNear(a.rho, 0.3285, Tolerance<double>::Rel(4), 0.0));
  EXPECT_STREQ(a.binding, "l - 1");
  EXPECT_TRUE(a.Guaranteed());
  // AND every term is reported: c_a, c_b - 1/2 = 3.7764, 1/(2 tau) - 1/4 = 1.95750...
  EXPECT_EQ(a.term_c_a, 7.4261);
  EXPECT_TRUE(CompareNear(a.term_c_b, 3.7764, Tolerance<double>::Rel(2), 0.0));
  EXPECT_TRUE(CompareNear(a.term_l, 0.3285, Tolerance<double>::Rel(4), 0.0));
  EXPECT_TRUE(CompareNear(a.term_tau, 1.0 / 0.453 - 0.25, Tolerance<double>::Rel(4), 0.0));
}

TEST(AnalyzeGainsTest, BsRollGainsGiveNoGuaranteedDecay) {
  // GIVEN the paper's untuned roll gains (Table 3 "before"), l = 1
  const GainAnalysis a = AnalyzeGains({10, 5, 1, 0.5});
  // THEN rho = 0 exactly, bound by "l - 1": no exponential decay is guaranteed (doc 01 s5)
  EXPECT_EQ(a.rho, 0.0);
  EXPECT_STREQ(a.binding, "l - 1");
  EXPECT_FALSE(a.Guaranteed());
  EXPECT_EQ(a.term_tau, 0.75);
}

struct BindingCase {
  const char* name;  ///< test name suffix
  ChannelGains gains;
  const char* binding;
  double rho;
};
void PrintTo(const BindingCase& c, std::ostream* os) { *os << c.name; }

class AnalyzeGainsBindingTest : public ::testing::TestWithParam<BindingCase> {};

TEST_P(AnalyzeGainsBindingTest, EachTermCanBind) {
  // GIVEN gains where one term is the smallest
  const BindingCase& c = GetParam();
  // WHEN analysed THEN that term is named and rho is its value (exact: binary fractions)
  const GainAnalysis a = AnalyzeGains(c.gains);
  EXPECT_STREQ(a.binding, c.binding);
  EXPECT_EQ(a.rho, c.rho);
  EXPECT_EQ(a.Guaranteed(), c.rho > 0.0);
}

INSTANTIATE_TEST_SUITE_P(
    AllTerms, AnalyzeGainsBindingTest,
    ::testing::Values(BindingCase{"CaBinds", {0.25, 5, 3, 0.25}, "c_a", 0.25},
                      BindingCase{"CbBinds", {4, 0.75, 3, 0.25}, "c_b - 1/2", 0.25},
                      BindingCase{"ObserverBinds", {4, 5, 1.5, 0.25}, "l - 1", 0.5},
                      BindingCase{"FilterBinds", {4, 5, 3, 1.0}, "1/(2 tau) - 1/4", 0.25},
                      // tau > 2 makes the filter term negative: rho < 0, not guaranteed
                      BindingCase{"SlowFilterIsNegative", {4, 5, 3, 4.0}, "1/(2 tau) - 1/4", -0.125},
                      // c_b < 1/2: negative too
                      BindingCase{"SmallCbIsNegative", {4, 0.25, 3, 0.25}, "c_b - 1/2", -0.25}),
    [](const ::testing::TestParamInfo<BindingCase>& info) { return std::string(info.param.name); });

TEST(ValidateGainsTest, DefaultsAreValid) {
  // GIVEN the default gains WHEN validated THEN no error
  EXPECT_NO_THROW(ValidateOrThrow(ChannelGains{}, "gains.IAOBS.roll"));
  // AND l = 0 (no observer: dtilde' = d') is refused (doc 08: the observer gain is > 0)
  EXPECT_THROW(ValidateOrThrow(ChannelGains{1, 1, 0, 0.1}, "gains.x"), ConfigError);
}

TEST(ValidateGainsTest, MessageNamesFieldValueAndRange) {
  // GIVEN one bad field at a time WHEN validated THEN the message names where, the field,
  // the value and the accepted range
  EXPECT_EQ(ErrorOf({7.4, 4.2, 1.3, -0.1}, "gains.IAOBS.roll"),
            "gains.IAOBS.roll.tau_s = -0.1 s: expected a value > 0 s");
  EXPECT_EQ(ErrorOf({0.0, 4.2, 1.3, 0.2}, "gains.BS.pitch"),
            "gains.BS.pitch.c_a = 0 1/s: expected a value in (0, 1e+06] 1/s");
  EXPECT_EQ(ErrorOf({1.0, -2.0, 1.3, 0.2}, "g"), "g.c_b = -2 1/s: expected a value in (0, 1e+06] 1/s");
  EXPECT_EQ(ErrorOf({1.0, 2.0, -1.0, 0.2}, "g"), "g.l = -1 1/s: expected a value > 0 1/s");
  // AND a gain that only makes the loop stiff (c_a = 1e12 kept CVODE busy for minutes)
  EXPECT_EQ(ErrorOf({1e12, 4.2, 1.3, 0.2}, "g"), "g.c_a = 1e+12 1/s: expected a value in (0, 1e+06] 1/s");
  // AND NaN is never accepted
  EXPECT_EQ(ErrorOf({1.0, 2.0, 1.0, std::nan("")}, "g"), "g.tau_s = nan s: expected a value > 0 s");
}

TEST(ValidateGainsTest, ErrorCarriesFieldValueRangeAndUnitAsData) {
  // GIVEN a negative tau_s WHEN validated THEN the ConfigError's info holds each part
  try {
    ValidateOrThrow(ChannelGains{7.4, 4.2, 1.3, -0.1}, "gains.IAOBS.roll");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    const ConfigErrorInfo& i = e.info();
    EXPECT_EQ(i.field, "gains.IAOBS.roll.tau_s");
    ASSERT_TRUE(i.number.has_value());
    EXPECT_EQ(*i.number, -0.1);
    ASSERT_TRUE(i.range.has_value());
    EXPECT_EQ(i.range->lo, 0.0);
    EXPECT_TRUE(i.range->lo_open);
    EXPECT_FALSE(std::isfinite(i.range->hi));
    EXPECT_EQ(i.unit, "s");
    EXPECT_EQ(i.position, "");  // built in C++: no file position
  }
}

TEST(ValidateControllerConfigTest, DefaultsAreValidAndCrossFieldThrustLimitsAreChecked) {
  // GIVEN the default controller config with positive kb WHEN validated THEN no error
  ControllerConfig c;
  for (auto& ch : c.channels) ch.kb = 0.5;
  EXPECT_NO_THROW(ValidateOrThrow(c, "controller"));
  // WHEN thrust_max is not above thrust_min THEN the error names the bound's field
  ControllerConfig t = c;
  t.thrust_min_N = 50.0;
  t.thrust_max_N = 40.0;
  EXPECT_EQ(ErrorText([&] { ValidateOrThrow(t, "controller"); }),
            "controller.thrust_max_N = 40 N: expected a value > 50 N (bound: thrust_min_N)");
  // AND an angle prints its range in multiples of pi
  ControllerConfig a = c;
  a.attitude_limit_rad = 2.0;
  EXPECT_EQ(ErrorText([&] { ValidateOrThrow(a, "controller"); }),
            "controller.attitude_limit_rad = 2 rad: expected a value in (0, pi/2) rad");
  // AND a moment limit is named by its axis
  ControllerConfig m = c;
  m.moment_limit_Nm[2] = 0.0;
  EXPECT_EQ(ErrorText([&] { ValidateOrThrow(m, "controller"); }),
            "controller.moment_limit_Nm.yaw = 0 N m: expected a value > 0 N m");
}

TEST(ValidateAllocationConfigTest, HostValidationThrowsTheFreestandingIssue) {
  // GIVEN the allocation defaults THEN valid; a negative tilt_diff_max THEN a ConfigError
  EXPECT_NO_THROW(ValidateOrThrow(AllocationConfig{}, "allocation"));
  AllocationConfig a;
  a.tilt_diff_max_rad = -0.1;
  EXPECT_EQ(ErrorText([&] { ValidateOrThrow(a, "allocation"); }),
            "allocation.tilt_diff_max_rad = -0.1 rad: expected a value in [0, pi/4] rad");
}

}  // namespace
}  // namespace tricert::controller
