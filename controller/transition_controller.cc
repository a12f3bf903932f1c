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
PathCoordinates<T> PathCoordinatesOf(const Measurement<T>& y, const Reference<T>& ref) noexcept {
  PathCoordinates<T> c;
  if (!ref.path.active) {
    c.x = {y[2], y[3], y[4], y[5]};
    c.r = {ref.pos[1], ref.pos_dot[1], ref.pos[2], ref.pos_dot[2]};
    return c;
  }
  const PathPoint<T> p = ClosestPathPoint(ref.path, y[2], y[4]);
  const std::array<T, 2> v = ToPathFrame(p.course, y[3], y[5]);
  const PathPoint<T> pr = ClosestPathPoint(ref.path, ref.pos[1], ref.pos[2]);
  const std::array<T, 2> vr = ToPathFrame(pr.course, ref.pos_dot[1], ref.pos_dot[2]);
  c.x = {p.s, v[0], p.e, v[1]};
  c.r = {pr.s, vr[0], pr.e, vr[1]};
  c.course = p.course;
  // The frame's kinematic accelerations (path.h): v_t' = a_t + kappa s' v_n, v_n' = a_n - kappa s' v_t.
  const T s_dot = v[0] / (T(1) - p.curvature * p.e);
  c.accel = {T(p.curvature * s_dot * v[1]), T(-p.curvature * s_dot * v[0])};
  const T kappa_ff = SmoothedCurvature(ref.path, p.s);
  c.feed_forward = {T(kappa_ff * s_dot * v[1]), T(-kappa_ff * s_dot * v[0])};
  return c;
}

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
  const PathCoordinates<T> p = PathCoordinatesOf(y, ref);
  s.manager.x_hold_m = p.x[0];
  s.manager.x_hold_dot_m_s = p.x[1];
  return s;
}

template <typename T>
ControllerOutput<T> TransitionController<T>::CalcOutput(const Measurement<T>& y, const Reference<T>& ref,
                                                        const TransitionControllerState<T>& state) const noexcept {
  using std::cos;
  using std::sin;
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
  // On a path (Reference::path) x is along-track and y cross-track (controller/path.h).
  const PathCoordinates<T> pc = PathCoordinatesOf(y, ref);
  // The heading: the path's course, turned in wing-borne flight (weighted by the blend
  // factor: 0 below the blend airspeed, so continuous at the transition's start and at the
  // hand-back) into the known wind by the wind correction angle, and by the sideslip-free
  // offset atan(tan(phi) sin(theta)) (path.h): a nose on the ground course slips by the crab
  // angle in a crosswind, and by V sin(phi) sin(theta) banked and pitched.
  bool wca_limited = false;
  const T wca = WindCorrectionAngle(pc.course, ref.wind_ned_m_s[0], ref.wind_ned_m_s[1], air.airspeed_m_s, &wca_limited);
  if (wca_limited && IsLess(T(0), blend)) out.status |= kAttitudeRefSaturated;
  const T yaw_ref =
      ref.path.active ? T(pc.course + blend * T(wca + CoordinatedHeadingOffset(y[6], y[8]))) : ref.yaw;
  out.input[0] = {y[0], y[1], ref.pos[0], ref.pos_dot[0]};
  out.input[1] = {pc.x[0], pc.x[1], pc.r[0], pc.r[1]};
  out.input[2] = {pc.x[2], pc.x[3], pc.r[2], pc.r[3]};
  if (released) {
    out.input[1] = {pc.x[0], pc.x[1], pc.x[0], pc.x[1]};
    out.released_mask |= std::uint8_t{1u << 1};
  } else if (phase == TransitionPhase::kHoverAfterBack) {
    out.input[1] = {pc.x[0], pc.x[1], ms.x_hold_m, ms.x_hold_dot_m_s};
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
  // transition, the braking law's in the back-transition. The -z_b axis carries the rotors'
  // thrust and the wing's body-Z force (the lift at small alpha), so what the axis must point
  // along is the required force less the known force NOT along it, the wing's body-X part
  // X x_b (lift sin(alpha) - drag cos(alpha)). (Taking the whole wing force out of the
  // horizontal components instead, as before issue 11's turn, took the banked lift's own
  // side component L sin(phi) out of the cross-track force: a feedback that pulled the bank
  // back to about half the coordinated one.)
  const T c_t = cos(y[8]);
  const std::array<T, 3> other_ned = {T(aero.body_N[0] * c_t * cos(y[10])), T(aero.body_N[0] * c_t * sin(y[10])),
                                      T(-aero.body_N[0] * sin(y[8]))};
  T tz = up_required + other_ned[2];
  if (IsLess(tz, thrust_floor_)) {
    tz = thrust_floor_;
    out.status |= kThrustFloor;
  }
  // In the position channels' frame (NED, or along and across the path with the frame's
  // kinematic acceleration taken out: the coordinated turn's centripetal force), then NED.
  const std::array<T, 2> aero_path = ToPathFrame(pc.course, other_ned[0], other_ned[1]);
  const T f_along = requested ? T(0)
                              : T(m_ * (back ? manager_.BrakingAcceleration(pc.x[1]) : T(v_x - pc.feed_forward[0])) -
                                  aero_path[0]);
  const T f_cross = m_ * T(v_y - pc.feed_forward[1]) - aero_path[1];
  const std::array<T, 2> f_ned = FromPathFrame(pc.course, f_along, f_cross);
  const T tx = f_ned[0], ty = f_ned[1];
  const T norm = sqrt(tx * tx + ty * ty + tz * tz);
  if (AttitudeFromThrustDirection(T(tx / norm), T(ty / norm), yaw_ref, sin_limit_, &out.attitude_cmd)) {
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
    const T theta_mc = manager_.BrakingPitch(f_along, Max(T(up_required - aero.Up()), thrust_floor_), air);
    const T mc = manager_.BackMulticopterWeight(ms, blend);
    bool sat = false;
    out.attitude_cmd[1] = Clamp(T((T(1) - mc) * theta_fw + mc * theta_mc), T(-pitch_limit_),
                                pitch_limit_, &sat);
    if (IsLess(T(0), ms.hand)) {
      // The hand-back: blend to the hover law's attitude (the x channel's force, its
      // reference the hold, which tracks x: the same output the hover will compute).
      const std::array<T, 2> h_ned = FromPathFrame(pc.course, T(m_ * T(v_x - pc.feed_forward[0]) - aero_path[0]), f_cross);
      const T hn = sqrt(h_ned[0] * h_ned[0] + h_ned[1] * h_ned[1] + tz * tz);
      std::array<T, 3> hover{};
      if (AttitudeFromThrustDirection(T(h_ned[0] / hn), T(h_ned[1] / hn), yaw_ref, sin_limit_, &hover)) sat = true;
      const T k = Clamp(ms.hand, T(0), T(1));
      for (int i = 0; i < 2; ++i) out.attitude_cmd[i] = (T(1) - k) * out.attitude_cmd[i] + k * hover[i];
    }
    if (sat) out.status |= kAttitudeRefSaturated;
  }
  ThrustDirectionOf(out.attitude_cmd[0], out.attitude_cmd[1], yaw_ref, &out.ux, &out.uy);

  // Attitude channels (BlfController's, unchanged) track the filtered references.
  for (int i = 0; i < 3; ++i) {
    const int k = 3 + i;
    out.input[k] = {y[6 + 2 * i], y[7 + 2 * i], state.blf.attitude_filter[i].q, state.blf.attitude_filter[i].q_dot};
    out.channel[k] = blf_.channel(k).CalcOutput(out.input[k], state.blf.channel[k]);
    bool msat = false;
    out.moment_Nm[i] = Clamp(T(j_[i] * out.channel[k].v), T(-moment_limit_[i]), moment_limit_[i], &msat);
    if (msat) out.status |= kMomentSaturated;
  }
  out.transition = {true, tilt, forward, air.airspeed_m_s, blend, aero.ned_N, pc.course, pc.accel};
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
  // In the position channels' frame, with its kinematic acceleration (path.h): on a path the
  // channels' x2' is the frame's acceleration, not NED's.
  const std::array<T, 2> v = ToPathFrame(out->transition.path_course_rad, out->v_applied[1], out->v_applied[2]);
  out->v_applied[1] = v[0] + out->transition.path_accel[0];
  out->v_applied[2] = v[1] + out->transition.path_accel[1];
}

TRICERT_INSTANTIATE_ON_CONTROLLER_SCALARS(class TransitionController)
template PathCoordinates<double> PathCoordinatesOf(const Measurement<double>&, const Reference<double>&) noexcept;

}  // namespace tricert::controller
