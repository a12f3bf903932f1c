// Tests of verify/budget.h, the integration error budget (doc 02 s3): a barrier verdict
// stands only when its margin exceeds the stated factor times the reruns' e1 difference.

#include "verify/budget.h"

#include "verify/barrier.h"
#include "verify/check_flight.h"

#include <gtest/gtest.h>

#include <atomic>
#include <bit>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

namespace tricert::verify {
namespace {

const std::string kCase1 = std::string(TRICERT_SOURCE_DIR) + "/scenarios/paper_case1.toml";
const std::string kCase2 = std::string(TRICERT_SOURCE_DIR) + "/scenarios/paper_case2.toml";
const std::string kFullHover = std::string(TRICERT_SOURCE_DIR) + "/scenarios/paper_case1_full_hover.toml";

/// The paper's set (IAOBS_PAPER): the tolerances and failures below were measured with it
/// (with the tool-tuned IAOBS, say, the hover circle's replaced loop of
/// AFailureThatEveryRerunConfirmsStands keeps its attitude).
sim::RunOptions Opts(sim::Mode m) {
  sim::RunOptions o;
  o.mode = m;
  o.gains = "IAOBS_PAPER";
  return o;
}

/// The flight with its budget (and, when asked, the other mode), without the attainability check.
CheckedFlight Checked(const sim::Scenario& s, sim::Mode m, bool compare_modes = false) {
  CheckOptions c;
  c.attainability = false;
  c.compare_modes = compare_modes;
  CheckedFlight f = CheckFlight(s, Opts(m), c);
  EXPECT_TRUE(f.budget.has_value());
  return f;
}

TEST(BudgetTest, SecondMethodIsAlwaysAnotherMethod) {
  using sim::Mode;
  // A CVODE method named in the scenario: the other CVODE method, as before "auto"
  EXPECT_EQ(SecondMethod(Mode::kContinuous, "bdf", "bdf"), "adams");
  EXPECT_EQ(SecondMethod(Mode::kContinuous, "adams", "adams"), "bdf");
  // "auto": BDF (stiff) -> Adams; Adams (not stiff) -> the one-step ERK, not BDF
  EXPECT_EQ(SecondMethod(Mode::kContinuous, "auto", "bdf"), "adams");
  EXPECT_EQ(SecondMethod(Mode::kContinuous, "auto", "adams"), "dormand_prince");
  // ERK tables, in either mode: Dormand-Prince <-> Verner, any other -> Dormand-Prince
  EXPECT_EQ(SecondMethod(Mode::kContinuous, "auto", "dormand_prince"), "verner");
  EXPECT_EQ(SecondMethod(Mode::kContinuous, "verner", "verner"), "dormand_prince");
  EXPECT_EQ(SecondMethod(Mode::kSampled, "dormand_prince", "dormand_prince"), "verner");
  EXPECT_EQ(SecondMethod(Mode::kSampled, "verner", "verner"), "dormand_prince");
  EXPECT_EQ(SecondMethod(Mode::kSampled, "fehlberg", "fehlberg"), "dormand_prince");
  for (const char* flown : {"bdf", "adams", "dormand_prince", "verner", "cash_karp"}) {
    for (const char* configured : {"auto", flown}) {
      EXPECT_NE(SecondMethod(Mode::kContinuous, configured, flown), flown) << configured << " " << flown;
    }
  }
}

TEST(BudgetTest, PaperCase1PassesWithAMarginFarBeyondTheIntegrationError) {
  const sim::Scenario s = sim::LoadScenario(kCase1);
  for (sim::Mode m : {sim::Mode::kContinuous, sim::Mode::kSampled}) {
    const CheckedFlight f = Checked(s, m, /*compare_modes=*/true);
    const IntegrationBudget& b = *f.budget;
    // THEN the reruns at 100x tighter tolerances and with the second method agree with the
    // flight to far below its margins: the pass stands
    EXPECT_EQ(BarrierVerdict(f), Verdict::kPass) << sim::ModeName(m);
    EXPECT_TRUE(b.checked);
    EXPECT_TRUE(b.decisive);
    EXPECT_EQ(b.tightened.rtol, s.integration.rtol / 100);
    // the tightened rerun flies the nominal's method ("auto" chose Adams), the second another
    EXPECT_EQ(b.tightened.integrator, f.result.integrator);
    EXPECT_EQ(b.second_method.integrator,
              m == sim::Mode::kContinuous ? "ARKODE ERK dormand_prince" : "ARKODE ERK verner");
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
  // GIVEN Case 1 in continuous mode (CVODE takes steps as long as the tolerance allows),
  // flown with BDF (second method Adams: the budget binds at rtol 3e-2) and as "auto"
  // chooses (Adams, second method ERK Dormand-Prince: more accurate, it binds at 1e-1)
  for (const char* method : {"bdf", "auto"}) {
    SCOPED_TRACE(method);
    sim::Scenario s = sim::LoadScenario(kCase1);
    s.integration.continuous_method = method;
    bool flipped = false;
    double previous_error = 0.0;
    for (double rtol : {1e-8, 1e-6, 1e-4, 1e-3, 1e-2, 3e-2, 1e-1}) {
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
    EXPECT_TRUE(flipped) << "no tolerance up to 1e-1 made the budget bind";
  }
}

TEST(BudgetTest, AFailureThatEveryRerunConfirmsStands) {
  // GIVEN the full-vehicle hover circle at 100 Hz flown with the loop issue 11 replaced
  // (equal front tilts, the observers told the rotors' whole force, the thrust raised for
  // roll and pitch), which loses its attitude after ~11 s: the reruns differ there by
  // tenths of a radian (the unstable loop amplifies any difference), but all of them fail
  sim::Scenario s = sim::LoadScenario(kFullHover);
  s.front_pair = controller::FrontPairRule::kEqualTilts;
  s.observer_feed.force = sim::ObserverForce::kRotorForce;
  s.airmode = controller::Airmode::kRollPitch;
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


// ---- The other mode on request; the reruns at once, bit for bit as one after another. ----

TEST(BudgetTest, TheOtherModeIsFlownOnlyWhenAskedFor) {
  const sim::Scenario s = sim::LoadScenario(kCase1);
  // GIVEN the default check options WHEN Case 1 is flown and checked
  CheckOptions c;
  c.attainability = false;
  EXPECT_FALSE(c.compare_modes);
  const CheckedFlight plain = CheckFlight(s, Opts(sim::Mode::kSampled), c);
  // THEN the budget has its two reruns and no other-mode comparison
  ASSERT_TRUE(plain.budget.has_value());
  EXPECT_FALSE(plain.budget->other_mode.has_value());
  // AND with compare_modes the continuous flight is compared too (not in the verdict)
  c.compare_modes = true;
  const CheckedFlight both = CheckFlight(s, Opts(sim::Mode::kSampled), c);
  ASSERT_TRUE(both.budget->other_mode.has_value());
  EXPECT_EQ(both.budget->other_mode->mode, sim::Mode::kContinuous);
  EXPECT_GT(both.budget->other_mode->max_state_diff, 0.0);
  EXPECT_EQ(both.verdict, plain.verdict);
  EXPECT_EQ(both.budget->decisive, plain.budget->decisive);
}

/// Bit-for-bit equality of two doubles (NaN payloads and the sign of zero included).
bool SameBits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

::testing::AssertionResult SameRerun(const RerunComparison& a, const RerunComparison& b) {
  bool same = a.label == b.label && a.flown == b.flown && a.integrator == b.integrator && a.mode == b.mode &&
              SameBits(a.rtol, b.rtol) && SameBits(a.atol, b.atol) && a.ok == b.ok && a.message == b.message &&
              a.crossed == b.crossed && SameBits(a.t_compared, b.t_compared) &&
              SameBits(a.max_state_diff, b.max_state_diff);
  for (int i = 0; i < 6; ++i) same = same && SameBits(a.max_e1_diff[i], b.max_e1_diff[i]);
  if (same) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << a.label << ": " << a.integrator << " max state diff " << a.max_state_diff
                                       << " vs " << b.integrator << " " << b.max_state_diff;
}

::testing::AssertionResult SameBudget(const IntegrationBudget& a, const IntegrationBudget& b) {
  if (auto r = SameRerun(a.tightened, b.tightened); !r) return r;
  if (auto r = SameRerun(a.second_method, b.second_method); !r) return r;
  if (a.other_mode.has_value() != b.other_mode.has_value()) return ::testing::AssertionFailure() << "other_mode";
  if (a.other_mode) {
    if (auto r = SameRerun(*a.other_mode, *b.other_mode); !r) return r;
  }
  bool same = SameBits(a.state_error, b.state_error) && a.checked == b.checked && a.decisive == b.decisive &&
              a.summary == b.summary;
  for (int i = 0; i < 6; ++i) same = same && SameBits(a.e1_error[i], b.e1_error[i]) && SameBits(a.margin[i], b.margin[i]);
  if (same) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "summaries: \"" << a.summary << "\" vs \"" << b.summary << "\"";
}

TEST(BudgetTest, RerunsFlownAtOnceAreBitIdenticalToOneAfterAnother) {
  // GIVEN flights whose three reruns (tightened, second method, other mode) differ from the
  // nominal by different amounts: Case 1 sampled, Case 2 continuous (ERK, held noise)
  struct Case {
    const std::string* file;
    sim::Mode mode;
  };
  for (const Case& c : {Case{&kCase1, sim::Mode::kSampled}, Case{&kCase2, sim::Mode::kContinuous}}) {
    const sim::Scenario s = sim::LoadScenario(*c.file);
    sim::RunOptions o = Opts(c.mode);
    o.record = true;
    const sim::SimulationResult nominal = sim::Simulate(s, o);
    ASSERT_TRUE(nominal.integration_ok) << nominal.integration_message;
    // WHEN the budget is computed one rerun after another, and on 2, 3 and hardware threads
    BudgetOptions one;
    one.other_mode = true;
    one.threads = 1;
    const IntegrationBudget sequential = CheckIntegrationBudget(s, o, nominal, one);
    ASSERT_TRUE(sequential.other_mode.has_value());
    EXPECT_GT(sequential.other_mode->max_state_diff, sequential.state_error) << *c.file;
    for (const int threads : {2, 3, 0}) {
      BudgetOptions many = one;
      many.threads = threads;
      // THEN every number and sentence is the same, bit for bit
      EXPECT_TRUE(SameBudget(CheckIntegrationBudget(s, o, nominal, many), sequential)) << *c.file << ", " << threads;
    }
  }
}

TEST(BudgetTest, ARerunsExceptionReachesTheCallerAfterTheOthersEnd) {
  // GIVEN an integrator factory that refuses the second method (as a failing allocation
  // would: not a SimulationError, which a flight reports instead of throwing)
  const sim::Scenario s = sim::LoadScenario(kCase1);
  const sim::SimulationResult nominal = sim::Simulate(s, Opts(sim::Mode::kSampled));
  std::atomic<int> built{0};
  const sim::IntegratorFactory sundials = sim::SundialsFactory();
  const sim::IntegratorFactory refusing = [&](sim::OdeRhs& rhs, int n, double t0, const double* y0,
                                              const sim::IntegrationConfig& cfg) {
    built.fetch_add(1);
    if (cfg.sampled_method == "verner") throw std::runtime_error("no integrator for the second-method rerun");
    return sundials(rhs, n, t0, y0, cfg);
  };
  for (const int threads : {1, 2}) {
    built = 0;
    BudgetOptions bo;
    bo.threads = threads;
    // WHEN the budget runs THEN that exception reaches the caller, whatever the thread count
    try {
      CheckIntegrationBudget(s, Opts(sim::Mode::kSampled), nominal, bo, refusing);
      ADD_FAILURE() << "no exception with " << threads << " threads";
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()), "no integrator for the second-method rerun");
    }
    // (one after another, the tightened rerun is not started once the second threw; at
    // once, it may have started before and then ran to its end)
    if (threads == 1) EXPECT_EQ(built.load(), 1);
    EXPECT_GE(built.load(), 1);
    EXPECT_LE(built.load(), 2);
  }
}

TEST(BudgetTest, ACancelledBudgetStopsItsReruns) {
  // GIVEN a flight, and the cancel flag (SIGINT) set before its budget
  const sim::Scenario s = sim::LoadScenario(kCase1);
  const sim::SimulationResult nominal = sim::Simulate(s, Opts(sim::Mode::kSampled));
  const std::atomic<bool> cancel{true};
  sim::RunOptions o = Opts(sim::Mode::kSampled);
  o.cancel = &cancel;
  for (const int threads : {1, 2}) {
    BudgetOptions bo;
    bo.threads = threads;
    bo.other_mode = true;
    // WHEN the budget runs THEN every rerun stops at its first sample and the budget says
    // it was not checked (CheckFlight then reports the interruption)
    const IntegrationBudget b = CheckIntegrationBudget(s, o, nominal, bo);
    EXPECT_FALSE(b.checked);
    EXPECT_FALSE(b.decisive);
    EXPECT_EQ(b.tightened.t_compared, 0.0);
    EXPECT_EQ(b.second_method.t_compared, 0.0);
    ASSERT_TRUE(b.other_mode.has_value());
    EXPECT_EQ(b.other_mode->t_compared, 0.0);
  }
}


TEST(BudgetTest, ASecondMethodThatCannotCoverTheFlightMakesTheTightenedRerunMoot) {
  // GIVEN Case 1 and an integrator factory under which the second method (Verner) gives up
  // in its first interval (one step per interval): the budget cannot be checked
  const sim::Scenario s = sim::LoadScenario(kCase1);
  const sim::SimulationResult nominal = sim::Simulate(s, Opts(sim::Mode::kSampled));
  std::atomic<int> tightened_built{0};
  const sim::IntegratorFactory sundials = sim::SundialsFactory();
  const sim::IntegratorFactory factory = [&](sim::OdeRhs& rhs, int n, double t0, const double* y0,
                                             const sim::IntegrationConfig& cfg) {
    sim::IntegrationConfig c = cfg;
    if (cfg.sampled_method == "verner") c.max_steps = 1;
    if (cfg.rtol < s.integration.rtol) tightened_built.fetch_add(1);
    return sundials(rhs, n, t0, y0, c);
  };
  std::optional<IntegrationBudget> sequential;
  for (const int threads : {1, 2}) {
    tightened_built = 0;
    BudgetOptions bo;
    bo.threads = threads;
    // WHEN the budget runs
    const IntegrationBudget b = CheckIntegrationBudget(s, Opts(sim::Mode::kSampled), nominal, bo, factory);
    // THEN it is not checked, says why, and the tightened rerun is reported as not flown
    EXPECT_FALSE(b.checked);
    EXPECT_FALSE(b.decisive);
    EXPECT_FALSE(b.second_method.ok);
    EXPECT_FALSE(b.tightened.flown);
    EXPECT_EQ(b.tightened.t_compared, 0.0);
    EXPECT_EQ(b.tightened.integrator, nominal.integrator);
    EXPECT_NE(b.summary.find("second method: ARKODE ERKStep failed"), std::string::npos) << b.summary;
    EXPECT_NE(b.summary.find("not flown to its end"), std::string::npos) << b.summary;
    // AND one rerun after another, the tightened one was not even started
    if (threads == 1) EXPECT_EQ(tightened_built.load(), 0);
    // AND the budget is the same, bit for bit, whether it was stopped, finished or skipped
    if (!sequential) {
      sequential = b;
    } else {
      EXPECT_TRUE(SameBudget(b, *sequential));
    }
  }
  // AND the flight's barriers are inconclusive, as for any budget that is not checked
  const auto q = BarrierRequirements(s, nominal, &*sequential);
  for (const Requirement& r : q) EXPECT_EQ(r.verdict, Verdict::kInconclusive) << r.id;
}

}  // namespace
}  // namespace tricert::verify
