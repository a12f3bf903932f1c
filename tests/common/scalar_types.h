#pragma once
/// @file
/// The one typed-test list of the controller scalars (doc 00, common/scalars.h), shared by
/// every test file, and what a test needs to know about each scalar: its bounds as doubles
/// (an interval stands for every value between its ends) and its tolerance against the
/// double reference (tests/common/compare.h, Tolerance<T>).

#include <gtest/gtest.h>

#include <type_traits>

#include "common/scalars.h"

namespace tricert::testing {

/// The flight types (IEEE): tests of exact, bit-level properties (the same operations give
/// the same bits, == on values, no heap in the step).
using FlightScalars = ::testing::Types<double, float>;

/// The types coarser than the double reference, whose rounding dominates a comparison with
/// it, so that a first-order rounding bound derived for them can be checked: float (a
/// Q format joins here).
using ReducedPrecisionScalars = ::testing::Types<float>;

#if defined(TRICERT_EXTENDED_SCALARS)
/// Every controller scalar: the controller's typed tests against the double reference.
using ControllerScalars = ::testing::Types<double, float, ::tricert::Interval, ::tricert::Mpfr,
                                          ::tricert::firmware::Float32Enclosure>;
inline constexpr bool kExtendedScalars = true;
#else
using ControllerScalars = FlightScalars;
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

}  // namespace tricert::testing
