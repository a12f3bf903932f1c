#pragma once
/// @file
/// The vehicle parameter file: every number the models use, with where it came from.
/// Sources: "T1"/"T2" = Table 1/Table 2 of Wu, Cheng, Wang, Drones 2026, 10(2), 109
/// (../shared/seed); "doc01 sN" = shared/design/01-model-and-controller.md section N (a
/// documented default where the paper is silent). A scenario file may override any field
/// in its [vehicle] table; the names there are the names here.

#include <array>

namespace tricert::model {

struct VehicleParams {
  double mass_kg{9.0};          ///< take-off mass [kg], > 0. T2.
  double gravity_m_s2{9.8};     ///< gravitational acceleration [m/s^2], > 0. T2.

  /// Inertia in rotor (hover) mode, diagonal [kg m^2], > 0 each. T2 (Jx, Jy, Jz).
  std::array<double, 3> inertia_rotor_mode_kg_m2{2.1653, 2.5376, 0.6027};
  /// Inertia in fixed-wing mode, diagonal [kg m^2], > 0 each. T2.
  std::array<double, 3> inertia_fixed_wing_kg_m2{2.1879, 2.7413, 0.6314};

  double front_rotor_spacing_m{1.0};   ///< L1, between the two front rotors [m]. T2.
  double front_rotor_offset_m{0.350};  ///< L2, front pair ahead of the CG [m]. T2 (doc01 s2).
  double rear_rotor_offset_m{0.532};   ///< L3, rear rotor behind the CG [m]. T2.
  double rear_cant_rad{0.349065850};   ///< gamma3 = 20 deg, rear thrust line to body z. T2.
  double thrust_coeff_N_s2{8.017e-5};  ///< kf, thrust = kf w^2 [N/(rad/s)^2]. T2.
  double torque_coeff_Nm_s2{1.6606e-6};///< km, reaction torque = km w^2 [N m/(rad/s)^2]. T2.
  double servo_time_constant_s{0.03};  ///< Tms, tilt servo lag [s]. T2.
  double rotor_time_constant_s{0.0167};///< Tmr, rotor speed lag [s]. T2.
  double wing_span_m{2.6};             ///< span [m]. T1.
  double mean_chord_m{0.221};          ///< mean aerodynamic chord [m]. T1.

  /// Translational drag G1, G2, G3 of the control-oriented model (x, y, z) [kg/s].
  /// doc01 s7 (the paper gives none): 0.2 each.
  std::array<double, 3> drag_translational_kg_s{0.2, 0.2, 0.2};
  /// Rotational damping G4, G5, G6 (roll, pitch, yaw) [N m s]. doc01 s7: 0.1 each.
  std::array<double, 3> damping_rotational_Nms{0.1, 0.1, 0.1};

  /// Maximum thrust of one rotor [N], > 0. doc01 s8 (the independent model used 75 N).
  double rotor_max_thrust_N{75.0};

  /// Derived: wing area S = span x chord [m^2] (doc01 s2; the paper's "wing-body area"
  /// would put the stall speed above the cruise speed).
  double WingArea() const { return wing_span_m * mean_chord_m; }
  /// Derived: a = km / kf [m] (doc01 s2, "ratio of anti-torque to lift coefficient").
  double TorqueToThrustRatio() const { return torque_coeff_Nm_s2 / thrust_coeff_N_s2; }
};

}  // namespace tricert::model
