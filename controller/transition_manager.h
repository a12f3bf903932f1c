#pragma once
/// @file
/// The transition manager of the tilt-rotor (issue 3, deliverable 4; doc 01 s8): the front
/// tilt scheduled with airspeed, the outer-loop blend from multicopter thrust vectoring to
/// fixed-wing guidance, the wing's lift and drag as KNOWN terms, and the fixed-wing
/// airspeed and altitude laws. Written once for every scalar T; every function is
/// noexcept, allocation-free and freestanding (the firmware can run it). The controller
/// that flies it is controller/transition_controller.h.
///
/// Phases (the PX4 tiltrotor front transition, Tiltrotor::update_transition_state, with its
/// parameters VT_ARSP_BLEND, VT_ARSP_TRANS, VT_TILT_TRANS, VT_TILT_FW, VT_TRANS_P2_DUR):
///  - hover (no airspeed commanded): tilt target 0; the BLF position loop of doc 01 s4.
///  - P1 (airspeed commanded, Va below the transition airspeed): tilt target
///    transition_tilt (the tilted rotors accelerate the vehicle); the x channel is released
///    (PX4 turns multicopter position control off in the front transition); pitch from
///    the blend below; altitude by the rotor thrust with the wing's lift known.
///  - P2 (Va reached the transition airspeed once; latched): the phase variable p goes
///    0 -> 1 in p2_duration_s and the tilt target transition_tilt -> fixed_wing_tilt.
///  - fixed-wing (commanded tilt within fixed_wing_tilt_tolerance of fixed_wing_tilt):
///    airspeed through the front rotors' forward thrust, altitude through pitch, the
///    cross-track through roll, heading held by the yaw channel.
///
/// The equations (sources in brackets):
///  - blend factor w = clamp((Va - V_blend) / (V_trans - V_blend), 0, 1)  [PX4, the same
///    two speeds as the allocation's elevon blend, controller/allocation.h];
///  - tilt target a* = 0 (hover), a_tr + p (a_fw - a_tr) (transition), and the command
///    a' = clamp(k_a (a* - a), -rate, +rate)  [rate-limited below the servo's 10.5 rad/s,
///    doc 01 s8]; p' = 1 / p2_duration_s once Va >= V_trans or p > 0, until p = 1 (ramped
///    in over 0.5 m/s or p's first 5 % and out over its last 2 %, Lipschitz for CVODE);
///  - known aerodynamic force of the wing (model/aerodynamics.h, the plant's own C_L and
///    C_D with the B&M eq. 4.9-4.11 post-stall blend, at the measured alpha and Va, no
///    elevon, rate or side-force terms): body (X, Z) = q S (C_L sin a - C_D cos a,
///    -C_L cos a - C_D sin a), q = rho Va^2 / 2;
///  - altitude: the rotors give what the wing does not,
///    u1 = (m (v_h + g) - F_aero,up) / (cos(phi) cos(theta) + sin(theta) s_f tan(a_c)),
///    s_f the front pair's share of u1 (their forward force s_f u1 tan(a_c) is along x_b);
///    so positive lift REDUCES the thrust demand and the altitude observer sees only the
///    residual (doc 01 s8, mechanism 1);
///  - attitude from the force direction (m v_x - F_aero,N, m v_y - F_aero,E, m (v_h + g)),
///    the x component 0 once released (doc 01 s4's conversion with the thrust replaced by
///    the required vertical force: the same law in hover, and g tan(phi) = a_lateral, the
///    coordinated turn, in wing-borne flight: no division by u1, doc 01 s8 mechanism 2);
///  - pitch: theta_d = (1 - w) theta_tr + w theta_fw, theta_fw = alpha_d + gamma (gamma
///    the measured flight-path angle), alpha_d = (C_L,req - cl0) / cl_alpha clamped to
///    [alpha_min, alpha_cap], C_L,req = (m (v_h + g) - sin(theta) F_fwd - U_extra) /
///    (cos(phi) q S), U_extra the rotors' vertical force beyond the altitude law's (P2);
///    alpha_cap = alpha_max_transition + s (alpha_max - alpha_max_transition) with s the
///    tilt's progress from transition_tilt to fixed_wing_tilt: during the acceleration the
///    wing may not take the whole weight, or the rotors' forward force (their thrust times
///    tan(a_c)) would vanish before the transition airspeed (the "transition hang");
///  - forward thrust (P2 and fixed-wing): F_fwd = (m k_v (V_cmd - Va) + D + m g sin(gamma))
///    / cos(alpha), clamped to [0, forward_thrust_max_N]  [a TECS-like speed loop with the
///    known drag D as feed-forward; B&M ch. 6.4 airspeed hold with throttle]. In the
///    fixed-wing guard of the allocation (cos(a_c) < fixed_wing_cos_guard) it is the front
///    pair's thrust and u1 = 0; in P2 before the guard it acts through the tilt:
///    u1 = max(u1_altitude, p F_fwd / (s_f tan(a_c))), so the forward force is continuous
///    across the guard and u1 goes to zero with cos(a_c) (without it the wing took the
///    weight at ~81 deg of tilt, the rotors' thrust and forward force dropped to zero, and
///    CVODE stalled on the rotors' sqrt(T) at zero thrust).
///
/// Back-transition (PX4 Tiltrotor::update_transition_state, TRANSITION_BACK, and its
/// parameters VT_BT_TILT_DUR, VT_B_TRANS_RAMP, VT_B_DEC_MSS, VT_B_TRANS_DUR): the commanded
/// airspeed returns to 0 after the front transition started (p > 0):
///  - the forward thrust is cut (F_fwd = 0) once the tilt command leaves the allocation's
///    fixed-wing guard (its first step, 6 ms at 1.57 rad/s; until then the airspeed loop's
///    speed-holding thrust, D + m g sin(gamma), keeps the front pair's differential-thrust
///    yaw: PX4 ramps the fixed-wing throttle down before it tilts back); the tilt target is 0 and the command moves at
///    back_tilt_rate = fixed_wing_tilt / back_tilt_duration_s (VT_BT_TILT_DUR), rate-limited
///    below the servo's rate (the scenario checks it);
///  - the back-transition clock c (c' = 1) gives the multicopter ramp b = clamp(c /
///    back_ramp_s, 0, 1) (VT_B_TRANS_RAMP), and the pitch is theta_d = (1 - m) theta_fw +
///    m theta_mc with m = min(b, 1 - w): the fixed-wing pitch law (altitude through the
///    wing) while the wing can carry the vehicle, the braking pitch below once the rotors
///    ramped up (pitching up for braking at speed would make the wing climb: the wing's
///    lift, not the rotors', would grow). The ramp weights the pitch law only; the rotors'
///    thrust keeps the altitude law's full authority (h is checked throughout);
///  - braking (VT_B_DEC_MSS) along x, the released channel (the transition flies north):
///    a_brake = -sign(x') min(back_deceleration, k_v |x'|), at most: the rotors tilt the
///    force m a_brake - F_aero,N back against what they carry, theta_mc = atan2(-(that
///    force along the heading), m (v_h + g) - F_aero,up), capped at alpha_max + gamma so the
///    wing stays below its stall (the drag and the rotors brake; what they cannot give, the
///    deceleration lacks); phi comes from the force direction as in hover;
///  - the rotors take back the lift as the wing loses it: u1 is the altitude law with the
///    wing's lift known (ThrustWithKnownLift), as in P1;
///  - hand-back (PX4: the tilt back and the speed below MPC_XY_CRUISE, or VT_B_TRANS_DUR
///    passed): once the commanded tilt is within 1 mrad of 0, b = 1, and Va <
///    back_handback_airspeed (<= V_blend: the wing no longer lifts much, so the hover law's
///    attitude, which ignores it, is right) or c >= back_duration_s, the hand-back variable
///    k goes 0 -> 1 in 0.5 s (latched), the attitude command blending linearly from the
///    back-transition's to the hover law's (bumpless); at k = 1 the x channel is back in
///    charge (multicopter position loop).
///  - the x hold (the rule for the position after hand-back): the states (x_r, v_r) track
///    the measured (x, x') while x is released, x_r' = x' + k_h (x - x_r), v_r' = k_h
///    (x' - v_r) (k_h = hold_gain_1_s); at hand-back they are the x channel's reference
///    (r, r') = (x_r, v_r), so e1 and the velocity error start at ~0 (bumpless), and from
///    then on v_r' = a_brake(v_r), x_r' = v_r: the reference brakes by the
///    back-transition's own law and holds where it comes to rest.

#include <array>
#include <cstdint>
#include <numbers>

#include "common/range.h"
#include "common/scalars.h"
#include "controller/status.h"
#include "model/aero_polar.h"
#include "model/rotation.h"

namespace tricert::controller {

/// Host-side configuration. Sources: "PX4" = the VTOL parameters named above (their
/// defaults are for lighter wings); "doc01 sN"; "aero" = model/aerodynamics.h (filled by
/// TransitionAeroFromVehicle). Validated by CheckTransitionConfig / ValidateOrThrow.
struct TransitionConfig {
  // Schedule.
  /// Blend airspeed [m/s], >= 0: the fixed-wing pitch law starts to take over. PX4
  /// VT_ARSP_BLEND (8 m/s); default 10 m/s: this wing stalls in level flight below
  /// 12.5 m/s (model/trim.h), so PX4's 10 m/s transition airspeed would tilt to fixed-wing
  /// before the wing can carry the vehicle.
  double blend_airspeed_m_s{10.0};
  /// Transition airspeed [m/s], > blend: P2 (tilt to fixed-wing) starts. PX4 VT_ARSP_TRANS
  /// (10 m/s); default 16 m/s, where level flight needs alpha of about 12 deg (between the
  /// 15 and 18 m/s trims, 14.2 and 8.3 deg) against the 23.6 deg stall.
  double transition_airspeed_m_s{16.0};
  /// Collective tilt of P1 [rad], in (0, fixed_wing_tilt). PX4 VT_TILT_TRANS (0.3 of 90 deg
  /// = 27 deg); default 40 deg: 0.6 x 88 N x tan(40 deg) = 44 N of forward force in hover.
  double transition_tilt_rad{40.0 * std::numbers::pi / 180.0};
  /// Collective tilt of fixed-wing flight [rad], in (0, pi/2]. PX4 VT_TILT_FW (90 deg).
  double fixed_wing_tilt_rad{std::numbers::pi / 2};
  /// The command counts as at the fixed-wing tilt within this [rad], in (0, 0.1]. Default
  /// 0.5 deg (the allocation's fixed-wing guard acts from 89.43 deg).
  double fixed_wing_tilt_tolerance_rad{0.5 * std::numbers::pi / 180.0};
  /// Rate limit of the commanded collective tilt [rad/s], > 0; keep it at or below the
  /// servo's tilt_rate_limit_rad_s (10.5, doc01 s8) so the servo follows. Default 3.
  double tilt_rate_rad_s{3.0};
  /// Gain of the command's approach to its target [1/s], > 0 (k_a above); the sampled
  /// step needs k_a dt < 1. Default 20.
  double tilt_gain_1_s{20.0};
  /// Duration of P2's phase ramp [s], > 0. PX4 VT_TRANS_P2_DUR (0.5 s).
  double p2_duration_s{0.5};

  // Back-transition (PX4 TRANSITION_BACK; the file comment has the equations).
  /// Time to tilt back from fixed_wing_tilt to 0 [s], in [0.1, 10]: the tilt-back rate is
  /// fixed_wing_tilt / this, at most the servo's rate (the scenario checks it). PX4
  /// VT_BT_TILT_DUR (1 s, [0.1, 10]).
  double back_tilt_duration_s{1.0};
  /// Ramp of the multicopter weight b from 0 to 1 [s], in (0, back_duration_s]. PX4
  /// VT_B_TRANS_RAMP (3 s, [0, 20]; PX4 too keeps it within VT_B_TRANS_DUR).
  double back_ramp_s{3.0};
  /// Braking deceleration of the back-transition and of the x hold [m/s^2], in [0.5, 10].
  /// PX4 VT_B_DEC_MSS (2 m/s^2, [0.5, 10]).
  double back_deceleration_m_s2{2.0};
  /// The hand-back no longer waits for Va < back_handback_airspeed after this [s], in
  /// [0.1, 20]. PX4 VT_B_TRANS_DUR (10 s, [0.1, 20]).
  double back_duration_s{10.0};
  /// x is handed back below this airspeed [m/s], in (0, blend_airspeed_m_s]. PX4 ends the
  /// back-transition below MPC_XY_CRUISE (5 m/s); default 5 m/s (the wing's lift is then at
  /// most q S C_L,max ~ 14 N of the 88 N weight).
  double back_handback_airspeed_m_s{5.0};
  /// Gain k_h of the x hold's tracking of the measured x while x is released [1/s], > 0;
  /// the sampled step needs k_h dt < 1 (the scenario checks it). Default 20.
  double hold_gain_1_s{20.0};

  // Longitudinal and lateral guidance.
  /// Pitch held in P1 below the blend airspeed [rad], in (-pi/4, pi/4). Default 3 deg (the
  /// wing at a small positive alpha while the tilted rotors accelerate).
  /// (alpha_min_rad below: in (-pi/2, 0), so that the pitch law can always command less
  /// than the zero-alpha lift cl0 > 0 and unload the wing.)
  double transition_pitch_rad{3.0 * std::numbers::pi / 180.0};
  /// Angle-of-attack range of the fixed-wing pitch law [rad]: alpha_min < alpha_max_transition
  /// <= alpha_max < the stall (23.6 deg, model/aerodynamics.h StallAngle). Defaults -5, 8
  /// and 15 deg (15 deg leaves 8.6 deg to the stall; 8 deg keeps, at the 16 m/s transition
  /// airspeed, about 20 N on the rotors and so their forward force).
  double alpha_min_rad{-5.0 * std::numbers::pi / 180.0};
  double alpha_max_transition_rad{8.0 * std::numbers::pi / 180.0};
  double alpha_max_rad{15.0 * std::numbers::pi / 180.0};
  /// Airspeed loop gain k_v [1/s], > 0. Default 0.8 (a ~1.25 s speed time constant).
  double airspeed_gain_1_s{0.8};
  /// Forward thrust limit [N], > 0: two front rotors, default 2 x 75 N (doc01 s8).
  double forward_thrust_max_N{150.0};
  /// Below this cos(a_c) the rotors give no -z_b thrust (the allocation's front_cos_guard,
  /// default 0.01): the manager commands u1 = 0 and the forward thrust instead. In (0, 1).
  double fixed_wing_cos_guard{0.01};
  /// Front pair's share of u1 in pitch balance, in (0, 1]: L2 V_f = ly T_2 gives
  /// V_f / u1 = 1 / (1 + cos(g3) L2 / ly) (0.607 for the defaults; TransitionAeroFromVehicle
  /// derives it). It sizes the tilted rotors' forward force s_f u1 tan(a_c) in the
  /// altitude law (a feed-forward: the observer sees the real rotor force).
  double front_thrust_share{0.607};
  /// true: the wing's lift and drag are known terms of the altitude law and the observers
  /// (doc01 s8). false only to show what they do: the observers then estimate the whole
  /// wing as a disturbance (the fixed-wing pitch law still inverts C_L).
  bool known_aero{true};

  // The wing (aero; TransitionAeroFromVehicle copies the plant's values).
  double cl0{0.28};              ///< lift at alpha = 0. aero
  double cl_alpha{3.45};         ///< lift slope [1/rad], > 0. aero
  double cd_p{0.0437};           ///< parasitic drag, >= 0. aero
  double oswald_e{0.9};          ///< Oswald efficiency, in (0, 1]. aero
  double blend_m_1_rad{50.0};    ///< stall blend sharpness [1/rad], > 0. aero
  double alpha0_rad{0.4712};     ///< stall blend angle [rad], in (0, pi/2). aero
  double wing_area_m2{0.5746};   ///< S [m^2], > 0. doc01 s2
  double aspect_ratio{11.765};   ///< b^2 / S, > 0. doc01 s2
  double air_density_kg_m3{1.225};  ///< rho [kg/m^3], > 0. ISA sea level
};

/// The first invalid field: its name, value, the accepted range and unit (common/range.h;
/// field == nullptr when valid). Noexcept and freestanding; the host's ValidateOrThrow
/// (controller/transition_config.h) throws it as a ConfigError. The conditions that need
/// the vehicle or the sample period (alpha below the stall, the tilt rate within the
/// servo's, k_a dt < 1, the forward thrust within the rotors') are the scenario's
/// (sim/scenario.h ValidateOrThrow(Scenario)).
using TransitionConfigIssue = ConfigIssue;
TransitionConfigIssue CheckTransitionConfig(const TransitionConfig& config) noexcept;

/// The manager's own states (plain scalars, ODE states in continuous mode).
template <typename T>
struct TransitionState {
  T tilt_rad{0};  ///< the commanded collective tilt a_c [rad]
  T p2{0};        ///< P2 phase variable in [0, 1] (latched once > 0)
  T back_s{0};    ///< back-transition clock c [s] (0 until the back-transition starts)
  T hand{0};      ///< hand-back variable k in [0, 1] (latched once > 0)
  T x_hold_m{0};        ///< x hold position x_r [m] (tracks x while x is released)
  T x_hold_dot_m_s{0};  ///< its rate v_r [m/s]
};

/// The manager's phase, from the request and the state (PhaseOf).
enum class TransitionPhase { kHover, kP1, kP2, kFixedWing, kBack, kHoverAfterBack };

/// Air data from the measured state and a wind estimate (without one the ground velocity
/// stands in for the air velocity; a flight build would take a pitot and vane).
template <typename T>
struct AirData {
  std::array<T, 3> v_body{};  ///< R^T (x', y', -h') [m/s], FRD
  T airspeed_m_s{0};          ///< |v_body|
  T alpha_rad{0};             ///< atan2(w, u); 0 below 0.1 m/s
  T gamma_rad{0};             ///< air-relative flight-path angle; 0 below 0.1 m/s
  T q_pa{0};                  ///< rho Va^2 / 2 [Pa]
};

/// The wing's known force: body (X, 0, Z) and NED (N, E, D) [N].
template <typename T>
struct KnownAeroForce {
  std::array<T, 3> body_N{};
  std::array<T, 3> ned_N{};
  T lift_N{0};  ///< q S C_L (perpendicular to the airspeed, in the body x-z plane)
  T drag_N{0};  ///< q S C_D (along -airspeed)
  T Up() const { return -ned_N[2]; }
};

template <typename T>
class TransitionManager {
 public:
  /// @pre CheckTransitionConfig(config).ok() (host side).
  explicit TransitionManager(const TransitionConfig& config);

  /// w = clamp((Va - V_blend) / (V_trans - V_blend), 0, 1).
  T BlendFactor(const T& airspeed_m_s) const noexcept;
  /// The tilt target a*: 0 when not requested, else a_tr + p2 (a_fw - a_tr).
  T TiltTarget(bool requested, const T& p2) const noexcept;
  /// The tilt to command for a state: its tilt_rad, or the target once within 1 mrad of it
  /// (the continuous form approaches its target exponentially; fixed-wing is then exactly
  /// the fixed-wing tilt, with no residual -z_b thrust).
  T CommandedTilt(bool requested, const TransitionState<T>& s) const noexcept;
  /// Progress of the commanded tilt from a_tr to a_fw, in [0, 1].
  T TiltProgress(const T& tilt_rad) const noexcept;
  /// The state's derivative (continuous form). x, x_dot: the measured x and x' [m, m/s]
  /// (the x hold tracks them while x is released).
  TransitionState<T> CalcDerivative(const TransitionState<T>& s, bool requested, const T& airspeed_m_s,
                                    const T& x_m = T(0), const T& x_dot_m_s = T(0)) const noexcept;
  /// One sampled step of dt (forward Euler of CalcDerivative, never past the target, p2
  /// and hand kept in [0, 1]): |tilt change| <= tilt_rate dt (back_tilt_rate in the
  /// back-transition), except that a gap below 1 mrad to the target is closed at once.
  void Advance(const T& dt, bool requested, const T& airspeed_m_s, TransitionState<T>* s,
               const T& x_m = T(0), const T& x_dot_m_s = T(0)) const noexcept;
  /// The phase: P1 / P2 / fixed-wing while requested; without a request, hover before any
  /// transition (p2 = 0), the back-transition after one until the hand-back (hand within
  /// 1e-3 of 1), then hover again.
  TransitionPhase PhaseOf(bool requested, const TransitionState<T>& s) const noexcept;
  /// kTransitionP1 / P2 / kFixedWing / kBackTransition bits (status.h) of a state; 0 in hover.
  std::uint32_t PhaseBits(bool requested, const TransitionState<T>& s) const noexcept;
  /// True while the x channel is released: any phase but hover.
  bool XReleased(bool requested, const TransitionState<T>& s) const noexcept;
  /// The multicopter weight of the back-transition's pitch, min(b, 1 - w), b = clamp(c /
  /// back_ramp_s, 0, 1).
  T BackMulticopterWeight(const TransitionState<T>& s, const T& blend) const noexcept;
  /// The braking law of the back-transition and of the x hold along x (north, the released
  /// channel): -sign(v) min(back_deceleration, k_v |v|) [m/s^2] for a velocity v [m/s].
  T BrakingAcceleration(const T& v_m_s) const noexcept;
  /// The braking pitch atan2(-forward_N, rotor_up_N), at most alpha_max + gamma [rad]:
  /// forward_N the required rotor force along the heading, rotor_up_N what they carry.
  T BrakingPitch(const T& forward_N, const T& rotor_up_N, const AirData<T>& air) const noexcept;
  /// True when the allocation's fixed-wing guard takes this commanded tilt.
  bool FixedWingGuard(const T& tilt_rad) const noexcept;

  /// C_L(alpha), C_D(alpha): the plant's polar, model/aero_polar.h (B&M eqs. 4.9-4.11,
  /// post-stall blend), with this config's coefficients.
  T LiftCoefficient(const T& alpha_rad) const noexcept;
  T DragCoefficient(const T& alpha_rad) const noexcept;
  /// Air data of a measurement (phi, theta, psi, NED velocity with h' = -down') and a wind
  /// estimate (NED): the air-relative velocity (x', y', -h') - wind, rotated to the body.
  AirData<T> CalcAirData(const T& phi, const T& theta, const T& psi, const T& h_dot,
                         const T& x_dot, const T& y_dot,
                         const std::array<T, 3>& wind_ned_m_s = {}) const noexcept;
  /// The wing's lift and drag at the air data, in body and NED axes (zero when the config's
  /// known_aero is false).
  KnownAeroForce<T> CalcKnownAero(const AirData<T>& air, const T& phi, const T& theta,
                                  const T& psi) const noexcept;

  /// The rotor thrust along -z_b for a required vertical force with the known lift:
  /// (up_force_required - aero_up) / max(cos(phi) cos(theta) + sin(theta) s_f tan(a_c),
  /// cos_floor), clamped to [thrust_min, thrust_max]. Positive aero_up reduces it.
  T ThrustWithKnownLift(const T& up_force_required_N, const T& aero_up_N, const T& phi,
                        const T& theta, const T& tilt_rad, const T& cos_floor,
                        const T& thrust_min_N, const T& thrust_max_N) const noexcept;
  /// The tilted front pair's forward force along +x_b, s_f u1 tan(a_c) [N]; 0 in the guard.
  T TiltedForwardForce(const T& u1_N, const T& tilt_rad) const noexcept;
  /// The -z_b thrust whose tilted forward force s_f u1 tan(a_c) is forward_N (P2: the
  /// airspeed loop's thrust, through the tilt, before the fixed-wing guard); 0 at a_c <= 0.
  T ThrustForForwardForce(const T& forward_N, const T& tilt_rad) const noexcept;
  /// theta_fw = alpha_d + gamma for a required vertical force (see the file comment), the
  /// alpha cap from the tilt's progress; rotor_up_N is vertical force the rotors give
  /// beyond what the altitude law asked of them (P2), which the wing need not carry.
  T FixedWingPitch(const T& up_force_required_N, const T& forward_thrust_N,
                   const AirData<T>& air, const T& phi, const T& theta,
                   const T& tilt_rad, const T& rotor_up_N = T(0)) const noexcept;
  /// The blended pitch reference (1 - w) theta_tr + w theta_fw.
  T BlendedPitch(const T& blend, const T& theta_fw) const noexcept;
  /// F_fwd of the airspeed loop, in [0, forward_thrust_max].
  T ForwardThrust(const T& airspeed_cmd_m_s, const AirData<T>& air,
                  const KnownAeroForce<T>& aero, const T& mass_kg,
                  const T& gravity_m_s2) const noexcept;

 private:
  T v_blend_, inv_blend_span_, v_trans_, a_tr_, a_fw_, a_tol_, rate_, k_tilt_, p2_rate_;
  T theta_tr_, alpha_min_, alpha_max_tr_, alpha_max_, k_v_, f_max_, cos_guard_, share_;
  T back_rate_, inv_back_ramp_, back_dec_, back_dur_, v_hand_, k_hold_;
  model::AeroPolar<T> polar_;  // the wing C_L, C_D of model/aero_polar.h
  T wing_area_, half_rho_, snap_;
  bool known_aero_;
};

}  // namespace tricert::controller
