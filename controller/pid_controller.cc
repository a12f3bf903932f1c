#include "controller/pid_controller.h"

#include <cmath>

#include "common/scalars.h"
#include "controller/attitude_reference.h"


namespace tricert::controller {

template <typename T>
PidController<T>::PidController(const PidGains& p, const ControllerConfig& c)
    : VehicleTerms<T>(c),
      pos_p_{Cast<T>(p.pos_p_z), Cast<T>(p.pos_p_xy), Cast<T>(p.pos_p_xy)},
      vel_p_{Cast<T>(p.vel_p_z), Cast<T>(p.vel_p_xy), Cast<T>(p.vel_p_xy)},
      vel_i_{Cast<T>(p.vel_i_z), Cast<T>(p.vel_i_xy), Cast<T>(p.vel_i_xy)},
      vel_d_{Cast<T>(p.vel_d_z), Cast<T>(p.vel_d_xy), Cast<T>(p.vel_d_xy)},
      vel_max_xy_(Cast<T>(p.vel_max_xy_m_s)),
      vel_max_up_(Cast<T>(p.vel_max_up_m_s)),
      vel_max_down_(Cast<T>(p.vel_max_down_m_s)),
      inv_tau_v_(Cast<T>(1.0 / p.vel_d_filter_tau_s)),
      vel_int_lim_(Cast<T>(p.vel_integrator_limit_m_s2)),
      acc_max_xy_(Cast<T>(p.accel_max_xy_m_s2)),
      acc_max_up_(Cast<T>(p.accel_max_up_m_s2)),
      acc_max_down_(Cast<T>(p.accel_max_down_m_s2)),
      ff_gain_(Cast<T>(p.accel_ff_gain)),
      inv_tau_ff_(Cast<T>(1.0 / p.accel_ff_tau_s)),
      att_p_{Cast<T>(p.att_p[0]), Cast<T>(p.att_p[1]), Cast<T>(p.att_p[2])},
      rate_max_{Cast<T>(p.rate_max_rad_s[0]), Cast<T>(p.rate_max_rad_s[1]),
                Cast<T>(p.rate_max_rad_s[2])},
      rate_p_{Cast<T>(p.rate_p[0]), Cast<T>(p.rate_p[1]), Cast<T>(p.rate_p[2])},
      rate_i_{Cast<T>(p.rate_i[0]), Cast<T>(p.rate_i[1]), Cast<T>(p.rate_i[2])},
      rate_d_{Cast<T>(p.rate_d[0]), Cast<T>(p.rate_d[1]), Cast<T>(p.rate_d[2])},
      rate_int_lim_{Cast<T>(p.rate_integrator_limit_rad_s2[0]),
                    Cast<T>(p.rate_integrator_limit_rad_s2[1]),
                    Cast<T>(p.rate_integrator_limit_rad_s2[2])},
      inv_tau_w_(Cast<T>(1.0 / p.rate_d_filter_tau_s)) {}

template <typename T>
PidState<T> PidController<T>::InitialState(const Measurement<T>& y,
                                           const Reference<T>& ref) const noexcept {
  PidState<T> s;
  for (int i = 0; i < 3; ++i) {
    s.vel_integral[i] = T(0);
    s.vel_filter[i] = y[2 * i + 1];
    s.ref_vel_filter[i] = ref.pos_dot[i];
    s.rate_integral[i] = T(0);
    s.rate_filter[i] = y[7 + 2 * i];
  }
  return s;
}

namespace {

/// Limits the 2-vector (a, b) to the norm `max`; returns true if it had to.
template <typename T>
bool LimitNorm(T* a, T* b, const T& max) noexcept {
  using std::sqrt;
  const T n2 = *a * *a + *b * *b;
  if (!IsLess(max * max, n2)) return false;
  const T scale = max / sqrt(n2);
  *a = *a * scale;
  *b = *b * scale;
  return true;
}

/// Anti-windup by clamping: hold the integrator when the output is saturated and the
/// integrator's input `e` drives it further in (same sign as the unsaturated command), or
/// when the integrator is at its limit and `e` points outward.
template <typename T>
bool HoldIntegrator(bool saturated, const T& e, const T& unsat_cmd, const T& integral,
                    const T& limit) noexcept {
  if (saturated && IsLess(T(0), T(e * unsat_cmd))) return true;
  if (!IsLess(integral, limit) && IsLess(T(0), e)) return true;
  if (!IsLess(T(-limit), integral) && IsLess(e, T(0))) return true;
  return false;
}

}  // namespace

template <typename T>
ControllerOutput<T> PidController<T>::CalcOutput(const Measurement<T>& y, const Reference<T>& ref,
                                                 const PidState<T>& s) const noexcept {
  using std::atan2;
  using std::cos;
  using std::sin;
  using std::sqrt;
  const UndecidedScope<T> undecided;
  ControllerOutput<T> out;

  // 1. Position P with the velocity set-point limits.
  std::array<T, 3> v_sp{};
  for (int i = 0; i < 3; ++i) {
    out.input[i] = {y[2 * i], y[2 * i + 1], ref.pos[i], ref.pos_dot[i]};
    out.channel[i].e1 = y[2 * i] - ref.pos[i];
    v_sp[i] = ref.pos_dot[i] + pos_p_[i] * (ref.pos[i] - y[2 * i]);
  }
  bool v_lim = false;
  v_sp[0] = Clamp(v_sp[0], T(-vel_max_down_), vel_max_up_, &v_lim);
  if (LimitNorm(&v_sp[1], &v_sp[2], vel_max_xy_)) v_lim = true;
  if (v_lim) out.status |= kPidVelocityLimited;

  // 2. Velocity PID (D on the measurement), plus the reference-acceleration feed-forward.
  std::array<T, 3> a_unsat{}, integral{};
  for (int i = 0; i < 3; ++i) {
    ChannelOutput<T>& ch = out.channel[i];
    const T v = y[2 * i + 1];
    ch.alpha = v_sp[i];
    ch.e2 = v - v_sp[i];
    const T dv = (v - s.vel_filter[i]) * inv_tau_v_;
    ch.xc_dot = ff_gain_ * (ref.pos_dot[i] - s.ref_vel_filter[i]) * inv_tau_ff_;
    integral[i] = Clamp(s.vel_integral[i], T(-vel_int_lim_), vel_int_lim_);
    a_unsat[i] = vel_p_[i] * (v_sp[i] - v) + integral[i] - vel_d_[i] * dv + ch.xc_dot;
  }
  std::array<T, 3> a = a_unsat;
  bool sat_z = false;
  a[0] = Clamp(a[0], T(-acc_max_down_), acc_max_up_, &sat_z);
  bool sat_xy = LimitNorm(&a[1], &a[2], acc_max_xy_);
  if (sat_z || sat_xy) out.status |= kPidAccelLimited;
  for (int i = 0; i < 3; ++i) out.channel[i].v = a[i];

  // 3. Acceleration to thrust vector (per unit mass: (a_x, a_y, a_h + g)) and attitude.
  T tz = a[0] + g_;
  if (IsLess(T(m_ * tz), thrust_floor_)) {
    tz = thrust_floor_ / m_;
    out.status |= kThrustFloor;
    sat_z = true;
  }
  const T norm = sqrt(a[1] * a[1] + a[2] * a[2] + tz * tz);
  const T ux_cmd = a[1] / norm, uy_cmd = a[2] / norm;
  if (AttitudeFromThrustDirection(ux_cmd, uy_cmd, ref.yaw, sin_limit_, &out.attitude_cmd)) {
    out.status |= kAttitudeRefSaturated;
    sat_xy = true;
  }

  bool thrust_sat = false;
  if (ideal_attitude_) {
    // Ideal attitude: the plant takes (u1, ux, uy); invert the thrust vector through the
    // limited attitude references, exactly as BlfController does.
    ThrustDirectionOf(out.attitude_cmd[0], out.attitude_cmd[1], ref.yaw, &out.ux, &out.uy);
    const T c = cos(out.attitude_cmd[0]) * cos(out.attitude_cmd[1]);
    out.u1_N = Clamp(T(m_ * tz / c), thrust_min_, thrust_max_, &thrust_sat);
    out.v_applied[0] = c * out.u1_N / m_ - g_;
    out.v_applied[1] = out.u1_N * out.ux / m_;
    out.v_applied[2] = out.u1_N * out.uy / m_;
  } else {
    // Altitude through the thrust, with the hover feed-forward m g / (cos(phi) cos(theta))
    // of the measured attitude.
    const T c_meas = cos(y[6]) * cos(y[8]);
    T c = c_meas;
    if (IsLess(c, tilt_guard_)) {
      c = tilt_guard_;
      out.status |= kTiltGuard;
    }
    out.u1_N = Clamp(T(m_ * tz / c), thrust_min_, thrust_max_, &thrust_sat);
    out.ux = ux_cmd;
    out.uy = uy_cmd;
    T ux_meas, uy_meas;
    ThrustDirectionOf(y[6], y[8], y[10], &ux_meas, &uy_meas);
    out.v_applied[0] = c_meas * out.u1_N / m_ - g_;
    out.v_applied[1] = out.u1_N * ux_meas / m_;
    out.v_applied[2] = out.u1_N * uy_meas / m_;
  }
  if (thrust_sat) {
    out.status |= kThrustSaturated;
    sat_z = true;
  }
  for (int i = 0; i < 3; ++i) {
    const T e = v_sp[i] - y[2 * i + 1];
    if (HoldIntegrator(i == 0 ? sat_z : sat_xy, e, a_unsat[i], s.vel_integral[i], vel_int_lim_)) {
      out.channel[i].status |= kPidIntegratorHeld;
    }
  }

  // 4-5. Attitude P and rate PID.
  if (!ideal_attitude_) {
    bool rate_lim = false, moment_sat = false;
    for (int i = 0; i < 3; ++i) {
      const int k = 3 + i;
      ChannelOutput<T>& ch = out.channel[k];
      const T angle = y[6 + 2 * i], rate = y[7 + 2 * i];
      out.input[k] = {angle, rate, out.attitude_cmd[i], T(0)};
      T err = out.attitude_cmd[i] - angle;
      if (i == 2) err = atan2(sin(err), cos(err));  // yaw: the short way round
      ch.e1 = -err;
      ch.alpha = Clamp(T(att_p_[i] * err), T(-rate_max_[i]), rate_max_[i], &rate_lim);
      ch.e2 = rate - ch.alpha;
      const T dw = (rate - s.rate_filter[i]) * inv_tau_w_;
      const T integ = Clamp(s.rate_integral[i], T(-rate_int_lim_[i]), rate_int_lim_[i]);
      const T e = ch.alpha - rate;
      ch.v = rate_p_[i] * e + integ - rate_d_[i] * dw;
      bool msat = false;
      out.moment_Nm[i] = Clamp(T(j_[i] * ch.v), T(-moment_limit_[i]), moment_limit_[i], &msat);
      if (msat) moment_sat = true;
      out.v_applied[k] = out.moment_Nm[i] / j_[i];
      if (HoldIntegrator(msat, e, ch.v, s.rate_integral[i], rate_int_lim_[i])) {
        ch.status |= kPidIntegratorHeld;
      }
    }
    if (rate_lim) out.status |= kPidRateLimited;
    if (moment_sat) out.status |= kMomentSaturated;
  }
  for (const auto& ch : out.channel) out.status |= ch.status;
  if (undecided.Raised()) out.status |= kUndecidedComparison;
  return out;
}

template <typename T>
PidState<T> PidController<T>::CalcStateDerivative(const ControllerOutput<T>& out,
                                                  const PidState<T>& s) const noexcept {
  PidState<T> d;
  for (int i = 0; i < 3; ++i) {
    const ChannelInput<T>& in = out.input[i];
    const ChannelOutput<T>& ch = out.channel[i];
    d.vel_integral[i] =
        (ch.status & kPidIntegratorHeld) ? T(0) : T(vel_i_[i] * (ch.alpha - in.x2));
    d.vel_filter[i] = (in.x2 - s.vel_filter[i]) * inv_tau_v_;
    d.ref_vel_filter[i] = (in.r_dot - s.ref_vel_filter[i]) * inv_tau_ff_;
  }
  if (!ideal_attitude_) {
    for (int i = 0; i < 3; ++i) {
      const ChannelInput<T>& in = out.input[3 + i];
      const ChannelOutput<T>& ch = out.channel[3 + i];
      d.rate_integral[i] =
          (ch.status & kPidIntegratorHeld) ? T(0) : T(rate_i_[i] * (ch.alpha - in.x2));
      d.rate_filter[i] = (in.x2 - s.rate_filter[i]) * inv_tau_w_;
    }
  }
  return d;
}

template <typename T>
ControllerOutput<T> PidController<T>::Step(const T& dt, const Measurement<T>& y,
                                           const Reference<T>& ref,
                                           PidState<T>* state) const noexcept {
  const ControllerOutput<T> out = CalcOutput(y, ref, *state);
  Advance(dt, out, state);
  return out;
}

template <typename T>
void PidController<T>::Advance(const T& dt, const ControllerOutput<T>& out,
                               PidState<T>* state) const noexcept {
  const PidState<T> d = CalcStateDerivative(out, *state);
  for (int i = 0; i < 3; ++i) {
    state->vel_integral[i] += dt * d.vel_integral[i];
    state->vel_filter[i] += dt * d.vel_filter[i];
    state->ref_vel_filter[i] += dt * d.ref_vel_filter[i];
    state->rate_integral[i] += dt * d.rate_integral[i];
    state->rate_filter[i] += dt * d.rate_filter[i];
  }
}

TRICERT_INSTANTIATE_ON_CONTROLLER_SCALARS(class PidController)


}  // namespace tricert::controller
