#pragma once
/// @file
/// The one tolerance helper of the test suites (doc 00; Drake CompareMatrices): returns an
/// AssertionResult that prints both values and their difference, fails on NaN, and never
/// hides its tolerance.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <type_traits>

#include "common/scalars.h"
#include "tests/common/scalar_types.h"

namespace tricert::testing {

/// |actual - expected| <= abs_tol + rel_tol |expected|, both finite.
inline ::testing::AssertionResult CompareNear(double actual, double expected, double rel_tol,
                                              double abs_tol) {
  const double diff = std::abs(actual - expected);
  const double allowed = abs_tol + rel_tol * std::abs(expected);
  if (std::isfinite(actual) && std::isfinite(expected) && diff <= allowed) {
    return ::testing::AssertionSuccess();
  }
  std::ostringstream os;
  os.precision(17);
  os << "actual " << actual << " vs expected " << expected << ": difference " << diff
     << " exceeds " << allowed << " (rel " << rel_tol << ", abs " << abs_tol << ")";
  return ::testing::AssertionFailure() << os.str();
}

/// The same for any other scalar of the list (tests/common/scalar_types.h): every value
/// `actual` stands for (both ends of an interval) is within the tolerance of `expected`.
/// For a Q format the relative tolerance applies to max(|expected|, 1): its rounding error
/// is absolute (half an LSB = eps/2 per rounding at every magnitude), so "ops roundings"
/// (Tolerance<T>::Rel/VsDouble(ops) = ops eps) means ops LSB below magnitude 1.
template <typename T>
  requires(!std::is_arithmetic_v<T>)
::testing::AssertionResult CompareNear(const T& actual, double expected, double rel_tol,
                                       double abs_tol) {
  const double lo = LowerBound(actual), hi = UpperBound(actual);
  const double diff = std::max(std::abs(lo - expected), std::abs(hi - expected));
  const double scale = kIsFixed<T> ? std::max(std::abs(expected), 1.0) : std::abs(expected);
  const double allowed = abs_tol + rel_tol * scale;
  if (std::isfinite(lo) && std::isfinite(hi) && std::isfinite(expected) && diff <= allowed) {
    return ::testing::AssertionSuccess();
  }
  std::ostringstream os;
  os.precision(17);
  os << "actual [" << lo << ", " << hi << "] vs expected " << expected << ": difference "
     << diff << " exceeds " << allowed << " (rel " << rel_tol << ", abs " << abs_tol << ")";
  return ::testing::AssertionFailure() << os.str();
}

/// Tolerances of a scalar type, derived from its epsilon (Eigen's test_precision<T>;
/// Epsilon<T>() of common/scalars.h, so every scalar of the list has one).
/// `ops` is the number of rounding steps the compared quantity went through.
template <typename T>
struct Tolerance {
  /// ops epsilons of T.
  static double Rel(double ops) { return ops * Epsilon<T>(); }
  /// ops epsilons of the coarser of T and double: against the double reference a type
  /// finer than double (MPFR) differs by the reference's own rounding. Twice that for an
  /// interval: each of its ends lies up to its width from the exact value, and the width
  /// of a point computation is, to first order, twice its rounding error.
  static double VsDouble(double ops) {
    return (ScalarTraits<T>::kCanBeUndecided ? 2.0 : 1.0) * ops *
           std::max(Epsilon<T>(), Epsilon<double>());
  }
};

}  // namespace tricert::testing
