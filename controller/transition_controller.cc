#include "controller/transition_controller.h"

#include <cmath>

#include "common/scalars.h"
#include "controller/attitude_reference.h"
#include "controller/status.h"

namespace tricert::controller {

namespace {
constexpr std::uint32_t kAnyPhase = kTransitionP1 | kTransitionP2 | kFixedWing;
}  // namespace

template <typename T>
TransitionController<T>::TransitionController(const ControllerConfig& c, const TransitionConfig& t)
    : VehicleTerms<T>(c),
      blf_(c),
      filter_(c.command_filter_wn_rad_s, c.command_filter_zeta),
      manager_(t),
      pitch_limit_(Cast<T>(c.attitude_limit_rad)) {}

template <typename T>
TransitionControllerState<T> TransitionController<T>::InitialState(const Measurement<T>& y,
                                                                   const Reference<T>& ref) const noexcept {
  TransitionControllerState<T> s;
  s.blf = blf_.InitialState(y, ref);
  s.manager.x_hold_m = y[2];
  s.manager.x_hold_dot_m_s = y[3];
  return s;
}

template <typename T>
ControllerOutput<T> TransitionController<T>::CalcOutput(const Measurement<T>& y, const Reference<T>& ref,
                                                        const TransitionControllerState<T>& state) const noexcept {
  using std::cos;
  using std::sqrt;
  const UndecidedScope<T> undecided;
  ControllerOutput<T> out;
  const bool requested = IsLess(T(0), ref.airspeed_m_s);
  const TransitionState<T>& ms = state.manager;
  const TransitionPhase phase = manager_.PhaseOf(requested, ms);
  const bool back = phase == TransitionPhase::kBack;
  const bool released = manager_.XReleased(requested, ms);
  const T tilt = manager_.CommandedTilt(requested, ms);
  const bool fixed_wing = manager_.FixedWingGuard(tilt);
  const AirData<T> air = manager_.CalcAirData(y[6], y[8], y[10], y[1], y[3], y[5], ref.wind_ned_m_s);
  const KnownAeroForce<T> aero = manager_.CalcKnownAero(air, y[6], y[8], y[10]);
  const T blend = released ? manager_.BlendFactor(air.airspeed_m_s) : T(0);
  out.status |= manager_.PhaseBits(requested, ms);

  // Position channels; x is released to the airspeed loop from the transition's start to the
  // hand-back (it then tracks itself: e1 = 0, its output unused, its barrier not checked),
  // and after the hand-back tracks the x hold (transition_manager.h).
  for (int i = 0; i < 3; ++i) out.input[i] = {y[2 * i], y[2 * i + 1], ref.pos[i], ref.pos_dot[i]};
  if (released) {
    out.input[1] = {y[2], y[3], y[2], y[3]};
    out.released_mask |= std::uint8_t{1u << 1};
  } else if (phase == TransitionPhase::kHoverAfterBack) {
    out.input[1] = {y[2], y[3], ms.x_hold_m, ms.x_hold_dot_m_s};
  }
  for (int i = 0; i < 3; ++i) out.channel[i] = blf_.channel(i).CalcOutput(out.input[i], state.blf.channel[i]);
  const T v_h = out.channel[0].v, v_x = out.channel[1].v, v_y = out.channel[2].v;
  const T up_required = m_ * (v_h + g_);

  // Propulsion (transition_manager.h): in the fixed-wing guard the forward thrust of the
  // airspeed loop and no -z_b thrust; before it the rotors' -z_b thrust with the wing's lift
  // known, and in P2 at least p times the thrust whose tilted forward force is the airspeed
  // loop's (so the forward force is continuous across the guard and the thrust goes to zero with
  // cos(a_c) instead of dropping to it); the extra vertical force is the wing's to shed.
  const bool p2 = requested && IsLess(T(0), ms.p2);
  // (In the back-transition, the speed-holding thrust while the tilt is still in the guard.)
  const T v_cmd = back ? air.airspeed_m_s : ref.airspeed_m_s;
  const T forward = (fixed_wing || p2) ? manager_.ForwardThrust(v_cmd, air, aero, m_, g_) : T(0);
  T rotor_extra_up(0);
  if (fixed_wing) {
    // What the front pair's forward thrust gives along -z_b short of 90 deg (the
    // allocation's fixed-wing guard starts at 89.43 deg): asked for, so not a shortfall.
    out.u1_N = forward * cos(tilt);
  } else {
    out.u1_N = manager_.ThrustWithKnownLift(up_required, aero.Up(), y[6], y[8], tilt, tilt_guard_, thrust_min_,
                                            thrust_max_);
    if (p2) {
      // Weighted by the phase variable, which starts at 0: no jump in the thrust at P2's start.
      const T u1_fwd = Min(T(Clamp(ms.p2, T(0), T(1)) * manager_.ThrustForForwardForce(forward, tilt)), thrust_max_);
      if (IsLess(out.u1_N, u1_fwd)) {
        rotor_extra_up = (u1_fwd - out.u1_N) * cos(y[6]) * cos(y[8]);
        out.u1_N = u1_fwd;
      }
    }
  }
  if (!IsLess(out.u1_N, thrust_max_)) out.status |= kThrustSaturated;

  // Attitude references from the required force direction: the x part dropped in the front
  // transition, the braking law's in the back-transition.
  T tz = up_required;
  if (IsLess(tz, thrust_floor_)) {
    tz = thrust_floor_;
    out.status |= kThrustFloor;
  }
  const T tx = requested ? T(0)
                         : T(m_ * (back ? manager_.BrakingAcceleration(y[3]) : v_x) - aero.ned_N[0]);
  const T ty = m_ * v_y - aero.ned_N[1];
  const T norm = sqrt(tx * tx + ty * ty + tz * tz);
  if (AttitudeFromThrustDirection(T(tx / norm), T(ty / norm), ref.yaw, sin_limit_, &out.attitude_cmd)) {
    out.status |= kAttitudeRefSaturated;
  }
  if (requested) {
    const T theta_fw = manager_.FixedWingPitch(up_required, forward, air, y[6], y[8], tilt, rotor_extra_up);
    bool sat = false;
    out.attitude_cmd[1] = Clamp(manager_.BlendedPitch(blend, theta_fw), T(-pitch_limit_), pitch_limit_, &sat);
    if (sat) out.status |= kAttitudeRefSaturated;
  } else if (back) {
    // The fixed-wing pitch law hands over to the braking pitch with min(b, 1 - w); the
    // rotors tilt the braking force back against the vertical force they carry.
    using std::cos;
    using std::sin;
    const T theta_fw = manager_.FixedWingPitch(up_required, T(0), air, y[6], y[8], tilt);
    const T along = tx * cos(ref.yaw) + ty * sin(ref.yaw);
    const T theta_mc = manager_.BrakingPitch(along, Max(T(up_required - aero.Up()), thrust_floor_), air);
    const T mc = manager_.BackMulticopterWeight(ms, blend);
    bool sat = false;
    out.attitude_cmd[1] = Clamp(T((T(1) - mc) * theta_fw + mc * theta_mc), T(-pitch_limit_),
                                pitch_limit_, &sat);
    if (IsLess(T(0), ms.hand)) {
      // The hand-back: blend to the hover law's attitude (the x channel's force, its
      // reference the hold, which tracks x: the same output the hover will compute).
      const T hx = m_ * v_x - aero.ned_N[0];
      const T hn = sqrt(hx * hx + ty * ty + tz * tz);
      std::array<T, 3> hover{};
      if (AttitudeFromThrustDirection(T(hx / hn), T(ty / hn), ref.yaw, sin_limit_, &hover)) sat = true;
      const T k = Clamp(ms.hand, T(0), T(1));
      for (int i = 0; i < 2; ++i) out.attitude_cmd[i] = (T(1) - k) * out.attitude_cmd[i] + k * hover[i];
    }
    if (sat) out.status |= kAttitudeRefSaturated;
  }
  ThrustDirectionOf(out.attitude_cmd[0], out.attitude_cmd[1], ref.yaw, &out.ux, &out.uy);

  // Attitude channels (BlfController's, unchanged) track the filtered references.
  for (int i = 0; i < 3; ++i) {
    const int k = 3 + i;
    out.input[k] = {y[6 + 2 * i], y[7 + 2 * i], state.blf.attitude_filter[i].q, state.blf.attitude_filter[i].q_dot};
    out.channel[k] = blf_.channel(k).CalcOutput(out.input[k], state.blf.channel[k]);
    bool msat = false;
    out.moment_Nm[i] = Clamp(T(j_[i] * out.channel[k].v), T(-moment_limit_[i]), moment_limit_[i], &msat);
    if (msat) out.status |= kMomentSaturated;
  }
  out.transition = {true, tilt, forward, air.airspeed_m_s, blend, aero.ned_N};
  // Observers' known part before the allocation reports: the rotors' force as commanded
  // (the tilted pair's forward force s_f u1 tan(a_c), or the forward thrust), the moments.
  const T fx = fixed_wing ? forward : manager_.TiltedForwardForce(out.u1_N, tilt);
  const std::array<T, 3> force{fx, T(0), T(-out.u1_N)};
  SetAppliedInput(y, force, out.moment_Nm, &out);
  for (int i = 0; i < 6; ++i) {
    if (i == 1 && released) continue;  // released: its bits say nothing about this flight
    out.status |= out.channel[i].status;
  }
  if (undecided.Raised()) out.status |= kUndecidedComparison;
  return out;
}

template <typename T>
TransitionControllerState<T> TransitionController<T>::CalcStateDerivative(
    const ControllerOutput<T>& out, const TransitionControllerState<T>& state) const noexcept {
  TransitionControllerState<T> d;
  for (int i = 0; i < 6; ++i) {
    d.blf.channel[i] = blf_.channel(i).CalcStateDerivative(out.input[i], out.channel[i], out.v_applied[i]);
  }
  for (int i = 0; i < 3; ++i) {
    d.blf.attitude_filter[i] = filter_.CalcDerivative(state.blf.attitude_filter[i], out.attitude_cmd[i]);
  }
  d.manager = manager_.CalcDerivative(state.manager, (out.status & kAnyPhase) != 0, out.transition.airspeed_m_s,
                                      out.input[1].x1, out.input[1].x2);
  return d;
}

template <typename T>
ControllerOutput<T> TransitionController<T>::Step(const T& dt, const Measurement<T>& y, const Reference<T>& ref,
                                                  TransitionControllerState<T>* state) const noexcept {
  ControllerOutput<T> out = CalcOutput(y, ref, *state);
  // The manager's advance branches on T too (its snap to the tilt target).
  const UndecidedScope<T> undecided;
  Advance(dt, out, state);
  if (undecided.Raised()) out.status |= kUndecidedComparison;
  return out;
}

template <typename T>
void TransitionController<T>::Advance(const T& dt, const ControllerOutput<T>& out,
                                      TransitionControllerState<T>* state) const noexcept {
  AdvanceEuler(CalcStateDerivative(out, *state).blf, dt, &state->blf);
  manager_.Advance(dt, (out.status & kAnyPhase) != 0, out.transition.airspeed_m_s, &state->manager,
                   out.input[1].x1, out.input[1].x2);
}

template <typename T>
void TransitionController<T>::SetAppliedInput(const Measurement<T>& y, const std::array<T, 3>& force_body_N,
                                              const std::array<T, 3>& moment_Nm,
                                              ControllerOutput<T>* out) const noexcept {
  blf_.SetAppliedInput(y, force_body_N, moment_Nm, out);
  // The known force CalcOutput used at this sample (same measurement, same wind estimate).
  const std::array<T, 3>& f = out->transition.aero_ned_N;
  out->v_applied[0] += -f[2] / m_;
  out->v_applied[1] += f[0] / m_;
  out->v_applied[2] += f[1] / m_;
}

TRICERT_INSTANTIATE_ON_CONTROLLER_SCALARS(class TransitionController)

}  // namespace tricert::controller
