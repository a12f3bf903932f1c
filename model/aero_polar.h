#pragma once
/// @file
/// The wing's lift and drag coefficients C_L(alpha), C_D(alpha) with the post-stall blend
/// (Beard & McLain eqs. 4.9-4.11, this project's drag form; see model/aerodynamics.h for
/// the sources and the changes from Table E.2), written once for every scalar T. The
/// plant's aerodynamics (model/aerodynamics.cc, double) and the transition manager's
/// known-lift term (controller/transition_manager.cc, every controller scalar) both
/// evaluate this one function.
///
/// Freestanding: noexcept, no heap, math through argument-dependent lookup, branches
/// through common/scalars.h.

#include <cmath>
#include <numbers>

#include "common/scalars.h"

namespace tricert::model {

/// The coefficients the polar needs, as the config gives them (double, host side).
struct AeroPolarParams {
  double cl0{};            ///< lift at alpha = 0
  double cl_alpha{};       ///< lift slope [1/rad], > 0
  double cd_p{};           ///< parasitic drag, >= 0
  double oswald_e{};       ///< Oswald efficiency, in (0, 1]
  double aspect_ratio{};   ///< b^2 / S, > 0
  double blend_m_1_rad{};  ///< sharpness M of the stall blend [1/rad], > 0
  double alpha0_rad{};     ///< stall angle alpha0 of the blend [rad], in (0, pi/2)
};

/// The polar in T, cast once from AeroPolarParams (CastAeroPolar).
template <typename T>
struct AeroPolar {
  T cl0, cl_alpha, cd_p;
  T pi_e_ar;  ///< pi e AR, the induced-drag denominator of B&M eq. 4.11
  T blend_m, alpha0;
};

template <typename T>
AeroPolar<T> CastAeroPolar(const AeroPolarParams& p) noexcept {
  return {Cast<T>(p.cl0),           Cast<T>(p.cl_alpha),
          Cast<T>(p.cd_p),          Cast<T>(std::numbers::pi * p.oswald_e * p.aspect_ratio),
          Cast<T>(p.blend_m_1_rad), Cast<T>(p.alpha0_rad)};
}

/// The coefficients at one alpha, and the two blend quantities the pitching moment reuses.
template <typename T>
struct LiftDrag {
  T cl;        ///< C_L
  T cd;        ///< C_D
  T sigma;     ///< the stall blend sigma(alpha) of B&M eq. 4.10, in [0, 1]
  T cn_plate;  ///< flat-plate normal force 2 sin(alpha)|sin(alpha)|
};

/// sigma(alpha) of B&M eq. 4.10, in [0, 1]: 0 in attached flow, 1 beyond stall, written as
/// 1 - s(-M (alpha - alpha0)) s(M (alpha + alpha0)) with the logistic s(x) = 1/(1 + e^-x).
/// The logistic's argument is clamped to [-60, 60], so exp cannot overflow in float; in
/// double the clamp changes no bit of sigma (beyond |x| = 60, s is 1 exactly or so small
/// that 1 - s s' rounds to 1).
template <typename T>
T CalcStallBlend(const AeroPolar<T>& p, const T& alpha) noexcept {
  using std::exp;
  const auto logistic = [](const T& x) { return T(1) / (T(1) + exp(-Clamp(x, T(-60), T(60)))); };
  return T(1) - logistic(T(-p.blend_m * (alpha - p.alpha0))) * logistic(T(p.blend_m * (alpha + p.alpha0)));
}

/// C_L and C_D at alpha [rad] (B&M eqs. 4.9-4.11 with this project's drag):
///   C_L = (1 - sigma)(cl0 + cl_alpha alpha) + sigma C_N cos(alpha),
///   C_D = (1 - sigma)(cd_p + (cl0 + cl_alpha alpha)^2 / (pi e AR)) + sigma (cd_p + C_N sin(alpha)),
/// C_N = 2 sin(alpha)|sin(alpha)| the flat plate's normal force (C_N sin(alpha) = 2 |sin|^3).
template <typename T>
LiftDrag<T> CalcLiftDrag(const AeroPolar<T>& p, const T& alpha) noexcept {
  using std::cos;
  using std::sin;
  const T sigma = CalcStallBlend(p, alpha);
  const T sa = sin(alpha), ca = cos(alpha);
  const T cn_plate = T(2) * sa * Abs(sa);
  const T cl_lin = p.cl0 + p.cl_alpha * alpha;
  const T cd_attached = p.cd_p + cl_lin * cl_lin / p.pi_e_ar;
  return {(T(1) - sigma) * cl_lin + sigma * cn_plate * ca,
          (T(1) - sigma) * cd_attached + sigma * (p.cd_p + cn_plate * sa), sigma, cn_plate};
}

}  // namespace tricert::model
