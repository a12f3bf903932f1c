#pragma once
/// @file
/// The scalar list of the controller and the helpers that `T` code uses
/// (doc 00, "One controller source, many number types"; Drake's default_scalars.h).
///
/// Every controller class is written once, templated on `T`, and instantiated on the list
/// below by the one macro at the end of its .cc. A new number type (fixed point, interval,
/// MPFR) is added here, plus its overloads of the helpers in this header; the controller
/// source does not change.
///
/// Rules inside `T` code: constants as `T(0.5)` or `Cast<T>(config_double)`, math through
/// argument-dependent lookup (`using std::cos; cos(x)`), no hidden double, and every
/// branch on a `T` value through `IsLess`/`Clamp`/`Select` below, so that an interval type
/// can refuse an undecided comparison.

#include <cstdint>
#include <limits>
#include <type_traits>

namespace tricert {

/// Casts a host-side double (a gain, a limit) into the scalar `T`, once, outside the loop.
template <typename T>
constexpr T Cast(double v) noexcept {
  return static_cast<T>(v);
}

/// The one comparison helper for `T` values (doc 00). For the floating types it is `a < b`;
/// an interval type will overload it and flag an undecided comparison.
template <typename T>
constexpr bool IsLess(const T& a, const T& b) noexcept {
  return a < b;
}

/// min/max/clamp built on IsLess (so an interval overload of IsLess covers them).
template <typename T>
constexpr T Min(const T& a, const T& b) noexcept {
  return IsLess(b, a) ? b : a;
}
template <typename T>
constexpr T Max(const T& a, const T& b) noexcept {
  return IsLess(a, b) ? b : a;
}
/// Clamps `v` into [lo, hi]; sets `*clamped` when it had to.
template <typename T>
constexpr T Clamp(const T& v, const T& lo, const T& hi, bool* clamped = nullptr) noexcept {
  if (IsLess(v, lo)) {
    if (clamped) *clamped = true;
    return lo;
  }
  if (IsLess(hi, v)) {
    if (clamped) *clamped = true;
    return hi;
  }
  return v;
}
template <typename T>
constexpr T Abs(const T& v) noexcept {
  return IsLess(v, T(0)) ? T(-v) : v;
}

/// Machine epsilon of `T`, for test tolerances and documented guards (never FLT_EPSILON).
template <typename T>
constexpr double Epsilon() noexcept {
  return static_cast<double>(std::numeric_limits<T>::epsilon());
}

}  // namespace tricert

/// The controller scalar list: double (reference) and float (the STM32F7 build).
/// Fixed point, interval and MPFR types join here in later issues.
#define TRICERT_INSTANTIATE_ON_CONTROLLER_SCALARS(...) \
  template __VA_ARGS__<double>;                        \
  template __VA_ARGS__<float>;
