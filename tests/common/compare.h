#pragma once
/// @file
/// The one tolerance helper of the test suites (doc 00; Drake CompareMatrices): returns an
/// AssertionResult that prints both values and their difference, fails on NaN, and never
/// hides its tolerance.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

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

/// Tolerances of a scalar type, derived from its epsilon (Eigen's test_precision<T>).
/// `ops` is the number of rounding steps the compared quantity went through.
template <typename T>
struct Tolerance {
  static double Rel(double ops) { return ops * static_cast<double>(std::numeric_limits<T>::epsilon()); }
};

}  // namespace tricert::testing
