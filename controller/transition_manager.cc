#include "controller/transition_manager.h"

#include <cmath>

namespace tricert::controller {

TransitionConfigIssue CheckTransitionConfig(const TransitionConfig& c) noexcept {
  constexpr double kHalfPi = std::numbers::pi / 2;
  const Range pos = Range::Positive();
  IssueFinder k;
  k.Check("blend_airspeed_m_s", c.blend_airspeed_m_s, Range::NonNegative(), "m/s");
  k.Check("transition_airspeed_m_s", c.transition_airspeed_m_s, Range::Above(c.blend_airspeed_m_s), "m/s",
          "blend_airspeed_m_s");
  k.Check("fixed_wing_tilt_rad", c.fixed_wing_tilt_rad, Range::LeftOpen(0, kHalfPi), "rad");
  k.Check("transition_tilt_rad", c.transition_tilt_rad, Range::Open(0, c.fixed_wing_tilt_rad), "rad",
          "fixed_wing_tilt_rad");
  k.Check("fixed_wing_tilt_tolerance_rad", c.fixed_wing_tilt_tolerance_rad, Range::LeftOpen(0, 0.1), "rad");
  k.Check("tilt_rate_rad_s", c.tilt_rate_rad_s, pos, "rad/s");
  k.Check("tilt_gain_1_s", c.tilt_gain_1_s, pos, "1/s");
  k.Check("p2_duration_s", c.p2_duration_s, pos, "s");
  k.Check("back_tilt_duration_s", c.back_tilt_duration_s, Range::Closed(0.1, 10), "s");
  k.Check("back_duration_s", c.back_duration_s, Range::Closed(0.1, 20), "s");
  k.Check("back_ramp_s", c.back_ramp_s, Range::LeftOpen(0, c.back_duration_s), "s", "back_duration_s");
  k.Check("back_handback_airspeed_m_s", c.back_handback_airspeed_m_s, Range::LeftOpen(0, c.blend_airspeed_m_s),
          "m/s", "blend_airspeed_m_s");
  k.Check("back_deceleration_m_s2", c.back_deceleration_m_s2, Range::Closed(0.5, 10), "m/s^2");
  k.Check("hold_gain_1_s", c.hold_gain_1_s, pos, "1/s");
  k.Check("transition_pitch_rad", c.transition_pitch_rad,
          Range::Open(-std::numbers::pi / 4, std::numbers::pi / 4), "rad");
  // Negative: the pitch law must be able to ask for less than the zero-alpha lift cl0.
  k.Check("alpha_min_rad", c.alpha_min_rad, Range::Open(-kHalfPi, 0), "rad");
  k.Check("alpha_max_transition_rad", c.alpha_max_transition_rad, Range::Open(c.alpha_min_rad, kHalfPi),
          "rad", "alpha_min_rad");
  k.Check("alpha_max_rad", c.alpha_max_rad, Range::RightOpen(c.alpha_max_transition_rad, kHalfPi), "rad",
          "alpha_max_transition_rad");
  k.Check("airspeed_gain_1_s", c.airspeed_gain_1_s, pos, "1/s");
  k.Check("forward_thrust_max_N", c.forward_thrust_max_N, pos, "N");
  k.Check("fixed_wing_cos_guard", c.fixed_wing_cos_guard, Range::Open(0, 1));
  k.Check("front_thrust_share", c.front_thrust_share, Range::LeftOpen(0, 1));
  k.Check("cl_alpha", c.cl_alpha, pos, "1/rad");
  k.Check("cd_p", c.cd_p, Range::NonNegative());
  k.Check("oswald_e", c.oswald_e, Range::LeftOpen(0, 1));
  k.Check("blend_m_1_rad", c.blend_m_1_rad, pos, "1/rad");
  k.Check("alpha0_rad", c.alpha0_rad, Range::Open(0, kHalfPi), "rad");
  k.Check("wing_area_m2", c.wing_area_m2, pos, "m^2");
  k.Check("aspect_ratio", c.aspect_ratio, pos);
  k.Check("air_density_kg_m3", c.air_density_kg_m3, pos, "kg/m^3");
  k.Check("cl0", c.cl0, Range::Any());
  return k.issue();
}

template <typename T>
TransitionManager<T>::TransitionManager(const TransitionConfig& c)
    : v_blend_(Cast<T>(c.blend_airspeed_m_s)),
      inv_blend_span_(Cast<T>(1.0 / (c.transition_airspeed_m_s - c.blend_airspeed_m_s))),
      v_trans_(Cast<T>(c.transition_airspeed_m_s)),
      a_tr_(Cast<T>(c.transition_tilt_rad)),
      a_fw_(Cast<T>(c.fixed_wing_tilt_rad)),
      a_tol_(Cast<T>(c.fixed_wing_tilt_tolerance_rad)),
      rate_(Cast<T>(c.tilt_rate_rad_s)),
      k_tilt_(Cast<T>(c.tilt_gain_1_s)),
      p2_rate_(Cast<T>(1.0 / c.p2_duration_s)),
      theta_tr_(Cast<T>(c.transition_pitch_rad)),
      alpha_min_(Cast<T>(c.alpha_min_rad)),
      alpha_max_tr_(Cast<T>(c.alpha_max_transition_rad)),
      alpha_max_(Cast<T>(c.alpha_max_rad)),
      k_v_(Cast<T>(c.airspeed_gain_1_s)),
      f_max_(Cast<T>(c.forward_thrust_max_N)),
      cos_guard_(Cast<T>(c.fixed_wing_cos_guard)),
      share_(Cast<T>(c.front_thrust_share)),
      back_rate_(Cast<T>(c.fixed_wing_tilt_rad / c.back_tilt_duration_s)),
      inv_back_ramp_(Cast<T>(1.0 / c.back_ramp_s)),
      back_dec_(Cast<T>(c.back_deceleration_m_s2)),
      back_dur_(Cast<T>(c.back_duration_s)),
      v_hand_(Cast<T>(c.back_handback_airspeed_m_s)),
      k_hold_(Cast<T>(c.hold_gain_1_s)),
      polar_(model::CastAeroPolar<T>({.cl0 = c.cl0, .cl_alpha = c.cl_alpha, .cd_p = c.cd_p, .oswald_e = c.oswald_e,
                                      .aspect_ratio = c.aspect_ratio, .blend_m_1_rad = c.blend_m_1_rad,
                                      .alpha0_rad = c.alpha0_rad})),
      wing_area_(Cast<T>(c.wing_area_m2)),
      half_rho_(Cast<T>(0.5 * c.air_density_kg_m3)),
      snap_(Cast<T>(1e-3)),
      known_aero_(c.known_aero) {}

template <typename T>
T TransitionManager<T>::BlendFactor(const T& va) const noexcept {
  return Clamp(T((va - v_blend_) * inv_blend_span_), T(0), T(1));
}

template <typename T>
T TransitionManager<T>::TiltTarget(bool requested, const T& p2) const noexcept {
  if (!requested) return T(0);
  // p within 1e-3 of 1 counts as 1: the smooth stop of CalcDerivative approaches 1 only
  // exponentially, and fixed-wing must be exactly the fixed-wing tilt.
  const T p = IsLess(p2, T(1) - Cast<T>(1e-3)) ? Clamp(p2, T(0), T(1)) : T(1);
  return a_tr_ + p * (a_fw_ - a_tr_);
}

template <typename T>
T TransitionManager<T>::CommandedTilt(bool requested, const TransitionState<T>& s) const noexcept {
  const T target = TiltTarget(requested, s.p2);
  return IsLess(Abs(T(target - s.tilt_rad)), snap_) ? target : s.tilt_rad;
}

template <typename T>
T TransitionManager<T>::TiltProgress(const T& tilt) const noexcept {
  return Clamp(T((tilt - a_tr_) / (a_fw_ - a_tr_)), T(0), T(1));
}

namespace {
/// k within 1e-3 of 1 counts as handed back (the continuous form approaches 1 only
/// exponentially, as p2 does).
template <typename T>
bool HandedBack(const TransitionState<T>& s) noexcept {
  return !IsLess(s.hand, T(1) - Cast<T>(1e-3));
}
}  // namespace

template <typename T>
TransitionPhase TransitionManager<T>::PhaseOf(bool requested, const TransitionState<T>& s) const noexcept {
  if (requested) {
    if (!IsLess(CommandedTilt(requested, s), T(a_fw_ - a_tol_))) return TransitionPhase::kFixedWing;
    return IsLess(T(0), s.p2) ? TransitionPhase::kP2 : TransitionPhase::kP1;
  }
  if (!IsLess(T(0), s.p2)) return TransitionPhase::kHover;
  return HandedBack(s) ? TransitionPhase::kHoverAfterBack : TransitionPhase::kBack;
}

template <typename T>
bool TransitionManager<T>::XReleased(bool requested, const TransitionState<T>& s) const noexcept {
  const TransitionPhase p = PhaseOf(requested, s);
  return p != TransitionPhase::kHover && p != TransitionPhase::kHoverAfterBack;
}

template <typename T>
T TransitionManager<T>::BackMulticopterWeight(const TransitionState<T>& s, const T& blend) const noexcept {
  const T b = Clamp(T(s.back_s * inv_back_ramp_), T(0), T(1));
  return Min(b, T(T(1) - blend));
}

template <typename T>
T TransitionManager<T>::BrakingAcceleration(const T& v) const noexcept {
  // Odd in v and Lipschitz: the k_v part acts near rest, the deceleration limit above it.
  return -Clamp(T(k_v_ * v), T(-back_dec_), back_dec_);
}

template <typename T>
T TransitionManager<T>::BrakingPitch(const T& forward, const T& rotor_up, const AirData<T>& air) const noexcept {
  using std::atan2;
  return Min(T(atan2(T(-forward), rotor_up)), T(alpha_max_ + air.gamma_rad));
}

template <typename T>
TransitionState<T> TransitionManager<T>::CalcDerivative(const TransitionState<T>& s, bool requested, const T& va,
                                                        const T& x, const T& x_dot) const noexcept {
  TransitionState<T> d;
  const TransitionPhase phase = PhaseOf(requested, s);
  const bool back = phase == TransitionPhase::kBack;
  const T rate = back ? back_rate_ : rate_;
  d.tilt_rad = Clamp(T(k_tilt_ * (TiltTarget(requested, s.p2) - s.tilt_rad)), T(-rate), rate);
  // The x hold tracks the measured x until the hand-back, then brakes to rest.
  if (phase == TransitionPhase::kHoverAfterBack) {
    d.x_hold_m = s.x_hold_dot_m_s;
    d.x_hold_dot_m_s = BrakingAcceleration(s.x_hold_dot_m_s);
  } else {
    d.x_hold_m = x_dot + k_hold_ * (x - s.x_hold_m);
    d.x_hold_dot_m_s = k_hold_ * (x_dot - s.x_hold_dot_m_s);
  }
  if (back) {
    // The clock runs, and the hand-back (latched, Lipschitz as P2's ramp below) starts once
    // the tilt is back (within 1 mrad, ramped over the next), b reached 1 (ramped over 5 %
    // of back_ramp_s), and the airspeed is below the hand-back airspeed or the clock passed
    // back_duration_s (each ramped over 0.5 m/s or 0.5 s).
    d.back_s = T(1);
    const T tilt_back = Clamp(T((T(2) * snap_ - Abs(s.tilt_rad)) / snap_), T(0), T(1));
    const T ramp_done = Clamp(T((s.back_s * inv_back_ramp_ - T(1)) * T(20)), T(0), T(1));
    const T slow = Max(Clamp(T((v_hand_ - va) * T(2)), T(0), T(1)), Clamp(T((s.back_s - back_dur_) * T(2)), T(0), T(1)));
    const T by_condition = Min(tilt_back, Min(ramp_done, slow));
    const T by_phase = Clamp(T(s.hand * T(20)), T(0), T(1));
    const T stop = Clamp(T((T(1) - s.hand) * T(50)), T(0), T(1));
    d.hand = T(2) * Max(by_condition, by_phase) * stop;
  }
  // P2 latches: once started it runs to p = 1 whatever the airspeed does. Written Lipschitz
  // in the state (CVODE cannot step across a switch at tight tolerances): the rate ramps in
  // over 0.5 m/s above the transition airspeed, or with p itself over its first 5 %, and
  // out over its last 2 %:  p' = rate max(ramp(Va), ramp(p)) min(1, (1 - p) / 0.02).
  if (!requested) {
    d.p2 = T(0);
    return d;
  }
  const T by_airspeed = Clamp(T((va - v_trans_) * T(2)), T(0), T(1));
  const T by_phase = Clamp(T(s.p2 * T(20)), T(0), T(1));
  const T stop = Clamp(T((T(1) - s.p2) * T(50)), T(0), T(1));
  d.p2 = p2_rate_ * Max(by_airspeed, by_phase) * stop;
  return d;
}

template <typename T>
void TransitionManager<T>::Advance(const T& dt, bool requested, const T& va, TransitionState<T>* s, const T& x,
                                   const T& x_dot) const noexcept {
  const TransitionState<T> d = CalcDerivative(*s, requested, va, x, x_dot);
  const T gap = TiltTarget(requested, s->p2) - s->tilt_rad;
  // Never past the target; the last milliradian is closed in one step, so that the
  // command reaches the target (fixed-wing: exactly 90 deg, no residual -z_b thrust).
  const T step = Clamp(T(dt * d.tilt_rad), T(-Abs(gap)), Abs(gap));
  s->tilt_rad = IsLess(Abs(gap), snap_) ? T(s->tilt_rad + gap) : T(s->tilt_rad + step);
  s->p2 = Clamp(T(s->p2 + dt * d.p2), T(0), T(1));
  s->back_s = s->back_s + dt * d.back_s;
  s->hand = Clamp(T(s->hand + dt * d.hand), T(0), T(1));
  s->x_hold_m = s->x_hold_m + dt * d.x_hold_m;
  s->x_hold_dot_m_s = s->x_hold_dot_m_s + dt * d.x_hold_dot_m_s;
}

template <typename T>
std::uint32_t TransitionManager<T>::PhaseBits(bool requested, const TransitionState<T>& s) const noexcept {
  switch (PhaseOf(requested, s)) {
    case TransitionPhase::kP1: return kTransitionP1;
    case TransitionPhase::kP2: return kTransitionP2;
    case TransitionPhase::kFixedWing: return kFixedWing;
    case TransitionPhase::kBack: return kBackTransition;
    default: return 0;
  }
}

template <typename T>
bool TransitionManager<T>::FixedWingGuard(const T& tilt) const noexcept {
  using std::cos;
  return IsLess(T(cos(tilt)), cos_guard_);
}

template <typename T>
T TransitionManager<T>::LiftCoefficient(const T& alpha) const noexcept {
  return model::CalcLiftDrag(polar_, alpha).cl;
}

template <typename T>
T TransitionManager<T>::DragCoefficient(const T& alpha) const noexcept {
  return model::CalcLiftDrag(polar_, alpha).cd;
}

template <typename T>
AirData<T> TransitionManager<T>::CalcAirData(const T& phi, const T& theta, const T& psi, const T& h_dot,
                                             const T& x_dot, const T& y_dot,
                                             const std::array<T, 3>& wind) const noexcept {
  using std::atan2;
  using std::sqrt;
  AirData<T> a;
  const T vn = x_dot - wind[0], ve = y_dot - wind[1], vd = T(-h_dot) - wind[2];
  // v_body = R^T v_ned (doc 01 s1).
  a.v_body = model::ToBody(model::BodyToNed(phi, theta, psi), {vn, ve, vd});
  const T& u = a.v_body[0];
  const T& w = a.v_body[2];
  a.airspeed_m_s = sqrt(u * u + a.v_body[1] * a.v_body[1] + w * w);
  const T tiny = Cast<T>(0.1);
  if (IsLess(tiny, a.airspeed_m_s)) {
    a.alpha_rad = atan2(w, u);
    a.gamma_rad = atan2(T(-vd), T(sqrt(vn * vn + ve * ve)));
  }
  a.q_pa = half_rho_ * a.airspeed_m_s * a.airspeed_m_s;
  return a;
}

template <typename T>
KnownAeroForce<T> TransitionManager<T>::CalcKnownAero(const AirData<T>& air, const T& phi, const T& theta,
                                                      const T& psi) const noexcept {
  using std::cos;
  using std::sin;
  KnownAeroForce<T> f;
  if (!known_aero_) return f;
  const T qs = air.q_pa * wing_area_;
  const model::LiftDrag<T> k = model::CalcLiftDrag(polar_, air.alpha_rad);
  f.lift_N = qs * k.cl;
  f.drag_N = qs * k.cd;
  const T ca = cos(air.alpha_rad), sa = sin(air.alpha_rad);
  // B&M eq. 4.19: C_X = -C_D cos(a) + C_L sin(a), C_Z = -C_D sin(a) - C_L cos(a).
  f.body_N = {f.lift_N * sa - f.drag_N * ca, T(0), T(-f.lift_N * ca - f.drag_N * sa)};
  f.ned_N = model::ToNed(model::BodyToNed(phi, theta, psi), f.body_N);
  return f;
}

template <typename T>
T TransitionManager<T>::ThrustWithKnownLift(const T& up_required, const T& aero_up, const T& phi,
                                            const T& theta, const T& tilt, const T& cos_floor,
                                            const T& thrust_min, const T& thrust_max) const noexcept {
  using std::cos;
  using std::sin;
  using std::tan;
  // The tilted front rotors' forward force s_f u1 tan(a_c) along x_b lifts by sin(theta).
  const T t = FixedWingGuard(tilt) ? T(0) : T(tan(tilt));
  const T c = Max(T(cos(phi) * cos(theta) + sin(theta) * share_ * t), cos_floor);
  return Clamp(T((up_required - aero_up) / c), thrust_min, thrust_max);
}

template <typename T>
T TransitionManager<T>::TiltedForwardForce(const T& u1, const T& tilt) const noexcept {
  using std::tan;
  return FixedWingGuard(tilt) ? T(0) : T(share_ * u1 * tan(tilt));
}

template <typename T>
T TransitionManager<T>::ThrustForForwardForce(const T& forward, const T& tilt) const noexcept {
  using std::tan;
  const T t = tan(tilt);
  return IsLess(Cast<T>(1e-6), t) ? T(forward / (share_ * t)) : T(0);
}

template <typename T>
T TransitionManager<T>::FixedWingPitch(const T& up_required, const T& forward_thrust, const AirData<T>& air,
                                       const T& phi, const T& theta, const T& tilt,
                                       const T& rotor_up) const noexcept {
  using std::cos;
  using std::sin;
  const T qs = Max(T(air.q_pa * wing_area_), Cast<T>(1e-3));
  const T lift = (up_required - sin(theta) * forward_thrust - rotor_up) / Max(T(cos(phi)), T(0.5));
  const T cap = alpha_max_tr_ + TiltProgress(tilt) * (alpha_max_ - alpha_max_tr_);
  const T alpha = Clamp(T((lift / qs - polar_.cl0) / polar_.cl_alpha), alpha_min_, cap);
  return alpha + air.gamma_rad;
}

template <typename T>
T TransitionManager<T>::BlendedPitch(const T& blend, const T& theta_fw) const noexcept {
  return (T(1) - blend) * theta_tr_ + blend * theta_fw;
}

template <typename T>
T TransitionManager<T>::ForwardThrust(const T& v_cmd, const AirData<T>& air, const KnownAeroForce<T>& aero,
                                      const T& m, const T& g) const noexcept {
  using std::cos;
  using std::sin;
  const T f = (m * k_v_ * (v_cmd - air.airspeed_m_s) + aero.drag_N + m * g * sin(air.gamma_rad)) /
              Max(T(cos(air.alpha_rad)), T(0.5));
  return Clamp(f, T(0), f_max_);
}

TRICERT_INSTANTIATE_ON_CONTROLLER_SCALARS(class TransitionManager)

}  // namespace tricert::controller
