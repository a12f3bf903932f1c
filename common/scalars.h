#pragma once
/// @file
/// The scalar list of the controller and the helpers that `T` code uses
/// (doc 00, "One controller source, many number types"; Drake's default_scalars.h).
///
/// Every controller class is written once, templated on `T`, and instantiated on the list
/// below by the one macro at the end of its .cc. A new number type (fixed point, ...) is
/// added here, with its ScalarTraits and its overloads of the helpers in this header; the
/// controller source does not change.
///
/// The list: double (reference) and float (the STM32F7 build) always; in test builds
/// (CMake TRICERT_EXTENDED_SCALARS, on with TRICERT_BUILD_TESTS, which defines the macro
/// of the same name for the controller and the tests) also tricert::Interval
/// (common/interval.h: rigorous enclosures), tricert::Mpfr (common/mpfr_scalar.h: 50
/// digits, the ground truth) and tricert::firmware::Fixed<16> (firmware/fixed_point.h:
/// Q15.16, saturating, its events counted). Their headers are included only then, so the firmware's
/// freestanding build never sees Boost or MPFR.
///
/// Rules inside `T` code: constants as `T(0.5)` or `Cast<T>(config_double)`, constants that
/// do not fit every type (guards such as 1e30 or 1e-12) from ScalarTraits<T>, math through
/// argument-dependent lookup (`using std::cos; cos(x)`), no hidden double, and every branch
/// on a `T` value through `IsLess` (Min/Max/Clamp/Abs are not branches: an interval type
/// computes them as exact hulls). An interval type cannot always decide IsLess: it then
/// raises the sticky flag of its traits (like an IEEE exception flag) instead of throwing,
/// and the controller step turns the flag into the status bit kUndecidedComparison
/// (UndecidedScope below). The step stays noexcept for every type.

#include <cstdint>
#include <limits>
#include <type_traits>

namespace tricert {

namespace detail {
/// 2^e for e <= 0, at compile time (std::ldexp is not constexpr in C++20).
constexpr double Pow2(int e) noexcept {
  double v = 1.0;
  for (; e < 0; ++e) v *= 0.5;
  return v;
}
}  // namespace detail

/// The guards of a floating type that always decides its comparisons (double, float,
/// MPFR): what the controller needs beyond the epsilon.
struct DecidingScalarGuards {
  /// Magnitudes at or above this count as not finite (the allocation's input guard, which
  /// replaces them by 0): 1e30 fits every IEEE type of the list (float's max is 3.4e38).
  static constexpr double kInputLimit = 1e30;
  /// A divisor, step or slope below this magnitude counts as zero (the allocation's LP and
  /// root bracketing): 1e-12.
  static constexpr double kTiny = 1e-12;
  /// Floor of the allocation's relative guards (determinant, convergence residual, elevon
  /// authority): 1e-9.
  static constexpr double kGuardFloor = 1e-9;
  /// True when a comparison of two T values can be undecided (intervals).
  static constexpr bool kCanBeUndecided = false;
  /// The sticky undecided-comparison flag (always clear for a type that always decides).
  static bool Undecided() noexcept { return false; }
  static void SetUndecided(bool) noexcept {}
};

/// What the controller needs to know about a scalar type beyond its arithmetic. This
/// primary template covers the IEEE types (double, float); every other type specialises it
/// (common/interval.h, common/mpfr_scalar.h; a Q-format type defines its own range-sized
/// guards, e.g. an input limit below its saturation value and a tiny of one LSB).
template <typename T>
struct ScalarTraits : DecidingScalarGuards {
  static_assert(std::numeric_limits<T>::is_iec559,
                "a scalar type that is not IEEE 754 specialises tricert::ScalarTraits");
  /// Spacing of T at 1 (machine epsilon), for tolerances and documented guards.
  static constexpr double kEpsilon = static_cast<double>(std::numeric_limits<T>::epsilon());
};

/// Casts a host-side double (a gain, a limit) into the scalar `T`, once, outside the loop.
template <typename T>
constexpr T Cast(double v) noexcept {
  return static_cast<T>(v);
}

/// The one comparison helper for `T` values (doc 00). For the floating types it is `a < b`;
/// the interval type overloads it, raising its undecided flag when it cannot decide.
template <typename T>
constexpr bool IsLess(const T& a, const T& b) noexcept {
  return a < b;
}

/// min/max/clamp built on IsLess. The interval type overloads each as an exact hull (never
/// undecided), so that they keep the enclosure property.
template <typename T>
constexpr T Min(const T& a, const T& b) noexcept {
  return IsLess(b, a) ? b : a;
}
template <typename T>
constexpr T Max(const T& a, const T& b) noexcept {
  return IsLess(a, b) ? b : a;
}
/// Clamps `v` into [lo, hi]; sets `*clamped` when it had to (the interval type: when it may
/// have had to, and when that is undecided it raises the undecided flag too, since callers
/// turn `*clamped` into a status bit or a branch).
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
  return ScalarTraits<T>::kEpsilon;
}

/// Holds the sticky undecided flag of T over one controller step, as feholdexcept /
/// feupdateenv do for the IEEE flags: the flag is cleared on entry, Raised() says whether
/// the step raised it, and on exit it is left raised if it was raised before or during the
/// step (so a caller that checks it after several steps still sees it). Nothing for the
/// types that always decide.
template <typename T>
class UndecidedScope {
 public:
  UndecidedScope() noexcept : outer_(ScalarTraits<T>::Undecided()) {
    ScalarTraits<T>::SetUndecided(false);
  }
  ~UndecidedScope() { ScalarTraits<T>::SetUndecided(outer_ || ScalarTraits<T>::Undecided()); }
  UndecidedScope(const UndecidedScope&) = delete;
  UndecidedScope& operator=(const UndecidedScope&) = delete;
  /// True when a comparison since entry was undecided.
  bool Raised() const noexcept { return ScalarTraits<T>::Undecided(); }

 private:
  bool outer_;
};

}  // namespace tricert

#if defined(TRICERT_EXTENDED_SCALARS)
// Host builds (TRICERT_EXTENDED_SCALARS: the tests and `tricert numerics`): the interval and
// MPFR types (Boost, MPFR), the Q format, the float32 error enclosure, and the list with them.
#include "common/interval.h"
#include "common/mpfr_scalar.h"
#include "firmware/fixed_point.h"
// firmware/float32_enclosure.h (Float32Enclosure below) is included at the end of
// common/interval.h: it builds on Interval, and interval.h includes this file before
// defining Interval, so an include here would see Interval incomplete.
/// The controller scalar list of the host build: double, float, the interval type, MPFR,
/// Q15.16 (firmware/fixed_point.h: saturating, rounding to nearest; the libfixmath format)
/// and the float32 error enclosure (firmware/float32_enclosure.h).
#define TRICERT_INSTANTIATE_ON_CONTROLLER_SCALARS(...) \
  template __VA_ARGS__<double>;                        \
  template __VA_ARGS__<float>;                         \
  template __VA_ARGS__<::tricert::Interval>;           \
  template __VA_ARGS__<::tricert::Mpfr>;               \
  template __VA_ARGS__<::tricert::firmware::Fixed<16>>; \
  template __VA_ARGS__<::tricert::firmware::Float32Enclosure>;
#else
/// The controller scalar list: double (reference) and float (the STM32F7 build).
#define TRICERT_INSTANTIATE_ON_CONTROLLER_SCALARS(...) \
  template __VA_ARGS__<double>;                        \
  template __VA_ARGS__<float>;
#endif
