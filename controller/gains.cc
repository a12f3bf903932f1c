#include "controller/gains.h"

#include <numbers>
#include <string>

#include "controller/blf_controller.h"
#include "controller/pid_controller.h"
#include "model/control_plant.h"


#include "common/config_reader.h"
#include "common/errors.h"

namespace tricert::controller {

namespace {
void Check(double v, const Range& r, std::string_view where, const std::string& field) {
  if (!r.Contains(v)) {
    throw ConfigError(std::string(where) + "." + field + " = " + FormatNumber(v) +
                      ": expected a number in " + r.ToString());
  }
}
void Check3(const std::array<double, 3>& v, const Range& r, std::string_view where,
            const std::string& field) {
  for (int i = 0; i < 3; ++i) Check(v[i], r, where, field + "[" + std::to_string(i) + "]");
}
}  // namespace

void ValidateOrThrow(const ChannelGains& g, std::string_view where) {
  Check(g.c_a, Range::Positive(), where, "c_a");
  Check(g.c_b, Range::Positive(), where, "c_b");
  Check(g.l, Range::NonNegative(), where, "l");
  Check(g.tau_s, Range::Positive(), where, "tau_s");
}

void ValidateOrThrow(const ControllerConfig& c, std::string_view where) {
  for (int i = 0; i < 6; ++i) {
    const std::string ch = std::string(where) + ".channel." + model::ChannelName(i);
    ValidateOrThrow(c.channels[i].gains, ch);
    Check(c.channels[i].kb, Range::Positive(), ch, "kb");
    Check(c.channels[i].a, Range::Any(), ch, "a");
    Check(c.channels[i].barrier_clamp_fraction, Range::Open(0, 1), ch, "barrier_clamp_fraction");
  }
  Check(c.mass_kg, Range::Positive(), where, "mass_kg");
  Check(c.gravity_m_s2, Range::Positive(), where, "gravity_m_s2");
  for (int i = 0; i < 3; ++i) {
    Check(c.inertia_kg_m2[i], Range::Positive(), where, "inertia_kg_m2[" + std::to_string(i) + "]");
    Check(c.moment_limit_Nm[i], Range::Positive(), where, "moment_limit_Nm[" + std::to_string(i) + "]");
  }
  Check(c.attitude_limit_rad, Range::Open(0, std::numbers::pi / 2), where, "attitude_limit_rad");
  Check(c.command_filter_wn_rad_s, Range::Positive(), where, "command_filter_wn_rad_s");
  Check(c.command_filter_zeta, Range::Positive(), where, "command_filter_zeta");
  Check(c.thrust_min_N, Range::NonNegative(), where, "thrust_min_N");
  Check(c.thrust_max_N, Range::Open(c.thrust_min_N, 1e308), where, "thrust_max_N");
  Check(c.tilt_cos_guard, Range::LeftOpen(0, 1), where, "tilt_cos_guard");
  Check(c.thrust_floor_fraction, Range::LeftOpen(0, 1), where, "thrust_floor_fraction");
}

void ValidateOrThrow(const PidGains& p, std::string_view where, double gravity_m_s2) {
  const Range pos = Range::Positive(), nonneg = Range::NonNegative();
  Check(p.pos_p_xy, pos, where, "pos_p_xy");
  Check(p.pos_p_z, pos, where, "pos_p_z");
  Check(p.vel_max_xy_m_s, pos, where, "vel_max_xy_m_s");
  Check(p.vel_max_up_m_s, pos, where, "vel_max_up_m_s");
  Check(p.vel_max_down_m_s, pos, where, "vel_max_down_m_s");
  Check(p.vel_p_xy, pos, where, "vel_p_xy");
  Check(p.vel_i_xy, nonneg, where, "vel_i_xy");
  Check(p.vel_d_xy, nonneg, where, "vel_d_xy");
  Check(p.vel_p_z, pos, where, "vel_p_z");
  Check(p.vel_i_z, nonneg, where, "vel_i_z");
  Check(p.vel_d_z, nonneg, where, "vel_d_z");
  Check(p.vel_d_filter_tau_s, pos, where, "vel_d_filter_tau_s");
  Check(p.vel_integrator_limit_m_s2, nonneg, where, "vel_integrator_limit_m_s2");
  Check(p.accel_max_xy_m_s2, pos, where, "accel_max_xy_m_s2");
  Check(p.accel_max_up_m_s2, pos, where, "accel_max_up_m_s2");
  Check(p.accel_max_down_m_s2, Range::Open(0.0, gravity_m_s2), where, "accel_max_down_m_s2");
  Check(p.accel_ff_gain, Range::Closed(0.0, 1.0), where, "accel_ff_gain");
  Check(p.accel_ff_tau_s, pos, where, "accel_ff_tau_s");
  Check3(p.att_p, pos, where, "att_p");
  Check3(p.rate_max_rad_s, pos, where, "rate_max_rad_s");
  Check3(p.rate_p, pos, where, "rate_p");
  Check3(p.rate_i, nonneg, where, "rate_i");
  Check3(p.rate_d, nonneg, where, "rate_d");
  Check(p.rate_d_filter_tau_s, pos, where, "rate_d_filter_tau_s");
  Check3(p.rate_integrator_limit_rad_s2, nonneg, where, "rate_integrator_limit_rad_s2");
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
