#include "model/full_plant.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tricert::model {

namespace fs = full_state;

namespace {

Vec3 Cross(const Vec3& a, const Vec3& b) noexcept {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
void AddTo(Vec3* acc, const Vec3& v, double scale = 1.0) noexcept {
  for (int i = 0; i < 3; ++i) (*acc)[i] += scale * v[i];
}

/// First-order servo with range and rate limits (doc01 s3).
double ServoRate(double position, double command, double lo, double hi, double tau,
                 double rate_limit) noexcept {
  const double target = std::clamp(command, lo, hi);
  return std::clamp((target - position) / tau, -rate_limit, rate_limit);
}

constexpr double kHalfPi = std::numbers::pi / 2;

}  // namespace

Vec3 RotorPosition(const VehicleParams& p, int rotor) {
  const double half = 0.5 * p.front_rotor_spacing_m;
  switch (rotor) {
    case 0: return {p.front_rotor_offset_m, -half, 0.0};
    case 1: return {p.front_rotor_offset_m, +half, 0.0};
    default: return {-p.rear_rotor_offset_m, 0.0, 0.0};
  }
}

Vec3 RotorThrustDirection(const VehicleParams& p, int rotor, double tilt_rad) {
  if (rotor < 2) return {std::sin(tilt_rad), 0.0, -std::cos(tilt_rad)};
  const double s = std::sin(p.rear_cant_rad), c = std::cos(p.rear_cant_rad);
  return p.rear_cant_plane == RearCantPlane::kYZ ? Vec3{0.0, s, -c} : Vec3{s, 0.0, -c};
}

Wrench CalcRotorWrench(const VehicleParams& p, const ActuatorCommand& act) noexcept {
  Wrench w;
  for (int i = 0; i < 3; ++i) {
    const double speed = act.rotor_speed_rad_s[i];
    const double w2 = speed * speed;
    const Vec3 d = RotorThrustDirection(p, i, i < 2 ? act.tilt_rad[i] : 0.0);
    const double thrust = p.thrust_coeff_N_s2 * w2;
    const Vec3 f{thrust * d[0], thrust * d[1], thrust * d[2]};
    AddTo(&w.force_N, f);
    Vec3 arm = RotorPosition(p, i);  // about the nominal CG; about the true CG below
    if (p.cg_offset_m != Vec3{}) {
      for (int k = 0; k < 3; ++k) arm[k] -= p.cg_offset_m[k];
    }
    AddTo(&w.moment_Nm, Cross(arm, f));
    AddTo(&w.moment_Nm, d, -p.rotor_spin[i] * p.torque_coeff_Nm_s2 * w2);
  }
  return w;
}

Wrench CalcActuatorWrench(const VehicleParams& p, const ActuatorCommand& act,
                          const Vec3& airspeed, const Vec3& omega) noexcept {
  Wrench w = CalcRotorWrench(p, act);
  const AeroOutput a =
      CalcAerodynamics(p.aero, p.AeroRef(), airspeed, omega, act.elevon_rad[0], act.elevon_rad[1]);
  AddTo(&w.force_N, a.force_body_N);
  AddTo(&w.moment_Nm, a.moment_body_Nm);
  if (p.cg_offset_m != Vec3{}) AddTo(&w.moment_Nm, Cross(p.cg_offset_m, a.force_body_N), -1.0);  // about the true CG
  return w;
}

FullPlant::FullPlant(const VehicleParams& params, const FullPlantOptions& options)
    : params_(params), options_(options), rotor_max_speed_rad_s_(params.RotorMaxSpeed()) {}

Inertia FullPlant::InertiaAt(double mean_tilt_rad) const noexcept {
  const double f = std::clamp(mean_tilt_rad / kHalfPi, 0.0, 1.0);
  const auto& jr = params_.inertia_rotor_mode_kg_m2;
  const auto& jf = params_.inertia_fixed_wing_kg_m2;
  return {jr[0] + f * (jf[0] - jr[0]), jr[1] + f * (jf[1] - jr[1]), jr[2] + f * (jf[2] - jr[2]),
          params_.Jxz_kg_m2};
}

ActuatorCommand FullPlant::ClampCommand(const ActuatorCommand& u) const noexcept {
  ActuatorCommand c;
  for (int i = 0; i < 3; ++i) c.rotor_speed_rad_s[i] = std::clamp(u.rotor_speed_rad_s[i], 0.0, rotor_max_speed_rad_s_);
  for (int j = 0; j < 2; ++j) {
    c.tilt_rad[j] = std::clamp(u.tilt_rad[j], params_.tilt_min_rad, params_.tilt_max_rad);
    c.elevon_rad[j] = std::clamp(u.elevon_rad[j], -params_.elevon_max_rad, params_.elevon_max_rad);
  }
  return c;
}

ActuatorCommand FullPlant::EffectiveActuators(const FullState& x,
                                              const ActuatorCommand& u) const noexcept {
  if (options_.ideal_actuators) return ClampCommand(u);
  ActuatorCommand a;
  for (int i = 0; i < 3; ++i) a.rotor_speed_rad_s[i] = x[fs::kRotor0 + i];
  a.tilt_rad = {x[fs::kTilt0], x[fs::kTilt0 + 1]};
  a.elevon_rad = {x[fs::kElevonL], x[fs::kElevonR]};
  return a;
}

Vec3 FullPlant::AirspeedBody(const FullState& x, const Vec3& wind_ned) const noexcept {
  const auto r = BodyToNed(x[fs::kPhi], x[fs::kTheta], x[fs::kPsi]);
  const Vec3 wind_b = ToBody(r, wind_ned);
  return {x[fs::kU] - wind_b[0], x[fs::kV] - wind_b[1], x[fs::kW] - wind_b[2]};
}

WrenchBreakdown FullPlant::Forces(const FullState& x, const ActuatorCommand& act,
                                  const ExternalInput& ext,
                                  const std::array<Vec3, 3>& r) const noexcept {
  WrenchBreakdown b;
  const double mg = params_.mass_kg * params_.gravity_m_s2;
  // Gravity m g R^T e3: the third row of R.
  b.gravity.force_N = {mg * r[2][0], mg * r[2][1], mg * r[2][2]};
  b.rotors = CalcRotorWrench(params_, act);
  const Vec3 omega{x[fs::kP], x[fs::kQ], x[fs::kR]};
  const Vec3 vb{x[fs::kU], x[fs::kV], x[fs::kW]};
  if (options_.aerodynamics) {
    const Vec3 wind_b = ToBody(r, ext.wind_ned_m_s);
    const Vec3 air{vb[0] - wind_b[0], vb[1] - wind_b[1], vb[2] - wind_b[2]};
    const AeroOutput a = CalcAerodynamics(params_.aero, params_.AeroRef(), air, omega,
                                          act.elevon_rad[0], act.elevon_rad[1]);
    b.aero = {a.force_body_N, a.moment_body_Nm};
    // The coefficients give the moment about the nominal CG; about the true CG at c:
    // M_cg = M_ref + (0 - c) x F.
    if (params_.cg_offset_m != Vec3{}) AddTo(&b.aero.moment_Nm, Cross(params_.cg_offset_m, a.force_body_N), -1.0);
  }
  if (options_.linear_damping) {
    const Vec3 v_ned = ToNed(r, vb);
    const auto& g = params_.drag_translational_kg_s;
    b.damping.force_N = ToBody(r, {-g[0] * v_ned[0], -g[1] * v_ned[1], -g[2] * v_ned[2]});
    const auto& gr = params_.damping_rotational_Nms;
    b.damping.moment_Nm = {-gr[0] * omega[0], -gr[1] * omega[1], -gr[2] * omega[2]};
  }
  b.external = {ext.force_body_N, ext.moment_body_Nm};
  for (const Wrench* w : {&b.gravity, &b.rotors, &b.aero, &b.damping, &b.external}) {
    AddTo(&b.total.force_N, w->force_N);
    AddTo(&b.total.moment_Nm, w->moment_Nm);
  }
  return b;
}

WrenchBreakdown FullPlant::CalcForcesAndMoments(const FullState& x, const ActuatorCommand& u,
                                                const ExternalInput& ext) const noexcept {
  return Forces(x, EffectiveActuators(x, u), ext, BodyToNed(x[fs::kPhi], x[fs::kTheta], x[fs::kPsi]));
}

void FullPlant::ActuatorDerivatives(const FullState& x, const ActuatorCommand& u,
                                    FullState* xdot) const noexcept {
  FullState& f = *xdot;
  if (options_.ideal_actuators) {
    for (int k = fs::kRotor0; k < fs::kSize; ++k) f[k] = 0.0;
    return;
  }
  const auto& p = params_;
  for (int i = 0; i < 3; ++i) {
    const double target = std::clamp(u.rotor_speed_rad_s[i], 0.0, rotor_max_speed_rad_s_);
    f[fs::kRotor0 + i] = (target - x[fs::kRotor0 + i]) / p.rotor_time_constant_s;
  }
  for (int j = 0; j < 2; ++j) {
    f[fs::kTilt0 + j] = ServoRate(x[fs::kTilt0 + j], u.tilt_rad[j], p.tilt_min_rad, p.tilt_max_rad,
                                  p.servo_time_constant_s, p.tilt_rate_limit_rad_s);
    f[fs::kElevonL + j] = ServoRate(x[fs::kElevonL + j], u.elevon_rad[j], -p.elevon_max_rad,
                                    p.elevon_max_rad, p.elevon_time_constant_s,
                                    p.elevon_rate_limit_rad_s);
  }
}

void FullPlant::CalcDerivative(const FullState& x, const ActuatorCommand& u,
                               const ExternalInput& ext, FullState* xdot) const noexcept {
  FullState& f = *xdot;
  ActuatorDerivatives(x, u, xdot);

  const double phi = x[fs::kPhi], theta = x[fs::kTheta], psi = x[fs::kPsi];
  const auto r_bn = BodyToNed(phi, theta, psi);
  const WrenchBreakdown wb = Forces(x, EffectiveActuators(x, u), ext, r_bn);
  const Vec3& force = wb.total.force_N;
  Vec3 moment = wb.total.moment_Nm;

  const double uu = x[fs::kU], vv = x[fs::kV], ww = x[fs::kW];
  const double p = x[fs::kP], q = x[fs::kQ], r = x[fs::kR];
  const double m = params_.mass_kg;
  f[fs::kU] = r * vv - q * ww + force[0] / m;
  f[fs::kV] = p * ww - r * uu + force[1] / m;
  f[fs::kW] = q * uu - p * vv + force[2] / m;

  // Inertia at the mean actual tilt; d(J w)/dt = -w x J w + M, so J w' = -w x J w + M - J' w.
  const double mean_tilt = 0.5 * (x[fs::kTilt0] + x[fs::kTilt0 + 1]);
  const Inertia j = InertiaAt(mean_tilt);
  if (options_.inertia_rate_term && !options_.ideal_actuators) {
    const double frac = mean_tilt / kHalfPi;
    const double frac_dot = 0.5 * (f[fs::kTilt0] + f[fs::kTilt0 + 1]) / kHalfPi;
    // The clamped fraction moves inside [0, 1], and at an end only inward (its one-sided
    // derivative: leaving 0 at the start of a transition counts).
    if (frac >= 0.0 && frac <= 1.0 && (frac > 0.0 || frac_dot > 0.0) &&
        (frac < 1.0 || frac_dot < 0.0)) {
      const auto& jr = params_.inertia_rotor_mode_kg_m2;
      const auto& jf = params_.inertia_fixed_wing_kg_m2;
      const Vec3 omega{p, q, r};
      for (int i = 0; i < 3; ++i) moment[i] -= frac_dot * (jf[i] - jr[i]) * omega[i];
    }
  }
  // Gamma terms (doc01 s3, B&M eq. 3.13).
  const double gam = j.jx * j.jz - j.jxz * j.jxz;
  const double g1 = j.jxz * (j.jx - j.jy + j.jz) / gam;
  const double g2 = (j.jz * (j.jz - j.jy) + j.jxz * j.jxz) / gam;
  const double g3 = j.jz / gam, g4 = j.jxz / gam;
  const double g5 = (j.jz - j.jx) / j.jy, g6 = j.jxz / j.jy;
  const double g7 = ((j.jx - j.jy) * j.jx + j.jxz * j.jxz) / gam, g8 = j.jx / gam;
  f[fs::kP] = g1 * p * q - g2 * q * r + g3 * moment[0] + g4 * moment[2];
  f[fs::kQ] = g5 * p * r - g6 * (p * p - r * r) + moment[1] / j.jy;
  f[fs::kR] = g7 * p * q - g1 * q * r + g4 * moment[0] + g8 * moment[2];

  const Vec3 euler_dot = EulerRatesFromBodyRates(phi, theta, {p, q, r});
  f[fs::kPhi] = euler_dot[0];
  f[fs::kTheta] = euler_dot[1];
  f[fs::kPsi] = euler_dot[2];

  const Vec3 pos_dot = ToNed(r_bn, {uu, vv, ww});
  f[fs::kNorth] = pos_dot[0];
  f[fs::kEast] = pos_dot[1];
  f[fs::kDown] = pos_dot[2];
}

PlantState ToControlState(const FullState& x) noexcept {
  const double phi = x[fs::kPhi], theta = x[fs::kTheta], psi = x[fs::kPsi];
  const auto r = BodyToNed(phi, theta, psi);
  const Vec3 pos_dot = ToNed(r, {x[fs::kU], x[fs::kV], x[fs::kW]});
  const Vec3 euler_dot = EulerRatesFromBodyRates(phi, theta, {x[fs::kP], x[fs::kQ], x[fs::kR]});
  PlantState s{};
  s[0] = -x[fs::kDown];
  s[1] = -pos_dot[2];
  s[2] = x[fs::kNorth];
  s[3] = pos_dot[0];
  s[4] = x[fs::kEast];
  s[5] = pos_dot[1];
  s[6] = phi;
  s[7] = euler_dot[0];
  s[8] = theta;
  s[9] = euler_dot[1];
  s[10] = psi;
  s[11] = euler_dot[2];
  return s;
}

}  // namespace tricert::model
