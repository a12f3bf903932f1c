#pragma once
/// @file
/// The vehicle parameter file: every number the models use, with where it came from.
/// Sources: "T1"/"T2" = Table 1/Table 2 of Wu, Cheng, Wang, Drones 2026, 10(2), 109
/// (../shared/seed); "doc01 sN" = shared/design/01-model-and-controller.md section N (a
/// documented default where the paper is silent); "B&M" = Beard & McLain, "Small Unmanned
/// Aircraft" (2012). A scenario file may override any field in its [vehicle] table; the
/// names there are the names here.
///
/// Geometry and sign conventions of the full plant (model/full_plant.h) and the allocation:
/// body FRD at the CG, NED world, Z-Y-X Euler angles. Rotor 0 front left at
/// (L2, -L1/2, 0), rotor 1 front right at (L2, +L1/2, 0), rotor 2 rear at (-L3, 0, 0).
/// Thrust kf w^2 along d_i: front d_i = (sin a_i, 0, -cos a_i) (a_i the tilt, 0 hover,
/// pi/2 forward); rear d_2 = (0, sin g3, -cos g3) (kYZ) or (sin g3, 0, -cos g3) (kXZ).
/// Reaction torque -s_i km w_i^2 d_i with s_i = rotor_spin[i].

#include <array>
#include <cmath>

#include "model/aerodynamics.h"

namespace tricert::model {

/// The plane in which the rear rotor's thrust line is canted by rear_cant_rad (doc01 s2, s8:
/// the paper does not say; the choice changes the hover trim).
enum class RearCantPlane {
  kYZ,  ///< d_2 = (0, sin g3, -cos g3): side force +y, its moment yaws the nose left
  kXZ,  ///< d_2 = (sin g3, 0, -cos g3): forward force, trimmed by a nose-up pitch
};

struct VehicleParams {
  double mass_kg{9.0};          ///< take-off mass [kg], > 0. T2.
  double gravity_m_s2{9.8};     ///< gravitational acceleration [m/s^2], > 0. T2.

  /// Inertia in rotor (hover) mode, diagonal [kg m^2], > 0 each. T2 (Jx, Jy, Jz).
  std::array<double, 3> inertia_rotor_mode_kg_m2{2.1653, 2.5376, 0.6027};
  /// Inertia in fixed-wing mode, diagonal [kg m^2], > 0 each. T2.
  std::array<double, 3> inertia_fixed_wing_kg_m2{2.1879, 2.7413, 0.6314};
  /// Product of inertia Jxz [kg m^2], |Jxz| < sqrt(Jx Jz); tilt-independent. Documented
  /// default 0: the paper neglects the products of inertia (its section 3.2); kept in the
  /// full plant's equations (doc01 s3, B&M eq. 3.13 Gamma terms).
  double Jxz_kg_m2{0.0};

  double front_rotor_spacing_m{1.0};   ///< L1, between the two front rotors [m]. T2.
  double front_rotor_offset_m{0.350};  ///< L2, front pair ahead of the CG [m]. T2 (doc01 s2).
  double rear_rotor_offset_m{0.532};   ///< L3, rear rotor behind the CG [m]. T2.
  /// The true CG relative to the nominal one, body FRD [m], each component in [-0.1, 0.1]
  /// (default 0). The rotor positions above and the aerodynamic moments are given about the
  /// nominal CG (the reference point); the full plant (model/full_plant.h) takes its moments
  /// about the true CG: rotor arms r_i - c, aerodynamic moment M_ref - c x F_aero (gravity
  /// acts at the CG). The inertia stays the one given (about the CG). The controller's
  /// allocation (controller::FromVehicle) keeps the nominal geometry: the point of
  /// dispersing the CG is that the controller does not know it.
  std::array<double, 3> cg_offset_m{};
  double rear_cant_rad{0.349065850};   ///< gamma3 = 20 deg, rear thrust line to body z. T2.
  /// Plane of the rear cant. Documented default kYZ (doc01 s2, s8).
  RearCantPlane rear_cant_plane{RearCantPlane::kYZ};
  double thrust_coeff_N_s2{8.017e-5};  ///< kf, thrust = kf w^2 [N/(rad/s)^2]. T2.
  double torque_coeff_Nm_s2{1.6606e-6};///< km, reaction torque = km w^2 [N m/(rad/s)^2]. T2.
  /// Spin direction s_i of rotors FL, FR, rear, each +1 or -1; the reaction torque of rotor
  /// i is -s_i km w_i^2 d_i. Documented default {+1, -1, +1}: the front pair counter-rotates
  /// (doc01 s3); the rear's sign is this project's choice.
  std::array<int, 3> rotor_spin{+1, -1, +1};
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

  /// Front tilt range [rad], tilt_min_rad < tilt_max_rad, the range containing [0, pi/2].
  /// Documented defaults -30 deg and 120 deg (doc01 s8, the independent model's range).
  double tilt_min_rad{-0.52359877559829887};
  double tilt_max_rad{2.0943951023931953};
  /// Front tilt servo rate limit [rad/s], > 0. Documented default 10.5 (doc01 s8; below
  /// about 4 rad/s the yaw channel fails).
  double tilt_rate_limit_rad_s{10.5};
  /// |differential front tilt| the allocation may use for yaw [rad], in [0, pi/4].
  /// Documented default 30 deg: with the rear cant in the y-z plane the hover trim alone
  /// needs 12.6 deg (the cant's yaw), so 15 deg left about 1.4 N m of yaw authority and the
  /// full-vehicle hover circle lost its yaw barrier within seconds.
  double tilt_diff_max_rad{0.52359877559829887};
  /// Elevon deflection limit, symmetric [rad], in (0, pi/2). Documented default 25 deg
  /// (this project's choice, a common hobby-servo elevon throw; the paper has no elevons).
  double elevon_max_rad{0.43633231299858238};
  /// Elevon servo rate limit [rad/s], > 0. Documented default 6.0 (about 60 deg in
  /// 0.17 s, a standard servo; this project's choice).
  double elevon_rate_limit_rad_s{6.0};
  /// Elevon servo lag [s], > 0. Documented default 0.02 (this project's choice, faster
  /// than the tilt servo's 0.03 s of T2 because the surface is lighter).
  double elevon_time_constant_s{0.02};
  /// Air density [kg/m^3], > 0. Documented default 1.225 (ISA sea level).
  double air_density_kg_m3{1.225};

  /// Aerodynamic coefficients of wing and body (doc01 s2: the B&M appendix E Aerosonde set
  /// with the changes documented in model/aerodynamics.h).
  AeroCoefficients aero{};

  /// Derived: wing area S = span x chord [m^2] (doc01 s2; the paper's "wing-body area"
  /// would put the stall speed above the cruise speed).
  double WingArea() const { return wing_span_m * mean_chord_m; }
  /// Derived: a = km / kf [m] (doc01 s2, "ratio of anti-torque to lift coefficient").
  double TorqueToThrustRatio() const { return torque_coeff_Nm_s2 / thrust_coeff_N_s2; }
  /// Derived: rotor speed at maximum thrust, sqrt(rotor_max_thrust_N / kf) [rad/s]
  /// (967.2 rad/s with the defaults).
  double RotorMaxSpeed() const { return std::sqrt(rotor_max_thrust_N / thrust_coeff_N_s2); }
  /// Derived: the reference lengths and density of the aerodynamic model.
  AeroReference AeroRef() const {
    return AeroReference{WingArea(), wing_span_m, mean_chord_m, air_density_kg_m3};
  }
};

}  // namespace tricert::model
