#include "model/aerodynamics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "model/aero_polar.h"

namespace tricert::model {

namespace {

/// C_L, C_D and the static C_m at one alpha, sharing one evaluation of the blend.
struct Coefficients {
  double cl, cd, cm;
};
AeroPolar<double> PolarOf(const AeroCoefficients& c, double aspect_ratio) noexcept {
  return CastAeroPolar<double>({.cl0 = c.cl0, .cl_alpha = c.cl_alpha, .cd_p = c.cd_p, .oswald_e = c.oswald_e,
                                .aspect_ratio = aspect_ratio, .blend_m_1_rad = c.blend_m_1_rad,
                                .alpha0_rad = c.alpha0_rad});
}
Coefficients CalcCoefficients(const AeroCoefficients& c, double alpha, double aspect_ratio) noexcept {
  // C_L and C_D of the one polar (model/aero_polar.h); the pitching moment blends into the
  // flat plate's normal force the same way.
  const LiftDrag<double> k = CalcLiftDrag(PolarOf(c, aspect_ratio), alpha);
  return {k.cl, k.cd, (1.0 - k.sigma) * (c.cm0 + c.cm_alpha * alpha) + k.sigma * c.cm_flat_plate * k.cn_plate};
}

}  // namespace

AeroCoefficients AeroCoefficients::BeardMcLainAerosonde() {
  AeroCoefficients c;
  c.cm0 = -0.02338;
  c.cl_delta_e = -0.36;
  return c;
}

double StallBlend(const AeroCoefficients& c, double alpha) noexcept {
  return CalcStallBlend(PolarOf(c, 1.0), alpha);
}

double LiftCoefficient(const AeroCoefficients& c, double alpha) noexcept {
  return CalcCoefficients(c, alpha, 1.0).cl;
}

double DragCoefficient(const AeroCoefficients& c, double alpha, double aspect_ratio) noexcept {
  return CalcCoefficients(c, alpha, aspect_ratio).cd;
}

double PitchCoefficient(const AeroCoefficients& c, double alpha) noexcept {
  return CalcCoefficients(c, alpha, 1.0).cm;
}

double StallAngle(const AeroCoefficients& c) noexcept {
  // Grid scan for the global maximum (the flat-plate branch has a lower peak at 55 deg),
  // then golden-section refinement inside the bracketing cells.
  constexpr int kCells = 2000;
  const double h = (std::numbers::pi / 2) / kCells;
  int best = 1;
  for (int k = 1; k < kCells; ++k) {
    if (LiftCoefficient(c, k * h) > LiftCoefficient(c, best * h)) best = k;
  }
  double a = (best - 1) * h, b = (best + 1) * h;
  const double ratio = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int it = 0; it < 100 && b - a > 1e-14; ++it) {
    const double x1 = b - ratio * (b - a), x2 = a + ratio * (b - a);
    if (LiftCoefficient(c, x1) > LiftCoefficient(c, x2)) b = x2; else a = x1;
  }
  return 0.5 * (a + b);
}

AeroOutput CalcAerodynamics(const AeroCoefficients& c, const AeroReference& ref,
                            const Vec3& vr, const Vec3& omega, double elevon_left_rad,
                            double elevon_right_rad) noexcept {
  AeroOutput out;
  const double va = std::sqrt(vr[0] * vr[0] + vr[1] * vr[1] + vr[2] * vr[2]);
  out.airspeed_m_s = va;
  if (!(va > 0.0)) return out;  // every term carries Va or Va^2

  const double alpha = std::atan2(vr[2], vr[0]);
  const double beta = std::asin(std::clamp(vr[1] / va, -1.0, 1.0));
  out.alpha_rad = alpha;
  out.beta_rad = beta;

  const double de = 0.5 * (elevon_left_rad + elevon_right_rad);
  const double da = 0.5 * (elevon_left_rad - elevon_right_rad);
  const double p = omega[0], q = omega[1], r = omega[2];
  const double s = ref.wing_area_m2, b = ref.span_m, ch = ref.chord_m;
  // qbar S and the rate-term factor 1/2 rho Va S (the non-dimensional rate x b/(2 Va) or
  // c/(2 Va) multiplied by qbar): no division by Va (B&M eqs. 4.18-4.19).
  const double qs = 0.5 * ref.air_density_kg_m3 * va * va * s;
  const double rs = 0.5 * ref.air_density_kg_m3 * va * s;

  const double ca = std::cos(alpha), sa = std::sin(alpha);
  const Coefficients k = CalcCoefficients(c, alpha, ref.AspectRatio());
  const double cl = k.cl, cd = k.cd;
  const double cx = -cd * ca + cl * sa;
  const double cx_q = -c.cd_q * ca + c.cl_q * sa;
  const double cx_de = -c.cd_delta_e * ca + c.cl_delta_e * sa;
  const double cz = -cd * sa - cl * ca;
  const double cz_q = -c.cd_q * sa - c.cl_q * ca;
  const double cz_de = -c.cd_delta_e * sa - c.cl_delta_e * ca;

  out.force_body_N[0] = qs * (cx + cx_de * de) + rs * 0.5 * ch * cx_q * q;
  out.force_body_N[1] = qs * (c.cy0 + c.cy_beta * beta + c.cy_delta_a * da) +
                        rs * 0.5 * b * (c.cy_p * p + c.cy_r * r);
  out.force_body_N[2] = qs * (cz + cz_de * de) + rs * 0.5 * ch * cz_q * q;

  out.moment_body_Nm[0] = qs * b * (c.c_ell0 + c.c_ell_beta * beta + c.c_ell_delta_a * da) +
                          rs * b * 0.5 * b * (c.c_ell_p * p + c.c_ell_r * r);
  out.moment_body_Nm[1] = qs * ch * (k.cm + c.cm_delta_e * de) +
                          rs * ch * 0.5 * ch * c.cm_q * q;
  out.moment_body_Nm[2] = qs * b * (c.cn0 + c.cn_beta * beta + c.cn_delta_a * da) +
                          rs * b * 0.5 * b * (c.cn_p * p + c.cn_r * r);
  return out;
}

}  // namespace tricert::model
