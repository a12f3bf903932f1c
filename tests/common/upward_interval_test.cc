// Tests of common/upward_interval.h: the upward-rounded interval and its double-precision
// cos/sin against MPFR at 266 bits (issue 10 item 3; doc 02 s2). For each interval the exact
// range is computed by MPFR (endpoint values and the +-1 of every critical point inside,
// decided at 266 bits); the double enclosure must contain it and be at most kMaxUlps ulp
// wider at each end (plus the header's absolute reduction term 2^-99, which only matters
// near a zero of the function).

#include "common/upward_interval.h"

#include <gtest/gtest.h>

#include <boost/multiprecision/mpfr.hpp>

#include <algorithm>
#include <cfenv>
#include <cmath>
#include <iostream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace tricert {
namespace {

using Big = boost::multiprecision::number<boost::multiprecision::mpfr_float_backend<80>,
                                          boost::multiprecision::et_off>;

/// Largest excess allowed at either end, in ulp of the exact end (header: reduction
/// <= 6 ulp(r) plus the Horner rounding; measured below).
constexpr double kMaxUlps = 6.0;
constexpr double kAbsoluteTerm = 0x1p-99;

const Big& Pi() {
  static const Big pi = boost::multiprecision::acos(Big(-1));
  return pi;
}

/// The exact range of cos (shift 0) or sin (shift 1) over [a, b], at 266 bits.
struct ExactRange {
  Big lo;
  Big hi;
};
ExactRange Exact(double a, double b, int shift) {
  auto f = [&](const Big& x) { return shift == 0 ? boost::multiprecision::cos(x) : boost::multiprecision::sin(x); };
  const Big fa = f(Big(a));
  const Big fb = f(Big(b));
  ExactRange r{std::min(fa, fb), std::max(fa, fb)};
  // Critical points: cos at m pi (value (-1)^m), sin at (m + 1/2) pi (value (-1)^m).
  const Big offset = shift == 0 ? Big(0) : Big(0.5);
  const Big m_lo = boost::multiprecision::ceil(Big(a) / Pi() - offset);
  const Big m_hi = boost::multiprecision::floor(Big(b) / Pi() - offset);
  for (Big m = m_lo; m <= m_hi && m <= m_lo + 2; m += 1) {
    const bool even = boost::multiprecision::fmod(boost::multiprecision::abs(m), Big(2)) == 0;
    if (even) r.hi = 1;
    else r.lo = -1;
  }
  return r;
}

double Ulp(double v) {
  const double m = std::abs(v);
  return std::nextafter(m, INFINITY) - m;
}

struct Tally {
  int cases = 0;
  int misses = 0;      // the exact range not enclosed
  int too_wide = 0;    // more than kMaxUlps (+ the absolute term) wider
  double worst_ulps = 0.0;
  std::string first_failure;
};

/// Checks one interval for one function.
void Check(double a, double b, int shift, Tally& t) {
  UpwardInterval got;
  {
    UpwardRoundingScope upward;
    got = shift == 0 ? Cos(UpwardInterval(a, b)) : Sin(UpwardInterval(a, b));
  }
  const ExactRange e = Exact(a, b, shift);
  ++t.cases;
  const bool contains = Big(got.lower()) <= e.lo && e.hi <= Big(got.upper());
  const double excess_lo = static_cast<double>(e.lo - Big(got.lower()));
  const double excess_hi = static_cast<double>(Big(got.upper()) - e.hi);
  const double ulp_lo = Ulp(static_cast<double>(e.lo));
  const double ulp_hi = Ulp(static_cast<double>(e.hi));
  const bool tight = excess_lo <= kMaxUlps * ulp_lo + kAbsoluteTerm && excess_hi <= kMaxUlps * ulp_hi + kAbsoluteTerm;
  if (excess_lo > kAbsoluteTerm) t.worst_ulps = std::max(t.worst_ulps, excess_lo / ulp_lo);
  if (excess_hi > kAbsoluteTerm) t.worst_ulps = std::max(t.worst_ulps, excess_hi / ulp_hi);
  if (!contains) ++t.misses;
  if (!tight) ++t.too_wide;
  if ((!contains || !tight) && t.first_failure.empty()) {
    char buf[320];
    std::snprintf(buf, sizeof buf, "%s [%a, %a] -> [%a, %a], exact [%.20g, %.20g]", shift ? "sin" : "cos", a, b,
                  got.lower(), got.upper(), static_cast<double>(e.lo), static_cast<double>(e.hi));
    t.first_failure = buf;
  }
}

void Report(const char* what, const Tally& t) {
  std::cout << what << ": " << t.cases << " intervals, worst excess " << t.worst_ulps << " ulp\n";
}

void ExpectAllGood(const char* what, const Tally& t) {
  Report(what, t);
  EXPECT_EQ(t.misses, 0) << what << ": " << t.first_failure;
  EXPECT_EQ(t.too_wide, 0) << what << ": " << t.first_failure;
}

TEST(UpwardIntervalTest, HalfPiSplitEnclosesHalfPi) {
  // GIVEN the Cody-Waite parts WHEN summed with the delta enclosure at 1000 bits THEN the
  // sum encloses pi/2; P1 and P2 have at most 33 significant bits (so k P1, k P2 are exact
  // for |k| < 2^20) and |delta| < 2^-120
  using Huge = boost::multiprecision::number<boost::multiprecision::mpfr_float_backend<301>,
                                             boost::multiprecision::et_off>;
  const HalfPiSplit& s = HalfPiParts();
  const Huge half_pi = boost::multiprecision::acos(Huge(-1)) / 2;
  const Huge base = Huge(s.p1) + Huge(s.p2) + Huge(s.p3);
  EXPECT_LE(base + Huge(s.delta_lo), half_pi);
  EXPECT_GE(base + Huge(s.delta_hi), half_pi);
  EXPECT_LT(std::max(std::abs(s.delta_lo), std::abs(s.delta_hi)), 0x1p-120);
  auto significant_bits = [](double v) {
    int e = 0;
    double m = std::frexp(std::abs(v), &e);  // m in [0.5, 1)
    int bits = 0;
    while (m != 0.0) {
      m = m * 2.0 - std::floor(m * 2.0);
      ++bits;
    }
    return bits;
  };
  EXPECT_LE(significant_bits(s.p1), 33);
  EXPECT_LE(significant_bits(s.p2), 33);
  EXPECT_EQ(s.p1, 0x1.921fb544p+0);
}

TEST(UpwardIntervalTest, PointIntervalsAreEnclosedTightly) {
  // GIVEN 20,000 seeded doubles: uniform in [-10, 10] and log-uniform magnitudes in
  // [1e-300, 2^20], both signs (tiny ones included)
  std::mt19937_64 gen(101);
  std::uniform_real_distribution<double> uni(-10.0, 10.0);
  std::uniform_real_distribution<double> expo(-300.0, std::log10(kUpwardTrigLimit));
  Tally cos_t;
  Tally sin_t;
  for (int i = 0; i < 10000; ++i) {
    const double x = i % 2 ? uni(gen) : (i % 4 ? -1.0 : 1.0) * std::pow(10.0, expo(gen));
    // WHEN cos and sin of the point interval THEN the exact value is enclosed within kMaxUlps
    Check(x, x, 0, cos_t);
    Check(x, x, 1, sin_t);
  }
  ExpectAllGood("cos, points", cos_t);
  ExpectAllGood("sin, points", sin_t);
}

TEST(UpwardIntervalTest, WideAndTinyIntervalsAreEnclosedTightly) {
  // GIVEN 8000 intervals: widths up to 10 (several periods' extrema), a few ulp, or up to
  // 1e-6, at centres in [-20, 20] and up to 2^20 in magnitude
  std::mt19937_64 gen(102);
  std::uniform_real_distribution<double> centre(-20.0, 20.0);
  std::uniform_real_distribution<double> large(-kUpwardTrigLimit + 11.0, kUpwardTrigLimit - 11.0);
  std::uniform_real_distribution<double> wide(0.0, 10.0);
  std::uniform_real_distribution<double> narrow(0.0, 1e-6);
  std::uniform_int_distribution<int> ulps(1, 8);
  Tally cos_t;
  Tally sin_t;
  for (int i = 0; i < 4000; ++i) {
    const double a = i % 3 == 0 ? large(gen) : centre(gen);
    double b = a;
    switch (i % 4) {
      case 0: b = a + wide(gen); break;
      case 1: for (int k = ulps(gen); k > 0; --k) b = std::nextafter(b, INFINITY); break;
      case 2: b = a + narrow(gen); break;
      default: b = a + wide(gen) / 10.0; break;
    }
    Check(a, b, 0, cos_t);
    Check(a, b, 1, sin_t);
  }
  ExpectAllGood("cos, intervals", cos_t);
  ExpectAllGood("sin, intervals", sin_t);
}

TEST(UpwardIntervalTest, IntervalsAroundExtremaAndZerosAreEnclosedTightly) {
  // GIVEN intervals reaching just past, or stopping just short of, k pi/2 for |k| up to
  // 600,000 (the extrema of cos at even k, of sin at odd k, and the zeros in between), and
  // the doubles nearest k pi/2 themselves
  std::mt19937_64 gen(103);
  std::uniform_int_distribution<long> kk(-600000, 600000);
  std::uniform_int_distribution<long> small_k(-12, 12);
  std::uniform_real_distribution<double> reach(-1e-3, 1e-3);
  Tally cos_t;
  Tally sin_t;
  for (int i = 0; i < 3000; ++i) {
    const long k = i % 2 ? kk(gen) : small_k(gen);
    const double c = static_cast<double>(Big(k) * Pi() / 2);  // the nearest double
    const double u = reach(gen);
    const double v = i % 3 ? reach(gen) : std::ldexp(reach(gen), -40);
    const double a = std::min(c + u, c + v);
    const double b = std::max(c + u, c + v);
    Check(a, b, 0, cos_t);
    Check(a, b, 1, sin_t);
    Check(c, c, 0, cos_t);
    Check(c, c, 1, sin_t);
  }
  ExpectAllGood("cos, near k pi/2", cos_t);
  ExpectAllGood("sin, near k pi/2", sin_t);
}

TEST(UpwardIntervalTest, TheProofsArgumentsAreEnclosedTightly) {
  // GIVEN the range the decay proof needs: s in [0, pi/2) and 2 s in [0, pi), intervals of
  // every width down to a point
  std::mt19937_64 gen(104);
  std::uniform_real_distribution<double> uni(0.0, std::numbers::pi);
  std::uniform_real_distribution<double> width_exp(-17.0, 0.5);
  Tally cos_t;
  Tally sin_t;
  for (int i = 0; i < 4000; ++i) {
    const double a = uni(gen);
    const double b = std::min(std::numbers::pi, a + std::pow(10.0, width_exp(gen)));
    Check(a, b, 0, cos_t);
    Check(a, b, 1, sin_t);
  }
  ExpectAllGood("cos, [0, pi]", cos_t);
  ExpectAllGood("sin, [0, pi]", sin_t);
}

TEST(UpwardIntervalTest, BeyondTheRangeMpfrEnclosesAndInfinityGivesTheWholeRange) {
  // GIVEN endpoints beyond 2^20 (the MPFR fallback) WHEN cos and sin are taken THEN the
  // exact range is enclosed (no tightness is claimed there)
  std::mt19937_64 gen(105);
  std::uniform_real_distribution<double> expo(std::log10(kUpwardTrigLimit), 12.0);
  std::uniform_real_distribution<double> w(0.0, 1.0);
  int misses = 0;
  for (int i = 0; i < 500; ++i) {
    const double a = (i % 2 ? -1.0 : 1.0) * std::pow(10.0, expo(gen));
    const double b = a + w(gen) * (i % 3 ? 1.0 : 0.0);
    for (int shift : {0, 1}) {
      UpwardInterval got;
      {
        UpwardRoundingScope upward;
        got = shift == 0 ? Cos(UpwardInterval(a, b)) : Sin(UpwardInterval(a, b));
      }
      const ExactRange e = Exact(a, b, shift);
      if (!(Big(got.lower()) <= e.lo && e.hi <= Big(got.upper()))) ++misses;
    }
  }
  EXPECT_EQ(misses, 0);
  // AND an infinite end gives [-1, 1], an empty interval stays empty, and one period or more
  // is the whole range
  UpwardRoundingScope upward;
  const UpwardInterval whole = Cos(UpwardInterval(-INFINITY, 0.0));
  EXPECT_EQ(whole.lower(), -1.0);
  EXPECT_EQ(whole.upper(), 1.0);
  EXPECT_TRUE(boost::numeric::empty(Sin(UpwardInterval::empty())));
  const UpwardInterval period = Sin(UpwardInterval(3.0, 3.0 + 2.0 * std::numbers::pi));
  EXPECT_EQ(period.lower(), -1.0);
  EXPECT_EQ(period.upper(), 1.0);
  // AND the exact points: cos 0 = 1, sin 0 = 0
  EXPECT_EQ(Cos(UpwardInterval(0.0)).lower(), 1.0);
  EXPECT_EQ(Sin(UpwardInterval(0.0)).upper(), 0.0);
  EXPECT_EQ(Sin(UpwardInterval(0.0)).lower(), 0.0);
}

TEST(UpwardIntervalTest, AgreesWithTheMpfrPathWithinAFewUlp) {
  // GIVEN the MPFR path of common/interval.h as the cross-check: its correctly rounded
  // directed values MpfrCos/MpfrSin at points, and its Interval cos/sin on intervals
  std::mt19937_64 gen(106);
  std::uniform_real_distribution<double> uni(-8.0, 8.0);
  std::uniform_real_distribution<double> w(0.0, 0.5);
  int point_failures = 0;
  int interval_failures = 0;
  for (int i = 0; i < 4000; ++i) {
    const double a = uni(gen);
    const double b = a + w(gen);
    for (int shift : {0, 1}) {
      UpwardInterval at_a;
      UpwardInterval over;
      {
        UpwardRoundingScope upward;
        at_a = shift == 0 ? Cos(UpwardInterval(a)) : Sin(UpwardInterval(a));
        over = shift == 0 ? Cos(UpwardInterval(a, b)) : Sin(UpwardInterval(a, b));
      }
      // WHEN a point: THEN the double enclosure contains MPFR's [RD f(a), RU f(a)] (the
      // narrowest double enclosure) and reaches at most kMaxUlps beyond it
      const double down = shift == 0 ? MpfrCos(a, RoundDir::kDown) : MpfrSin(a, RoundDir::kDown);
      const double up = shift == 0 ? MpfrCos(a, RoundDir::kUp) : MpfrSin(a, RoundDir::kUp);
      if (!(at_a.lower() <= down && up <= at_a.upper() && down - at_a.lower() <= kMaxUlps * Ulp(down) &&
            at_a.upper() - up <= kMaxUlps * Ulp(up))) {
        ++point_failures;
      }
      // WHEN an interval: THEN both enclosures overlap and the double one reaches at most
      // kMaxUlps beyond the MPFR Interval's ends (which reduce by an interval 2 pi, so they
      // are often the wider)
      const Interval ref = shift == 0 ? boost::numeric::cos(Interval(a, b)) : boost::numeric::sin(Interval(a, b));
      if (!(over.lower() <= ref.upper() && ref.lower() <= over.upper() &&
            ref.lower() - over.lower() <= kMaxUlps * Ulp(ref.lower()) + kAbsoluteTerm &&
            over.upper() - ref.upper() <= kMaxUlps * Ulp(ref.upper()) + kAbsoluteTerm)) {
        ++interval_failures;
      }
    }
  }
  EXPECT_EQ(point_failures, 0);
  EXPECT_EQ(interval_failures, 0);
}

TEST(UpwardIntervalTest, ArithmeticEnclosesExactResultInsideTheScope) {
  // GIVEN random operands WHEN + - * / run inside one UpwardRoundingScope THEN each result
  // encloses the exact one (MPFR, 266 bits: exact for + - *, decisive for /) in at most one ulp
  std::mt19937_64 gen(107);
  std::uniform_real_distribution<double> uni(-10.0, 10.0);
  int failures = 0;
  const int saved = std::fegetround();
  {
    UpwardRoundingScope upward;
    EXPECT_TRUE(RoundingIsUpward());
    for (int i = 0; i < 10000; ++i) {
      const double x = uni(gen);
      const double y = uni(gen);
      const UpwardInterval X(x);
      const UpwardInterval Y(y);
      const UpwardInterval r[] = {X + Y, X - Y, X * Y, X / Y};
      const Big e[] = {Big(x) + Big(y), Big(x) - Big(y), Big(x) * Big(y), Big(x) / Big(y)};
      for (int k = 0; k < 4; ++k) {
        if (Big(r[k].lower()) > e[k] || e[k] > Big(r[k].upper()) ||
            std::nextafter(r[k].lower(), INFINITY) < r[k].upper()) {
          ++failures;
        }
      }
    }
    // 1/3 is not a double: two adjacent doubles around it
    const UpwardInterval third = UpwardInterval(1.0) / 3.0;
    EXPECT_EQ(std::nextafter(third.lower(), INFINITY), third.upper());
  }
  EXPECT_EQ(failures, 0);
  // AND the scope restored the mode it found
  EXPECT_EQ(std::fegetround(), saved);
}

}  // namespace
}  // namespace tricert
