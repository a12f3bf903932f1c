#pragma once
/// @file
/// The frame conventions of doc 01 s1, written once for every scalar T: the body-to-NED
/// rotation of the Z-Y-X Euler angles, its application and that of its transpose, the
/// Euler-angle kinematics (doc 01 s3) and the thrust-direction terms ux, uy (doc 01 s4).
/// The plant (double), the host plant and the controller (every scalar of
/// common/scalars.h) all rotate through these, so there is one place where a sign can be
/// wrong and one test that catches it (tests/model/rotation_test.cc).
///
/// Freestanding: noexcept, no heap, math through argument-dependent lookup (the controller
/// step includes this header and compiles for the Cortex-M7).

#include <array>
#include <cmath>

namespace tricert::model {

/// A 3-vector and a row-major 3x3 matrix (m[i][j], row i, column j) of scalar T.
template <typename T>
using Vector3 = std::array<T, 3>;
template <typename T>
using Matrix3 = std::array<Vector3<T>, 3>;

/// R = Rz(psi) Ry(theta) Rx(phi), the rotation from the body frame (FRD) to NED (doc 01 s1):
/// v_ned = R v_body. Row-major R[i][j]:
///   [ ct cp   sf st cp - cf sp   cf st cp + sf sp ]
///   [ ct sp   sf st sp + cf cp   cf st sp - sf cp ]
///   [ -st     sf ct              cf ct            ]
/// with cf = cos(phi), sf = sin(phi), ct = cos(theta), ... Its transpose maps NED to body.
/// @param phi, theta, psi  roll, pitch, yaw [rad]
template <typename T>
Matrix3<T> BodyToNed(const T& phi, const T& theta, const T& psi) noexcept {
  using std::cos;
  using std::sin;
  const T cf = cos(phi), sf = sin(phi);
  const T ct = cos(theta), st = sin(theta);
  const T cp = cos(psi), sp = sin(psi);
  return {{{ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp},
           {ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp},
           {T(-st), sf * ct, cf * ct}}};
}

/// R v: a body-frame (FRD) vector in NED.
template <typename T>
Vector3<T> ToNed(const Matrix3<T>& r, const Vector3<T>& v_body) noexcept {
  Vector3<T> out{};
  for (int i = 0; i < 3; ++i) out[i] = r[i][0] * v_body[0] + r[i][1] * v_body[1] + r[i][2] * v_body[2];
  return out;
}

/// R^T v: an NED vector in the body frame (FRD). R^T = R^-1 (R is orthonormal).
template <typename T>
Vector3<T> ToBody(const Matrix3<T>& r, const Vector3<T>& v_ned) noexcept {
  Vector3<T> out{};
  for (int i = 0; i < 3; ++i) out[i] = r[0][i] * v_ned[0] + r[1][i] * v_ned[1] + r[2][i] * v_ned[2];
  return out;
}

/// Euler-angle rates from the body rates (doc 01 s3):
///   phi'   = p + sin(phi) tan(theta) q + cos(phi) tan(theta) r
///   theta' = cos(phi) q - sin(phi) r
///   psi'   = (sin(phi) q + cos(phi) r) / cos(theta)
/// @param pqr  body rates (p, q, r) [rad/s]; undefined at theta = +-pi/2
template <typename T>
Vector3<T> EulerRatesFromBodyRates(const T& phi, const T& theta, const Vector3<T>& pqr) noexcept {
  using std::cos;
  using std::sin;
  using std::tan;
  const T sf = sin(phi), cf = cos(phi);
  const T ct = cos(theta), tt = tan(theta);
  const T& p = pqr[0];
  const T& q = pqr[1];
  const T& r = pqr[2];
  return {p + sf * tt * q + cf * tt * r, cf * q - sf * r, (sf * q + cf * r) / ct};
}

/// The inverse of EulerRatesFromBodyRates:
///   p = phi' - sin(theta) psi',  q = cos(phi) theta' + sin(phi) cos(theta) psi',
///   r = -sin(phi) theta' + cos(phi) cos(theta) psi'.
/// @param euler_rates  (phi', theta', psi') [rad/s]
template <typename T>
Vector3<T> BodyRatesFromEulerRates(const T& phi, const T& theta, const Vector3<T>& euler_rates) noexcept {
  using std::cos;
  using std::sin;
  const T sf = sin(phi), cf = cos(phi), st = sin(theta), ct = cos(theta);
  const T& phi_dot = euler_rates[0];
  const T& theta_dot = euler_rates[1];
  const T& psi_dot = euler_rates[2];
  return {phi_dot - st * psi_dot, cf * theta_dot + sf * ct * psi_dot, T(-sf) * theta_dot + cf * ct * psi_dot};
}

/// The thrust-direction terms of doc 01 s4 (thrust along -z_b, its north and east parts):
///   ux = -(cos(phi) sin(theta) cos(psi) + sin(phi) sin(psi)) = -R[0][2],
///   uy = -(cos(phi) sin(theta) sin(psi) - sin(phi) cos(psi)) = -R[1][2].
template <typename T>
void ThrustDirection(const T& phi, const T& theta, const T& psi, T* ux, T* uy) noexcept {
  const Matrix3<T> r = BodyToNed(phi, theta, psi);
  *ux = -r[0][2];
  *uy = -r[1][2];
}

}  // namespace tricert::model
