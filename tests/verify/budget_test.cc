// Tests of verify/budget.h, the integration error budget (doc 02 s3): a barrier verdict
// stands only when its margin exceeds the stated factor times the reruns' e1 difference.

#include "verify/budget.h"

#include <gtest/gtest.h>

#include <string>

namespace tricert::verify {
namespace {

const std::string kCase1 = std::string(TRICERT_SOURCE_DIR) + "/scenarios/paper_case1.toml";
const std::string kFullHover = std::string(TRICERT_SOURCE_DIR) + "/scenarios/paper_case1_full_hover.toml";

RunOptions Opts(Mode m) {
  RunOptions o;
  o.mode = m;
  return o;
}

TEST(BudgetTest, SecondMethodSwapsTheFamilyMember) {
  IntegrationConfig c;
  EXPECT_EQ(SecondMethod(c, Mode::kContinuous), "adams");
  EXPECT_EQ(SecondMethod(c, Mode::kSampled), "verner");
  c.continuous_method = "adams";
  c.sampled_method = "verner";
  EXPECT_EQ(SecondMethod(c, Mode::kContinuous), "bdf");
  EXPECT_EQ(SecondMethod(c, Mode::kSampled), "dormand_prince");
  c.sampled_method = "fehlberg";
  EXPECT_EQ(SecondMethod(c, Mode::kSampled), "dormand_prince");
}

TEST(BudgetTest, PaperCase1PassesWithAMarginFarBeyondTheIntegrationError) {
  const Scenario s = LoadScenario(kCase1);
  for (Mode m : {Mode::kContinuous, Mode::kSampled}) {
    const CheckedFlight f = SimulateChecked(s, Opts(m));
    // THEN the reruns at 100x tighter tolerances and with the second method agree with the
    // flight to far below its margins: the pass stands
    EXPECT_EQ(f.result.verdict, "pass") << ModeName(m);
    EXPECT_TRUE(f.budget.checked);
    EXPECT_TRUE(f.budget.decisive);
    EXPECT_EQ(f.budget.tightened.rtol, s.integration.rtol / 100);
    EXPECT_EQ(f.budget.second_method.integrator.find(m == Mode::kContinuous ? "adams" : "verner") != std::string::npos, true)
        << f.budget.second_method.integrator;
    for (int i = 0; i < 6; ++i) {
      EXPECT_LT(f.budget.e1_error[i], 1e-6) << i;
      EXPECT_GT(f.budget.margin[i], 1e4 * f.budget.factor * f.budget.e1_error[i]) << i;
    }
    // and the continuous vs sampled-data difference is reported, a model difference far
    // larger than the integration error (the controller's discretisation)
    ASSERT_TRUE(f.budget.other_mode.has_value());
    EXPECT_NE(f.budget.other_mode->mode, m);
    EXPECT_GT(f.budget.other_mode->max_e1_diff[4], 1e3 * f.budget.e1_error[4]);
  }
}

TEST(BudgetTest, LooseningTheToleranceTurnsThePassInconclusive) {
  // GIVEN Case 1 in continuous mode (CVODE takes steps as long as the tolerance allows)
  Scenario s = LoadScenario(kCase1);
  bool flipped = false;
  double previous_error = 0.0;
  for (double rtol : {1e-8, 1e-6, 1e-4, 1e-3, 1e-2, 3e-2}) {
    s.integration.rtol = s.integration.atol = rtol;
    const SimulationResult plain = Simulate(s, Opts(Mode::kContinuous));
    const CheckedFlight f = SimulateChecked(s, Opts(Mode::kContinuous));
    double err = 0.0;
    for (int i = 0; i < 6; ++i) err = std::max(err, f.budget.e1_error[i]);
    EXPECT_GT(err, previous_error) << rtol;  // the error estimate grows with the tolerance
    previous_error = err;
    if (rtol == 1e-8) EXPECT_EQ(f.result.verdict, "pass");
    if (plain.verdict == "pass" && !f.budget.decisive) {
      // THEN once the error estimate x 10 exceeds a margin, the barrier pass (which the flight
      // alone still reports) is inconclusive
      flipped = true;
      EXPECT_EQ(f.result.verdict, "inconclusive") << rtol;
      bool some = false;
      for (int i = 0; i < 6; ++i) some = some || f.budget.margin[i] <= f.budget.factor * f.budget.e1_error[i];
      EXPECT_TRUE(some);
    }
  }
  EXPECT_TRUE(flipped) << "no tolerance up to 3e-2 made the budget bind";
}

TEST(BudgetTest, AFailureThatEveryRerunConfirmsStands) {
  // GIVEN the full-vehicle hover circle at 100 Hz, which loses its attitude after ~11 s:
  // the reruns differ there by tenths of a radian (the unstable loop amplifies any
  // difference), but all of them fail
  const Scenario s = LoadScenario(kFullHover);
  const CheckedFlight f = SimulateChecked(s, Opts(Mode::kSampled));
  EXPECT_EQ(f.budget.tightened.verdict, "fail");
  EXPECT_EQ(f.budget.second_method.verdict, "fail");
  EXPECT_TRUE(f.budget.decisive);
  EXPECT_EQ(f.result.verdict, "fail");
}

TEST(BudgetTest, ApplyingANonDecisiveBudgetMakesPassAndFailInconclusive) {
  for (const char* v : {"pass", "fail", "inconclusive"}) {
    SimulationResult r;
    r.verdict = v;
    IntegrationBudget b;
    b.decisive = false;
    b.summary = "not met";
    ApplyIntegrationBudget(b, &r);
    EXPECT_EQ(r.verdict, "inconclusive") << v;
    EXPECT_EQ(r.reasons.front(), "not met");
    SimulationResult q;
    q.verdict = v;
    b.decisive = true;
    ApplyIntegrationBudget(b, &q);
    EXPECT_EQ(q.verdict, v);
  }
}

}  // namespace
}  // namespace tricert::verify
