#include "verify/transition_report.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/config_reader.h"
#include "controller/allocation.h"
#include "controller/status.h"
#include "model/control_plant.h"
#include "verify/scenario.h"
#include "verify/simulate.h"

namespace tricert::verify {

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

int PhaseOf(std::uint32_t status) {
  if (status & controller::kFixedWing) return 3;
  if (status & controller::kTransitionP2) return 2;
  if (status & controller::kTransitionP1) return 1;
  return 0;
}

std::string Opt(const std::optional<double>& v, int digits = 4) {
  return v ? FormatMeasured(*v, digits) : std::string("never");
}

}  // namespace

const char* TransitionPhaseName(int phase) {
  static const char* kNames[kNumTransitionPhases] = {"hover", "p1_accelerate", "p2_tilt_up", "fixed_wing"};
  return phase >= 0 && phase < kNumTransitionPhases ? kNames[phase] : "?";
}

TransitionMonitor::TransitionMonitor(const Scenario& s) : s_(s) {
  sum_.altitude_loss_bound_m = s.transition->max_altitude_loss_m;
  sum_.cruise_airspeed_min_m_s = s.transition->cruise_airspeed_min_m_s;
  sum_.cruise_airspeed_max_m_s = s.transition->cruise_airspeed_max_m_s;
}

void TransitionMonitor::Add(const Sample& smp, double dt) {
  if (first_) {
    sum_.start_altitude_m = smp.x[0];
    sum_.commanded_altitude_m = smp.ref[0];
    first_ = false;
  }
  const int phase = PhaseOf(smp.status);
  const double t = smp.t;
  sum_.phase_duration_s[phase] += dt;
  if (phase >= 1 && !sum_.start_s) sum_.start_s = t;
  if (phase >= 2 && !sum_.p2_s) sum_.p2_s = t;
  if (phase == 3 && !sum_.full_tilt_s) sum_.full_tilt_s = t;
  const double h = smp.x[0];
  sum_.max_drop_below_start_m = std::max(sum_.max_drop_below_start_m, sum_.start_altitude_m - h);
  sum_.max_drop_below_command_m = std::max(sum_.max_drop_below_command_m, smp.ref[0] - h);
  sum_.max_rise_above_command_m = std::max(sum_.max_rise_above_command_m, h - smp.ref[0]);
  sum_.final_airspeed_m_s = smp.airspeed_m_s;
  sum_.max_airspeed_m_s = std::max(sum_.max_airspeed_m_s, smp.airspeed_m_s);
  if (sum_.full_tilt_s) {
    sum_.min_airspeed_after_full_tilt_m_s =
        std::min(sum_.min_airspeed_after_full_tilt_m_s.value_or(HUGE_VAL), smp.airspeed_m_s);
  }
  sum_.final_tilt_rad = smp.collective_tilt_rad;
  sum_.final_pitch_rad = smp.x[8];
  for (int i = 0; i < s_.NumChannels(); ++i) {
    if (smp.status & (controller::kChannelReleased << i)) {
      if (i == model::kX && !sum_.x_released_s) sum_.x_released_s = t;
      continue;
    }
    const double r = std::isfinite(smp.e1_true[i]) ? std::abs(smp.e1_true[i]) / s_.kb[i] : HUGE_VAL;
    auto& slot = sum_.max_barrier_ratio[phase][i];
    slot = std::max(slot.value_or(0.0), r);
  }
  if (phase >= 1) {
    constexpr std::uint32_t kShort = controller::kThrustReduced | controller::kThrustRaised |
                                     controller::kYawReduced | controller::kRollPitchReduced;
    const std::uint32_t a = smp.allocation_status;
    if (a & kShort) sum_.allocation_short_s += dt;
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
  if (t.final_airspeed_m_s < t.cruise_airspeed_min_m_s || t.final_airspeed_m_s > t.cruise_airspeed_max_m_s) {
    why.push_back("final airspeed " + FormatMeasured(t.final_airspeed_m_s, 4) + " m/s outside the cruise band [" +
                  FormatNumber(t.cruise_airspeed_min_m_s) + ", " + FormatNumber(t.cruise_airspeed_max_m_s) + "] m/s");
  }
  if (t.max_drop_below_start_m > t.altitude_loss_bound_m) {
    why.push_back("altitude loss " + FormatMeasured(t.max_drop_below_start_m, 3) + " m above the stated bound " +
                  FormatNumber(t.altitude_loss_bound_m) + " m");
  }
  t.completed = why.empty();
  return t;
}

std::vector<std::string> TransitionLines(const TransitionSummary& t) {
  std::vector<std::string> out;
  out.push_back("transition " + std::string(t.completed ? "completed" : "NOT completed") + ": started at t = " +
                Opt(t.start_s) + " s, transition airspeed at t = " + Opt(t.p2_s) + " s, full tilt at t = " +
                Opt(t.full_tilt_s) + " s; final airspeed " + FormatMeasured(t.final_airspeed_m_s, 4) +
                " m/s at pitch " + FormatMeasured(t.final_pitch_rad * kRadToDeg, 3) + " deg (band " + FormatNumber(t.cruise_airspeed_min_m_s) + "-" + FormatNumber(t.cruise_airspeed_max_m_s) +
                "), min after full tilt " +
                (t.min_airspeed_after_full_tilt_m_s ? FormatMeasured(*t.min_airspeed_after_full_tilt_m_s, 4) : "-") +
                " m/s");
  out.push_back("altitude loss " + FormatMeasured(t.max_drop_below_start_m, 3) + " m below the start altitude (bound " +
                FormatNumber(t.altitude_loss_bound_m) + " m), " + FormatMeasured(t.max_drop_below_command_m, 3) +
                " m below the command, " + FormatMeasured(t.max_rise_above_command_m, 3) + " m above it");
  std::string bar = "max |e1|/kb by phase:";
  for (int p = 0; p < kNumTransitionPhases; ++p) {
    if (t.phase_duration_s[p] <= 0) continue;
    bar += std::string(" ") + TransitionPhaseName(p) + " (" + FormatMeasured(t.phase_duration_s[p], 3) + " s)";
    for (int i = 0; i < 6; ++i) {
      if (t.max_barrier_ratio[p][i]) {
        bar += std::string(" ") + model::ChannelName(i) + " " + FormatMeasured(*t.max_barrier_ratio[p][i], 3);
      }
    }
    bar += ";";
  }
  out.push_back(bar);
  out.push_back("from the transition start: allocation short " + FormatMeasured(t.allocation_short_s, 3) +
                " s, elevon at its limit " + FormatMeasured(t.elevon_at_limit_s, 3) + " s, rotor at max " +
                FormatMeasured(t.rotor_at_max_s, 3) + " s, differential tilt at its limit " +
                FormatMeasured(t.tilt_diff_at_limit_s, 3) + " s, moment clamp " +
                FormatMeasured(t.moment_saturated_s, 3) + " s");
  if (t.x_released_s) {
    out.push_back("x released to the airspeed loop at t = " + FormatMeasured(*t.x_released_s, 4) +
                  " s: its barrier is checked until then");
  }
  for (const auto& w : t.not_completed) out.push_back("transition not completed: " + w);
  return out;
}

void ApplyTransitionVerdict(SimulationResult* r) {
  if (!r->transition) return;
  for (const auto& line : TransitionLines(*r->transition)) r->reasons.push_back(line);
  if (!r->transition->completed && r->verdict == "pass") r->verdict = "fail";
}

nlohmann::ordered_json TransitionJson(const TransitionSummary& t) {
  using json = nlohmann::ordered_json;
  const auto opt = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  json phases = json::object();
  for (int p = 0; p < kNumTransitionPhases; ++p) {
    json ch = json::object();
    for (int i = 0; i < 6; ++i) ch[model::ChannelName(i)] = opt(t.max_barrier_ratio[p][i]);
    phases[TransitionPhaseName(p)] = {{"duration_s", t.phase_duration_s[p]}, {"max_barrier_ratio", ch}};
  }
  return {{"completed", t.completed},
          {"not_completed", t.not_completed},
          {"start_s", opt(t.start_s)},
          {"transition_airspeed_reached_s", opt(t.p2_s)},
          {"full_tilt_s", opt(t.full_tilt_s)},
          {"final_tilt_deg", t.final_tilt_rad * kRadToDeg},
          {"final_pitch_deg", t.final_pitch_rad * kRadToDeg},
          {"final_airspeed_m_s", t.final_airspeed_m_s},
          {"max_airspeed_m_s", t.max_airspeed_m_s},
          {"min_airspeed_after_full_tilt_m_s", opt(t.min_airspeed_after_full_tilt_m_s)},
          {"cruise_airspeed_band_m_s", {t.cruise_airspeed_min_m_s, t.cruise_airspeed_max_m_s}},
          {"altitude", {{"start_m", t.start_altitude_m},
                        {"commanded_m", t.commanded_altitude_m},
                        {"max_drop_below_start_m", t.max_drop_below_start_m},
                        {"max_drop_below_command_m", t.max_drop_below_command_m},
                        {"max_rise_above_command_m", t.max_rise_above_command_m},
                        {"stated_bound_m", t.altitude_loss_bound_m}}},
          {"x_released_s", opt(t.x_released_s)},
          {"phases", phases},
          {"saturation_after_start_s", {{"allocation_short", t.allocation_short_s},
                                        {"elevon_at_limit", t.elevon_at_limit_s},
                                        {"rotor_at_max", t.rotor_at_max_s},
                                        {"tilt_diff_at_limit", t.tilt_diff_at_limit_s},
                                        {"moment_clamp", t.moment_saturated_s}}}};
}

}  // namespace tricert::verify
