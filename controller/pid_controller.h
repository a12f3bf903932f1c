#pragma once
/// @file
/// Cascaded PID baseline, "as a PX4-style multicopter stack would have" (doc 01 s6), flown
/// on the same plant and through the same interface as BlfController so that the simulator
/// can fly either:
///
///   position P  ->  velocity PID  ->  acceleration to thrust vector  ->  attitude references
///   ->  attitude P  ->  rate PID  ->  body moments.
///
/// Per loop (altitude h is up-positive, doc 01 s1; x, y are NED):
///
///   1. Position P (PX4 MPC_XY_P, MPC_Z_P):  v_sp = r' + Kp_pos (r - x1), the horizontal
///      (x, y) setpoint limited in norm to vel_max_xy, the vertical one to
///      [-vel_max_down, vel_max_up] (status kPidVelocityLimited).
///   2. Velocity PID (PX4 MPC_*_VEL_{P,I,D}_ACC):
///         a = Kp_vel (v_sp - v) + I - Kd_vel dv_f + k_ff a_ff,   I' = Ki_vel (v_sp - v),
///      D on the measurement (no derivative kick from v_sp), dv_f = (v - z_v)/tau_v the
///      first-order-filtered derivative of the measured velocity (z_v' = (v - z_v)/tau_v);
///      a_ff = (r' - z_r)/tau_ff the filtered derivative of the reference velocity (the
///      Reference carries no r'': PX4 takes the trajectory's acceleration set-point here).
///      Output limits: horizontal norm <= accel_max_xy, vertical in [-accel_max_down,
///      accel_max_up] (kPidAccelLimited). Anti-windup by clamping: the integrator is held
///      (I' = 0, status kPidIntegratorHeld) while its output is saturated (acceleration
///      limit, attitude-reference limit, thrust limit or floor) and the error would drive it
///      further in, or while |I| is at its limit and the error points outward; the output
///      uses I clamped to its limit.
///   3. Thrust vector (PX4 thrustToAttitude): t = (a_x, a_y, a_h + g); its direction gives
///      ux, uy (doc 01 s4) and the attitude references through the same heading-frame
///      conversion and attitude limit as BlfController (doc 01 s4):
///         sin(phi_d) = -ux sin(psi_d) + uy cos(psi_d),
///         sin(theta_d) = -(ux cos(psi_d) + uy sin(psi_d)) / cos(phi_d),  psi_d = ref.yaw.
///      Altitude through the thrust with the hover feed-forward:
///         u1 = m (g + a_h) / (cos(phi) cos(theta))   (measured attitude, tilt guard),
///      clamped to [thrust_min, thrust_max].
///   4. Attitude P (PX4 MC_{ROLL,PITCH,YAW}_P): w_sp = Kp_att (angle_d - angle), the yaw
///      error wrapped to (-pi, pi], each setpoint clamped to +-rate_max (kPidRateLimited).
///   5. Rate PID (PX4 MC_*RATE_{P,I,D}):
///         w_dot_sp = Kp_rate (w_sp - w) + I_w - Kd_rate dw_f,   I_w' = Ki_rate (w_sp - w),
///      D on the measurement through the same first-order filter (tau_rate), moment
///      M = J w_dot_sp clamped to +-moment_limit (kMomentSaturated), the integrator held
///      while that moment is saturated and the error drives it further in (or at its limit).
///
/// Rates: the measurement carries Euler-angle rates (phi', theta', psi'), and the
/// control-oriented plant (doc 01 s4) integrates the Euler angles directly, so for it they
/// are exactly the rates the moments act on. On the full rigid body they equal the body
/// rates (p, q, r) only to first order in the angles; with the attitude limit of 0.4 rad
/// this baseline treats them as body rates, as a small-angle multicopter stack does.
///
/// Euler-angle error per axis instead of PX4's quaternion error: the same small-angle
/// approximation (exact on the control-oriented plant).
///
/// Ideal-attitude plant (ControllerConfig::ideal_attitude, Case 2): steps 1-3 only; the
/// thrust vector is inverted exactly as BlfController does it (u1, ux, uy from the limited
/// attitude references), no attitude loop runs and the moments stay zero.
///
/// Two forms, as BlfController: continuous (CalcOutput + CalcStateDerivative, integrators
/// and filters as ODE states) and sampled (Step: output at the sample, states advanced by
/// one forward-Euler step of the sample period dt). The forward-Euler filters are stable
/// for dt < 2 tau; with tau = dt the filtered derivative is exactly the backward difference
/// (v_k - v_(k-1))/dt, i.e. "no D filter" in the sampled form.
///
/// What CalcStateDerivative reads from ControllerOutput (no field beyond BlfController's):
/// per channel, input[i] = {x1, x2, r, r'} and channel[i].e1 = x1 - r (the tracking error:
/// the barrier monitor reads it), .alpha = the velocity or rate set-point after its limit,
/// .e2 = x2 - alpha, .v = the loop's acceleration command [m/s^2 or rad/s^2] after the
/// loop's own limit (accel_max_*) and before the actuator limits (thrust, moment),
/// .xc_dot = the acceleration feed-forward k_ff a_ff (position channels), .status = the
/// channel's bits (kPidIntegratorHeld gates the integrator); .dhat and .barrier stay zero.
/// v_applied is the input term as applied (as BlfController fills it).
///
/// Written once for every scalar T; the step is noexcept, allocation-free and throws nothing.

#include <array>
#include <cstdint>
#include <string_view>

#include "controller/blf_controller.h"
#include "controller/status.h"

namespace tricert::controller {

// Status bits of the PID baseline: kPid* in controller/status.h (the registry).

/// Gains and limits of the cascaded PID (host config; defaults tuned on the paper's Case 1
/// vehicle, m = 9 kg, J = (2.1653, 2.5376, 0.6027) kg m^2, attitude limit 0.4 rad; the PX4
/// parameter each one corresponds to in brackets). Axis arrays are (roll, pitch, yaw).
/// The vehicle side (mass, gravity, inertia, attitude limit, thrust and moment limits,
/// tilt guard, thrust floor, ideal_attitude) is taken from ControllerConfig, so that the
/// PID and the BLF controller fly with the same limits.
///
/// Bandwidths: position ~1 rad/s, velocity ~2.5 rad/s, attitude 5 rad/s (2.5 yaw), rate
/// 20 rad/s (12 yaw). Measured with these defaults on model::ControlPlant (RK4 at 1 ms, the
/// PID sampled at 100 Hz; tests/controller/pid_controller_test.cc):
///   - hover hold from 0.5 m off in h, x and y: overshoot h 0 %, x and y 6.2 %; 2 % (1 cm)
///     settling h 3.8 s, x and y 3.4 s; peak |M| 27 N m, peak u1 106 N;
///   - Case 1 circle (5 m, 12 s, off-reference start, inertia moving to fixed-wing values):
///     RMS error after 4 s h 0.0014 m, x 0.079 m, y 0.084 m; peak |M| 51 N m, at the first
///     sample (Jy rate_p rate_max: the rate set-point limit bounds it).
/// The PX4 defaults (MPC_XY_P 0.95, MPC_XY_VEL_P_ACC 1.8, I 0.4) gave 13-14 % overshoot and a
/// 6.5 s settling in x and y, and a circle RMS of 0.13 m; hence the stiffer velocity loop.
struct PidGains {
  // --- 1. Position P ---
  double pos_p_xy{1.0};           ///< horizontal position gain [1/s], > 0 [MPC_XY_P]
  double pos_p_z{1.0};            ///< altitude position gain [1/s], > 0 [MPC_Z_P]
  double vel_max_xy_m_s{5.0};     ///< horizontal velocity set-point norm limit [m/s], > 0
  double vel_max_up_m_s{3.0};     ///< climb-rate set-point limit [m/s], > 0 [MPC_Z_VEL_MAX_UP]
  double vel_max_down_m_s{1.5};   ///< sink-rate set-point limit [m/s], > 0 [MPC_Z_VEL_MAX_DN]

  // --- 2. Velocity PID ---
  double vel_p_xy{2.5};           ///< horizontal velocity P [1/s], > 0 [MPC_XY_VEL_P_ACC]
  double vel_i_xy{0.5};           ///< horizontal velocity I [1/s^2], >= 0 [MPC_XY_VEL_I_ACC]
  double vel_d_xy{0.2};           ///< horizontal velocity D [-], >= 0 [MPC_XY_VEL_D_ACC]
  double vel_p_z{4.0};            ///< vertical velocity P [1/s], > 0 [MPC_Z_VEL_P_ACC]
  double vel_i_z{2.0};            ///< vertical velocity I [1/s^2], >= 0 [MPC_Z_VEL_I_ACC]
  double vel_d_z{0.0};            ///< vertical velocity D [-], >= 0 [MPC_Z_VEL_D_ACC]
  double vel_d_filter_tau_s{0.05};///< velocity D filter time constant [s], > 0
  double vel_integrator_limit_m_s2{4.0};  ///< |I| of each velocity axis [m/s^2], >= 0
  double accel_max_xy_m_s2{4.0};  ///< horizontal acceleration norm limit [m/s^2], > 0
  double accel_max_up_m_s2{5.0};  ///< upward acceleration limit [m/s^2], > 0
  /// Downward acceleration limit [m/s^2], in (0, g): the thrust stays above m (g - this).
  double accel_max_down_m_s2{4.0};
  /// Weight of the reference-acceleration feed-forward [-], in [0, 1] (0 = off).
  double accel_ff_gain{1.0};
  double accel_ff_tau_s{0.1};     ///< its derivative filter time constant [s], > 0

  // --- 4. Attitude P ---
  std::array<double, 3> att_p{5.0, 5.0, 2.5};   ///< angle-error gain [1/s], > 0 [MC_*_P]
  /// Rate set-point limits [rad/s], > 0 [MC_*RATE_MAX]. Lower than PX4's 220 deg/s: with
  /// ~30 N m of authority (doc 01 s8) this 9 kg vehicle stops 1 rad/s within ~0.1 rad.
  std::array<double, 3> rate_max_rad_s{1.0, 1.0, 0.8};

  // --- 5. Rate PID (in angular acceleration; moment = J x this) ---
  std::array<double, 3> rate_p{20.0, 20.0, 12.0};  ///< rate P [1/s], > 0 [MC_*RATE_P / J]
  std::array<double, 3> rate_i{10.0, 10.0, 5.0};   ///< rate I [1/s^2], >= 0 [MC_*RATE_I / J]
  std::array<double, 3> rate_d{0.0, 0.0, 0.0};     ///< rate D [-], >= 0 [MC_*RATE_D / J]
  double rate_d_filter_tau_s{0.01};  ///< rate D filter time constant [s], > 0
  /// |I_w| of each axis [rad/s^2], >= 0 [MC_*R_INT_LIM, scaled].
  std::array<double, 3> rate_integrator_limit_rad_s2{5.0, 5.0, 5.0};
};

/// Throws tricert::ConfigError naming the field under `where`, its value and the accepted
/// range, e.g. "pid.vel_p_xy = 0: expected a number in (0, inf)". Host only: defined in
/// gains.cc with the other validations, so the step's source stays freestanding. accel_max_down_m_s2 is checked against `gravity_m_s2`.
void ValidateOrThrow(const PidGains& gains, std::string_view where, double gravity_m_s2 = 9.8);

/// The PID's own states: integrators and filter states, a plain struct of T (so that the
/// simulator can keep it as a flat array of ODE states; 15 values).
template <typename T>
struct PidState {
  std::array<T, 3> vel_integral{};    ///< velocity integrators I (h, x, y) [m/s^2]
  std::array<T, 3> vel_filter{};      ///< velocity D filter states z_v (h, x, y) [m/s]
  std::array<T, 3> ref_vel_filter{};  ///< feed-forward filter states z_r (h, x, y) [m/s]
  std::array<T, 3> rate_integral{};   ///< rate integrators I_w (roll, pitch, yaw) [rad/s^2]
  std::array<T, 3> rate_filter{};     ///< rate D filter states (roll, pitch, yaw) [rad/s]
};

template <typename T>
class PidController : private VehicleTerms<T> {
  using VehicleTerms<T>::m_, VehicleTerms<T>::g_, VehicleTerms<T>::sin_limit_,
      VehicleTerms<T>::thrust_min_, VehicleTerms<T>::thrust_max_, VehicleTerms<T>::tilt_guard_,
      VehicleTerms<T>::thrust_floor_, VehicleTerms<T>::j_, VehicleTerms<T>::moment_limit_,
      VehicleTerms<T>::ideal_attitude_;

 public:
  using Scalar = T;  ///< (controller/controller_concept.h)
  using State = PidState<T>;

  /// @param gains    the PID gains; @pre ValidateOrThrow(gains) passed.
  /// @param vehicle  the vehicle side and the limits (the channel gains and the command
  ///                 filter are not used); @pre ValidateOrThrow(vehicle) passed.
  PidController(const PidGains& gains, const ControllerConfig& vehicle);

  /// Integrators at zero, each D filter at the measured rate (no derivative at t = 0), the
  /// feed-forward filters at the reference velocity (no feed-forward at t = 0).
  PidState<T> InitialState(const Measurement<T>& y, const Reference<T>& ref) const noexcept;

  /// Continuous form: the output at one instant (see the file comment for the fields).
  ControllerOutput<T> CalcOutput(const Measurement<T>& y, const Reference<T>& ref,
                                 const PidState<T>& state) const noexcept;
  /// Continuous form: the states' derivative given that output.
  PidState<T> CalcStateDerivative(const ControllerOutput<T>& out,
                                  const PidState<T>& state) const noexcept;

  /// Sampled form: CalcOutput at this sample, then the states advanced by dt [s] (forward
  /// Euler, as the firmware does). The output is held until the next sample.
  /// Step = CalcOutput, then Advance.
  ControllerOutput<T> Step(const T& dt, const Measurement<T>& y, const Reference<T>& ref,
                           PidState<T>* state) const noexcept;
  /// The states advanced by dt (forward Euler of CalcStateDerivative) for an output.
  void Advance(const T& dt, const ControllerOutput<T>& out, PidState<T>* state) const noexcept;

  int num_active_channels() const { return ideal_attitude_ ? 3 : 6; }

 private:

  // Position and velocity loops, per channel (h, x, y).
  std::array<T, 3> pos_p_, vel_p_, vel_i_, vel_d_;
  T vel_max_xy_, vel_max_up_, vel_max_down_;
  T inv_tau_v_, vel_int_lim_, acc_max_xy_, acc_max_up_, acc_max_down_, ff_gain_, inv_tau_ff_;
  // Attitude and rate loops, per axis (roll, pitch, yaw).
  std::array<T, 3> att_p_, rate_max_, rate_p_, rate_i_, rate_d_, rate_int_lim_;
  T inv_tau_w_;
};

}  // namespace tricert::controller
