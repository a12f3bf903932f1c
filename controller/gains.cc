#include "controller/gains.h"

#include <numbers>
#include <string>

#include "common/validate.h"
#include "controller/allocation.h"
#include "controller/blf_controller.h"
#include "controller/pid_controller.h"
#include "model/control_plant.h"

// The host-side validations of the controller's config structs (doc 00 "One Validate()
// per config struct"), written with the one helper of common/validate.h.

namespace tricert::controller {

namespace {
constexpr const char* kAxes[3] = {"roll", "pitch", "yaw"};
constexpr const char* kXyz[3] = {"x", "y", "z"};

void CheckAxes(std::string_view where, const std::string& field, const std::array<double, 3>& v,
               const Range& r, std::string_view unit, const char* const (&names)[3] = kAxes) {
  for (int i = 0; i < 3; ++i) Check(where, field + "." + names[i], v[i], r, unit);
}
}  // namespace

void ValidateOrThrow(const ChannelGains& g, std::string_view where) {
  // Up to 1e6 1/s: a time constant of a microsecond, 10^4 times faster than the 100 Hz
  // loop; beyond it the continuous loop only grows stiff (c_a = 1e12 kept CVODE busy for
  // minutes) and no sampled controller could follow.
  Check(where, "c_a", g.c_a, Range::LeftOpen(0, 1e6), "1/s");
  Check(where, "c_b", g.c_b, Range::LeftOpen(0, 1e6), "1/s");
  // l > 0: with l = 0 there is no observer (dtilde' = d'; doc 08 "observer gain, > 0").
  Check(where, "l", g.l, Range::Positive(), "1/s");
  Check(where, "tau_s", g.tau_s, Range::Positive(), "s");
}

void ValidateOrThrow(const ControllerConfig& c, std::string_view where) {
  for (int i = 0; i < 6; ++i) {
    const std::string ch = JoinPath(where, std::string("channel.") + model::ChannelName(i));
    ValidateOrThrow(c.channels[i].gains, ch);
    Check(ch, "kb", c.channels[i].kb, Range::Positive(), i < model::kRoll ? "m" : "rad");
    Check(ch, "a", c.channels[i].a, Range::Any(), "1/s");
    Check(ch, "barrier_clamp_fraction", c.channels[i].barrier_clamp_fraction, Range::Open(0, 1));
  }
  Check(where, "mass_kg", c.mass_kg, Range::Positive(), "kg");
  Check(where, "gravity_m_s2", c.gravity_m_s2, Range::Positive(), "m/s^2");
  CheckAxes(where, "inertia_kg_m2", c.inertia_kg_m2, Range::Positive(), "kg m^2", kXyz);
  CheckAxes(where, "moment_limit_Nm", c.moment_limit_Nm, Range::Positive(), "N m");
  Check(where, "attitude_limit_rad", c.attitude_limit_rad, Range::Open(0, std::numbers::pi / 2), "rad");
  Check(where, "command_filter_wn_rad_s", c.command_filter_wn_rad_s, Range::Positive(), "rad/s");
  Check(where, "command_filter_zeta", c.command_filter_zeta, Range::Positive());
  Check(where, "thrust_min_N", c.thrust_min_N, Range::NonNegative(), "N");
  Check(where, "thrust_max_N", c.thrust_max_N, Range::Above(c.thrust_min_N), "N", "thrust_min_N");
  Check(where, "tilt_cos_guard", c.tilt_cos_guard, Range::LeftOpen(0, 1));
  Check(where, "thrust_floor_fraction", c.thrust_floor_fraction, Range::LeftOpen(0, 1));
}

void ValidateOrThrow(const PidGains& p, std::string_view where, double gravity_m_s2) {
  const Range pos = Range::Positive(), nonneg = Range::NonNegative();
  Check(where, "pos_p_xy", p.pos_p_xy, pos, "1/s");
  Check(where, "pos_p_z", p.pos_p_z, pos, "1/s");
  Check(where, "vel_max_xy_m_s", p.vel_max_xy_m_s, pos, "m/s");
  Check(where, "vel_max_up_m_s", p.vel_max_up_m_s, pos, "m/s");
  Check(where, "vel_max_down_m_s", p.vel_max_down_m_s, pos, "m/s");
  Check(where, "vel_p_xy", p.vel_p_xy, pos, "1/s");
  Check(where, "vel_i_xy", p.vel_i_xy, nonneg, "1/s^2");
  Check(where, "vel_d_xy", p.vel_d_xy, nonneg);
  Check(where, "vel_p_z", p.vel_p_z, pos, "1/s");
  Check(where, "vel_i_z", p.vel_i_z, nonneg, "1/s^2");
  Check(where, "vel_d_z", p.vel_d_z, nonneg);
  Check(where, "vel_d_filter_tau_s", p.vel_d_filter_tau_s, pos, "s");
  Check(where, "vel_integrator_limit_m_s2", p.vel_integrator_limit_m_s2, nonneg, "m/s^2");
  Check(where, "accel_max_xy_m_s2", p.accel_max_xy_m_s2, pos, "m/s^2");
  Check(where, "accel_max_up_m_s2", p.accel_max_up_m_s2, pos, "m/s^2");
  Check(where, "accel_max_down_m_s2", p.accel_max_down_m_s2, Range::Open(0.0, gravity_m_s2), "m/s^2",
        "gravity_m_s2");
  Check(where, "accel_ff_gain", p.accel_ff_gain, Range::Closed(0.0, 1.0));
  Check(where, "accel_ff_tau_s", p.accel_ff_tau_s, pos, "s");
  CheckAxes(where, "att_p", p.att_p, pos, "1/s");
  CheckAxes(where, "rate_max_rad_s", p.rate_max_rad_s, pos, "rad/s");
  CheckAxes(where, "rate_p", p.rate_p, pos, "1/s");
  CheckAxes(where, "rate_i", p.rate_i, nonneg, "1/s^2");
  CheckAxes(where, "rate_d", p.rate_d, nonneg, "");
  Check(where, "rate_d_filter_tau_s", p.rate_d_filter_tau_s, pos, "s");
  CheckAxes(where, "rate_integrator_limit_rad_s2", p.rate_integrator_limit_rad_s2, nonneg, "rad/s^2");
}

void ValidateOrThrow(const AllocationConfig& config, std::string_view where) {
  ThrowIfIssue(CheckAllocationConfig(config), where);
}

GainAnalysis AnalyzeGains(const ChannelGains& g) {
  GainAnalysis a;
  a.term_c_a = g.c_a;
  a.term_c_b = g.c_b - 0.5;
  a.term_l = g.l - 1.0;
  a.term_tau = 1.0 / (2.0 * g.tau_s) - 0.25;
  a.rho = a.term_c_a;
  a.binding = "c_a";
  if (a.term_c_b < a.rho) a.rho = a.term_c_b, a.binding = "c_b - 1/2";
  if (a.term_l < a.rho) a.rho = a.term_l, a.binding = "l - 1";
  if (a.term_tau < a.rho) a.rho = a.term_tau, a.binding = "1/(2 tau) - 1/4";
  return a;
}

}  // namespace tricert::controller
