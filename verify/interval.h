#pragma once
/// @file
/// A rigorous interval type for the decay proof (doc 02 s2). Boost.Interval with
/// + - * / from rounded_arith_std (hardware directed rounding; compile users with
/// -frounding-math) and a transcendental policy whose down/up values come from MPFR with
/// directed rounding. glibc ignores the rounding mode (doc 02 s2: Boost's
/// rounded_transc_std missed the true value for 100% of atan point intervals), so std::cos
/// and friends are never used for bounds. Only cos, sin, tan and atan are provided; using
/// another transcendental function of Interval fails to compile.

#include <boost/numeric/interval.hpp>

#include <cmath>

namespace tricert::verify {

/// Direction of a correctly rounded bound.
enum class RoundDir { kDown, kUp };

/// Correctly rounded cos/sin/tan/atan of the exact double x, rounded down or up (MPFR).
double MpfrCos(double x, RoundDir dir);
double MpfrSin(double x, RoundDir dir);
double MpfrTan(double x, RoundDir dir);
double MpfrAtan(double x, RoundDir dir);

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
};

using IntervalPolicies = boost::numeric::interval_lib::policies<
    boost::numeric::interval_lib::save_state<MpfrTranscRounding>,
    boost::numeric::interval_lib::checking_base<double>>;

/// The rigorous interval of the decay proof.
using Interval = boost::numeric::interval<double, IntervalPolicies>;

}  // namespace tricert::verify
