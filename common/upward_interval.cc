#include "common/upward_interval.h"

#include <mpfr.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <initializer_list>

namespace tricert {
namespace {

// Bounds in the upward mode (file comment of the header): the upper bound is the plain
// operation, the lower bound the negated operation on a negated operand.
inline double AddDown(double x, double y) { return -(Opaque(-x) - Opaque(y)); }
inline double AddUp(double x, double y) { return Opaque(x) + Opaque(y); }
inline double SubDown(double x, double y) { return -(Opaque(y) - Opaque(x)); }
inline double SubUp(double x, double y) { return Opaque(x) - Opaque(y); }
inline double MulDown(double x, double y) { return -(Opaque(-x) * Opaque(y)); }
inline double MulUp(double x, double y) { return Opaque(x) * Opaque(y); }

/// A raw interval [lo, hi] of the kernel (no emptiness, no checks: the callers know).
struct Bounds {
  double lo;
  double hi;
};

constexpr int kSinTerms = 10;  // 9 coefficients and the remainder
constexpr int kCosTerms = 11;  // 10 coefficients and the remainder

/// Everything MPFR computes once: the pi/2 split and the Taylor coefficients' enclosures.
struct TrigConstants {
  HalfPiSplit split{};
  Bounds sin_c[kSinTerms]{};  ///< (-1)^i / (2i+1)!, i < 9; [-1, 1] / 19!
  Bounds cos_c[kCosTerms]{};  ///< (-1)^i / (2i)!, i < 10; [-1, 1] / 20!
};

/// [RD(s / n!), RU(s / n!)] for s = +-1 (MPFR at 300 bits rounded in the direction, then to
/// double in the same direction: both roundings move the same way).
Bounds InverseFactorial(int n, int sign) {
  mpfr_t f;
  mpfr_t q;
  mpfr_inits2(300, f, q, static_cast<mpfr_ptr>(nullptr));
  mpfr_fac_ui(f, static_cast<unsigned long>(n), MPFR_RNDN);  // exact: n <= 20 needs 62 bits
  mpfr_ui_div(q, 1, f, MPFR_RNDD);
  const double down = mpfr_get_d(q, MPFR_RNDD);
  mpfr_ui_div(q, 1, f, MPFR_RNDU);
  const double up = mpfr_get_d(q, MPFR_RNDU);
  mpfr_clears(f, q, static_cast<mpfr_ptr>(nullptr));
  return sign > 0 ? Bounds{down, up} : Bounds{-up, -down};
}

TrigConstants MakeConstants() {
  const int saved = std::fegetround();
  std::fesetround(FE_TONEAREST);
  TrigConstants c;
  // pi/2 enclosed at 300 bits: lo <= pi/2 <= hi.
  mpfr_t lo;
  mpfr_t hi;
  mpfr_t rest;
  mpfr_t part33;
  mpfr_t part53;
  mpfr_inits2(300, lo, hi, rest, static_cast<mpfr_ptr>(nullptr));
  mpfr_init2(part33, 33);
  mpfr_init2(part53, 53);
  mpfr_const_pi(lo, MPFR_RNDD);
  mpfr_const_pi(hi, MPFR_RNDU);
  mpfr_div_2ui(lo, lo, 1, MPFR_RNDD);  // exact
  mpfr_div_2ui(hi, hi, 1, MPFR_RNDU);
  // P1, P2 of 33 bits and P3 of 53, each the nearest to what is left of (the lower) pi/2;
  // every subtraction at 300 bits is exact (all parts lie within 2^1 .. 2^-130).
  mpfr_set(part33, lo, MPFR_RNDN);
  c.split.p1 = mpfr_get_d(part33, MPFR_RNDN);  // exact
  mpfr_sub_d(rest, lo, c.split.p1, MPFR_RNDN);
  mpfr_set(part33, rest, MPFR_RNDN);
  c.split.p2 = mpfr_get_d(part33, MPFR_RNDN);
  mpfr_sub_d(rest, rest, c.split.p2, MPFR_RNDN);
  mpfr_set(part53, rest, MPFR_RNDN);
  c.split.p3 = mpfr_get_d(part53, MPFR_RNDN);
  // delta = pi/2 - (P1 + P2 + P3) in [lo - S, hi - S].
  for (mpfr_ptr v : {lo, hi}) {
    mpfr_sub_d(v, v, c.split.p1, MPFR_RNDN);
    mpfr_sub_d(v, v, c.split.p2, MPFR_RNDN);
    mpfr_sub_d(v, v, c.split.p3, MPFR_RNDN);
  }
  c.split.delta_lo = mpfr_get_d(lo, MPFR_RNDD);
  c.split.delta_hi = mpfr_get_d(hi, MPFR_RNDU);
  mpfr_clears(lo, hi, rest, static_cast<mpfr_ptr>(nullptr));
  mpfr_clear(part33);
  mpfr_clear(part53);
  for (int i = 0; i + 1 < kSinTerms; ++i) c.sin_c[i] = InverseFactorial(2 * i + 1, i % 2 ? -1 : 1);
  const Bounds r19 = InverseFactorial(19, 1);
  c.sin_c[kSinTerms - 1] = {-r19.hi, r19.hi};
  for (int i = 0; i + 1 < kCosTerms; ++i) c.cos_c[i] = InverseFactorial(2 * i, i % 2 ? -1 : 1);
  const Bounds r20 = InverseFactorial(20, 1);
  c.cos_c[kCosTerms - 1] = {-r20.hi, r20.hi};
  std::fesetround(saved);
  return c;
}

const TrigConstants& Constants() {
  static const TrigConstants c = MakeConstants();
  return c;
}

/// x = k pi/2 + r with r in the enclosure `r`.
struct Reduced {
  std::int64_t k{0};
  Bounds r{};
};

/// Cody-Waite reduction of the header. @pre finite |x| <= kUpwardTrigLimit.
Reduced Reduce(double x, const HalfPiSplit& s) {
  if (std::abs(x) < 0.5) return {0, {x, x}};  // |x| < pi/4: nothing to take away
  // k near x (2/pi): a truncating conversion (no dependence on the rounding mode); any
  // integer within one of the nearest keeps |r| < pi/2, which the caller checks.
  const double t = x * 0.63661977236758134;
  const auto k = static_cast<std::int64_t>(t + (t >= 0.0 ? 0.5 : -0.5));
  const double kd = static_cast<double>(k);
  // t1 = x - k P1 (exact), t2 = t1 - k P2, r = t2 - k (P3 + delta): each product, sum and
  // difference enclosed by its two directed roundings (equal when exact). The tail k (P3 +
  // delta) (below 2^-47) is enclosed first, so that r is rounded once more, not twice.
  const Bounds t1{SubDown(x, MulUp(kd, s.p1)), SubUp(x, MulDown(kd, s.p1))};
  const Bounds t2{SubDown(t1.lo, MulUp(kd, s.p2)), SubUp(t1.hi, MulDown(kd, s.p2))};
  const Bounds kdelta = kd >= 0.0 ? Bounds{MulDown(kd, s.delta_lo), MulUp(kd, s.delta_hi)}
                                  : Bounds{MulDown(kd, s.delta_hi), MulUp(kd, s.delta_lo)};
  const Bounds tail{AddDown(MulDown(kd, s.p3), kdelta.lo), AddUp(MulUp(kd, s.p3), kdelta.hi)};
  return {k, {SubDown(t2.lo, tail.hi), SubUp(t2.hi, tail.lo)}};
}

/// {r^2 : r in R}.
Bounds Square(const Bounds& r) {
  if (r.lo >= 0.0) return {MulDown(r.lo, r.lo), MulUp(r.hi, r.hi)};
  if (r.hi <= 0.0) return {MulDown(r.hi, r.hi), MulUp(r.lo, r.lo)};
  const double m = std::max(-r.lo, r.hi);
  return {0.0, MulUp(m, m)};
}

/// Z X for Z >= 0 (z.lo >= 0).
Bounds MulNonNegative(const Bounds& z, const Bounds& x) {
  return {x.lo >= 0.0 ? MulDown(x.lo, z.lo) : MulDown(x.lo, z.hi), x.hi >= 0.0 ? MulUp(x.hi, z.hi) : MulUp(x.hi, z.lo)};
}

/// X Y, general signs.
Bounds Mul(const Bounds& x, const Bounds& y) {
  const double lo = std::min({MulDown(x.lo, y.lo), MulDown(x.lo, y.hi), MulDown(x.hi, y.lo), MulDown(x.hi, y.hi)});
  const double hi = std::max({MulUp(x.lo, y.lo), MulUp(x.lo, y.hi), MulUp(x.hi, y.lo), MulUp(x.hi, y.hi)});
  return {lo, hi};
}

/// Interval Horner sum_{i >= first} c_i z^(i - first) over Z >= 0 (c[N-1] the remainder).
template <int N>
Bounds Horner(const Bounds (&c)[N], int first, const Bounds& z) {
  Bounds acc = c[N - 1];
  for (int i = N - 2; i >= first; --i) {
    const Bounds p = MulNonNegative(z, acc);
    acc = {AddDown(c[i].lo, p.lo), AddUp(c[i].hi, p.hi)};
  }
  return acc;
}

/// sin r = r + r z S(z), S = -1/6 + z/120 - ...: the correction r z S (at most 0.11 |r|) carries
/// the Horner rounding, scaled down, and the sum is rounded once per end.
Bounds SinOfReduced(const Bounds& r, const TrigConstants& c) {
  const Bounds z = Square(r);
  const Bounds correction = Mul(r, MulNonNegative(z, Horner(c.sin_c, 1, z)));
  return {AddDown(r.lo, correction.lo), AddUp(r.hi, correction.hi)};
}

/// cos r = 1 + z C(z), C = -1/2 + z/24 - ....
Bounds CosOfReduced(const Bounds& r, const TrigConstants& c) {
  const Bounds z = Square(r);
  const Bounds correction = MulNonNegative(z, Horner(c.cos_c, 1, z));
  return {AddDown(1.0, correction.lo), AddUp(1.0, correction.hi)};
}

/// cos(q pi/2 + r) over R, q = 0..3.
Bounds QuadrantValue(int q, const Bounds& r, const TrigConstants& c) {
  switch (q) {
    case 0: return CosOfReduced(r, c);
    case 1: { const Bounds s = SinOfReduced(r, c); return {-s.hi, -s.lo}; }
    case 2: { const Bounds v = CosOfReduced(r, c); return {-v.hi, -v.lo}; }
    default: return SinOfReduced(r, c);
  }
}

int Mod4(std::int64_t v) { return static_cast<int>(((v % 4) + 4) % 4); }

/// MPFR outside the reduction's range; [-1, 1] for an infinite end.
UpwardInterval Fallback(const UpwardInterval& x, int shift) {
  if (!std::isfinite(x.lower()) || !std::isfinite(x.upper())) return UpwardInterval(-1.0, 1.0);
  const Interval v = ToInterval(x);
  return ToUpward(shift == 0 ? boost::numeric::cos(v) : boost::numeric::sin(v));
}

/// {cos(x - shift pi/2) : x in X}: cos for shift 0, sin for shift 1 (header, step 3).
UpwardInterval CosShifted(const UpwardInterval& x, int shift) {
  assert(RoundingIsUpward());
  if (boost::numeric::empty(x)) return UpwardInterval::empty();
  const double a = x.lower();
  const double b = x.upper();
  if (!(std::abs(a) <= kUpwardTrigLimit && std::abs(b) <= kUpwardTrigLimit)) return Fallback(x, shift);
  const TrigConstants& c = Constants();
  const Reduced ra = Reduce(a, c.split);
  const Reduced rb = a == b ? ra : Reduce(b, c.split);
  // |r| < pi/2 is what the critical-point test needs (always so for this k; checked).
  if (!(ra.r.lo > -1.5 && ra.r.hi < 1.5 && rb.r.lo > -1.5 && rb.r.hi < 1.5)) return Fallback(x, shift);
  if (rb.k - ra.k > 8) return UpwardInterval(-1.0, 1.0);  // more than a period
  const Bounds va = QuadrantValue(Mod4(ra.k - shift), ra.r, c);
  const Bounds vb = a == b ? va : QuadrantValue(Mod4(rb.k - shift), rb.r, c);
  double lo = std::min(va.lo, vb.lo);
  double hi = std::max(va.hi, vb.hi);
  for (std::int64_t m = ra.k; m <= rb.k; ++m) {
    const int q = Mod4(m - shift);
    if (q % 2 != 0) continue;  // not a critical point of cos(x - shift pi/2)
    const bool inside = (m > ra.k || ra.r.lo <= 0.0) && (m < rb.k || rb.r.hi >= 0.0);
    if (!inside) continue;
    if (q == 0) hi = 1.0;
    else lo = -1.0;
  }
  return UpwardInterval(std::max(lo, -1.0), std::min(hi, 1.0));
}

}  // namespace

UpwardInterval Cos(const UpwardInterval& x) { return CosShifted(x, 0); }
UpwardInterval Sin(const UpwardInterval& x) { return CosShifted(x, 1); }

const HalfPiSplit& HalfPiParts() { return Constants().split; }

}  // namespace tricert
