#pragma once
/// @file
/// The one typed-test list of the controller scalars (doc 00, common/scalars.h), shared by
/// every test file, and what a test needs to know about each scalar: its bounds as doubles
/// (an interval stands for every value between its ends) and its tolerance against the
/// double reference (tests/common/compare.h, Tolerance<T>).

#include <gtest/gtest.h>

#include <ostream>
#include <type_traits>

#include "common/scalars.h"

namespace tricert::testing {

/// The flight types (IEEE): tests of exact, bit-level properties (the same operations give
/// the same bits, == on values, no heap in the step).
using FlightScalars = ::testing::Types<double, float>;

/// The types coarser than the double reference, whose rounding dominates a comparison with
/// it, so that a first-order rounding bound derived for them can be checked: float. (Q15.16
/// is not here: its error is absolute, one LSB per rounding at every magnitude, not the
/// relative error these bounds are derived for; its typed tests are in ControllerScalars,
/// whose CompareNear gives it the absolute floor below.)
using ReducedPrecisionScalars = ::testing::Types<float>;

#if defined(TRICERT_EXTENDED_SCALARS)
/// Q15.16 (firmware/fixed_point.h), the controller list's fixed-point type.
using Q16 = ::tricert::firmware::Fixed<16>;
/// Every controller scalar: the controller's typed tests against the double reference.
using ControllerScalars = ::testing::Types<double, float, ::tricert::Interval, ::tricert::Mpfr, Q16,
                                           ::tricert::firmware::Float32Enclosure>;
/// The same without the Q format, for the tests that cannot hold in Q15.16 for a physical
/// reason (each says which; the allocation's rotor thrust kf w^2 and speeds ~1e3 rad/s
/// exceed its range of 32768).
using ControllerScalarsInRange = ::testing::Types<double, float, ::tricert::Interval, ::tricert::Mpfr,
                                                  ::tricert::firmware::Float32Enclosure>;
inline constexpr bool kExtendedScalars = true;
#else
using ControllerScalars = FlightScalars;
using ControllerScalarsInRange = FlightScalars;
inline constexpr bool kExtendedScalars = false;
#endif

/// The smallest and largest double that `x` stands for: the value itself rounded to
/// nearest (double, float, MPFR), the ends of an interval.
template <typename T>
double LowerBound(const T& x) {
  return static_cast<double>(x);
}
template <typename T>
double UpperBound(const T& x) {
  return static_cast<double>(x);
}
#if defined(TRICERT_EXTENDED_SCALARS)
inline double LowerBound(const ::tricert::Interval& x) { return x.lower(); }
inline double UpperBound(const ::tricert::Interval& x) { return x.upper(); }
/// A float32 enclosure stands for every float value it allows: the ends of real + err.
inline double LowerBound(const ::tricert::firmware::Float32Enclosure& x) { return x.Float().lower(); }
inline double UpperBound(const ::tricert::firmware::Float32Enclosure& x) { return x.Float().upper(); }
#endif

/// One double as the scalar T (exact for every type of the list but float, which rounds to
/// nearest; a test gives both the T and the double code ToDouble(FromDouble<T>(v))).
template <typename T>
T FromDouble(double v) {
  return Cast<T>(v);
}
/// The double that `x` stands for (an interval: its midpoint). For test inputs, which are
/// points: exact.
template <typename T>
double ToDouble(const T& x) {
  return 0.5 * LowerBound(x) + 0.5 * UpperBound(x);
}

/// True for the interval types (Interval, Float32Enclosure: their results are enclosures;
/// tests check containment too).
template <typename T>
inline constexpr bool kIsInterval = ScalarTraits<T>::kCanBeUndecided;

/// True for a Q format (firmware/fixed_point.h): its rounding error is absolute.
template <typename T>
inline constexpr bool kIsFixed = false;
#if defined(TRICERT_EXTENDED_SCALARS)
template <int F, ::tricert::firmware::FixedRounding R>
inline constexpr bool kIsFixed<::tricert::firmware::Fixed<F, R>> = true;
#endif

}  // namespace tricert::testing

#if defined(TRICERT_EXTENDED_SCALARS)
namespace tricert::firmware {
/// A Q-format value in a test message: its exact value and its raw word (test-only: the
/// header itself stays free of iostreams).
template <int F, FixedRounding R>
std::ostream& operator<<(std::ostream& os, const Fixed<F, R>& x) {
  return os << static_cast<double>(x) << " (raw " << x.raw() << ")";
}
}  // namespace tricert::firmware
#endif
