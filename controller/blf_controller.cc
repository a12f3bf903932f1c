#include "controller/blf_controller.h"

#include <cmath>
#include <numbers>

#include "common/scalars.h"
#include "controller/attitude_reference.h"
#include "model/rotation.h"

namespace tricert::controller {

template <typename T>
VehicleTerms<T>::VehicleTerms(const ControllerConfig& c)
    : m_(Cast<T>(c.mass_kg)),
      g_(Cast<T>(c.gravity_m_s2)),
      sin_limit_(Cast<T>(std::sin(c.attitude_limit_rad))),
      thrust_min_(Cast<T>(c.thrust_min_N)),
      thrust_max_(Cast<T>(c.thrust_max_N)),
      tilt_guard_(Cast<T>(c.tilt_cos_guard)),
      thrust_floor_(Cast<T>(c.thrust_floor_fraction * c.mass_kg * c.gravity_m_s2)),
      j_{Cast<T>(c.inertia_kg_m2[0]), Cast<T>(c.inertia_kg_m2[1]), Cast<T>(c.inertia_kg_m2[2])},
      moment_limit_{Cast<T>(c.moment_limit_Nm[0]), Cast<T>(c.moment_limit_Nm[1]),
                    Cast<T>(c.moment_limit_Nm[2])},
      ideal_attitude_(c.ideal_attitude) {}

template <typename T>
BlfController<T>::BlfController(const ControllerConfig& c)
    : VehicleTerms<T>(c),
      channels_{BlfChannel<T>(c.channels[0]), BlfChannel<T>(c.channels[1]),
                BlfChannel<T>(c.channels[2]), BlfChannel<T>(c.channels[3]),
                BlfChannel<T>(c.channels[4]), BlfChannel<T>(c.channels[5])},
      filter_(c.command_filter_wn_rad_s, c.command_filter_zeta) {}

template <typename T>
ControllerState<T> BlfController<T>::InitialState(const Measurement<T>& y,
                                                  const Reference<T>& ref) const noexcept {
  ControllerState<T> s;
  for (int i = 0; i < 3; ++i) {
    s.channel[i] = channels_[i].InitialState({y[2 * i], y[2 * i + 1], ref.pos[i], ref.pos_dot[i]});
    s.attitude_filter[i] = {y[6 + 2 * i], T(0)};
    s.channel[3 + i] = channels_[3 + i].InitialState({y[6 + 2 * i], y[7 + 2 * i], y[6 + 2 * i], T(0)});
  }
  return s;
}

template <typename T>
ControllerOutput<T> BlfController<T>::CalcOutput(const Measurement<T>& y, const Reference<T>& ref,
                                                 const ControllerState<T>& state) const noexcept {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const UndecidedScope<T> undecided;
  ControllerOutput<T> out;
  // Position channels (altitude, x, y): v = the input terms of doc 01 s4.
  for (int i = 0; i < 3; ++i) {
    out.input[i] = {y[2 * i], y[2 * i + 1], ref.pos[i], ref.pos_dot[i]};
    out.channel[i] = channels_[i].CalcOutput(out.input[i], state.channel[i]);
  }
  const T v_h = out.channel[0].v, v_x = out.channel[1].v, v_y = out.channel[2].v;
  bool sat = false;

  if (ideal_attitude_) {
    // Ideal attitude: invert the thrust vector m (v_x, v_y, v_h + g) exactly.
    T tz = m_ * (v_h + g_);
    if (IsLess(tz, thrust_floor_)) {
      tz = thrust_floor_;
      out.status |= kThrustFloor;
    }
    const T tx = m_ * v_x, ty = m_ * v_y;
    const T norm = sqrt(tx * tx + ty * ty + tz * tz);
    if (AttitudeFromThrustDirection(T(tx / norm), T(ty / norm), ref.yaw, sin_limit_, &out.attitude_cmd)) {
      out.status |= kAttitudeRefSaturated;
    }
    ThrustDirectionOf(out.attitude_cmd[0], out.attitude_cmd[1], ref.yaw, &out.ux, &out.uy);
    const T c = cos(out.attitude_cmd[0]) * cos(out.attitude_cmd[1]);
    out.u1_N = Clamp(T(m_ * (v_h + g_) / c), thrust_min_, thrust_max_, &sat);
    if (sat) out.status |= kThrustSaturated;
    out.v_applied[0] = c * out.u1_N / m_ - g_;
    out.v_applied[1] = out.u1_N * out.ux / m_;
    out.v_applied[2] = out.u1_N * out.uy / m_;
    for (const auto& ch : out.channel) out.status |= ch.status;
    if (undecided.Raised()) out.status |= kUndecidedComparison;
    return out;
  }

  // Cascade (the paper's law): u1 from the measured attitude, then ux, uy.
  const T c_meas = cos(y[6]) * cos(y[8]);
  T c = c_meas;
  if (IsLess(c, tilt_guard_)) {
    c = tilt_guard_;
    out.status |= kTiltGuard;
  }
  out.u1_N = Clamp(T(m_ * (v_h + g_) / c), thrust_min_, thrust_max_, &sat);
  if (sat) out.status |= kThrustSaturated;
  T u1_dir = out.u1_N;
  if (IsLess(u1_dir, thrust_floor_)) {
    u1_dir = thrust_floor_;
    out.status |= kThrustFloor;
  }
  out.ux = m_ * v_x / u1_dir;
  out.uy = m_ * v_y / u1_dir;
  if (AttitudeFromThrustDirection(out.ux, out.uy, ref.yaw, sin_limit_, &out.attitude_cmd)) {
    out.status |= kAttitudeRefSaturated;
  }

  // Attitude channels track the filtered references.
  for (int i = 0; i < 3; ++i) {
    const int k = 3 + i;
    out.input[k] = {y[6 + 2 * i], y[7 + 2 * i], state.attitude_filter[i].q,
                    state.attitude_filter[i].q_dot};
    out.channel[k] = channels_[k].CalcOutput(out.input[k], state.channel[k]);
    bool msat = false;
    out.moment_Nm[i] = Clamp(T(j_[i] * out.channel[k].v), T(-moment_limit_[i]), moment_limit_[i], &msat);
    if (msat) out.status |= kMomentSaturated;
    out.v_applied[k] = out.moment_Nm[i] / j_[i];
  }
  // Observers' known part: the thrust as applied, its direction from the measured attitude.
  T ux_meas, uy_meas;
  ThrustDirectionOf(y[6], y[8], y[10], &ux_meas, &uy_meas);
  out.v_applied[0] = c_meas * out.u1_N / m_ - g_;
  out.v_applied[1] = out.u1_N * ux_meas / m_;
  out.v_applied[2] = out.u1_N * uy_meas / m_;
  for (const auto& ch : out.channel) out.status |= ch.status;
  if (undecided.Raised()) out.status |= kUndecidedComparison;
  return out;
}

template <typename T>
ControllerState<T> BlfController<T>::CalcStateDerivative(const ControllerOutput<T>& out,
                                                         const ControllerState<T>& state) const noexcept {
  ControllerState<T> d;
  const int n = num_active_channels();
  for (int i = 0; i < n; ++i) {
    d.channel[i] = channels_[i].CalcStateDerivative(out.input[i], out.channel[i], out.v_applied[i]);
  }
  if (!ideal_attitude_) {
    for (int i = 0; i < 3; ++i) {
      d.attitude_filter[i] = filter_.CalcDerivative(state.attitude_filter[i], out.attitude_cmd[i]);
    }
  }
  return d;
}

template <typename T>
ControllerOutput<T> BlfController<T>::Step(const T& dt, const Measurement<T>& y,
                                           const Reference<T>& ref,
                                           ControllerState<T>* state) const noexcept {
  ControllerOutput<T> out = CalcOutput(y, ref, *state);
  Advance(dt, out, state);
  return out;
}

template <typename T>
void BlfController<T>::Advance(const T& dt, const ControllerOutput<T>& out,
                               ControllerState<T>* state) const noexcept {
  AdvanceEuler(CalcStateDerivative(out, *state), dt, state);
}

template <typename T>
void BlfController<T>::SetAppliedInput(const Measurement<T>& y, const std::array<T, 3>& f,
                                       const std::array<T, 3>& moment_Nm,
                                       ControllerOutput<T>* out) const noexcept {
  if (ideal_attitude_) return;
  // NED force = R f (doc 01 s1).
  const std::array<T, 3> f_ned = model::ToNed(model::BodyToNed(y[6], y[8], y[10]), f);
  out->v_applied[0] = -f_ned[2] / m_ - g_;  // h = -down
  out->v_applied[1] = f_ned[0] / m_;
  out->v_applied[2] = f_ned[1] / m_;
  for (int i = 0; i < 3; ++i) out->v_applied[3 + i] = moment_Nm[i] / j_[i];
}

TRICERT_INSTANTIATE_ON_CONTROLLER_SCALARS(struct VehicleTerms)
TRICERT_INSTANTIATE_ON_CONTROLLER_SCALARS(class BlfController)

}  // namespace tricert::controller
