#include "model/vehicle_validation.h"

#include <cmath>
#include <numbers>
#include <string>

#include "common/validate.h"

namespace tricert::model {

namespace {
constexpr double kHalfPi = std::numbers::pi / 2;

void CheckXyz(std::string_view where, const char* field, const std::array<double, 3>& v,
              const Range& r, std::string_view unit) {
  const char* axes[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) Check(where, std::string(field) + "." + axes[i], v[i], r, unit);
}
}  // namespace

void ValidateOrThrow(const VehicleParams& p, std::string_view where) {
  const Range pos = Range::Positive(), nonneg = Range::NonNegative();
  Check(where, "mass_kg", p.mass_kg, pos, "kg");
  Check(where, "gravity_m_s2", p.gravity_m_s2, pos, "m/s^2");
  CheckXyz(where, "inertia_rotor_mode_kg_m2", p.inertia_rotor_mode_kg_m2, pos, "kg m^2");
  CheckXyz(where, "inertia_fixed_wing_kg_m2", p.inertia_fixed_wing_kg_m2, pos, "kg m^2");
  // A positive-definite inertia in both modes.
  const double jxz_max = std::sqrt(std::min(p.inertia_rotor_mode_kg_m2[0] * p.inertia_rotor_mode_kg_m2[2],
                                            p.inertia_fixed_wing_kg_m2[0] * p.inertia_fixed_wing_kg_m2[2]));
  Check(where, "Jxz_kg_m2", p.Jxz_kg_m2, Range::Open(-jxz_max, jxz_max), "kg m^2", "sqrt(Jx Jz)");
  Check(where, "front_rotor_spacing_m", p.front_rotor_spacing_m, pos, "m");
  CheckXyz(where, "cg_offset_m", p.cg_offset_m, Range::Closed(-0.1, 0.1), "m");
  Check(where, "front_rotor_offset_m", p.front_rotor_offset_m, pos, "m");
  Check(where, "rear_rotor_offset_m", p.rear_rotor_offset_m, pos, "m");
  Check(where, "rear_cant_rad", p.rear_cant_rad, Range::Open(-kHalfPi, kHalfPi), "rad");
  Check(where, "thrust_coeff_N_s2", p.thrust_coeff_N_s2, pos, "N s^2");
  Check(where, "torque_coeff_Nm_s2", p.torque_coeff_Nm_s2, nonneg, "N m s^2");
  for (int i = 0; i < 3; ++i) {
    if (p.rotor_spin[i] != 1 && p.rotor_spin[i] != -1) {
      FailField(where, "rotor_spin[" + std::to_string(i) + "]", std::to_string(p.rotor_spin[i]), "+1 or -1");
    }
  }
  Check(where, "servo_time_constant_s", p.servo_time_constant_s, pos, "s");
  Check(where, "rotor_time_constant_s", p.rotor_time_constant_s, pos, "s");
  Check(where, "wing_span_m", p.wing_span_m, pos, "m");
  Check(where, "mean_chord_m", p.mean_chord_m, pos, "m");
  CheckXyz(where, "drag_translational_kg_s", p.drag_translational_kg_s, nonneg, "kg/s");
  CheckXyz(where, "damping_rotational_Nms", p.damping_rotational_Nms, nonneg, "N m s");
  Check(where, "rotor_max_thrust_N", p.rotor_max_thrust_N, pos, "N");
  // The tilt range contains hover (0) and fixed-wing flight (pi/2); the allocation needs both.
  Check(where, "tilt_min_rad", p.tilt_min_rad, Range::Closed(-kHalfPi, 0), "rad");
  Check(where, "tilt_max_rad", p.tilt_max_rad, Range::Closed(kHalfPi, std::numbers::pi), "rad");
  Check(where, "tilt_rate_limit_rad_s", p.tilt_rate_limit_rad_s, pos, "rad/s");
  Check(where, "tilt_diff_max_rad", p.tilt_diff_max_rad, Range::Closed(0, std::numbers::pi / 4), "rad");
  Check(where, "elevon_max_rad", p.elevon_max_rad, Range::Open(0, kHalfPi), "rad");
  Check(where, "elevon_rate_limit_rad_s", p.elevon_rate_limit_rad_s, pos, "rad/s");
  Check(where, "elevon_time_constant_s", p.elevon_time_constant_s, pos, "s");
  Check(where, "air_density_kg_m3", p.air_density_kg_m3, pos, "kg/m^3");
  // The aerodynamic coefficients (model/aerodynamics.h): the signs the model's stability
  // rests on, and magnitudes below 100 (Table E.2's are below 4); the rest finite.
  const AeroCoefficients& a = p.aero;
  const std::string aw = std::string(where) + ".aero";
  const Range any = Range::Closed(-100, 100);
  for (const auto& [key, field] : kAeroFields) Check(aw, key, a.*field, any);
  Check(aw, "cl_alpha", a.cl_alpha, Range::LeftOpen(0, 100));
  Check(aw, "cd_p", a.cd_p, Range::Closed(0, 100));
  Check(aw, "oswald_e", a.oswald_e, Range::LeftOpen(0, 1));
  Check(aw, "cm_alpha", a.cm_alpha, Range::RightOpen(-100, 0));
  Check(aw, "cm_q", a.cm_q, Range::RightOpen(-100, 0));
  Check(aw, "cm_delta_e", a.cm_delta_e, Range::RightOpen(-100, 0));
  Check(aw, "c_ell_p", a.c_ell_p, Range::RightOpen(-100, 0));
  Check(aw, "cn_beta", a.cn_beta, Range::LeftOpen(0, 100));
  Check(aw, "cn_r", a.cn_r, Range::RightOpen(-100, 0));
}

void ValidateOrThrow(const TiltSchedule& t, std::string_view where) {
  Check(where, "start_rad", t.start_rad, Range::Closed(0, kHalfPi), "rad");
  Check(where, "end_rad", t.end_rad, Range::Closed(0, kHalfPi), "rad");
  Check(where, "t_start_s", t.t_start_s, Range::NonNegative(), "s");
  Check(where, "t_end_s", t.t_end_s, Range::AtLeast(t.t_start_s), "s", "t_start_s");
}

}  // namespace tricert::model
