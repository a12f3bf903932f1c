#pragma once
/// @file
/// The interval of the decay proof's inner loop (doc 02 s2; issue 10 item 3): Boost.Interval
/// whose every bound is computed in the one hardware mode "round upward", set once around a
/// whole branch and bound by an UpwardRoundingScope instead of saved, switched and restored
/// at every operation (common/interval.h's Interval does that, and fesetround/fegetround were
/// 20% of a proof), with a rigorous double-precision cos and sin (MPFR cos was 54%).
///
/// Arithmetic: Boost's rounded_arith_opp. In the upward mode RU(x op y) is the upper bound
/// and the lower bound is -RU(-(x op y)) written as an operation on negated operands, e.g.
/// RD(x + y) = -RU((-x) - y), RD(x y) = -RU((-x) y): exact identities of IEEE 754 directed
/// rounding, so no mode switch is needed. The operands pass through Opaque (common/interval.h)
/// so that GCC does not fold or move an operation (GCC PR 34678); users compile with
/// -frounding-math, never -ffast-math.
///
/// cos and sin of an interval X = [a, b], |a|, |b| <= kUpwardTrigLimit (2^20):
///  1. Reduction (Cody-Waite, 3-part pi/2). For an endpoint x, k = nearest integer to
///     x (2/pi) (any integer near it will do: only |r| < pi/2 is needed, and checked), and
///     r = x - k pi/2 is enclosed as ((x - k P1) - k P2) - k (P3 + D) in interval arithmetic,
///     where pi/2 = P1 + P2 + P3 + delta: P1 = 0x1.921fb544p+0 and P2 (~2^-34) of 33 significant
///     bits, P3 (~2^-69) of 53, |delta| ~ 1.0e-37 < 2^-122; all three and the enclosure D of delta
///     are computed once by MPFR at 300 bits, and tests/common/upward_interval_test.cc checks
///     P1 + P2 + P3 + D against pi/2 at 1000 bits. Error: for |x| <= 2^20 (so |k| < 2^20),
///     k P1 and k P2 are exact (at most 20 + 33 bits), and x - k P1 is exact (a multiple of
///     min(ulp x, 2^-32) below 1 in magnitude; k = 0 for |x| < 0.5). The later steps are rounded
///     outward (t2 once, the tail k (P3 + D) of at most 2^-47 once, r once more), so the true r
///     lies in the enclosure R by construction, each end of R is within 2 ulp(r) of r, and
///        width(R) <= 3 ulp(r) + 2 ulp(k P3)  <=  3 ulp(r) + 2^-99   (|x| <= 2^20),
///     and <= 3 ulp(r) + 2^-119 on the proof's range [0, pi] (k <= 2). The absolute term
///     matters only within about 2^-45 of a multiple of pi/2.
///  2. Evaluation on R (|R| <= 0.8 after reduction): Taylor polynomials in z = r^2 by interval
///     Horner, with the Lagrange remainder as the top coefficient (|f^(n)| <= 1 for sin, cos):
///        sin r = r + r z (sum_{1<=i<9} (-1)^i z^(i-1) / (2i+1)!  +  [-1, 1] z^8 / 19!),
///        cos r = 1 +   z (sum_{1<=i<10} (-1)^i z^(i-1) / (2i)!  +  [-1, 1] z^9 / 20!),
///     coefficients enclosed by MPFR (directed rounding) once. For |r| <= 0.8 the remainder is
///     below 1.6e-19 relative (sin) and 5e-21 (cos), far under an ulp. The correction term
///     (at most 0.11 |r| for sin, 0.32 for cos) carries the Horner rounding, scaled down, and
///     the last sum is rounded once per end. Error per end of a point's enclosure: at most 2
///     ulp(r) from the reduction, about 0.5 ulp(r) from the correction and 1 ulp from the
///     last rounding, and ulp(r) <= 2 ulp(f) (|sin r| >= 0.89 |r|): at most 6 ulp of the
///     result plus the absolute term above. Measured (tests, 56,000 intervals against MPFR
///     at 266 bits): at most 5.0 ulp per end, 2.7 near the extrema and zeros.
///  3. The interval: cos(qpi/2 + r) is +-cos r or +-sin r by q = k mod 4; over [a, b] the range
///     is the hull of the endpoint enclosures and of +-1 at every critical point m pi/2 (m
///     even for cos, odd for sin) that may lie in [a, b]: k_a < m < k_b, or m = k_a with
///     R_a's lower end <= 0, or m = k_b with R_b's upper end >= 0 (since |r| < pi/2, a critical
///     point in [a, b] always passes this test, so none is missed; a doubtful one is included).
///  Outside the limit, or when an endpoint is not finite, the MPFR-rounded Interval's cos/sin
///  (common/interval.h) give the enclosure ([-1, 1] for an infinite end); empty stays empty.
///
/// @pre Every operation on an UpwardInterval runs inside an UpwardRoundingScope (checked by
///      assert in Cos/Sin and ProveDecay's debug builds); outside one its bounds are wrong.

#include <boost/numeric/interval.hpp>

#include <cfenv>

#include "common/interval.h"

namespace tricert {

/// Rounds upward (FE_UPWARD) for its lifetime and then restores the mode it found. Set once
/// around a whole branch and bound; nesting is allowed. Host code only (not async-signal-safe
/// to share: the mode is per thread).
class UpwardRoundingScope {
 public:
  UpwardRoundingScope() noexcept : saved_(std::fegetround()) { std::fesetround(FE_UPWARD); }
  ~UpwardRoundingScope() { std::fesetround(saved_); }
  UpwardRoundingScope(const UpwardRoundingScope&) = delete;
  UpwardRoundingScope& operator=(const UpwardRoundingScope&) = delete;

 private:
  int saved_;
};

/// True when the calling thread rounds upward (inside an UpwardRoundingScope).
inline bool RoundingIsUpward() noexcept { return std::fegetround() == FE_UPWARD; }

/// Boost's rounded_arith_opp with opaque operands: every bound in the upward mode, never a
/// mode switch (save_state_nothing below). sqrt_down uses RD(sqrt x) >= RU(sqrt x) - 1 ulp.
/// No transcendental members: boost::numeric::cos etc. do not compile on UpwardInterval; use
/// Cos and Sin below.
struct UpwardArithRounding : boost::numeric::interval_lib::rounded_arith_opp<double> {
  double add_down(double x, double y) { return -(Opaque(-x) - Opaque(y)); }
  double add_up(double x, double y) { return Opaque(x) + Opaque(y); }
  double sub_down(double x, double y) { return -(Opaque(y) - Opaque(x)); }
  double sub_up(double x, double y) { return Opaque(x) - Opaque(y); }
  double mul_down(double x, double y) { return -(Opaque(-x) * Opaque(y)); }
  double mul_up(double x, double y) { return Opaque(x) * Opaque(y); }
  double div_down(double x, double y) { return -(Opaque(-x) / Opaque(y)); }
  double div_up(double x, double y) { return Opaque(x) / Opaque(y); }
  double sqrt_up(double x) { return std::sqrt(Opaque(x)); }
  double sqrt_down(double x) {
    const double up = std::sqrt(Opaque(x));
    return up > 0.0 ? std::nextafter(up, 0.0) : up;
  }
};

using UpwardIntervalPolicies = boost::numeric::interval_lib::policies<
    boost::numeric::interval_lib::save_state_nothing<UpwardArithRounding>,
    boost::numeric::interval_lib::checking_base<double>>;

/// The proof's interval (see the file comment; only inside an UpwardRoundingScope).
using UpwardInterval = boost::numeric::interval<double, UpwardIntervalPolicies>;

/// Largest |endpoint| of the double-precision reduction; beyond it Cos/Sin use MPFR.
inline constexpr double kUpwardTrigLimit = 1048576.0;  // 2^20

/// Rigorous enclosures of {cos x : x in X} and {sin x : x in X} (file comment).
/// @pre inside an UpwardRoundingScope.
UpwardInterval Cos(const UpwardInterval& x);
UpwardInterval Sin(const UpwardInterval& x);

/// The Cody-Waite split of pi/2 (for the tests): pi/2 = p1 + p2 + p3 + delta with delta in
/// [delta_lo, delta_hi].
struct HalfPiSplit {
  double p1, p2, p3, delta_lo, delta_hi;
};
const HalfPiSplit& HalfPiParts();

/// Exact conversions between the two interval types (endpoints copied).
inline Interval ToInterval(const UpwardInterval& x) {
  return boost::numeric::empty(x) ? Interval::empty() : Interval(x.lower(), x.upper());
}
inline UpwardInterval ToUpward(const Interval& x) {
  return boost::numeric::empty(x) ? UpwardInterval::empty() : UpwardInterval(x.lower(), x.upper());
}

}  // namespace tricert
