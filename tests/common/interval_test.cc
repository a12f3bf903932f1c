// Enclosure tests of common/interval.h against MPFR at 200 bits (doc 02 s2): the one
// interval type of the decay proof (verify/interval.h) and of the controller scalar list.

#include "common/interval.h"

#include <gtest/gtest.h>
#include <mpfr.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <vector>

namespace tricert {
namespace {

namespace il = boost::numeric::interval_lib;
using MpfrFn = int (*)(mpfr_ptr, mpfr_srcptr, mpfr_rnd_t);

/// Boost's default transcendental policy: glibc after switching the rounding mode.
using GlibcInterval = boost::numeric::interval<
    double, il::policies<il::save_state<il::rounded_transc_std<double>>, il::checking_base<double>>>;

/// True when f(x), computed by MPFR at 200 bits, lies in [lo, hi]. 200 bits decide the
/// comparison: f(x) of a double x != 0 is not itself a double except at trivial points,
/// and the 200-bit value is within 2^-200 relative of it.
bool Contains(MpfrFn f, double x, double lo, double hi) {
  mpfr_t a;
  mpfr_t t;
  mpfr_init2(a, 53);
  mpfr_init2(t, 200);
  mpfr_set_d(a, x, MPFR_RNDN);
  f(t, a, MPFR_RNDN);
  const bool ok = mpfr_cmp_d(t, lo) >= 0 && mpfr_cmp_d(t, hi) <= 0;
  mpfr_clear(a);
  mpfr_clear(t);
  return ok;
}

/// 10,000 doubles: half uniform in [-10, 10], half log-uniform magnitude in [1e-8, 1e6].
std::vector<double> RandomPoints(unsigned seed) {
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> uni(-10.0, 10.0);
  std::uniform_real_distribution<double> expo(-8.0, 6.0);
  std::vector<double> xs;
  for (int i = 0; i < 5000; ++i) {
    xs.push_back(uni(gen));
    xs.push_back((i % 2 ? -1.0 : 1.0) * std::pow(10.0, expo(gen)));
  }
  return xs;
}

struct Fn {
  const char* name;
  MpfrFn mpfr;
  Interval (*of)(const Interval&);
  double (*bound)(double, RoundDir);
};

const Fn kFns[] = {
    {"cos", mpfr_cos, [](const Interval& x) { return boost::numeric::cos(x); }, MpfrCos},
    {"sin", mpfr_sin, [](const Interval& x) { return boost::numeric::sin(x); }, MpfrSin},
    {"tan", mpfr_tan, [](const Interval& x) { return boost::numeric::tan(x); }, MpfrTan},
    {"atan", mpfr_atan, [](const Interval& x) { return boost::numeric::atan(x); }, MpfrAtan},
    {"exp", mpfr_exp, [](const Interval& x) { return boost::numeric::exp(x); }, MpfrExp},
};

TEST(IntervalTest, AsinEnclosesOnItsDomain) {
  // GIVEN 10,000 seeded points in [-1, 1] and 2000 intervals of width up to 0.5 in it
  std::mt19937_64 gen(6);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::uniform_real_distribution<double> width(0.0, 0.5);
  int failures = 0;
  for (int i = 0; i < 10000; ++i) {
    const double x = uni(gen);
    // WHEN the directed bounds and the point interval's asin are taken THEN both enclose
    // the 200-bit value and the bounds are one ulp apart
    const double lo = MpfrAsin(x, RoundDir::kDown), hi = MpfrAsin(x, RoundDir::kUp);
    if (!Contains(mpfr_asin, x, lo, hi) || std::nextafter(lo, INFINITY) < hi) ++failures;
    const Interval r = boost::numeric::asin(Interval(x));
    if (!Contains(mpfr_asin, x, r.lower(), r.upper())) ++failures;
  }
  for (int i = 0; i < 2000; ++i) {
    const double a = uni(gen), b = std::min(1.0, a + width(gen));
    const Interval r = boost::numeric::asin(Interval(a, b));
    for (double x : {a, 0.5 * (a + b), b}) {
      if (!Contains(mpfr_asin, x, r.lower(), r.upper())) ++failures;
    }
  }
  EXPECT_EQ(failures, 0);
}

TEST(IntervalTest, DirectedBoundsEncloseAndAreOneUlpApart) {
  const std::vector<double> xs = RandomPoints(1);
  for (const Fn& fn : kFns) {
    int failures = 0;
    for (double x : xs) {
      const double lo = fn.bound(x, RoundDir::kDown);
      const double hi = fn.bound(x, RoundDir::kUp);
      if (!Contains(fn.mpfr, x, lo, hi) || std::nextafter(lo, INFINITY) < hi) ++failures;
    }
    EXPECT_EQ(failures, 0) << fn.name;
  }
}

TEST(IntervalTest, PointIntervalsEncloseTrueValue) {
  // Every double is a "measured failure case" of Boost's glibc policy for atan (doc 02 s2:
  // 100%), and 5-20% for cos, sin, tan; the same points must all be enclosed here.
  const std::vector<double> xs = RandomPoints(2);
  for (const Fn& fn : kFns) {
    int failures = 0;
    for (double x : xs) {
      const Interval r = fn.of(Interval(x));
      if (!Contains(fn.mpfr, x, r.lower(), r.upper())) ++failures;
    }
    EXPECT_EQ(failures, 0) << fn.name;
  }
}

TEST(IntervalTest, WideIntervalsEncloseEndpointsAndMidpoint) {
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> uni(-4.0, 4.0);
  std::uniform_real_distribution<double> width(0.0, 0.5);
  for (const Fn& fn : kFns) {
    int failures = 0;
    for (int i = 0; i < 2000; ++i) {
      const double a = uni(gen);
      const double b = a + width(gen);
      const Interval r = fn.of(Interval(a, b));
      for (double x : {a, 0.5 * (a + b), b}) {
        if (!Contains(fn.mpfr, x, r.lower(), r.upper())) ++failures;
      }
    }
    EXPECT_EQ(failures, 0) << fn.name;
  }
}

TEST(IntervalTest, GlibcDirectedAtanIsNotTrusted) {
  // Boost's rounded_transc_std calls std::atan after switching the rounding mode; glibc
  // ignores the mode, so the "enclosure" misses the true value (doc 02 s2).
  const std::vector<double> xs = RandomPoints(4);
  int failures = 0;
  for (double x : xs) {
    const GlibcInterval r = boost::numeric::atan(GlibcInterval(x));
    if (!Contains(mpfr_atan, x, r.lower(), r.upper())) ++failures;
  }
  EXPECT_GT(failures, 0);
  std::cout << "glibc atan enclosure failures: " << failures << " of " << xs.size() << "\n";
}

TEST(IntervalTest, ArithmeticEnclosesExactResult) {
  // Random operands hidden from the optimiser; the exact result (MPFR, 200 bits is exact
  // for + - * of doubles near 1 and decides /) must lie in the enclosure, 1 ulp wide.
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> uni(-10.0, 10.0);
  using Op = int (*)(mpfr_ptr, mpfr_srcptr, mpfr_srcptr, mpfr_rnd_t);
  const Op ops[] = {mpfr_add, mpfr_sub, mpfr_mul, mpfr_div};
  int failures = 0;
  for (int i = 0; i < 10000; ++i) {
    const double x = uni(gen);
    const double y = uni(gen);
    const Interval X(x);
    const Interval Y(y);
    const Interval r[] = {X + Y, X - Y, X * Y, X / Y};
    mpfr_t a;
    mpfr_t b;
    mpfr_t t;
    mpfr_inits2(200, a, b, t, static_cast<mpfr_ptr>(nullptr));
    mpfr_set_d(a, x, MPFR_RNDN);
    mpfr_set_d(b, y, MPFR_RNDN);
    for (int k = 0; k < 4; ++k) {
      ops[k](t, a, b, MPFR_RNDN);
      if (mpfr_cmp_d(t, r[k].lower()) < 0 || mpfr_cmp_d(t, r[k].upper()) > 0 ||
          std::nextafter(r[k].lower(), INFINITY) < r[k].upper()) {
        ++failures;
      }
    }
    mpfr_clears(a, b, t, static_cast<mpfr_ptr>(nullptr));
  }
  EXPECT_EQ(failures, 0);
}

TEST(IntervalTest, ArithmeticIsDirected) {
  // 1/3 is not a double: the enclosure must be two adjacent doubles around it.
  const Interval third = Interval(1.0) / 3.0;
  EXPECT_LT(third.lower(), third.upper());
  EXPECT_EQ(std::nextafter(third.lower(), INFINITY), third.upper());
  EXPECT_TRUE(boost::numeric::in(1.0, third * 3.0));
}

}  // namespace
}  // namespace tricert
