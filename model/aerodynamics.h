#pragma once
/// @file
/// Aerodynamics of wing and body (doc 01 s3): lift, drag and side force, rolling, pitching
/// and yawing moments with damping and elevon derivatives, in the form of Beard & McLain,
/// "Small Unmanned Aircraft" (2012), ch. 4 (eqs. 4.9-4.19), with the post-stall blend of
/// eqs. 4.9-4.10 so that the model stays finite and smooth from hover (airspeed 0) through
/// the transition (angle of attack near 90 deg) to cruise.
///
/// Header-only dependencies on purpose (no Eigen): model/vehicle_params.h includes it.

#include <array>
#include <utility>

namespace tricert::model {

using Vec3 = std::array<double, 3>;

/// Non-dimensional aerodynamic coefficients; angles in rad, rates made non-dimensional by
/// b/(2 Va) (roll, yaw) or c/(2 Va) (pitch) as in B&M eq. 4.12-4.16.
///
/// Source: B&M appendix E, Table E.2 (Aerosonde UAV), unscaled: the coefficients are
/// non-dimensional and are applied to this wing's S = span x chord = 0.5746 m^2,
/// b = wing_span_m = 2.6 m, c = mean_chord_m = 0.221 m (doc01 s2); the induced drag uses
/// this wing's aspect ratio b^2/S = 11.8 (the Aerosonde's is 15.2). The lift slope is not
/// corrected for the lower aspect ratio (lifting-line theory would lower it by ~4%).
/// The tricopter has elevons and no rudder, so the rudder derivatives are left out.
///
/// Changes from Table E.2, each this project's choice:
///  - cm0: -0.02338 -> +0.0375, so that the pitching moment trims in cruise with the
///    elevons near neutral (a reflexed flying-wing section). It is -cm_alpha alpha_20,
///    alpha_20 = 0.0989 rad the angle of attack of level flight at 20 m/s (the middle of
///    the 15-25 m/s cruise, doc01 s2) with the elevons at 0 (measured with model/trim.h:
///    the elevator trim there is -0.01 deg). With Table E.2's cm0 the zero-elevon trim is
///    at alpha = -3.5 deg, where C_L = 0.068 carries the 88 N vehicle only near 60 m/s: no
///    control surfaces, no cruise (doc01 s8). With elevons and Table E.2's cm0 the level
///    trim does exist, at -12.0 deg (15 m/s) .. -3.9 deg (25 m/s) of elevator: up to half
///    of the 25 deg range is spent on trim, which leaves little for control at the low end
///    of the cruise. With +0.0375 the trim is -6.5 .. +3.0 deg. (doc01 s8's "cannot trim"
///    holds without control surfaces, not with the elevons.)
///  - cl_delta_e: -0.36 -> +0.36. With positive delta_e trailing edge down and
///    cm_delta_e < 0 (the surface acts behind the CG), a trailing-edge-down deflection adds
///    lift; Table E.2's negative sign contradicts its own cm_delta_e (B&M's later
///    supplement set has C_L_delta_e = +0.13).
///  - drag: the nonlinear polar of eq. 4.11, C_D = cd_p + (cl0 + cl_alpha alpha)^2 /
///    (pi e AR), not the linear cd0 + cd_alpha alpha (negative drag at negative alpha), and
///    blended like the lift into the flat-plate drag cd_p + 2 |sin alpha|^3 beyond stall
///    (the force normal to a flat plate, 2 sin(alpha)|sin(alpha)|, resolved along the
///    airspeed; its lift component is eq. 4.9's 2 sign(a) sin^2 a cos a).
///  - post-stall pitching moment (B&M blend only the lift): C_m = (1 - sigma)(cm0 +
///    cm_alpha alpha) + sigma cm_flat_plate C_N with the flat-plate normal force
///    C_N = 2 sin(alpha)|sin(alpha)|; cm_flat_plate = cm_alpha / cl_alpha puts the centre of
///    pressure at the attached-flow neutral point (0.11 chords behind the CG). This keeps
///    C_m bounded and continuous over alpha in [-pi, pi] (the linear term alone jumps at
///    alpha = +-pi).
struct AeroCoefficients {
  // Longitudinal (B&M eqs. 4.12-4.14, Table E.2).
  double cl0{0.28};           ///< lift at alpha = 0. Table E.2.
  double cl_alpha{3.45};      ///< lift slope [1/rad], > 0. Table E.2.
  double cl_q{0.0};           ///< lift per non-dimensional pitch rate. Table E.2.
  double cl_delta_e{0.36};    ///< lift per elevator [1/rad]; sign changed (see above).
  double cd_p{0.0437};        ///< parasitic drag of the polar, eq. 4.11, >= 0. Table E.2.
  double cd_q{0.0};           ///< drag per non-dimensional pitch rate. Table E.2.
  double cd_delta_e{0.0};     ///< drag per elevator [1/rad]. Table E.2.
  double oswald_e{0.9};       ///< Oswald efficiency of the polar, in (0, 1]. Table E.2.
  double cm0{0.0375};         ///< pitching moment at alpha = 0; changed (see above).
  double cm_alpha{-0.38};     ///< pitch stiffness [1/rad], < 0 for static stability. E.2.
  double cm_q{-3.6};          ///< pitch damping per non-dimensional rate, < 0. Table E.2.
  double cm_delta_e{-0.5};    ///< elevator power [1/rad], < 0: trailing edge down pitches
                              ///< the nose down. Table E.2.
  /// Post-stall pitching moment per flat-plate normal force (centre of pressure behind the
  /// CG, in chords, negated). This project's choice: cm_alpha / cl_alpha.
  double cm_flat_plate{-0.38 / 3.45};

  // Lateral-directional (B&M eqs. 4.14-4.16, Table E.2; no rudder).
  double cy0{0.0};            ///< side force at beta = 0. Table E.2.
  double cy_beta{-0.98};      ///< side force per sideslip [1/rad]. Table E.2.
  double cy_p{0.0};           ///< side force per non-dimensional roll rate. Table E.2.
  double cy_r{0.0};           ///< side force per non-dimensional yaw rate. Table E.2.
  double cy_delta_a{0.0};     ///< side force per aileron [1/rad]. Table E.2.
  double c_ell0{0.0};         ///< rolling moment at beta = 0. Table E.2 (C_l0).
  double c_ell_beta{-0.12};   ///< dihedral effect [1/rad], < 0 stable. Table E.2.
  double c_ell_p{-0.26};      ///< roll damping, < 0. Table E.2.
  double c_ell_r{0.14};       ///< roll due to yaw rate. Table E.2.
  double c_ell_delta_a{0.08}; ///< aileron power [1/rad], > 0: positive delta_a rolls the
                              ///< right wing down. Table E.2.
  double cn0{0.0};            ///< yawing moment at beta = 0. Table E.2.
  double cn_beta{0.25};       ///< weathercock stability [1/rad], > 0 stable. Table E.2.
  double cn_p{0.022};         ///< yaw due to roll rate. Table E.2.
  double cn_r{-0.35};         ///< yaw damping, < 0. Table E.2.
  double cn_delta_a{0.06};    ///< yaw per aileron [1/rad] (Table E.2's value is proverse;
                              ///< adverse yaw would be negative). Table E.2.

  // Stall blend (B&M eq. 4.10).
  double blend_m_1_rad{50.0}; ///< M, sharpness of the blend [1/rad], > 0. Table E.2.
  double alpha0_rad{0.4712};  ///< alpha0, stall angle of the blend [rad], in (0, pi/2).
                              ///< Table E.2 (27 deg).

  /// Table E.2 exactly as printed (cm0 = -0.02338, cl_delta_e = -0.36), with this
  /// project's drag and post-stall forms: the reference the defaults are compared against.
  static AeroCoefficients BeardMcLainAerosonde();
};

/// The coefficients a scenario's [vehicle.aero] may set, by name (each a member of
/// AeroCoefficients; ValidateOrThrow checks their signs and ranges).
inline constexpr std::pair<const char*, double AeroCoefficients::*> kAeroFields[] = {
    {"cl0", &AeroCoefficients::cl0},
    {"cl_alpha", &AeroCoefficients::cl_alpha},
    {"cl_q", &AeroCoefficients::cl_q},
    {"cl_delta_e", &AeroCoefficients::cl_delta_e},
    {"cd_p", &AeroCoefficients::cd_p},
    {"cd_q", &AeroCoefficients::cd_q},
    {"cd_delta_e", &AeroCoefficients::cd_delta_e},
    {"oswald_e", &AeroCoefficients::oswald_e},
    {"cm0", &AeroCoefficients::cm0},
    {"cm_alpha", &AeroCoefficients::cm_alpha},
    {"cm_q", &AeroCoefficients::cm_q},
    {"cm_delta_e", &AeroCoefficients::cm_delta_e},
    {"cy0", &AeroCoefficients::cy0},
    {"cy_beta", &AeroCoefficients::cy_beta},
    {"cy_p", &AeroCoefficients::cy_p},
    {"cy_r", &AeroCoefficients::cy_r},
    {"cy_delta_a", &AeroCoefficients::cy_delta_a},
    {"c_ell0", &AeroCoefficients::c_ell0},
    {"c_ell_beta", &AeroCoefficients::c_ell_beta},
    {"c_ell_p", &AeroCoefficients::c_ell_p},
    {"c_ell_r", &AeroCoefficients::c_ell_r},
    {"c_ell_delta_a", &AeroCoefficients::c_ell_delta_a},
    {"cn0", &AeroCoefficients::cn0},
    {"cn_beta", &AeroCoefficients::cn_beta},
    {"cn_p", &AeroCoefficients::cn_p},
    {"cn_r", &AeroCoefficients::cn_r},
    {"cn_delta_a", &AeroCoefficients::cn_delta_a},
};

/// Reference geometry and air density of the aerodynamic model.
struct AeroReference {
  double wing_area_m2{0.5746};     ///< S [m^2], > 0
  double span_m{2.6};              ///< b [m], > 0
  double chord_m{0.221};           ///< c [m], > 0
  double air_density_kg_m3{1.225}; ///< rho [kg/m^3], > 0
  double AspectRatio() const { return span_m * span_m / wing_area_m2; }
};

/// Body-frame aerodynamic force and moment about the CG, and the air data they came from.
struct AeroOutput {
  Vec3 force_body_N{};     ///< (X, Y, Z) in FRD [N]
  Vec3 moment_body_Nm{};   ///< (L, M, N) about the CG in FRD [N m]
  double airspeed_m_s{0};  ///< Va = |airspeed vector| [m/s]
  double alpha_rad{0};     ///< atan2(w_r, u_r), in [-pi, pi]; 0 at Va = 0
  double beta_rad{0};      ///< asin(v_r / Va), in [-pi/2, pi/2]; 0 at Va = 0
};

/// StallBlend, LiftCoefficient and DragCoefficient evaluate the one polar of
/// model/aero_polar.h (shared with the transition manager's known lift).
///
/// sigma(alpha) of B&M eq. 4.10, in [0, 1]: 0 in attached flow, 1 beyond stall. Written as
/// 1 - s(-M (alpha - alpha0)) s(M (alpha + alpha0)) with the logistic s, which equals
/// eq. 4.10 and cannot overflow.
double StallBlend(const AeroCoefficients& c, double alpha_rad) noexcept;
/// C_L(alpha), B&M eq. 4.9: (1 - sigma)(cl0 + cl_alpha alpha) + sigma 2 sign(a) sin^2 a cos a.
double LiftCoefficient(const AeroCoefficients& c, double alpha_rad) noexcept;
/// C_D(alpha): (1 - sigma)(cd_p + (cl0 + cl_alpha alpha)^2/(pi e AR)) (B&M eq. 4.11)
/// + sigma (cd_p + 2 |sin alpha|^3) (flat plate).
double DragCoefficient(const AeroCoefficients& c, double alpha_rad,
                       double aspect_ratio) noexcept;
/// The stall angle: the angle of attack of maximum C_L in (0, pi/2) (B&M eq. 4.9's blended
/// curve peaks a little below alpha0). 0.4123 rad (23.6 deg, C_L = 1.632) for the defaults;
/// level flight in fixed-wing mode then needs at least 12.5 m/s (model/trim.h).
double StallAngle(const AeroCoefficients& c) noexcept;
/// C_m(alpha) without rate and elevator terms: (1 - sigma)(cm0 + cm_alpha alpha)
/// + sigma cm_flat_plate 2 sin(alpha)|sin(alpha)|.
double PitchCoefficient(const AeroCoefficients& c, double alpha_rad) noexcept;

/// Force and moment of wing and body, B&M eqs. 4.18-4.19 (body axes), with the
/// non-dimensional rates multiplied out so that nothing divides by Va:
///   X = 1/2 rho Va^2 S [C_X(alpha) + C_X,de de] + 1/2 rho Va S (c/2) C_X,q q,
///   C_X = -C_D cos(alpha) + C_L sin(alpha),  C_Z = -C_D sin(alpha) - C_L cos(alpha),
/// and likewise Y, Z, L, M, N. Every term is O(Va^2) or O(Va |omega|): the force and
/// moment vanish continuously as Va -> 0 (alpha and beta are set to 0 at Va = 0 exactly,
/// where they multiply zero).
/// @param airspeed_body_m_s  body velocity minus wind, in FRD [m/s]
/// @param omega_body_rad_s   body rates (p, q, r) [rad/s]
/// @param elevon_left_rad, elevon_right_rad  positive trailing edge down [rad]; the
///        elevator is (eL + eR)/2 (positive pitches nose down), the aileron (eL - eR)/2
///        (positive rolls the right wing down).
AeroOutput CalcAerodynamics(const AeroCoefficients& c, const AeroReference& ref,
                            const Vec3& airspeed_body_m_s, const Vec3& omega_body_rad_s,
                            double elevon_left_rad, double elevon_right_rad) noexcept;

}  // namespace tricert::model
