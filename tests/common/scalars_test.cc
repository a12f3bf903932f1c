// Tests of common/scalars.h: the comparison helpers every branch of `T` code goes through,
// the per-type traits, and (test builds) the interval and MPFR types of the extended list:
// their math helpers, the interval's hulls and its undecided-comparison flag.

#include "common/scalars.h"

#include <gtest/gtest.h>

#include <type_traits>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "common/rng.h"
#include "tests/common/compare.h"
#include "tests/common/scalar_types.h"

namespace tricert {
namespace {

using ::tricert::testing::CompareNear;
using ::tricert::testing::ControllerScalars;
using ::tricert::testing::FlightScalars;
using ::tricert::testing::FromDouble;
using ::tricert::testing::kIsInterval;
using ::tricert::testing::LowerBound;
using ::tricert::testing::Tolerance;
using ::tricert::testing::UpperBound;

template <typename T>
class ScalarHelpersTest : public ::testing::Test {};
TYPED_TEST_SUITE(ScalarHelpersTest, FlightScalars);

TYPED_TEST(ScalarHelpersTest, ClampReportsOnlyWhenItClamps) {
  using T = TypeParam;
  // GIVEN [-1, 2] and values below, inside, on the ends of and above it
  bool clamped = false;
  // WHEN clamped THEN the value is kept inside (ends included) and the flag stays false...
  EXPECT_EQ(Clamp(T(0.5), T(-1), T(2), &clamped), T(0.5));
  EXPECT_EQ(Clamp(T(-1), T(-1), T(2), &clamped), T(-1));
  EXPECT_EQ(Clamp(T(2), T(-1), T(2), &clamped), T(2));
  EXPECT_FALSE(clamped);
  // ...and outside the value goes to the nearer end with the flag set
  EXPECT_EQ(Clamp(T(-3), T(-1), T(2), &clamped), T(-1));
  EXPECT_TRUE(clamped);
  clamped = false;
  EXPECT_EQ(Clamp(T(5), T(-1), T(2), &clamped), T(2));
  EXPECT_TRUE(clamped);
  // AND the flag is sticky (several clamps can share it) and optional
  EXPECT_EQ(Clamp(T(0), T(-1), T(2), &clamped), T(0));
  EXPECT_TRUE(clamped);
  EXPECT_EQ(Clamp(T(9), T(-1), T(2)), T(2));
}

TYPED_TEST(ScalarHelpersTest, MinMaxAbs) {
  using T = TypeParam;
  // GIVEN pairs in both orders WHEN Min/Max/Abs THEN the expected member
  EXPECT_EQ(Min(T(1), T(2)), T(1));
  EXPECT_EQ(Min(T(2), T(1)), T(1));
  EXPECT_EQ(Max(T(1), T(2)), T(2));
  EXPECT_EQ(Max(T(2), T(1)), T(2));
  EXPECT_EQ(Abs(T(-3.5)), T(3.5));
  EXPECT_EQ(Abs(T(3.5)), T(3.5));
  EXPECT_TRUE(IsLess(T(1), T(2)));
  EXPECT_FALSE(IsLess(T(2), T(2)));
}

TYPED_TEST(ScalarHelpersTest, CastAndEpsilonMatchTheType) {
  using T = TypeParam;
  // GIVEN a double without an exact representation WHEN cast THEN it rounds to nearest T
  EXPECT_EQ(Cast<T>(0.1), static_cast<T>(0.1));
  // AND Epsilon<T>() is the type's machine epsilon (2^-52 or 2^-23)
  EXPECT_EQ(Epsilon<T>(), std::ldexp(1.0, 1 - std::numeric_limits<T>::digits));
}

// ---- Every scalar of the list ----

template <typename T>
class ScalarTraitsTest : public ::testing::Test {};
TYPED_TEST_SUITE(ScalarTraitsTest, ControllerScalars);

TYPED_TEST(ScalarTraitsTest, GuardConstantsFitTheType) {
  using T = TypeParam;
  using Traits = ScalarTraits<T>;
  // GIVEN the guards the allocation casts into T (the constants the issue found to overflow
  // or underflow a Q format) WHEN cast THEN each keeps its value to T's precision: no
  // overflow to inf, no underflow to 0
  for (const double v : {Traits::kInputLimit, Traits::kTiny, Traits::kGuardFloor}) {
    const T t = Cast<T>(v);
    EXPECT_TRUE(CompareNear(t, v, Tolerance<T>::Rel(1), 0.0)) << v;
    EXPECT_TRUE(IsLess(T(0), t)) << v;
  }
  // AND they are ordered as the allocation uses them (tiny < guard floor < 1 < input limit)
  EXPECT_LT(Traits::kTiny, Traits::kGuardFloor);
  EXPECT_LT(Traits::kGuardFloor, 1.0);
  EXPECT_LT(1.0, Traits::kInputLimit);
}

TYPED_TEST(ScalarTraitsTest, EpsilonIsTheSpacingAtOne) {
  using T = TypeParam;
  const double eps = Epsilon<T>();
  // GIVEN 1 + eps and 1 + eps/4 computed in T
  const T above = T(1) + Cast<T>(eps);
  const T below = T(1) + Cast<T>(eps / 4);
  // THEN 1 + eps is the next value above 1 and 1 + eps/4 rounds back to 1 (an interval:
  // its upper end, rounded upward, moves by one spacing, its lower end not at all)
  if constexpr (std::is_same_v<T, firmware::Float32Enclosure>) {
    // (the float32 enclosure: its float-value enclosure holds float's 1 + eps and 1, each
    // within two spacings: it is rigorous and rounded outward, not always a point)
    EXPECT_LE(LowerBound(above), 1.0 + eps);
    EXPECT_GE(UpperBound(above), 1.0 + eps);
    EXPECT_LE(UpperBound(above) - LowerBound(above), 2 * eps);
    EXPECT_LE(LowerBound(below), 1.0);
    EXPECT_GE(UpperBound(below), 1.0);
    EXPECT_LE(UpperBound(below) - LowerBound(below), 2 * eps);
  } else if constexpr (kIsInterval<T>) {
    EXPECT_EQ(LowerBound(above), 1.0 + eps);
    EXPECT_EQ(LowerBound(below), 1.0);
    EXPECT_EQ(UpperBound(below), 1.0 + eps);
  } else {
    EXPECT_TRUE(IsLess(T(1), above));
    EXPECT_FALSE(IsLess(T(1), below));
    EXPECT_FALSE(IsLess(below, T(1)));
  }
  // AND it is the one Tolerance<T> uses
  EXPECT_EQ(Tolerance<T>::Rel(1), eps);
}

TYPED_TEST(ScalarTraitsTest, MathHelpersMatchTheDoubleFunctions) {
  using T = TypeParam;
  // GIVEN 1000 seeded points: x in [-0.99, 0.99] (asin), y, x in [-3, 3] (atan2), e in
  // [-5, 5] (exp), q in [0, 100] (sqrt)
  const CounterRng rng(5, 8);
  for (std::uint64_t k = 0; k < 1000; ++k) {
    const T x = FromDouble<T>(-0.99 + 1.98 * rng.Uniform(k, 0));
    const T a = FromDouble<T>(-3 + 6 * rng.Uniform(k, 1)), b = FromDouble<T>(-3 + 6 * rng.Uniform(k, 2));
    const T e = FromDouble<T>(-5 + 10 * rng.Uniform(k, 3)), q = FromDouble<T>(100 * rng.Uniform(k, 4));
    // WHEN evaluated in T through argument-dependent lookup, as controller code does
    using std::asin;
    using std::atan2;
    using std::exp;
    using std::sqrt;
    const T r_asin = asin(x), r_atan2 = atan2(a, b), r_exp = exp(e), r_sqrt = sqrt(q);
    // THEN each agrees with the double function of the same arguments within 4 epsilons of
    // the coarser type (glibc's double functions are within 1 ulp; an interval must hold
    // the value in a few ulps' width; atan2's quadrant case analysis costs a few more)
    const double xd = testing::ToDouble(x), ad = testing::ToDouble(a), bd = testing::ToDouble(b);
    const double ed = testing::ToDouble(e), qd = testing::ToDouble(q);
    EXPECT_TRUE(CompareNear(r_asin, std::asin(xd), Tolerance<T>::VsDouble(4), 0.0)) << xd;
    EXPECT_TRUE(CompareNear(r_atan2, std::atan2(ad, bd), Tolerance<T>::VsDouble(8), 0.0))
        << ad << ", " << bd;
    EXPECT_TRUE(CompareNear(r_exp, std::exp(ed), Tolerance<T>::VsDouble(4), 0.0)) << ed;
    EXPECT_TRUE(CompareNear(r_sqrt, std::sqrt(qd), Tolerance<T>::VsDouble(4), 0.0)) << qd;
  }
}

#if defined(TRICERT_EXTENDED_SCALARS)

// ---- The interval type as a controller scalar ----

bool Undecided() { return ScalarTraits<Interval>::Undecided(); }

TEST(IntervalScalarTest, IsLessDecidesDisjointIntervalsAndFlagsOverlappingOnes) {
  ScalarTraits<Interval>::SetUndecided(false);
  // GIVEN disjoint, touching and overlapping intervals
  const Interval a(1, 2), b(3, 4), c(2, 3), d(1.5, 3.5);
  // WHEN compared THEN disjoint and touching ones are decided, without the flag
  EXPECT_TRUE(IsLess(a, b));
  EXPECT_FALSE(IsLess(b, a));
  EXPECT_FALSE(IsLess(c, a));  // [2, 3] < [1, 2]: certainly not (2 >= 2)
  EXPECT_FALSE(IsLess(Interval(2), Interval(2)));
  EXPECT_FALSE(Undecided());
  // AND an overlap ([1, 2] < [2, 3] holds except at 2; [1.5, 3.5] vs [3, 4]) raises the flag
  // and returns (it does not throw, unlike Boost's own operator<)
  EXPECT_TRUE(IsLess(a, c));
  EXPECT_TRUE(Undecided());
  ScalarTraits<Interval>::SetUndecided(false);
  EXPECT_TRUE(IsLess(d, b));
  EXPECT_TRUE(Undecided());
  ScalarTraits<Interval>::SetUndecided(false);
  // AND an empty interval is never decided
  EXPECT_FALSE(IsLess(Interval::empty(), b));
  EXPECT_TRUE(Undecided());
  ScalarTraits<Interval>::SetUndecided(false);
}

TEST(IntervalScalarTest, UndecidedScopeReportsTheStepAndKeepsTheFlagSticky) {
  ScalarTraits<Interval>::SetUndecided(true);
  {
    // GIVEN the flag raised before a step WHEN the step's scope opens THEN it starts clear
    const UndecidedScope<Interval> step;
    EXPECT_FALSE(step.Raised());
    EXPECT_FALSE(IsLess(Interval(3), Interval(1)));
    EXPECT_FALSE(step.Raised());  // a decided comparison leaves it clear
    (void)IsLess(Interval(1, 3), Interval(2));
    EXPECT_TRUE(step.Raised());
  }
  // AND on exit it is raised (it was before, and during)
  EXPECT_TRUE(Undecided());
  ScalarTraits<Interval>::SetUndecided(false);
  { const UndecidedScope<Interval> step; }
  EXPECT_FALSE(Undecided());  // a clean step leaves a clear flag clear
  // AND the IEEE types never raise it
  EXPECT_FALSE(UndecidedScope<double>().Raised());
  EXPECT_FALSE(ScalarTraits<float>::kCanBeUndecided);
}

TEST(IntervalScalarTest, MinMaxAbsClampAreExactHullsAndNeverUndecided) {
  ScalarTraits<Interval>::SetUndecided(false);
  // GIVEN 1000 seeded pairs of overlapping boxes and 20 points in each
  const CounterRng rng(6, 2);
  for (std::uint64_t k = 0; k < 1000; ++k) {
    auto uni = [&](int j, double lo, double hi) { return lo + (hi - lo) * rng.Uniform(k, j); };
    const double a0 = uni(0, -2, 2), b0 = uni(1, -2, 2);
    const Interval a(a0, a0 + uni(2, 0, 2)), b(b0, b0 + uni(3, 0, 2));
    const Interval lo(-0.5), hi(1.0);
    // WHEN Min, Max, Abs and Clamp (without a flag) are taken
    const Interval mn = Min(a, b), mx = Max(a, b), ab = Abs(a), cl = Clamp(a, lo, hi);
    // THEN the endpoints are exactly those of the pointwise results' range...
    EXPECT_EQ(mn.lower(), std::min(a.lower(), b.lower()));
    EXPECT_EQ(mn.upper(), std::min(a.upper(), b.upper()));
    EXPECT_EQ(mx.lower(), std::max(a.lower(), b.lower()));
    EXPECT_EQ(mx.upper(), std::max(a.upper(), b.upper()));
    EXPECT_EQ(ab.upper(), std::max(std::abs(a.lower()), std::abs(a.upper())));
    EXPECT_EQ(cl.lower(), std::clamp(a.lower(), -0.5, 1.0));
    EXPECT_EQ(cl.upper(), std::clamp(a.upper(), -0.5, 1.0));
    // ...so they enclose the pointwise results at every point
    for (int j = 0; j < 20; ++j) {
      const double x = a.lower() + (a.upper() - a.lower()) * rng.Uniform(k + 10000, j);
      const double y = b.lower() + (b.upper() - b.lower()) * rng.Uniform(k + 20000, j);
      EXPECT_TRUE(boost::numeric::in(std::min(x, y), mn));
      EXPECT_TRUE(boost::numeric::in(std::max(x, y), mx));
      EXPECT_TRUE(boost::numeric::in(std::abs(x), ab));
      EXPECT_TRUE(boost::numeric::in(std::clamp(x, -0.5, 1.0), cl));
    }
  }
  // AND none of them raised the flag, however much the boxes overlapped
  EXPECT_FALSE(Undecided());
}

TEST(IntervalScalarTest, ClampReportsCertainAndUndecidedClamping) {
  ScalarTraits<Interval>::SetUndecided(false);
  const Interval lo(-1), hi(2);
  bool clamped = false;
  // GIVEN a box inside [lo, hi] (ends included) WHEN clamped THEN no flag of either kind
  EXPECT_EQ(Clamp(Interval(-1, 2), lo, hi, &clamped).lower(), -1.0);
  EXPECT_FALSE(clamped);
  EXPECT_FALSE(Undecided());
  // GIVEN a box wholly above hi THEN clamped, decided
  EXPECT_EQ(Clamp(Interval(3, 4), lo, hi, &clamped).lower(), 2.0);
  EXPECT_TRUE(clamped);
  EXPECT_FALSE(Undecided());
  // GIVEN a box across hi THEN clamped at some of its points only: both flags
  clamped = false;
  const Interval c = Clamp(Interval(1, 3), lo, hi, &clamped);
  EXPECT_EQ(c.lower(), 1.0);
  EXPECT_EQ(c.upper(), 2.0);
  EXPECT_TRUE(clamped);
  EXPECT_TRUE(Undecided());
  ScalarTraits<Interval>::SetUndecided(false);
}

TEST(IntervalScalarTest, Atan2EnclosesOnBoxesInEveryQuadrant) {
  // GIVEN 2000 seeded boxes (y, x) of widths up to 0.5 anywhere in [-3, 3]^2, and 20 points
  // in each
  const CounterRng rng(7, 4);
  int whole = 0;
  for (std::uint64_t k = 0; k < 2000; ++k) {
    auto uni = [&](int j, double lo, double hi) { return lo + (hi - lo) * rng.Uniform(k, j); };
    const double y0 = uni(0, -3, 3), x0 = uni(1, -3, 3);
    const Interval y(y0, y0 + uni(2, 0, 0.5)), x(x0, x0 + uni(3, 0, 0.5));
    // WHEN atan2 of the boxes is taken
    const Interval r = atan2(y, x);
    whole += r.lower() < -3.14 && r.upper() > 3.14;
    // THEN it holds atan2 at every point (to glibc's 1 ulp: the enclosure itself is
    // rigorous, interval_test.cc checks the MPFR endpoints it is built on)
    for (int j = 0; j < 20; ++j) {
      const double yy = y.lower() + (y.upper() - y.lower()) * rng.Uniform(k + 10000, j);
      const double xx = x.lower() + (x.upper() - x.lower()) * rng.Uniform(k + 20000, j);
      const double v = std::atan2(yy, xx), ulp = 4.5e-16;
      EXPECT_TRUE(r.lower() <= v + ulp && v - ulp <= r.upper())
          << "atan2(" << yy << ", " << xx << ") = " << v << " not in [" << r.lower() << ", "
          << r.upper() << "]";
    }
  }
  // AND only the boxes on the branch cut (x <= 0 with 0 in y, about 1 in 24 here) give
  // [-pi, pi]
  EXPECT_GT(whole, 20);
  EXPECT_LT(whole, 200);
}

#endif  // TRICERT_EXTENDED_SCALARS

}  // namespace
}  // namespace tricert
