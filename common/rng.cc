#include "common/rng.h"

#include <cmath>
#include <limits>

// This file's results must not depend on the platform's libm (rng.h): the only <cmath>
// calls are frexp and ldexp (exact by definition: they move the exponent), std::floor on a
// value that is an exact binary fraction (exact), and std::sqrt (correctly rounded by
// IEEE 754 section 5.4.1). The project compiles with -ffp-contract=off, so no multiply-add
// is fused behind the written roundings.

namespace tricert {

namespace {

// ln 2 split: ln2_hi has 32 significant bits, so k * ln2_hi is exact for |k| < 2^21
// (fdlibm e_log.c: 3fe62e42 fee00000 and 3dea39ef 35793c76).
constexpr double kLn2Hi = 6.93147180369123816490e-01;
constexpr double kLn2Lo = 1.90821492927058770002e-10;
// fdlibm e_log.c's minimax coefficients of R(z), z = s^2: log(1+f) = 2s + s R(z) with
// |2s + s R - log(1+f)| < 2^-58.45 on |s| < 0.1716 (f in [sqrt(1/2) - 1, sqrt(2) - 1)).
constexpr double kLg1 = 6.666666666666735130e-01;
constexpr double kLg2 = 3.999999999940941908e-01;
constexpr double kLg3 = 2.857142874366239149e-01;
constexpr double kLg4 = 2.222219843214978396e-01;
constexpr double kLg5 = 1.818357216161805012e-01;
constexpr double kLg6 = 1.531383769920937332e-01;
constexpr double kLg7 = 1.479819860511658591e-01;

}  // namespace

double LogIeee(double x) noexcept {
  if (x != x) return x;  // NaN
  if (x < 0.0) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0.0) return -std::numeric_limits<double>::infinity();
  if (x == std::numeric_limits<double>::infinity()) return x;
  int e = 0;
  double m = std::frexp(x, &e);  // x = m 2^e, m in [0.5, 1), exact (also for subnormal x)
  // The mantissa in [1, 2) and its 20 leading fraction bits, which fdlibm tests (the high
  // word of the double): exact operations on an exact binary fraction.
  const double m12 = 2.0 * m;
  const double frac20 = std::floor((m12 - 1.0) * 1048576.0);
  // Reduce to mr in [sqrt(1/2), sqrt(2)) as fdlibm does: it halves the mantissa when
  // (hx + 0x95f64) & 0x100000 is set, i.e. when the fraction bits hx >= 0x6a09c
  // (0x6a09c + 0x95f64 = 0x100000): m12 >= 1 + 0x6a09c / 2^20 = 1.41419...
  int k = e - 1;
  double mr = m12;
  if (frac20 >= static_cast<double>(0x6a09c)) {
    mr = m;  // in [0.7071, 1)
    k = e;
  }
  const double f = mr - 1.0;  // exact (Sterbenz: mr in [1/2, 2])
  const double dk = static_cast<double>(k);
  if (frac20 == 0.0 || frac20 >= static_cast<double>(0xffffe)) {  // |f| < 2^-20: fdlibm's (0xfffff & (2 + hx)) < 3
    if (f == 0.0) return k == 0 ? 0.0 : dk * kLn2Hi + dk * kLn2Lo;
    const double r = f * f * (0.5 - 0.33333333333333333 * f);
    return k == 0 ? f - r : dk * kLn2Hi - ((r - dk * kLn2Lo) - f);
  }
  const double s = f / (2.0 + f);
  const double z = s * s;
  const double w = z * z;
  const double t1 = w * (kLg2 + w * (kLg4 + w * kLg6));
  const double t2 = z * (kLg1 + w * (kLg3 + w * (kLg5 + w * kLg7)));
  const double r = t2 + t1;
  // fdlibm: the half-square form where the fraction bits lie in [0x6147a, 0x6b851] (its
  // (i | j) > 0), m12 in [1.38, 1.42]: |f| near its largest, where s (f - R) would lose a bit.
  const double i = frac20 - static_cast<double>(0x6147a);
  const double j = static_cast<double>(0x6b851) - frac20;
  if (i >= 0.0 && j >= 0.0) {
    const double hfsq = 0.5 * f * f;
    return k == 0 ? f - (hfsq - s * (hfsq + r)) : dk * kLn2Hi - ((hfsq - (s * (hfsq + r) + dk * kLn2Lo)) - f);
  }
  return k == 0 ? f - s * (f - r) : dk * kLn2Hi - ((s * (f - r) - dk * kLn2Lo) - f);
}

double NormalQuantile(double p) noexcept {
  if (!(p > 0.0 && p < 1.0)) return std::numeric_limits<double>::quiet_NaN();
  // Wichura, "The percentage points of the normal distribution", Algorithm AS 241 (PPND16),
  // Applied Statistics 37(3):477-484, 1988: the coefficients as published.
  const double q = p - 0.5;
  if (std::abs(q) <= 0.425) {  // central region: z = q A(r) / B(r), r = 0.180625 - q^2
    const double r = 0.180625 - q * q;
    return q *
           (((((((2.5090809287301226727e+3 * r + 3.3430575583588128105e+4) * r + 6.7265770927008700853e+4) * r +
                4.5921953931549871457e+4) * r + 1.3731693765509461125e+4) * r + 1.9715909503065514427e+3) * r +
             1.3314166789178437745e+2) * r + 3.3871328727963666080e0) /
           (((((((5.2264952788528545610e+3 * r + 2.8729085735721942674e+4) * r + 3.9307895800092710610e+4) * r +
                2.1213794301586595867e+4) * r + 5.3941960214247511077e+3) * r + 6.8718700749205790830e+2) * r +
             4.2313330701600911252e+1) * r + 1.0);
  }
  // Tails: r = sqrt(-log(min(p, 1 - p))); 1 - p is exact for p in [1/2, 1).
  double r = std::sqrt(-LogIeee(q < 0.0 ? p : 1.0 - p));
  double z;
  if (r <= 5.0) {
    r -= 1.6;
    z = (((((((7.74545014278341407640e-4 * r + 2.27238449892691845833e-2) * r + 2.41780725177450611770e-1) * r +
             1.27045825245236838258e0) * r + 3.64784832476320460504e0) * r + 5.76949722146069140550e0) * r +
          4.63033784615654529590e0) * r + 1.42343711074968357734e0) /
        (((((((1.05075007164441684324e-9 * r + 5.47593808499534494600e-4) * r + 1.51986665636164571966e-2) * r +
             1.48103976427480074590e-1) * r + 6.89767334985100004550e-1) * r + 1.67638483018380384940e0) * r +
          2.05319162663775882187e0) * r + 1.0);
  } else {
    r -= 5.0;
    z = (((((((2.01033439929228813265e-7 * r + 2.71155556874348757815e-5) * r + 1.24266094738807843860e-3) * r +
             2.65321895265761230930e-2) * r + 2.96560571828504891230e-1) * r + 1.78482653991729133580e0) * r +
          5.46378491116411436990e0) * r + 6.65790464350110377720e0) /
        (((((((2.04426310338993978564e-15 * r + 1.42151175831644588870e-7) * r + 1.84631831751005468180e-5) * r +
             7.86869131145613259100e-4) * r + 1.48753612908506148525e-2) * r + 1.36929880922735805310e-1) * r +
          5.99832206555887937690e-1) * r + 1.0);
  }
  return q < 0.0 ? -z : z;
}

}  // namespace tricert
