// Tests of the back-transition flight (issue 11, deliverable 3): scenarios/back_transition.toml
// flown closed loop (controller/transition_manager.h's back-transition), its summary
// (sim/transition_stats.h TransitionSummary::Back) and requirement TRANS, in both modes:
// it ends in a hover held inside every barrier. Each flight is 32 s of the full vehicle
// (~0.1 s in Release).

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>

#include "common/errors.h"
#include "model/control_plant.h"
#include "sim/scenario.h"
#include "sim/simulate.h"
#include "tests/common/files.h"
#include "verify/check_flight.h"

namespace tricert::verify {
namespace {

using tricert::testing::kSourceDir;

const std::string kBack = kSourceDir + "/scenarios/back_transition.toml";

/// The flight checked on its barriers and its transition, samples recorded, with the paper's
/// set (IAOBS_PAPER): the numbers below are its; the scenario's default, the full-vehicle
/// tuning (IAOBS), is BackTransitionTest.ToolTunedSet*'s.
CheckedFlight Fly(const sim::Scenario& s, std::optional<sim::Mode> mode = std::nullopt,
                  const std::string& gains = "IAOBS_PAPER") {
  sim::RunOptions opt;
  opt.mode = mode;
  opt.gains = gains;
  opt.record = true;
  CheckOptions c;
  c.integration_budget = false;
  c.attainability = false;
  c.require = RequirementFilter::Parse("BLF,TRANS");
  return CheckFlight(s, opt, c);
}

/// The shipped file with one line replaced (the test fails if the line is not there).
std::string WithLine(const std::string& from, const std::string& to) {
  const std::string text = testing::ReadTextWithLine(kBack, from, to);
  EXPECT_FALSE(text.empty()) << from;
  return text;
}

void ExpectBackInHoverInsideEveryBarrier(const sim::Scenario& s, const CheckedFlight& f) {
  const sim::SimulationResult& r = f.result;
  ASSERT_TRUE(r.integration_ok) << r.integration_message;
  ASSERT_TRUE(r.transition.has_value());
  const sim::TransitionSummary& t = *r.transition;
  ASSERT_TRUE(t.back.has_value());
  const sim::TransitionSummary::Back& b = *t.back;
  // THEN every BLF requirement and TRANS pass: the verdict is the simulator's own
  int blf = 0;
  for (const Requirement& q : f.requirements) {
    if (q.kind == RequirementKind::kBarrier) {
      ++blf;
      EXPECT_EQ(q.verdict, Verdict::kPass) << q.id << ": " << q.summary;
    }
    if (q.kind == RequirementKind::kTransition) EXPECT_EQ(q.verdict, Verdict::kPass) << q.summary;
  }
  EXPECT_EQ(blf, 6);
  EXPECT_EQ(f.verdict, Verdict::kPass);
  EXPECT_TRUE(t.completed);
  // AND the front transition reached fixed-wing and the cruise before the back-transition
  ASSERT_TRUE(t.full_tilt_s.has_value());
  ASSERT_TRUE(b.start_s.has_value());
  EXPECT_LT(*t.full_tilt_s, *b.start_s);
  EXPECT_DOUBLE_EQ(*b.start_s, *s.reference.back_start_s);
  EXPECT_GE(b.airspeed_at_start_m_s, s.transition->cruise_airspeed_min_m_s);
  // AND the tilt came back first, then x was handed back within the stated time
  ASSERT_TRUE(b.tilt_back_s.has_value());
  ASSERT_TRUE(b.handed_back_s.has_value());
  EXPECT_LT(*b.tilt_back_s, *b.handed_back_s);
  EXPECT_LE(*b.duration_s, s.transition->max_back_transition_s);
  // AND it ends in hover: tilt 0, airspeed below the blend airspeed, at rest on the hold
  EXPECT_EQ(t.final_tilt_rad, 0.0);
  EXPECT_LT(t.final_airspeed_m_s, s.transition->config.blend_airspeed_m_s);
  EXPECT_LT(b.final_ground_speed_m_s, 0.05);
  EXPECT_LT(std::abs(b.final_x_hold_error_m), 0.05);
  EXPECT_LT(t.max_drop_below_start_m, s.transition->max_altitude_loss_m);
  // AND x was checked before the front transition and after the hand-back, not between;
  // every other channel in every phase, all inside their barriers
  const auto& m = t.max_barrier_ratio;
  EXPECT_FALSE(m[sim::kBackPhase][model::kX].has_value());
  ASSERT_TRUE(m[sim::kHoverAfterBackPhase][model::kX].has_value());
  for (int i = 0; i < 6; ++i) {
    EXPECT_LT(r.channels[i].max_barrier_ratio, 1.0) << model::ChannelName(i);
    for (int p : {sim::kBackPhase, sim::kHoverAfterBackPhase}) {
      if (i == model::kX && p == sim::kBackPhase) continue;
      ASSERT_TRUE(m[p][i].has_value()) << model::ChannelName(i) << " " << p;
      EXPECT_LT(*m[p][i], 1.0) << model::ChannelName(i) << " " << p;
    }
  }
  // AND the hand-back is bumpless (the hold starts on x) and the position is held: over
  // the last 3 s x moves less than 5 cm
  double x_at_hand = NAN, x_3s_before_end = NAN;
  for (const sim::Sample& smp : r.samples) {
    if (std::isnan(x_at_hand) && smp.t >= *b.handed_back_s - 1e-9) x_at_hand = smp.e1_true[model::kX];
    if (std::isnan(x_3s_before_end) && smp.t >= s.duration_s - 3 - 1e-9) x_3s_before_end = smp.x[2];
  }
  EXPECT_LT(std::abs(x_at_hand), 0.01);
  EXPECT_LT(std::abs(r.samples.back().x[2] - x_3s_before_end), 0.05);
}

TEST(BackTransitionTest, EndsInAHoverHeldInsideEveryBarrier) {
  // GIVEN the shipped back-transition: 18 m/s cruise, airspeed 0 commanded at 12 s, 100 Hz
  const sim::Scenario s = sim::LoadScenario(kBack);
  // WHEN it is flown (sampled, the file's mode)
  ExpectBackInHoverInsideEveryBarrier(s, Fly(s));
}

TEST(BackTransitionTest, EndsInAHoverHeldInsideEveryBarrierInContinuousMode) {
  const sim::Scenario s = sim::LoadScenario(kBack);
  ExpectBackInHoverInsideEveryBarrier(s, Fly(s, sim::Mode::kContinuous));
}

TEST(BackTransitionTest, ToolTunedSetEndsInAHoverInsideEveryBarrierSampledButIsNotIntegrableContinuously) {
  // GIVEN the shipped back-transition with its default, the full-vehicle tuning (IAOBS)
  const sim::Scenario s = sim::LoadScenario(kBack);
  // WHEN flown sampled (the file's mode) THEN it is back in hover inside every barrier
  ExpectBackInHoverInsideEveryBarrier(s, Fly(s, std::nullopt, "IAOBS"));
  // WHEN flown continuously THEN the integration fails as the back-transition starts (12 s:
  // the tuned observers, l up to 15.6, and the 0.013 s y filter make the loop stiff for the
  // method "auto" chose), so the barriers are inconclusive, not passed: a finding (README,
  // "What the shipped scenarios show"), where the paper's set passes
  const CheckedFlight c = Fly(s, sim::Mode::kContinuous, "IAOBS");
  EXPECT_FALSE(c.result.integration_ok);
  EXPECT_NEAR(c.result.t_end, 12.0, 0.1);
  EXPECT_EQ(BarrierVerdict(c), Verdict::kInconclusive);
}

TEST(BackTransitionTest, AStatedTimeTheBackTransitionExceedsFailsIt) {
  // GIVEN the same flight held to a back-transition of 5 s (it takes about 10 s)
  const sim::Scenario s = sim::LoadScenarioFromString(WithLine("max_back_transition_s = 12.0", "max_back_transition_s = 5.0"),
                                                      "back_tight.toml");
  const CheckedFlight f = Fly(s);
  // THEN TRANS fails and says why; the barriers still pass
  ASSERT_TRUE(f.result.transition.has_value());
  EXPECT_FALSE(f.result.transition->completed);
  EXPECT_EQ(f.verdict, Verdict::kFail);
  EXPECT_EQ(BarrierVerdict(f), Verdict::kPass);
  bool said = false;
  for (const auto& why : f.reasons) said = said || (why.rfind("TRANS fail", 0) == 0 && why.find("took") != std::string::npos);
  EXPECT_TRUE(said);
}

TEST(BackTransitionTest, AFlightThatEndsBeforeTheHandBackIsNotCompleted) {
  // GIVEN the back-transition commanded 2 s before the end of the flight
  const sim::Scenario s = sim::LoadScenarioFromString(WithLine("back_start_s = 12.0", "back_start_s = 30.0"),
                                                      "back_late.toml");
  const CheckedFlight f = Fly(s);
  // THEN it started but never handed x back, the airspeed is still above the blend
  // airspeed, and TRANS fails
  ASSERT_TRUE(f.result.transition.has_value());
  const sim::TransitionSummary& t = *f.result.transition;
  ASSERT_TRUE(t.back.has_value());
  EXPECT_TRUE(t.back->start_s.has_value());
  EXPECT_FALSE(t.back->handed_back_s.has_value());
  EXPECT_FALSE(t.completed);
  EXPECT_GT(t.final_airspeed_m_s, s.transition->config.blend_airspeed_m_s);
  EXPECT_EQ(f.verdict, Verdict::kFail);
}

}  // namespace
}  // namespace tricert::verify
