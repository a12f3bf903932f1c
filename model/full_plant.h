#pragma once
/// @file
/// The full vehicle plant (doc 01 s3): rigid body with the paper's eq. (1) and the Gamma
/// terms of B&M eq. 3.13 (Jxz allowed), Z-Y-X Euler kinematics, NED position, gravity,
/// three rotors (thrust, moment arm, reaction torque), the two front tilts, two elevons,
/// aerodynamics (model/aerodynamics.h), first-order actuators with rate and range limits,
/// and the tilt-dependent inertia with its -J^-1 (dJ/dt) w term. Conventions: see
/// model/vehicle_params.h.
///
/// The derivative is allocation-free and noexcept (it is integrated at rtol 1e-8 in the
/// closed loop); the public API uses std::array, Eigen stays inside the .cc.

#include <array>

#include "model/aerodynamics.h"
#include "model/control_plant.h"
#include "model/rotation.h"
#include "model/vehicle_params.h"

namespace tricert::model {

/// Full-plant state layout (19): rigid body (12), then the actuators (7).
namespace full_state {
enum Index : int {
  kU = 0, kV = 1, kW = 2,            ///< body velocity (FRD) [m/s]
  kP = 3, kQ = 4, kR = 5,            ///< body rates [rad/s]
  kPhi = 6, kTheta = 7, kPsi = 8,    ///< Z-Y-X Euler angles (roll, pitch, yaw) [rad]
  kNorth = 9, kEast = 10, kDown = 11,///< NED position of the CG [m]
  kRotor0 = 12,                      ///< rotor speeds w0 (FL), w1 (FR), w2 (rear) [rad/s]
  kTilt0 = 15,                       ///< actual front tilts a0 (FL), a1 (FR) [rad]
  kElevonL = 17, kElevonR = 18,      ///< actual elevons eL, eR [rad], trailing edge down
};
inline constexpr int kSize = 19;
}  // namespace full_state

using FullState = std::array<double, full_state::kSize>;

/// Actuator commands, held constant between controller samples (zero-order hold). The same
/// struct carries actuator positions where a function says so (CalcRotorWrench).
struct ActuatorCommand {
  std::array<double, 3> rotor_speed_rad_s{};  ///< FL, FR, rear; clamped to [0, w_max]
  std::array<double, 2> tilt_rad{};           ///< a0 = a_c + delta (FL), a1 = a_c - delta
                                              ///< (FR); clamped to [tilt_min, tilt_max]
  std::array<double, 2> elevon_rad{};         ///< eL, eR; clamped to +-elevon_max
};

/// What acts on the vehicle from outside.
struct ExternalInput {
  Vec3 wind_ned_m_s{};     ///< wind velocity in NED [m/s] (airspeed = v_body - R^T wind)
  Vec3 force_body_N{};     ///< external disturbance force, FRD [N]
  Vec3 moment_body_Nm{};   ///< external disturbance moment about the CG, FRD [N m]
};

struct FullPlantOptions {
  bool aerodynamics{true};     ///< false: no wing/body aerodynamics
  /// true: infinite actuator bandwidth. The forces use the clamped commands (range limits
  /// still apply) and the 7 actuator derivatives are zero (no tilt rate, so no dJ/dt).
  bool ideal_actuators{false};
  /// false drops the -J^-1 (dJ/dt) w term (only to show, in a test, that it is there).
  bool inertia_rate_term{true};
  /// true adds the control-oriented model's linear damping (doc01 s4, s7): force
  /// -diag(G1, G2, G3) v_NED (NED velocity, as the control model's a4..a6, then expressed
  /// in the body frame) and moment -diag(G4, G5, G6) (p, q, r). For the reduction test.
  bool linear_damping{false};
};

/// A force and a moment about the CG, both in FRD.
struct Wrench {
  Vec3 force_N{};
  Vec3 moment_Nm{};
};

/// The force and moment of each source, and their sum (all body frame, about the CG).
struct WrenchBreakdown {
  Wrench gravity;   ///< m g R^T e3 (no moment)
  Wrench rotors;    ///< thrusts, their moments r_i x T_i d_i, reaction torques
  Wrench aero;      ///< wing and body (zero when options.aerodynamics is false)
  Wrench damping;   ///< linear damping (zero unless options.linear_damping)
  Wrench external;  ///< ExternalInput force and moment
  Wrench total;
};

/// Inertia tensor of B&M's form [[Jx, 0, -Jxz], [0, Jy, 0], [-Jxz, 0, Jz]].
struct Inertia {
  double jx{}, jy{}, jz{}, jxz{};
  /// J w [kg m^2/s].
  Vec3 Times(const Vec3& w) const {
    return {jx * w[0] - jxz * w[2], jy * w[1], -jxz * w[0] + jz * w[2]};
  }
};

/// Position of rotor i (0 FL, 1 FR, 2 rear) in FRD [m].
Vec3 RotorPosition(const VehicleParams& p, int rotor);
/// Unit thrust direction of rotor i: front (sin a, 0, -cos a) with a = tilt_rad (ignored
/// for the rear), rear by rear_cant_plane and rear_cant_rad.
Vec3 RotorThrustDirection(const VehicleParams& p, int rotor, double tilt_rad);
/// The rotors' force and moment at the given actuator POSITIONS (speeds and tilts; elevons
/// ignored): sum of T_i d_i, r_i x T_i d_i and -s_i km w_i^2 d_i, T_i = kf w_i^2. No clamping.
Wrench CalcRotorWrench(const VehicleParams& p, const ActuatorCommand& actuators) noexcept;

/// What the actuators alone produce at an airspeed (for allocation round trips): the rotor
/// wrench plus the aerodynamic wrench of wing, body and elevons, no gravity.
/// @param actuators  actuator POSITIONS (speeds, tilts, elevons), not clamped
/// @param airspeed_body_m_s  body velocity minus wind, FRD [m/s]
/// @param omega_body_rad_s   body rates [rad/s] (the aerodynamic damping terms)
Wrench CalcActuatorWrench(const VehicleParams& p, const ActuatorCommand& actuators,
                          const Vec3& airspeed_body_m_s, const Vec3& omega_body_rad_s) noexcept;

class FullPlant {
 public:
  explicit FullPlant(const VehicleParams& params, const FullPlantOptions& options = {});

  /// J(abar): rotor-mode to fixed-wing values, linear in abar / (pi/2) clamped to [0, 1],
  /// abar the mean ACTUAL front tilt (doc01 s3); Jxz constant.
  Inertia InertiaAt(double mean_tilt_rad) const noexcept;

  /// The command clamped to the actuator ranges ([0, w_max], [tilt_min, tilt_max],
  /// +-elevon_max).
  ActuatorCommand ClampCommand(const ActuatorCommand& command) const noexcept;
  /// The actuator positions the forces use: the state's, or the clamped command when the
  /// actuators are ideal.
  ActuatorCommand EffectiveActuators(const FullState& x,
                                     const ActuatorCommand& command) const noexcept;

  /// Airspeed vector in FRD: (u, v, w) - R^T wind [m/s].
  Vec3 AirspeedBody(const FullState& x, const Vec3& wind_ned_m_s) const noexcept;

  /// Total body-frame force and moment about the CG at a state and command (for trim and
  /// allocation round trips), with the share of each source. Gyroscopic terms of the rigid
  /// body (w x J w) and the inertia-rate term are not forces and are not included.
  WrenchBreakdown CalcForcesAndMoments(const FullState& x, const ActuatorCommand& command,
                                       const ExternalInput& ext = {}) const noexcept;

  /// dx/dt of the 19 states (doc01 s3):
  ///   (u,v,w)' = (r v - q w, p w - r u, q u - p v) + F/m
  ///   (p,q,r)' = Gamma form of eq. (1) with M - (dJ/dt) w in place of M
  ///   Euler rates from the kinematics; (north, east, down)' = R (u, v, w)
  ///   w_i' = (clamp(w_cmd, 0, w_max) - w_i) / Tmr
  ///   a_j' = clamp((clamp(a_cmd, tilt_min, tilt_max) - a_j) / Tms, -rate, +rate)
  ///   e_j' = clamp((clamp(e_cmd, -e_max, e_max) - e_j) / Te, -rate_e, +rate_e)
  /// Singular at theta = +-pi/2 (Euler kinematics).
  void CalcDerivative(const FullState& x, const ActuatorCommand& command,
                      const ExternalInput& ext, FullState* xdot) const noexcept;

  const VehicleParams& params() const { return params_; }
  const FullPlantOptions& options() const { return options_; }

 private:
  /// The 7 actuator derivatives (zero when ideal), written into xdot[12..18].
  void ActuatorDerivatives(const FullState& x, const ActuatorCommand& command,
                           FullState* xdot) const noexcept;
  WrenchBreakdown Forces(const FullState& x, const ActuatorCommand& act,
                         const ExternalInput& ext,
                         const std::array<Vec3, 3>& r_bn) const noexcept;

  VehicleParams params_;
  FullPlantOptions options_;
  double rotor_max_speed_rad_s_;
};

/// The control-oriented state of a full-plant state (doc01 s4 layout): h = -down,
/// h' = -down', x = north, x', y = east, y' (from R (u, v, w)), phi, phi', theta, theta',
/// psi, psi' (Euler rates from the kinematics).
PlantState ToControlState(const FullState& x) noexcept;

}  // namespace tricert::model
