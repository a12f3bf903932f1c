// Tests of controller/gains.h: channel-gain validation and the paper's decay rate
// rho = min(c_a, c_b - 1/2, l - 1, 1/(2 tau) - 1/4) (doc 01 s5).

#include "controller/gains.h"

#include <gtest/gtest.h>

#include <cmath>
#include <ostream>
#include <string>

#include "common/errors.h"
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
  // AND l = 0 (no observer) is allowed: the law is defined, the guarantee is not
  EXPECT_NO_THROW(ValidateOrThrow(ChannelGains{1, 1, 0, 0.1}, "gains.x"));
}

TEST(ValidateGainsTest, MessageNamesFieldValueAndRange) {
  // GIVEN one bad field at a time WHEN validated THEN the message names where, the field,
  // the value and the accepted range
  EXPECT_EQ(ErrorOf({7.4, 4.2, 1.3, -0.1}, "gains.IAOBS.roll"),
            "gains.IAOBS.roll.tau_s = -0.1: expected a number in (0, inf)");
  EXPECT_EQ(ErrorOf({0.0, 4.2, 1.3, 0.2}, "gains.BS.pitch"),
            "gains.BS.pitch.c_a = 0: expected a number in (0, inf)");
  EXPECT_EQ(ErrorOf({1.0, -2.0, 1.3, 0.2}, "g"), "g.c_b = -2: expected a number in (0, inf)");
  EXPECT_EQ(ErrorOf({1.0, 2.0, -1.0, 0.2}, "g"), "g.l = -1: expected a number in [0, inf)");
  // AND NaN is never accepted
  EXPECT_EQ(ErrorOf({1.0, 2.0, 1.0, std::nan("")}, "g"), "g.tau_s = nan: expected a number in (0, inf)");
}

}  // namespace
}  // namespace tricert::controller
