// Tests of verify/budget.h, the integration error budget (doc 02 s3): a barrier verdict
// stands only when its margin exceeds the stated factor times the reruns' e1 difference.

#include "verify/budget.h"

#include "verify/barrier.h"
#include "verify/check_flight.h"

#include <gtest/gtest.h>

#include <string>

namespace tricert::verify {
namespace {

const std::string kCase1 = std::string(TRICERT_SOURCE_DIR) + "/scenarios/paper_case1.toml";
const std::string kFullHover = std::string(TRICERT_SOURCE_DIR) + "/scenarios/paper_case1_full_hover.toml";

sim::RunOptions Opts(sim::Mode m) {
  sim::RunOptions o;
  o.mode = m;
  return o;
}

/// The flight with its budget (and the other mode), without the attainability check.
CheckedFlight Checked(const sim::Scenario& s, sim::Mode m) {
  CheckOptions c;
  c.attainability = false;
  CheckedFlight f = CheckFlight(s, Opts(m), c);
  EXPECT_TRUE(f.budget.has_value());
  return f;
}

TEST(BudgetTest, SecondMethodSwapsTheFamilyMember) {
  sim::IntegrationConfig c;
  EXPECT_EQ(SecondMethod(c, sim::Mode::kContinuous), "adams");
  EXPECT_EQ(SecondMethod(c, sim::Mode::kSampled), "verner");
  c.continuous_method = "adams";
  c.sampled_method = "verner";
  EXPECT_EQ(SecondMethod(c, sim::Mode::kContinuous), "bdf");
  EXPECT_EQ(SecondMethod(c, sim::Mode::kSampled), "dormand_prince");
  c.sampled_method = "fehlberg";
  EXPECT_EQ(SecondMethod(c, sim::Mode::kSampled), "dormand_prince");
}

TEST(BudgetTest, PaperCase1PassesWithAMarginFarBeyondTheIntegrationError) {
  const sim::Scenario s = sim::LoadScenario(kCase1);
  for (sim::Mode m : {sim::Mode::kContinuous, sim::Mode::kSampled}) {
    const CheckedFlight f = Checked(s, m);
    const IntegrationBudget& b = *f.budget;
    // THEN the reruns at 100x tighter tolerances and with the second method agree with the
    // flight to far below its margins: the pass stands
    EXPECT_EQ(BarrierVerdict(f), Verdict::kPass) << sim::ModeName(m);
    EXPECT_TRUE(b.checked);
    EXPECT_TRUE(b.decisive);
    EXPECT_EQ(b.tightened.rtol, s.integration.rtol / 100);
    EXPECT_EQ(b.second_method.integrator.find(m == sim::Mode::kContinuous ? "adams" : "verner") != std::string::npos, true)
        << b.second_method.integrator;
    for (int i = 0; i < 6; ++i) {
      EXPECT_LT(b.e1_error[i], 1e-6) << i;
      EXPECT_GT(b.margin[i], 1e4 * b.factor * b.e1_error[i]) << i;
    }
    // and the continuous vs sampled-data difference is reported, a model difference far
    // larger than the integration error (the controller's discretisation)
    ASSERT_TRUE(b.other_mode.has_value());
    EXPECT_NE(b.other_mode->mode, m);
    EXPECT_GT(b.other_mode->max_e1_diff[4], 1e3 * b.e1_error[4]);
  }
}

TEST(BudgetTest, LooseningTheToleranceTurnsThePassInconclusive) {
  // GIVEN Case 1 in continuous mode (CVODE takes steps as long as the tolerance allows)
  sim::Scenario s = sim::LoadScenario(kCase1);
  bool flipped = false;
  double previous_error = 0.0;
  for (double rtol : {1e-8, 1e-6, 1e-4, 1e-3, 1e-2, 3e-2}) {
    s.integration.rtol = s.integration.atol = rtol;
    const sim::SimulationResult plain = sim::Simulate(s, Opts(sim::Mode::kContinuous));
    const CheckedFlight f = Checked(s, sim::Mode::kContinuous);
    const IntegrationBudget& b = *f.budget;
    double err = 0.0;
    for (int i = 0; i < 6; ++i) err = std::max(err, b.e1_error[i]);
    EXPECT_GT(err, previous_error) << rtol;  // the error estimate grows with the tolerance
    previous_error = err;
    if (rtol == 1e-8) EXPECT_EQ(BarrierVerdict(f), Verdict::kPass);
    if (!AnyBarrierCrossed(plain) && plain.integration_ok && !b.decisive) {
      // THEN once the error estimate x 10 exceeds a margin, the barrier pass (which the flight
      // alone still reports) is inconclusive
      flipped = true;
      EXPECT_EQ(BarrierVerdict(f), Verdict::kInconclusive) << rtol;
      EXPECT_EQ(f.verdict, Verdict::kInconclusive) << rtol;
      bool some = false;
      for (int i = 0; i < 6; ++i) some = some || b.margin[i] <= b.factor * b.e1_error[i];
      EXPECT_TRUE(some);
    }
  }
  EXPECT_TRUE(flipped) << "no tolerance up to 3e-2 made the budget bind";
}

TEST(BudgetTest, AFailureThatEveryRerunConfirmsStands) {
  // GIVEN the full-vehicle hover circle at 100 Hz, which loses its attitude after ~11 s:
  // the reruns differ there by tenths of a radian (the unstable loop amplifies any
  // difference), but all of them fail
  const sim::Scenario s = sim::LoadScenario(kFullHover);
  const CheckedFlight f = Checked(s, sim::Mode::kSampled);
  const IntegrationBudget& b = *f.budget;
  EXPECT_TRUE(b.tightened.crossed);
  EXPECT_TRUE(b.second_method.crossed);
  EXPECT_TRUE(b.decisive);
  EXPECT_EQ(BarrierVerdict(f), Verdict::kFail);
  EXPECT_EQ(f.verdict, Verdict::kFail);
}

TEST(BudgetTest, ANonDecisiveBudgetMakesPassAndFailInconclusive) {
  // GIVEN a one-channel flight statistic that passed, failed, or stopped on an integration
  // failure, and a budget that is (not) decisive
  const sim::Scenario s = sim::LoadScenario(kCase1);
  for (const Verdict v : {Verdict::kPass, Verdict::kFail, Verdict::kInconclusive}) {
    sim::SimulationResult r;
    r.num_channels = 1;
    if (v == Verdict::kFail) r.channels[0].first_violation_s = 1.0;
    r.integration_ok = v != Verdict::kInconclusive;
    IntegrationBudget b;
    b.decisive = false;
    b.summary = "not met";
    // THEN a budget that is not decisive makes the barrier inconclusive and says why
    const auto q = BarrierRequirements(s, r, &b);
    ASSERT_EQ(q.size(), 1u);
    EXPECT_EQ(q[0].verdict, Verdict::kInconclusive) << VerdictName(v);
    EXPECT_NE(q[0].summary.find("not met"), std::string::npos) << q[0].summary;
    // AND a decisive one lets the verdict stand
    b.decisive = true;
    EXPECT_EQ(BarrierRequirements(s, r, &b)[0].verdict, v);
    EXPECT_EQ(BarrierRequirements(s, r, nullptr)[0].verdict, v);
  }
}

}  // namespace
}  // namespace tricert::verify
