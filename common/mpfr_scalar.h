#pragma once
/// @file
/// The high-precision scalar of the controller list (test builds; doc 00): MPFR at 50
/// decimal digits (168 bits) through Boost.Multiprecision, expression templates off so that
/// `auto` and lambdas returning T in controller code hold values, not references to
/// temporaries. It always decides its comparisons; it allocates (host only: the no-heap
/// guarantee is for the flight types double and float). Its math (asin, atan2, exp, sqrt,
/// cos, ...) is Boost.Multiprecision's, found by argument-dependent lookup.
/// (Boost's types rather than mpreal.h, which breaks when mpfr.h is included first, doc 07.)

#include <boost/multiprecision/mpfr.hpp>

#include <limits>

#include "common/scalars.h"

namespace tricert {

using Mpfr = boost::multiprecision::number<boost::multiprecision::mpfr_float_backend<50>,
                                           boost::multiprecision::et_off>;

template <>
struct ScalarTraits<Mpfr> : DecidingScalarGuards {
  /// 2^(1 - 168).
  static constexpr double kEpsilon = detail::Pow2(1 - std::numeric_limits<Mpfr>::digits);
};

}  // namespace tricert
