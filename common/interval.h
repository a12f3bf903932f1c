#pragma once
/// @file
/// The one rigorous interval type of the project: the decay proof's (doc 02 s2, through
/// verify/interval.h) and the controller scalar list's (common/scalars.h, test builds).
///
/// Boost.Interval with + - * / sqrt from rounded_arith_std (hardware directed rounding;
/// compile users with -frounding-math) and a transcendental policy whose down/up values come
/// from MPFR with directed rounding. glibc ignores the rounding mode (doc 02 s2: Boost's
/// rounded_transc_std missed the true value for 100% of atan point intervals), so std::cos
/// and friends are never used for bounds. Provided: cos, sin, tan, atan, asin, exp (Boost's
/// interval functions on the MPFR policy), sqrt, and atan2 below; using another
/// transcendental function of Interval fails to compile.
///
/// As a controller scalar: IsLess decides when the intervals do not overlap and otherwise
/// raises the sticky flag of ScalarTraits<Interval> (never throws: Boost's own operator<
/// throws when undecided, and the controller never uses it); Min, Max, Abs and Clamp are
/// exact hulls, so that a controller step on a box of inputs encloses the step at every
/// point of the box as long as the flag stays clear.

#include <boost/numeric/interval.hpp>

#include <cmath>

#include "common/scalars.h"

namespace tricert {

/// Direction of a correctly rounded bound.
enum class RoundDir { kDown, kUp };

/// Correctly rounded f(x) of the exact double x, rounded down or up (MPFR).
double MpfrCos(double x, RoundDir dir);
double MpfrSin(double x, RoundDir dir);
double MpfrTan(double x, RoundDir dir);
double MpfrAtan(double x, RoundDir dir);
double MpfrAsin(double x, RoundDir dir);  ///< @pre -1 <= x <= 1
double MpfrExp(double x, RoundDir dir);

/// Hides a value from the optimiser, so that an operation on it is evaluated after the
/// rounding-mode change before it. Without it GCC 12 -O2/-O3 evaluates x / y once for both
/// div_down and div_up of Boost's rounded_arith_std despite -frounding-math (GCC PR 34678):
/// measured here, [1, 1] / 3 gave the point interval [0x1.5555555555556p-2, same], whose lower
/// end is above 1/3.
inline double Opaque(double v) {
#if defined(__x86_64__)
  asm volatile("" : "+x"(v));
#elif defined(__aarch64__)
  asm volatile("" : "+w"(v));
#else
  volatile double w = v;
  v = w;
#endif
  return v;
}

/// Rounding policy: hardware directed + - * / sqrt (Boost's rounded_arith_std with the
/// operands made opaque after each mode switch) plus MPFR transcendentals.
struct MpfrTranscRounding : boost::numeric::interval_lib::rounded_arith_std<double> {
  double add_down(double x, double y) { downward(); return force_rounding(Opaque(x) + Opaque(y)); }
  double add_up(double x, double y) { upward(); return force_rounding(Opaque(x) + Opaque(y)); }
  double sub_down(double x, double y) { downward(); return force_rounding(Opaque(x) - Opaque(y)); }
  double sub_up(double x, double y) { upward(); return force_rounding(Opaque(x) - Opaque(y)); }
  double mul_down(double x, double y) { downward(); return force_rounding(Opaque(x) * Opaque(y)); }
  double mul_up(double x, double y) { upward(); return force_rounding(Opaque(x) * Opaque(y)); }
  double div_down(double x, double y) { downward(); return force_rounding(Opaque(x) / Opaque(y)); }
  double div_up(double x, double y) { upward(); return force_rounding(Opaque(x) / Opaque(y)); }
  double sqrt_down(double x) { downward(); return force_rounding(std::sqrt(Opaque(x))); }
  double sqrt_up(double x) { upward(); return force_rounding(std::sqrt(Opaque(x))); }
  double cos_down(double x) { return MpfrCos(x, RoundDir::kDown); }
  double cos_up(double x) { return MpfrCos(x, RoundDir::kUp); }
  double sin_down(double x) { return MpfrSin(x, RoundDir::kDown); }
  double sin_up(double x) { return MpfrSin(x, RoundDir::kUp); }
  double tan_down(double x) { return MpfrTan(x, RoundDir::kDown); }
  double tan_up(double x) { return MpfrTan(x, RoundDir::kUp); }
  double atan_down(double x) { return MpfrAtan(x, RoundDir::kDown); }
  double atan_up(double x) { return MpfrAtan(x, RoundDir::kUp); }
  double asin_down(double x) { return MpfrAsin(x, RoundDir::kDown); }
  double asin_up(double x) { return MpfrAsin(x, RoundDir::kUp); }
  double exp_down(double x) { return MpfrExp(x, RoundDir::kDown); }
  double exp_up(double x) { return MpfrExp(x, RoundDir::kUp); }
};

using IntervalPolicies = boost::numeric::interval_lib::policies<
    boost::numeric::interval_lib::save_state<MpfrTranscRounding>,
    boost::numeric::interval_lib::checking_base<double>>;

/// The rigorous interval (the policy lives in namespace tricert, so argument-dependent
/// lookup finds the overloads below from controller code).
using Interval = boost::numeric::interval<double, IntervalPolicies>;

/// An enclosure of atan2(y, x) over the boxes y, x: exact case analysis on the signs (atan
/// of a rigorous quotient, plus or minus a rigorous pi). [-pi, pi] when the box touches the
/// branch cut (x <= 0 with 0 in y) or the origin.
Interval atan2(const Interval& y, const Interval& x);

/// The sticky undecided-comparison flag of the interval type (one per thread).
bool& IntervalUndecidedFlag() noexcept;

template <>
struct ScalarTraits<Interval> {
  /// The endpoints' epsilon (2^-52): a point interval is as precise as a double.
  static constexpr double kEpsilon = detail::Pow2(-52);
  static constexpr double kInputLimit = 1e30;
  static constexpr double kTiny = 1e-12;
  static constexpr double kGuardFloor = 1e-9;
  static constexpr bool kCanBeUndecided = true;
  static bool Undecided() noexcept { return IntervalUndecidedFlag(); }
  static void SetUndecided(bool v) noexcept { IntervalUndecidedFlag() = v; }
};

/// Certainly a < b: true; certainly not (a.lower >= b.upper): false. Otherwise (the
/// intervals overlap, or one is empty) the comparison is undecided: the flag is raised and
/// the midpoints decide, a guess that the status bit kUndecidedComparison then reports.
inline bool IsLess(const Interval& a, const Interval& b) noexcept {
  if (a.upper() < b.lower()) return true;
  if (b.upper() <= a.lower()) return false;
  IntervalUndecidedFlag() = true;
  return a.lower() + a.upper() < b.lower() + b.upper();
}

/// Exact hulls (endpoint min/max, no rounding): never undecided.
inline Interval Min(const Interval& a, const Interval& b) noexcept {
  return boost::numeric::min(a, b);
}
inline Interval Max(const Interval& a, const Interval& b) noexcept {
  return boost::numeric::max(a, b);
}
inline Interval Abs(const Interval& v) noexcept { return boost::numeric::abs(v); }
/// {min(max(x, lo), hi) : x in v}; *clamped is set when some x of v lies outside
/// [lo, hi], and when that is not so for every x the undecided flag is raised too.
inline Interval Clamp(const Interval& v, const Interval& lo, const Interval& hi,
                      bool* clamped = nullptr) noexcept {
  if (clamped) {
    const bool some_below = v.lower() < lo.upper(), all_below = v.upper() < lo.lower();
    const bool some_above = hi.lower() < v.upper(), all_above = hi.upper() < v.lower();
    if (some_below || some_above) {
      *clamped = true;
      if (!all_below && !all_above) IntervalUndecidedFlag() = true;
    }
  }
  return boost::numeric::min(boost::numeric::max(v, lo), hi);
}

}  // namespace tricert

#if defined(TRICERT_EXTENDED_SCALARS)
// The extended list's float32 error enclosure (common/scalars.h) builds on Interval: included
// here, after Interval, so that it is complete whichever header a file includes first.
#include "firmware/float32_enclosure.h"
#endif
