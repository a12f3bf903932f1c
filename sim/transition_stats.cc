#include "sim/transition_stats.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/config_reader.h"
#include "controller/allocation.h"
#include "controller/status.h"
#include "model/control_plant.h"
#include "sim/scenario.h"
#include "sim/simulate.h"

namespace tricert::sim {

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

int PhaseOf(std::uint32_t status, bool after_back) {
  if (status & controller::kBackTransition) return kBackPhase;
  if (status & controller::kFixedWing) return 3;
  if (status & controller::kTransitionP2) return 2;
  if (status & controller::kTransitionP1) return 1;
  return after_back ? kHoverAfterBackPhase : 0;
}

/// The back-transition's conditions: handed back within the stated time, the tilt back at
/// 0 and the airspeed below the blend airspeed at the end.
void FinishBack(const TransitionSummary& t, std::vector<std::string>* why) {
  const TransitionSummary::Back& b = *t.back;
  if (!b.handed_back_s) {
    why->push_back("the back-transition started at t = " + FormatMeasured(*b.start_s, 4) +
                   " s never handed x back to the position loop");
  } else if (*b.duration_s > b.duration_bound_s) {
    why->push_back("the back-transition took " + FormatMeasured(*b.duration_s, 4) + " s, above the stated bound " +
                   FormatNumber(b.duration_bound_s) + " s");
  }
  if (std::abs(t.final_tilt_rad) > 1e-3) {
    why->push_back("final tilt command " + FormatMeasured(t.final_tilt_rad * kRadToDeg, 3) + " deg, not back at 0");
  }
  if (!(t.final_airspeed_m_s < b.blend_airspeed_m_s)) {
    why->push_back("final airspeed " + FormatMeasured(t.final_airspeed_m_s, 4) + " m/s not below the blend airspeed " +
                   FormatNumber(b.blend_airspeed_m_s) + " m/s");
  }
}

}  // namespace

const char* TransitionPhaseName(int phase) {
  static const char* kNames[kNumTransitionPhases] = {"hover",      "p1_accelerate",   "p2_tilt_up",
                                                     "fixed_wing", "back_transition", "hover_after_back"};
  return phase >= 0 && phase < kNumTransitionPhases ? kNames[phase] : "?";
}

TransitionMonitor::TransitionMonitor(const Scenario& s) : s_(s), path_(s.reference.Path()) {
  sum_.altitude_loss_bound_m = s.transition->max_altitude_loss_m;
  sum_.cruise_airspeed_min_m_s = s.transition->cruise_airspeed_min_m_s;
  sum_.cruise_airspeed_max_m_s = s.transition->cruise_airspeed_max_m_s;
  if (s.reference.turn_angle_rad != 0.0) {
    TurnSummary turn;
    turn.angle_rad = s.reference.turn_angle_rad;
    turn.radius_m = s.reference.turn_radius_m;
    const double v = s.reference.airspeed_m_s;
    turn.coordinated_bank_rad =
        std::copysign(std::atan(v * v / (s.vehicle.gravity_m_s2 * turn.radius_m)), turn.angle_rad);
    turn.final_course_rad = s.reference.yaw_rad + turn.angle_rad;
    sum_.turn = turn;
  }
  if (s.reference.back_start_s) {
    sum_.back.emplace();
    sum_.back->commanded_s = *s.reference.back_start_s;
    sum_.back->duration_bound_s = s.transition->max_back_transition_s;
    sum_.back->blend_airspeed_m_s = s.transition->config.blend_airspeed_m_s;
  }
}

void TransitionMonitor::Add(const Sample& smp, double dt) {
  if (first_) {
    sum_.start_altitude_m = smp.x[0];
    sum_.commanded_altitude_m = smp.ref[0];
    first_ = false;
  }
  auto& b = sum_.back;
  const int phase = PhaseOf(smp.status, b && b->start_s);
  const double t = smp.t;
  const double h = smp.x[0];
  if (b) {
    if (phase == kBackPhase && !b->start_s) {
      b->start_s = t;
      b->start_altitude_m = h;
      b->airspeed_at_start_m_s = sum_.final_airspeed_m_s;  // the previous sample's
    }
    if (phase == kBackPhase && !b->tilt_back_s && std::abs(smp.collective_tilt_rad) <= 1e-3) b->tilt_back_s = t;
    if (phase == kHoverAfterBackPhase && !b->handed_back_s) {
      b->handed_back_s = t;
      b->duration_s = t - *b->start_s;
    }
    if (b->start_s) b->max_drop_below_start_m = std::max(b->max_drop_below_start_m, b->start_altitude_m - h);
    b->final_ground_speed_m_s = std::sqrt(smp.x[1] * smp.x[1] + smp.x[3] * smp.x[3] + smp.x[5] * smp.x[5]);
    b->final_x_hold_error_m = smp.e1_true[model::kX];
  }
  if (auto& u = sum_.turn) {
    const auto p = controller::ClosestPathPoint(path_, smp.x[2], smp.x[4]);
    const double arc_s = p.s - s_.reference.turn_at_m;  // along the arc from its start
    const double arc_len = u->radius_m * std::abs(u->angle_rad);
    if (arc_s > 0 && !u->arc_start_s) u->arc_start_s = t;
    if (arc_s > arc_len && !u->arc_end_s) u->arc_end_s = t;
    if (u->arc_start_s) u->max_cross_track_m = std::max(u->max_cross_track_m, std::abs(p.e));
    if (arc_s > 0.25 * arc_len && arc_s < 0.75 * arc_len) {
      const double phi = smp.x[6];
      bank_sum_ += phi;
      ++bank_n_;
      u->mean_bank_rad = bank_sum_ / bank_n_;
      u->min_bank_rad = std::min(u->min_bank_rad.value_or(phi), phi);
      u->max_bank_rad = std::max(u->max_bank_rad.value_or(phi), phi);
    }
    u->final_yaw_error_rad = smp.x[10] - u->final_course_rad;
  }
  sum_.phase_duration_s[phase] += dt;
  if (phase >= 1 && !sum_.start_s) sum_.start_s = t;
  if (phase >= 2 && !sum_.p2_s) sum_.p2_s = t;
  if (phase == 3 && !sum_.full_tilt_s) sum_.full_tilt_s = t;
  sum_.max_drop_below_start_m = std::max(sum_.max_drop_below_start_m, sum_.start_altitude_m - h);
  sum_.max_drop_below_command_m = std::max(sum_.max_drop_below_command_m, smp.ref[0] - h);
  sum_.max_rise_above_command_m = std::max(sum_.max_rise_above_command_m, h - smp.ref[0]);
  sum_.final_airspeed_m_s = smp.airspeed_m_s;
  sum_.max_airspeed_m_s = std::max(sum_.max_airspeed_m_s, smp.airspeed_m_s);
  if (phase == 3) {
    sum_.min_airspeed_after_full_tilt_m_s =
        std::min(sum_.min_airspeed_after_full_tilt_m_s.value_or(HUGE_VAL), smp.airspeed_m_s);
  }
  sum_.final_tilt_rad = smp.collective_tilt_rad;
  sum_.final_pitch_rad = smp.x[8];
  for (int i = 0; i < s_.NumChannels(); ++i) {
    if (smp.released_mask & (1u << i)) {
      if (i == model::kX && !sum_.x_released_s) sum_.x_released_s = t;
      continue;
    }
    const double r = std::isfinite(smp.e1_true[i]) ? std::abs(smp.e1_true[i]) / s_.kb[i] : HUGE_VAL;
    auto& slot = sum_.max_barrier_ratio[phase][i];
    slot = std::max(slot.value_or(0.0), r);
  }
  if (phase >= 1) {
    const std::uint32_t a = smp.allocation_status;
    if (a & controller::kAllocationShortfall) sum_.allocation_short_s += dt;
    if (a & controller::kElevonAtLimit) sum_.elevon_at_limit_s += dt;
    if (a & controller::kRotorAtMax) sum_.rotor_at_max_s += dt;
    if (a & controller::kTiltDiffAtLimit) sum_.tilt_diff_at_limit_s += dt;
    if (smp.status & controller::kMomentSaturated) sum_.moment_saturated_s += dt;
  }
}

TransitionSummary TransitionMonitor::Finish(double t_end, double duration_s) const {
  TransitionSummary t = sum_;
  auto& why = t.not_completed;
  if (t_end < duration_s - 1e-9) why.push_back("the flight ended at t = " + FormatMeasured(t_end, 4) + " s of " +
                                               FormatNumber(duration_s) + " s");
  if (!t.full_tilt_s) {
    why.push_back("the commanded tilt never reached fixed-wing (final " + FormatMeasured(t.final_tilt_rad * kRadToDeg, 3) +
                  " deg)");
  }
  // The cruise: at the end of the flight, or the last sample before the back-transition.
  const double cruise = t.back ? t.back->airspeed_at_start_m_s : t.final_airspeed_m_s;
  if (t.back && !t.back->start_s) {
    why.push_back("the back-transition commanded at t = " + FormatNumber(t.back->commanded_s) + " s never started");
  } else if (cruise < t.cruise_airspeed_min_m_s || cruise > t.cruise_airspeed_max_m_s) {
    why.push_back(std::string(t.back ? "airspeed at the back-transition's start " : "final airspeed ") +
                  FormatMeasured(cruise, 4) + " m/s outside the cruise band [" + FormatNumber(t.cruise_airspeed_min_m_s) +
                  ", " + FormatNumber(t.cruise_airspeed_max_m_s) + "] m/s");
  }
  if (t.back && t.back->start_s) FinishBack(t, &why);
  if (t.turn && !t.turn->arc_end_s) {
    why.push_back(t.turn->arc_start_s ? "the turn never reached its final leg (on the arc from t = " +
                                            FormatMeasured(*t.turn->arc_start_s, 4) + " s)"
                                      : std::string("the turn never started"));
  }
  if (t.max_drop_below_start_m > t.altitude_loss_bound_m) {
    why.push_back("altitude loss " + FormatMeasured(t.max_drop_below_start_m, 3) + " m above the stated bound " +
                  FormatNumber(t.altitude_loss_bound_m) + " m");
  }
  t.completed = why.empty();
  return t;
}

}  // namespace tricert::sim
