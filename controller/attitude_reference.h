#pragma once
/// @file
/// The position loop's attitude references from a thrust direction (doc 01 s4), shared by
/// every controller: sin(phi_d) = -ux sin(psi_d) + uy cos(psi_d),
/// sin(theta_d) = -(ux cos(psi_d) + uy sin(psi_d)) / cos(phi_d), with the attitude limit
/// applied in the heading frame (|phi_d|, |theta_d| <= limit). Header-only, any scalar T.

#include <array>
#include <cmath>

#include "common/scalars.h"
#include "model/rotation.h"

namespace tricert::controller {

/// @param sin_limit  sin of the attitude limit
/// @param[out] attitude  phi_d, theta_d, psi_d [rad]
/// @return true if the limit clamped a reference
template <typename T>
bool AttitudeFromThrustDirection(const T& ux, const T& uy, const T& yaw, const T& sin_limit,
                                 std::array<T, 3>* attitude) noexcept {
  using std::asin;
  using std::cos;
  using std::sin;
  // Heading-frame components: a_right = sin(phi_d), a_fwd = cos(phi_d) sin(theta_d).
  const T sy = sin(yaw), cy = cos(yaw);
  const T a_right = -ux * sy + uy * cy;
  const T a_fwd = -(ux * cy + uy * sy);
  bool sat = false;
  const T phi = asin(Clamp(a_right, T(-sin_limit), sin_limit, &sat));
  const T s_theta = Clamp(T(a_fwd / cos(phi)), T(-sin_limit), sin_limit, &sat);
  *attitude = {phi, asin(s_theta), yaw};
  return sat;
}

/// The thrust direction of doc 01 s4 for an attitude (thrust along -z_b, in NED):
///   ux = -(cos(phi) sin(theta) cos(psi) + sin(phi) sin(psi)),
///   uy = -(cos(phi) sin(theta) sin(psi) - sin(phi) cos(psi)).
/// (model::ThrustDirection: the one body-to-NED rotation, model/rotation.h.)
template <typename T>
void ThrustDirectionOf(const T& phi, const T& theta, const T& psi, T* ux, T* uy) noexcept {
  model::ThrustDirection(phi, theta, psi, ux, uy);
}

}  // namespace tricert::controller
