// Tests of sim/stiffness.h: the measured stiffness test behind continuous_method = "auto"
// (its Jacobian spectrum on systems whose eigenvalues are known, the rule at its threshold)
// and the choice Simulate makes with it on real loops: a stiff loop is flown with BDF, a
// non-stiff one with Adams (or ERK when held noise restarts it at every sample), and a
// method the scenario names is flown as named.

#include "sim/stiffness.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sim/scenario.h"
#include "sim/simulate.h"
#include "tests/common/compare.h"
#include "tests/common/files.h"

namespace tricert::sim {
namespace {

using tricert::testing::CompareNear;
using tricert::testing::kCase1;
using tricert::testing::kCase2;

/// y' = A y for a block-diagonal A: a decay of rate `fast` and `slow` [1/s], and an
/// undamped oscillator of `w` rad/s (eigenvalues +-i w).
class LinearRhs final : public OdeRhs {
 public:
  LinearRhs(double fast, double slow, double w) : fast_(fast), slow_(slow), w_(w) {}
  void operator()(double /*t*/, const double* y, double* ydot) override {
    ++calls;
    ydot[0] = -fast_ * y[0];
    ydot[1] = -slow_ * y[1] + 0.5 * y[0];  // a coupling that leaves the eigenvalues alone
    ydot[2] = w_ * y[3];
    ydot[3] = -w_ * y[2];
  }
  int calls{0};

 private:
  double fast_, slow_, w_;
};

TEST(StiffnessTest, TheSpectralRadiusIsTheLargestEigenvalueModulus) {
  const double y0[4] = {1.0, -2.0, 0.5, 3.0};
  for (const double fast : {20.0, 5e3, 1e6}) {
    // GIVEN a linear system with eigenvalues -fast, -2, +-30i
    LinearRhs f(fast, 2.0, 30.0);
    // WHEN its stiffness is estimated at y0
    const StiffnessEstimate e = EstimateStiffness(f, 4, 0.0, y0);
    // THEN rho is max(fast, 30), the slowest nonzero mode 2, with 2n + 1 calls
    EXPECT_TRUE(e.finite);
    EXPECT_TRUE(e.converged);
    EXPECT_TRUE(CompareNear(e.spectral_radius_1_s, std::max(fast, 30.0), 1e-6, 0.0)) << fast;
    EXPECT_TRUE(CompareNear(e.slowest_1_s, 2.0, 1e-6, 0.0)) << fast;
    EXPECT_EQ(e.rhs_evals, 9);
    EXPECT_EQ(f.calls, 9);
  }
}

TEST(StiffnessTest, TheRuleSplitsAtItsThresholdAndSaysWhy) {
  StiffnessEstimate e;
  const double dt = 1.0 / 128;  // a power of 2: rho x dt is exact
  // GIVEN rho x dt at the threshold and one ulp above it
  e.spectral_radius_1_s = kStiffnessThreshold / dt;
  const MethodChoice at = ChooseContinuousMethod(e, dt, false);
  ASSERT_EQ(at.stiffness_index, kStiffnessThreshold);
  e.spectral_radius_1_s = std::nextafter(kStiffnessThreshold / dt, HUGE_VAL);
  const MethodChoice above = ChooseContinuousMethod(e, dt, false);
  const MethodChoice above_noisy = ChooseContinuousMethod(e, dt, true);
  // THEN at the threshold the loop is not stiff (Adams), above it is (BDF, noise or not)
  EXPECT_FALSE(at.stiff);
  EXPECT_EQ(at.method, "adams");
  EXPECT_TRUE(above.stiff);
  EXPECT_EQ(above.method, "bdf");
  EXPECT_EQ(above_noisy.method, "bdf");
  EXPECT_NE(above.reason.find("stiff, CVODE BDF"), std::string::npos) << above.reason;
  // AND a non-stiff loop that restarts at every sample is flown by the one-step ERK
  e.spectral_radius_1_s = 20.0;
  const MethodChoice noisy = ChooseContinuousMethod(e, 0.01, true);
  EXPECT_EQ(noisy.method, "dormand_prince");
  EXPECT_TRUE(CompareNear(noisy.stiffness_index, 0.2, 1e-15, 0.0));
  EXPECT_NE(noisy.reason.find("<= 30"), std::string::npos) << noisy.reason;
  // AND a Jacobian that is not finite gives BDF, the robust choice
  e.finite = false;
  e.spectral_radius_1_s = HUGE_VAL;
  const MethodChoice broken = ChooseContinuousMethod(e, 0.01, true);
  EXPECT_TRUE(broken.stiff);
  EXPECT_EQ(broken.method, "bdf");
}

TEST(StiffnessTest, ANonFiniteRightHandSideIsReportedNotFinite) {
  class NanRhs final : public OdeRhs {
   public:
    void operator()(double, const double* y, double* ydot) override { ydot[0] = std::sqrt(y[0] - 2.0); }
  } f;
  const double y0[1] = {1.0};  // sqrt(-1): NaN
  const StiffnessEstimate e = EstimateStiffness(f, 1, 0.0, y0);
  EXPECT_FALSE(e.finite);
  EXPECT_EQ(ChooseContinuousMethod(e, 0.01, false).method, "bdf");
}

// ---- The choice on real loops (Simulate). ----

SimulationResult FlyContinuous(const Scenario& s) {
  RunOptions o;
  o.mode = Mode::kContinuous;
  o.record = false;
  return Simulate(s, o);
}

/// Case 1 with every channel's c_a and c_b multiplied by `factor`.
Scenario Case1WithGainsScaled(double factor) {
  Scenario s = LoadScenario(kCase1);
  s.integration.continuous_method = "auto";
  for (GainSet& g : s.gain_sets) {
    for (auto& c : g.channel) c.c_a *= factor, c.c_b *= factor;
  }
  return s;
}

TEST(StiffnessTest, AutoFliesTheShippedCase1WithAdams) {
  // GIVEN Case 1 with "auto" (its file's choice; rho 20.7 1/s, rho dt = 0.21)
  Scenario s = LoadScenario(kCase1);
  s.integration.continuous_method = "auto";
  // WHEN flown in continuous mode
  const SimulationResult r = FlyContinuous(s);
  // THEN the test found it not stiff, and Adams flew it through
  ASSERT_TRUE(r.integration_ok) << r.integration_message;
  ASSERT_TRUE(r.method_choice.has_value());
  EXPECT_FALSE(r.method_choice->stiff);
  EXPECT_LT(r.method_choice->stiffness_index, 1.0);
  EXPECT_GT(r.method_choice->stiffness_index, 0.01);
  EXPECT_EQ(r.method, "adams");
  EXPECT_EQ(r.integrator, "CVODE adams");
}

TEST(StiffnessTest, AutoFliesAStiffLoopWithBdf) {
  // GIVEN Case 1 with c_a, c_b x 3000 (rho dt = 169: BDF 27 ms, Adams 160 ms per flight)
  const Scenario s = Case1WithGainsScaled(3000.0);
  // WHEN flown with "auto"
  const SimulationResult r = FlyContinuous(s);
  // THEN the test found it stiff and BDF flew it
  ASSERT_TRUE(r.method_choice.has_value());
  EXPECT_TRUE(r.method_choice->stiff) << r.method_choice->reason;
  EXPECT_GT(r.method_choice->stiffness_index, kStiffnessThreshold);
  EXPECT_EQ(r.method, "bdf");
  EXPECT_EQ(r.integrator, "CVODE bdf");
  EXPECT_TRUE(r.integration_ok) << r.integration_message;
}

TEST(StiffnessTest, AutoFliesALoopRestartedAtEverySampleWithErk) {
  // GIVEN Case 2 (held measurement noise: a restart at every sample) WHEN flown with "auto"
  Scenario s = LoadScenario(kCase2);
  s.integration.continuous_method = "auto";
  ASSERT_TRUE(s.noise.Any());
  const SimulationResult r = FlyContinuous(s);
  // THEN the one-step ERK flew it (CVODE BDF restarted 1200 times took 68.6k RHS calls)
  ASSERT_TRUE(r.integration_ok) << r.integration_message;
  ASSERT_TRUE(r.method_choice.has_value());
  EXPECT_TRUE(r.method_choice->restarts_every_sample);
  EXPECT_EQ(r.method, "dormand_prince");
  EXPECT_EQ(r.integrator, "ARKODE ERK dormand_prince");
  EXPECT_GT(r.stats.restarts, 1000);
}

TEST(StiffnessTest, ANamedMethodIsFlownAsNamed) {
  // GIVEN the stiff loop with "adams" and the non-stiff one with "bdf" or an ERK table
  struct Case {
    double factor;
    const char* method;
    const char* integrator;
  };
  for (const Case& c : {Case{3000.0, "adams", "CVODE adams"}, Case{1.0, "bdf", "CVODE bdf"},
                        Case{1.0, "verner", "ARKODE ERK verner"}}) {
    Scenario s = Case1WithGainsScaled(c.factor);
    s.integration.continuous_method = c.method;
    // WHEN flown THEN with exactly that method, and no test was made
    const SimulationResult r = FlyContinuous(s);
    EXPECT_EQ(r.method, c.method);
    EXPECT_EQ(r.integrator, c.integrator);
    EXPECT_FALSE(r.method_choice.has_value()) << c.method;
    EXPECT_TRUE(r.integration_ok) << c.method << ": " << r.integration_message;
  }
  // AND the sampled mode flies its ERK table whatever continuous_method says
  Scenario s = LoadScenario(kCase1);
  RunOptions o;
  o.mode = Mode::kSampled;
  o.record = false;
  const SimulationResult r = Simulate(s, o);
  EXPECT_EQ(r.method, "dormand_prince");
  EXPECT_FALSE(r.method_choice.has_value());
}

}  // namespace
}  // namespace tricert::sim
