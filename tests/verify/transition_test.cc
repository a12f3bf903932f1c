// Tests of the transition flight (issue 3, deliverable 4): scenarios/transition.toml flown
// closed loop (sim/simulate.h with controller/transition_controller.h), its summary
// (sim/transition_stats.h), its requirement TRANS (verify/check_flight.h) and result.json
// block, the [transition] table's located errors, and the coordinated-turn leg in cruise
// (controller/path.h; issue 11). Each flight is 30 s of the full vehicle (~50 ms in Release).

#include <gtest/gtest.h>

#include <numbers>
#include <optional>
#include <string>

#include "common/errors.h"
#include "controller/status.h"
#include "model/control_plant.h"
#include "model/trim.h"
#include "reports/run_writer.h"
#include "tests/common/files.h"
#include "sim/scenario.h"
#include "sim/simulate.h"
#include "verify/check_flight.h"

namespace tricert::verify {
namespace {

using tricert::testing::kSourceDir;

const std::string kTransition = kSourceDir + "/scenarios/transition.toml";

/// The flight checked on its barriers and its transition (the budget and the attainability
/// check, tested elsewhere, are off: the verdict is decided by BLF and TRANS).
CheckedFlight Fly(const sim::Scenario& s, const std::string& gains = "",
                  std::optional<sim::Mode> mode = std::nullopt) {
  sim::RunOptions opt;
  opt.gains = gains;
  opt.mode = mode;
  CheckOptions c;
  c.integration_budget = false;
  c.attainability = false;
  c.require = RequirementFilter::Parse("BLF,TRANS");
  return CheckFlight(s, opt, c);
}

/// The shipped file with one line replaced (the test fails if the line is not there).
std::string WithLine(const std::string& from, const std::string& to) {
  const std::string text = testing::ReadTextWithLine(kTransition, from, to);
  EXPECT_FALSE(text.empty()) << from;
  return text;
}

void ExpectCompletedInsideEveryBarrier(const sim::Scenario& s, const CheckedFlight& f) {
  const sim::SimulationResult& r = f.result;
  ASSERT_TRUE(r.transition.has_value());
  const sim::TransitionSummary& t = *r.transition;
  // THEN it reaches full tilt, ends inside the cruise band, loses less altitude than the
  // scenario states, and every channel in charge stayed inside its barrier
  ASSERT_TRUE(t.full_tilt_s.has_value());
  EXPECT_GT(*t.full_tilt_s, *t.start_s);
  EXPECT_GE(t.final_airspeed_m_s, s.transition->cruise_airspeed_min_m_s);
  EXPECT_LE(t.final_airspeed_m_s, s.transition->cruise_airspeed_max_m_s);
  EXPECT_LT(t.max_drop_below_start_m, s.transition->max_altitude_loss_m);
  EXPECT_TRUE(t.completed);
  EXPECT_TRUE(r.integration_ok) << r.integration_message;
  for (int i = 0; i < r.num_channels; ++i) {
    EXPECT_FALSE(r.channels[i].first_violation_s.has_value()) << model::ChannelName(i);
    EXPECT_LT(r.channels[i].max_barrier_ratio, 1.0) << model::ChannelName(i);
    for (int p = 0; p < sim::kNumTransitionPhases; ++p) {
      if (t.max_barrier_ratio[p][i]) {
        EXPECT_LT(*t.max_barrier_ratio[p][i], 1.0) << model::ChannelName(i) << " " << p;
      }
    }
  }
  // AND the attitude and altitude channels were checked in fixed-wing flight; x was not
  for (int i : {model::kAltitude, model::kY, model::kRoll, model::kPitch, model::kYaw}) {
    EXPECT_TRUE(t.max_barrier_ratio[3][i].has_value()) << model::ChannelName(i);
  }
  EXPECT_FALSE(t.max_barrier_ratio[3][model::kX].has_value());
  ASSERT_TRUE(t.x_released_s.has_value());
  EXPECT_DOUBLE_EQ(*t.x_released_s, s.reference.start_s);
  EXPECT_EQ(f.verdict, Verdict::kPass);
}

TEST(TransitionTest, TransitionScenarioCompletes) {
  // GIVEN the shipped transition: hover at 30 m, 18 m/s commanded at 1 s, IAOBS, 100 Hz
  const sim::Scenario s = sim::LoadScenario(kTransition);
  // WHEN it is flown
  const CheckedFlight f = Fly(s);
  ExpectCompletedInsideEveryBarrier(s, f);
  // AND result.json carries the transition's numbers
  const auto j = reports::ResultJson(s, f);
  ASSERT_TRUE(j.contains("transition"));
  EXPECT_TRUE(j["transition"]["completed"].get<bool>());
  EXPECT_TRUE(j["transition"]["full_tilt_s"].is_number());
  EXPECT_TRUE(j["transition"]["altitude"]["max_drop_below_start_m"].is_number());
  EXPECT_TRUE(j["transition"]["phases"]["fixed_wing"]["max_barrier_ratio"]["pitch"].is_number());
  EXPECT_TRUE(j["transition"]["phases"]["fixed_wing"]["max_barrier_ratio"]["x"].is_null());
  EXPECT_TRUE(j["transition"]["saturation_after_start_s"]["elevon_at_limit"].is_number());
}

TEST(TransitionTest, TransitionScenarioCompletesInContinuousMode) {
  const sim::Scenario s = sim::LoadScenario(kTransition);
  ExpectCompletedInsideEveryBarrier(s, Fly(s, "", sim::Mode::kContinuous));
}

TEST(TransitionTest, CruiseEndsNearTheLevelTrim) {
  // GIVEN the shipped transition flown to its end
  const sim::Scenario s = sim::LoadScenario(kTransition);
  const sim::SimulationResult r = Fly(s).result;
  ASSERT_TRUE(r.transition.has_value());
  // THEN its final pitch is the level trim's at its final airspeed (model/trim.h: alpha =
  // theta in level flight) within 0.5 deg: the manager's known lift and the fixed-wing
  // pitch law hold the wing where the plant's own trim puts it
  model::LevelTrimRequest req;
  req.airspeed_m_s = r.transition->final_airspeed_m_s;
  const model::TrimResult trim = model::SolveLevelTrim(s.vehicle, req);
  ASSERT_TRUE(trim.converged) << trim.message;
  EXPECT_NEAR(r.transition->final_pitch_rad, trim.state[model::full_state::kTheta], 0.5 * 3.14159265 / 180);
}

TEST(TransitionTest, TransitionScenarioCompletesWithTheBsGains) {
  const sim::Scenario s = sim::LoadScenario(kTransition);
  ExpectCompletedInsideEveryBarrier(s, Fly(s, "BS"));
}

TEST(TransitionTest, AStatedBoundTheFlightExceedsFailsIt) {
  // GIVEN the same flight held to a 1 mm altitude loss
  const sim::Scenario s = sim::LoadScenarioFromString(WithLine("max_altitude_loss_m = 2.0", "max_altitude_loss_m = 0.001"),
                                            "transition_tight.toml");
  const CheckedFlight f = Fly(s);
  const sim::SimulationResult& r = f.result;
  // THEN the transition is not completed, and the verdict says why
  ASSERT_TRUE(r.transition.has_value());
  EXPECT_FALSE(r.transition->completed);
  EXPECT_EQ(f.verdict, Verdict::kFail);
  EXPECT_EQ(BarrierVerdict(f), Verdict::kPass);
  bool said = false;
  for (const auto& why : f.reasons) said = said || (why.rfind("TRANS fail", 0) == 0 && why.find("altitude loss") != std::string::npos);
  EXPECT_TRUE(said);
}

TEST(TransitionTest, WithoutTheKnownLiftTheAltitudeBarrierFails) {
  // GIVEN the same flight with the wing's lift and drag NOT known to the altitude law and
  // the observers (doc 01 s8, mechanism 1)
  const sim::Scenario s = sim::LoadScenarioFromString(
      WithLine("max_altitude_loss_m = 2.0", "known_aero = false\nmax_altitude_loss_m = 2.0"), "transition_unknown.toml");
  const CheckedFlight f = Fly(s);
  const sim::SimulationResult& r = f.result;
  // THEN the altitude barrier is crossed after full tilt and the transition does not complete
  ASSERT_TRUE(r.transition.has_value());
  ASSERT_TRUE(r.channels[model::kAltitude].first_violation_s.has_value());
  ASSERT_TRUE(r.transition->full_tilt_s.has_value());
  EXPECT_GT(*r.channels[model::kAltitude].first_violation_s, *r.transition->full_tilt_s);
  EXPECT_FALSE(r.transition->completed);
  EXPECT_EQ(f.verdict, Verdict::kFail);
}

TEST(TransitionTest, AHeadwindNeedsTheWindEstimate) {
  // GIVEN a 3 m/s headwind (flying north into wind from the north)
  const std::string windy = WithLine("[initial]", "[wind]\nnorth_m_s = -3.0\n\n[initial]");
  // WHEN the air-data system knows the wind THEN the transition completes at 18 m/s of air
  const sim::Scenario known = sim::LoadScenarioFromString(windy, "transition_headwind.toml");
  ExpectCompletedInsideEveryBarrier(known, Fly(known));
  // WHEN the manager's air data are the ground velocity THEN the ground speed settles below
  // the 16 m/s transition airspeed (the true airspeed is above it): no full tilt, a fail
  std::string text = windy;
  const std::string from = "max_altitude_loss_m = 2.0";
  text.replace(text.find(from), from.size(), "wind_known = false\n" + from);
  const CheckedFlight f = Fly(sim::LoadScenarioFromString(text, "transition_headwind_unknown.toml"));
  ASSERT_TRUE(f.result.transition.has_value());
  EXPECT_FALSE(f.result.transition->full_tilt_s.has_value());
  EXPECT_EQ(f.verdict, Verdict::kFail);
}

TEST(TransitionTest, TooShortAFlightDoesNotReachFullTilt) {
  // GIVEN the flight stopped at 5 s, before the transition airspeed
  std::string text = WithLine("duration_s = 30.0", "duration_s = 5.0");
  text.replace(text.find("steady_state_after_s = 10.0"), 27, "steady_state_after_s = 4.0");  // inside the flight
  const sim::Scenario s = sim::LoadScenarioFromString(text, "transition_5s.toml");
  const CheckedFlight f = Fly(s);
  ASSERT_TRUE(f.result.transition.has_value());
  EXPECT_FALSE(f.result.transition->full_tilt_s.has_value());
  EXPECT_FALSE(f.result.transition->completed);
  EXPECT_EQ(f.verdict, Verdict::kFail);
}

/// The summary's turn: reached the final leg on the final course, banked on the arc as a
/// coordinated turn does, stayed on the path.
void ExpectCoordinatedTurn(const sim::Scenario& s, const CheckedFlight& f) {
  ASSERT_TRUE(f.result.transition.has_value());
  const sim::TransitionSummary& t = *f.result.transition;
  ASSERT_TRUE(t.turn.has_value());
  const sim::TurnSummary& u = *t.turn;
  // THEN the vehicle went onto the arc after full tilt and reached the final leg
  ASSERT_TRUE(u.arc_start_s.has_value());
  ASSERT_TRUE(u.arc_end_s.has_value());
  EXPECT_GT(*u.arc_start_s, *t.full_tilt_s);
  // the arc at ~V took its length / V (18 m/s, 251 m: 14 s)
  const double arc_len = u.radius_m * std::abs(u.angle_rad);
  EXPECT_NEAR(*u.arc_end_s - *u.arc_start_s, arc_len / s.reference.airspeed_m_s, 1.5);
  // heading on the final course at the end within 0.1 deg
  EXPECT_LT(std::abs(u.final_yaw_error_rad), 0.1 * std::numbers::pi / 180);
  // mid-arc bank on the turn's side and steady: the coordinated atan(V^2/(gR)) = 11.7 deg
  // within 1.5 deg (measured 12.6: the observer cancels a residual 0.13 m/s^2 outward; with
  // the nose on the course instead of the sideslip-free heading it was 15.0), within 1 deg
  // of its own mean
  ASSERT_TRUE(u.mean_bank_rad.has_value());
  EXPECT_GT(*u.mean_bank_rad * u.coordinated_bank_rad, 0.0);
  EXPECT_NEAR(*u.mean_bank_rad, u.coordinated_bank_rad, 1.5 * std::numbers::pi / 180);
  EXPECT_LT(*u.max_bank_rad - *u.min_bank_rad, 1.0 * std::numbers::pi / 180);
  // and the cross-track error stayed under a quarter of its barrier from the arc on
  EXPECT_LT(u.max_cross_track_m, 0.25 * s.kb[model::kY]);
}

TEST(TransitionTest, CoordinatedTurnInCruiseReachesTheFinalCourse) {
  const sim::Scenario s = sim::LoadScenario(kTransition);
  ASSERT_NE(s.reference.turn_angle_rad, 0.0);
  // (the paper's set: the full-vehicle tuning, IAOBS, completes the turn inside every barrier
  // but its bank swings by 6-7 deg on the arc and it ends 0.4 deg off the course; see
  // ToolTunedSetFliesTheTurnLessSteadily)
  for (const auto mode : {sim::Mode::kSampled, sim::Mode::kContinuous}) {
    const CheckedFlight f = Fly(s, "IAOBS_PAPER", mode);
    ExpectCompletedInsideEveryBarrier(s, f);
    ExpectCoordinatedTurn(s, f);
  }
}

TEST(TransitionTest, ToolTunedSetFliesTheTurnLessSteadily) {
  // GIVEN the shipped transition with its default, the full-vehicle tuning (IAOBS), which
  // never flew a turn in its objective
  const sim::Scenario s = sim::LoadScenario(kTransition);
  for (const auto mode : {sim::Mode::kSampled, sim::Mode::kContinuous}) {
    const CheckedFlight f = Fly(s, "IAOBS", mode);
    // THEN it completes the transition and the turn inside every barrier, on the arc at the
    // coordinated bank on average, but its bank swings by more than the paper's set's 1 deg
    // (measured 6.1-6.9 deg) and it ends 0.38-0.41 deg off the final course (a finding: the
    // README's "What the shipped scenarios show")
    ExpectCompletedInsideEveryBarrier(s, f);
    const sim::TurnSummary& u = *f.result.transition->turn;
    ASSERT_TRUE(u.mean_bank_rad.has_value());
    EXPECT_NEAR(*u.mean_bank_rad, u.coordinated_bank_rad, 1.5 * std::numbers::pi / 180);
    EXPECT_GT(*u.max_bank_rad - *u.min_bank_rad, 1.0 * std::numbers::pi / 180);
    EXPECT_LT(u.max_cross_track_m, 0.25 * s.kb[model::kY]);
  }
}

TEST(TransitionTest, LeftTurnMirrorsTheRightTurn) {
  // GIVEN the same path turning left
  const sim::Scenario r = sim::LoadScenario(kTransition);
  const sim::Scenario l = sim::LoadScenarioFromString(WithLine("turn_angle_deg = 90.0", "turn_angle_deg = -90.0"), "l.toml");
  const CheckedFlight fr = Fly(r, "IAOBS_PAPER"), fl = Fly(l, "IAOBS_PAPER");
  ExpectCompletedInsideEveryBarrier(l, fl);
  ExpectCoordinatedTurn(l, fl);
  // THEN it ends on course -90 deg, having banked left by about as much as right
  const sim::TurnSummary& ur = *fr.result.transition->turn;
  const sim::TurnSummary& ul = *fl.result.transition->turn;
  EXPECT_NEAR(ul.final_course_rad, -std::numbers::pi / 2, 1e-15);
  EXPECT_LT(*ul.mean_bank_rad, 0.0);
  EXPECT_NEAR(-*ul.mean_bank_rad, *ur.mean_bank_rad, 0.5 * std::numbers::pi / 180);
  EXPECT_LT(fl.result.samples.back().x[4], -100.0);  // west of the start
}

TEST(TransitionTest, TurnTooTightForTheBankLimitIsRefused) {
  // GIVEN a 60 m radius: a coordinated bank of atan(18^2 / (9.8 60)) = 28.9 deg, past the
  // 23 deg attitude limit: refused before any flight, naming the field and the bound
  try {
    sim::LoadScenarioFromString(WithLine("turn_radius_m = 160.0", "turn_radius_m = 60.0"), "t.toml");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("reference.turn_radius_m = 60"), std::string::npos) << m;
    EXPECT_NE(m.find("attitude_limit"), std::string::npos) << m;
  }
  // A turn needs all four fields; an entry as long as the arc is refused; a turn on a
  // hover reference is refused (it has no path).
  EXPECT_THROW(sim::LoadScenarioFromString(WithLine("turn_entry_m = 36.0", ""), "t.toml"), ConfigError);
  EXPECT_THROW(sim::LoadScenarioFromString(WithLine("turn_entry_m = 36.0", "turn_entry_m = 300.0"), "t.toml"), ConfigError);
  EXPECT_THROW(sim::LoadScenarioFromString(WithLine("turn_angle_deg = 90.0", "turn_angle_deg = 200.0"), "t.toml"), ConfigError);
  sim::Scenario hover = sim::LoadScenario(kSourceDir + "/scenarios/paper_case1_full_hover.toml");
  hover.reference.turn_angle_rad = 0.5;
  try {
    sim::ValidateOrThrow(hover);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("reference.turn_angle_rad"), std::string::npos) << e.what();
  }
}

TEST(TransitionTest, TransitionTableErrorsAreLocated) {
  // A tilt beyond fixed-wing: file:line:column, the dotted field, the value, the range.
  try {
    sim::LoadScenarioFromString(WithLine("transition_tilt_deg = 40.0", "transition_tilt_deg = 95.0"), "t.toml");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("t.toml:"), std::string::npos) << m;
    EXPECT_NE(m.find("transition.transition_tilt_deg = 95"), std::string::npos) << m;
    EXPECT_NE(m.find("expected"), std::string::npos) << m;
  }
  // A cruise airspeed below the transition airspeed.
  EXPECT_THROW(sim::LoadScenarioFromString(WithLine("airspeed_m_s = 18.0", "airspeed_m_s = 15.5"), "t.toml"), ConfigError);
  // A misspelt field.
  EXPECT_THROW(sim::LoadScenarioFromString(WithLine("p2_duration_s = 0.5", "p2_duration = 0.5"), "t.toml"), ConfigError);
  // The transition needs the full vehicle.
  EXPECT_THROW(sim::LoadScenarioFromString(WithLine("plant = \"full\"", "plant = \"cascade\""), "t.toml"), ConfigError);
  // The PID baseline has no transition.
  const sim::Scenario s = sim::LoadScenario(kTransition);
  sim::RunOptions opt;
  opt.gains = "PID";
  EXPECT_THROW(sim::Simulate(s, opt), ConfigError);
}

}  // namespace
}  // namespace tricert::verify
