// Tests of firmware/float32_enclosure.h and firmware/float32_bound.h: for points and boxes,
// the MPFR value lies in `real` and the float32 result minus the MPFR value in `err`, for
// every operation, every function and the whole flight step; libm's measured error stays
// within Float32LibmUlps; the hazard and undecided flags rise where they must.

#include "firmware/float32_enclosure.h"

#include <gtest/gtest.h>
#include <mpfr.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "common/errors.h"
#include "common/mpfr_scalar.h"
#include "common/rng.h"
#include "firmware/float32_bound.h"
#include "firmware/flight_step.h"

namespace tricert::firmware {
namespace {

namespace bn = boost::numeric;
using F = Float32Enclosure;

/// v in [box.lower, box.upper], compared in MPFR (no rounding of v to double).
::testing::AssertionResult In(const Interval& box, const Mpfr& v, const std::string& what) {
  if (Mpfr(box.lower()) <= v && v <= Mpfr(box.upper())) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << what << ": " << v.str(20) << " not in [" << Mpfr(box.lower()).str(20) << ", "
         << Mpfr(box.upper()).str(20) << "]";
}

/// A float drawn uniformly in [lo, hi] (rounded to nearest float, then kept inside).
float DrawFloat(const CounterRng& rng, std::uint64_t k, std::uint64_t j, double lo, double hi) {
  const float f = static_cast<float>(lo + (hi - lo) * rng.Uniform(k, j));
  return std::clamp(f, static_cast<float>(lo), static_cast<float>(hi));
}

/// One test expression in three inputs, written once for float, the enclosure and MPFR.
struct Expression {
  std::string name;
  std::array<double, 3> lo, hi;  // input ranges
  std::function<float(const std::array<float, 3>&)> as_float;
  std::function<F(const std::array<F, 3>&)> as_enclosure;
  std::function<Mpfr(const std::array<Mpfr, 3>&)> as_mpfr;
};

#define TRICERT_EXPRESSION(NAME, LO, HI, ...)                                 \
  Expression {                                                                \
    NAME, LO, HI, [](const std::array<float, 3>& a) -> float { __VA_ARGS__ }, \
        [](const std::array<F, 3>& a) -> F { __VA_ARGS__ },                    \
        [](const std::array<Mpfr, 3>& a) -> Mpfr { __VA_ARGS__ }              \
  }

/// Every operation and function, most of them on operands that carry an error already
/// (a product or sum first), so that the propagation rules are exercised too.
std::vector<Expression> Expressions() {
  using A = std::array<double, 3>;
  // (using-declarations: the float and MPFR overloads of the helpers and the math)
#define TRICERT_USING                                                                    \
  using std::sin, std::cos, std::tan, std::atan, std::asin, std::exp, std::sqrt, std::atan2; \
  using ::tricert::Min, ::tricert::Max, ::tricert::Abs, ::tricert::Clamp;
#define TRICERT_T using T = std::decay_t<decltype(a[0])>;
  return {
      TRICERT_EXPRESSION("a+b", (A{-10, -10, 0}), (A{10, 10, 0}), return a[0] + a[1];),
      TRICERT_EXPRESSION("a-b", (A{-10, -10, 0}), (A{10, 10, 0}), return a[0] - a[1];),
      TRICERT_EXPRESSION("a*b", (A{-10, -10, 0}), (A{10, 10, 0}), return a[0] * a[1];),
      TRICERT_EXPRESSION("a/b", (A{-10, 0.5, 0}), (A{10, 4, 0}), return a[0] / a[1];),
      TRICERT_EXPRESSION("(a*b+c)/(a-c)", (A{-3, -3, 5}), (A{3, 3, 8}),
                         return (a[0] * a[1] + a[2]) / (a[0] - a[2]);),
      TRICERT_EXPRESSION("-(a*b)+c", (A{-10, -10, -10}), (A{10, 10, 10}), return -(a[0] * a[1]) + a[2];),
      TRICERT_EXPRESSION("a*a-b (square)", (A{-3, -3, 0}), (A{3, 3, 0}), return a[0] * a[0] - a[1];),
      TRICERT_EXPRESSION("(a*b)*(b+c)", (A{-3, -3, -3}), (A{3, 3, 3}), return (a[0] * a[1]) * (a[1] + a[2]);),
      TRICERT_EXPRESSION("a*T(0.1)+T(1/3)", (A{-10, 0, 0}), (A{10, 0, 0}),
                         using T = std::decay_t<decltype(a[0])>;
                         return a[0] * T(0.1) + T(1.0 / 3.0);),
      TRICERT_EXPRESSION("sqrt(a*b+c)", (A{0, 0.5, 0}), (A{10, 2, 1}), TRICERT_USING return sqrt(a[0] * a[1] + a[2]);),
      TRICERT_EXPRESSION("sin(a*b+c)", (A{-3, 0.5, -1}), (A{3, 1.5, 1}), TRICERT_USING return sin(a[0] * a[1] + a[2]);),
      TRICERT_EXPRESSION("cos(a*b+c)", (A{-3, 0.5, -1}), (A{3, 1.5, 1}), TRICERT_USING return cos(a[0] * a[1] + a[2]);),
      TRICERT_EXPRESSION("tan(a*b+c)", (A{-1, 0.5, -0.3}), (A{1, 1, 0.3}), TRICERT_USING return tan(a[0] * a[1] + a[2]);),
      TRICERT_EXPRESSION("atan(a*b+c)", (A{-10, 0.5, -1}), (A{10, 2, 1}), TRICERT_USING return atan(a[0] * a[1] + a[2]);),
      TRICERT_EXPRESSION("asin(a*b+c)", (A{-0.8, 0.5, -0.1}), (A{0.8, 1, 0.1}), TRICERT_USING return asin(a[0] * a[1] + a[2]);),
      TRICERT_EXPRESSION("exp(a*b+c)", (A{-5, 0.5, -1}), (A{5, 1.5, 1}), TRICERT_USING return exp(a[0] * a[1] + a[2]);),
      TRICERT_EXPRESSION("atan2(a*b, c+a)", (A{-3, 0.5, -3}), (A{3, 2, 3}), TRICERT_USING return atan2(a[0] * a[1], a[2] + a[0]);),
      TRICERT_EXPRESSION("min(a*b, c+b)", (A{-3, -3, -3}), (A{3, 3, 3}), TRICERT_USING TRICERT_T return Min(T(a[0] * a[1]), T(a[2] + a[1]));),
      TRICERT_EXPRESSION("max(a*b, c+b)", (A{-3, -3, -3}), (A{3, 3, 3}), TRICERT_USING TRICERT_T return Max(T(a[0] * a[1]), T(a[2] + a[1]));),
      TRICERT_EXPRESSION("abs(a*b-c)", (A{-3, -3, -3}), (A{3, 3, 3}), TRICERT_USING TRICERT_T return Abs(T(a[0] * a[1] - a[2]));),
      TRICERT_EXPRESSION("clamp(a*b, c-1.5, c+b)", (A{-3, 0.5, -3}), (A{3, 2, 3}), TRICERT_USING TRICERT_T
                         return Clamp(T(a[0] * a[1]), T(a[2] - T(1.5)), T(a[2] + a[1]));),
  };
#undef TRICERT_USING
#undef TRICERT_T
}

/// Checks, for the box [lo, hi] of float inputs and the float points `samples` in it: the
/// enclosure of the box contains every sample's MPFR value in real and its float result
/// minus the MPFR value in err. Returns the number of failures (each reported).
int CheckBox(const Expression& e, const std::array<float, 3>& lo, const std::array<float, 3>& hi,
             const std::vector<std::array<float, 3>>& samples, double* worst_err_ratio) {
  std::array<F, 3> box;
  for (int i = 0; i < 3; ++i) box[i] = F(Interval(lo[i], hi[i]), Interval(0.0));
  Float32HazardFlags() = 0;
  const F z = e.as_enclosure(box);
  int failures = 0;
  if (Float32HazardFlags() != 0) {
    ADD_FAILURE() << e.name << ": hazard " << Float32HazardFlags() << " over [" << lo[0] << ", "
                  << hi[0] << "] x [" << lo[1] << ", " << hi[1] << "] x [" << lo[2] << ", " << hi[2] << "]";
    return 1;
  }
  for (const auto& s : samples) {
    const float f = e.as_float(s);
    const Mpfr m = e.as_mpfr({Mpfr(s[0]), Mpfr(s[1]), Mpfr(s[2])});
    const std::string at = e.name + " at (" + std::to_string(s[0]) + ", " + std::to_string(s[1]) +
                           ", " + std::to_string(s[2]) + ")";
    const auto real_ok = In(z.real(), m, at + " mpfr in real");
    const auto err_ok = In(z.err(), Mpfr(f) - m, at + " float - mpfr in err");
    if (!real_ok || !err_ok) {
      if (++failures <= 3) ADD_FAILURE() << (real_ok ? err_ok.message() : real_ok.message()) << " " << z;
    }
    const double d = std::abs(static_cast<double>(Mpfr(f) - m));
    if (d > 0) *worst_err_ratio = std::min(*worst_err_ratio, bn::norm(z.err()) / d);
  }
  return failures;
}

// GIVEN random float points and small random boxes in each expression's range
// WHEN each is evaluated in float, in MPFR and on the enclosure
// THEN the MPFR value lies in real and the float result minus it in err, every time
TEST(Float32EnclosureTest, EveryOperationEnclosesPointsAndBoxes) {
  const CounterRng rng(13, 1);
  std::uint64_t k = 0;
  for (const Expression& e : Expressions()) {
    int failures = 0;
    // the smallest bound / |float - mpfr| over the points: how close the float error comes
    // to the bound (>= 1; 1 is tight)
    double tightness = std::numeric_limits<double>::infinity();
    for (int p = 0; p < 2000; ++p, ++k) {
      std::array<float, 3> x;
      for (int i = 0; i < 3; ++i) x[i] = DrawFloat(rng, k, i, e.lo[i], e.hi[i]);
      failures += CheckBox(e, x, x, {x}, &tightness);
    }
    for (int b = 0; b < 200; ++b, ++k) {
      std::array<float, 3> lo, hi;
      for (int i = 0; i < 3; ++i) {
        const double w = 1e-3 * (e.hi[i] - e.lo[i]) * rng.Uniform(k, 3);
        const double c = DrawFloat(rng, k, i, e.lo[i], e.hi[i] - w);
        lo[i] = static_cast<float>(c);
        hi[i] = std::max(lo[i], static_cast<float>(c + w));
        if (hi[i] > e.hi[i]) hi[i] = lo[i];
      }
      std::vector<std::array<float, 3>> samples;
      for (int s = 0; s < 50; ++s) {
        std::array<float, 3> x;
        for (int i = 0; i < 3; ++i) {
          // the corners first, then uniform draws
          x[i] = s < 8 ? ((s >> i) & 1 ? hi[i] : lo[i])
                       : DrawFloat(CounterRng(13, 2), k * 64 + static_cast<std::uint64_t>(s), i, lo[i], hi[i]);
        }
        samples.push_back(x);
      }
      double unused = std::numeric_limits<double>::infinity();
      failures += CheckBox(e, lo, hi, samples, &unused);
    }
    EXPECT_EQ(failures, 0) << e.name;
    std::printf("[ measured ] %-24s closest point: bound / |float - mpfr| = %.3g\n", e.name.c_str(), tightness);
  }
}

// GIVEN constants of the controller (Cast<T> of a double)
// THEN real is the double and err the exact float32 rounding of it
TEST(Float32EnclosureTest, ConstantsCarryTheirFloatRounding) {
  const F c = Cast<F>(0.1);
  EXPECT_EQ(c.real().lower(), 0.1);
  EXPECT_EQ(c.real().upper(), 0.1);
  EXPECT_EQ(c.err().lower(), static_cast<double>(0.1f) - 0.1);
  EXPECT_EQ(c.err().upper(), c.err().lower());
  EXPECT_NE(c.err().lower(), 0.0);
  const F i(3);
  EXPECT_EQ(i.real().lower(), 3.0);
  EXPECT_EQ(bn::norm(i.err()), 0.0);
  const F h = F(0.5);  // a power of 2 is exact in float
  EXPECT_EQ(bn::norm(h.err()), 0.0);
}

// GIVEN operations that may overflow or give NaN in float32
// THEN the sticky hazard flag rises and err becomes the whole line; and not otherwise
TEST(Float32EnclosureTest, HazardsRaiseTheStickyFlags) {
  const auto hazard = [](const std::function<F()>& op) {
    Float32HazardFlags() = 0;
    const F z = op();
    const std::uint32_t h = Float32HazardFlags();
    if (h != 0) {
      EXPECT_TRUE(std::isinf(z.err().upper())) << z;
    }
    return h;
  };
  const F box_through_0(Interval(-1, 1), Interval(0.0));
  const F one(1.0);
  EXPECT_EQ(hazard([&] { return one / F(Interval(0.5, 2.0), Interval(0.0)); }), 0u);
  EXPECT_EQ(hazard([&] { return one / box_through_0; }), kFloat32Overflow);
  EXPECT_NE(hazard([&] { return box_through_0 / box_through_0; }) & kFloat32Invalid, 0u);
  EXPECT_EQ(hazard([&] { return sqrt(box_through_0); }), kFloat32Invalid);
  EXPECT_EQ(hazard([&] { return sqrt(F(Interval(0.0, 1.0), Interval(0.0))); }), 0u);
  EXPECT_EQ(hazard([&] { return asin(F(Interval(0.9, 1.1), Interval(0.0))); }), kFloat32Invalid);
  EXPECT_EQ(hazard([&] { return asin(F(Interval(0.9, 1.0), Interval(0.0))); }), 0u);
  // |e1| near kb: a float 1e38 times 10 overflows; exp(89) > FLT_MAX
  EXPECT_EQ(hazard([&] { return F(1e38) * F(10.0); }), kFloat32Overflow);
  EXPECT_EQ(hazard([&] { return exp(F(89.0)); }), kFloat32Overflow);
  EXPECT_EQ(hazard([&] { return F(1e300); }), kFloat32Overflow);
  EXPECT_EQ(hazard([&] { return tan(F(Interval(1.5, 1.6), Interval(0.0))); }), kFloat32Overflow);
  // sticky: an overflowed operand keeps err unbounded downstream without a new flag
  Float32HazardFlags() = 0;
  const F inf = F(1e38) * F(10.0);
  Float32HazardFlags() = 0;
  const F later = inf + one;
  EXPECT_TRUE(std::isinf(later.err().upper()));
  // the float min(inf, 1) is at most 1 (its err is bounded above), and a clamp of an
  // overflowed value is finite on the chip: so is its enclosure
  EXPECT_EQ(Min(inf, one).err().upper(), 0.0);
  const F clamped = Clamp(inf, F(-2.0), F(2.0));
  EXPECT_TRUE(std::isfinite(clamped.err().lower()) && std::isfinite(clamped.err().upper())) << clamped;
  Float32HazardFlags() = 0;
}

// GIVEN comparisons decided for both the reals and the floats, undecided for either, and
// decided but disagreeing (the chip branches differently from the real controller)
// THEN only the first leave the undecided flag clear
TEST(Float32EnclosureTest, ComparisonsDecideOnlyWhenRealAndFloatAgree) {
  using Traits = ScalarTraits<F>;
  Traits::SetUndecided(false);
  EXPECT_TRUE(IsLess(F(1.0), F(2.0)));
  EXPECT_FALSE(IsLess(F(2.0), F(1.0)));
  EXPECT_FALSE(IsLess(F(1.0), F(1.0)));
  EXPECT_FALSE(Traits::Undecided());
  EXPECT_TRUE(IsLess(F(Interval(0, 1), Interval(0.0)), F(2.0)));
  EXPECT_FALSE(Traits::Undecided());
  (void)IsLess(F(Interval(0, 3), Interval(0.0)), F(2.0));
  EXPECT_TRUE(Traits::Undecided());
  Traits::SetUndecided(false);
  // real 1 < 2 certainly; the float is 1 + 2 = 3 > 2 certainly: disagree
  const F shifted(Interval(1.0), Interval(2.0));
  (void)IsLess(shifted, F(2.0));
  EXPECT_TRUE(Traits::Undecided());
  Traits::SetUndecided(false);
  // real decided, float undecided (err [-2, 2])
  (void)IsLess(F(Interval(1.0), Interval(-2.0, 2.0)), F(2.0));
  EXPECT_TRUE(Traits::Undecided());
  Traits::SetUndecided(false);
  // Clamp: certainly inside for both: no flag, the value itself; partly out: clamped, flag
  bool clamped = false;
  const F v = Clamp(F(0.5), F(0.0), F(1.0), &clamped);
  EXPECT_FALSE(clamped);
  EXPECT_FALSE(Traits::Undecided());
  EXPECT_EQ(v.real().lower(), 0.5);
  (void)Clamp(F(Interval(0.5, 1.5), Interval(0.0)), F(0.0), F(1.0), &clamped);
  EXPECT_TRUE(clamped);
  EXPECT_TRUE(Traits::Undecided());
  Traits::SetUndecided(false);
}

/// The function f of MPFR and of libm in float, for the table check.
struct LibmCase {
  const char* name;
  double k;  // the table's ulps (sqrt: the rounding model's u, in the same unit: 0.5)
  int (*mpfr)(mpfr_ptr, mpfr_srcptr, mpfr_rnd_t);
  float (*libm)(float);
  double lo, hi;       // uniform range
  int log_lo, log_hi;  // log-uniform magnitudes 2^[log_lo, log_hi], random sign
};

/// |f^ - f| / (2^-23 |f| + 2^-149) at x, the model's ulp unit, with f in 128-bit MPFR.
double UlpRatio(int (*mf)(mpfr_ptr, mpfr_srcptr, mpfr_rnd_t), float fx, float x, mpfr_t a,
                mpfr_t r) {
  mpfr_set_flt(a, x, MPFR_RNDN);
  mf(r, a, MPFR_RNDN);
  const double exact_abs = std::abs(mpfr_get_d(r, MPFR_RNDN));
  mpfr_sub_d(r, r, static_cast<double>(fx), MPFR_RNDN);
  const double diff = std::abs(mpfr_get_d(r, MPFR_RNDU));
  return diff / (F::kUlpSlope * exact_abs + F::kUlpFloor);
}

// GIVEN glibc's float functions at 10^6 random points each (uniform over the controller's
// range and log-uniform in magnitude)
// THEN none exceeds Float32LibmUlps (in the model's unit 2^-23 |f| + 2^-149), and sqrtf is
// correctly rounded (within u |f|, i.e. 0.5 in that unit)
TEST(Float32EnclosureTest, LibmTableHoldsForGlibc) {
  const LibmCase cases[] = {
      {"sinf", Float32LibmUlps::kSin, mpfr_sin, [](float x) { return std::sin(x); }, -8, 8, -20, 8},
      {"cosf", Float32LibmUlps::kCos, mpfr_cos, [](float x) { return std::cos(x); }, -8, 8, -20, 8},
      {"tanf", Float32LibmUlps::kTan, mpfr_tan, [](float x) { return std::tan(x); }, -1.57, 1.57, -20, 0},
      {"atanf", Float32LibmUlps::kAtan, mpfr_atan, [](float x) { return std::atan(x); }, -10, 10, -20, 20},
      {"asinf", Float32LibmUlps::kAsin, mpfr_asin, [](float x) { return std::asin(x); }, -1, 1, -20, -1},
      {"expf", Float32LibmUlps::kExp, mpfr_exp, [](float x) { return std::exp(x); }, -87, 88, -20, 6},
      {"sqrtf", 0.5, mpfr_sqrt, [](float x) { return std::sqrt(x); }, 0, 1e4, -100, 100},
  };
  // 10^5 points per function in the suite (about 8 s; the table in the header was chosen from
  // 10^6, where the worst glibc errors were measured; this keeps checking it in every run).
  constexpr int kPoints = 100000;
  mpfr_t a, r, y;
  mpfr_inits2(128, a, r, y, static_cast<mpfr_ptr>(nullptr));
  int stream = 10;
  for (const LibmCase& c : cases) {
    const CounterRng rng(13, static_cast<std::uint64_t>(stream++));
    double worst = 0;
    float worst_x = 0;
    for (int k = 0; k < kPoints; ++k) {
      float x;
      if (k % 2 == 0) {
        x = DrawFloat(rng, k, 0, c.lo, c.hi);
      } else {
        const double e = c.log_lo + (c.log_hi - c.log_lo) * rng.Uniform(k, 0);
        x = static_cast<float>(std::exp2(e));
        if (c.lo < 0 && rng.Uniform(k, 1) < 0.5) x = -x;
        if (std::string(c.name) == "expf" && x > 88.0f) x = 88.0f;
      }
      const double q = UlpRatio(c.mpfr, c.libm(x), x, a, r);
      if (q > worst) {
        worst = q;
        worst_x = x;
      }
    }
    EXPECT_LE(worst, c.k) << c.name << " at " << worst_x;
    std::printf("[ measured ] %-6s worst %.3f ulp-units at %.9g (table %.1f)\n", c.name, worst,
                static_cast<double>(worst_x), c.k);
  }
  // atan2f(y, x): y and x log-uniform with random signs
  {
    const CounterRng rng(13, 99);
    double worst = 0;
    for (int k = 0; k < kPoints; ++k) {
      float yx[2];
      for (int j = 0; j < 2; ++j) {
        yx[j] = static_cast<float>(std::exp2(-20 + 40 * rng.Uniform(k, j)));
        if (rng.Uniform(k, 2 + j) < 0.5) yx[j] = -yx[j];
      }
      mpfr_set_flt(y, yx[0], MPFR_RNDN);
      mpfr_set_flt(a, yx[1], MPFR_RNDN);
      mpfr_atan2(r, y, a, MPFR_RNDN);
      const double exact_abs = std::abs(mpfr_get_d(r, MPFR_RNDN));
      mpfr_sub_d(r, r, static_cast<double>(std::atan2(yx[0], yx[1])), MPFR_RNDN);
      const double q = std::abs(mpfr_get_d(r, MPFR_RNDU)) / (F::kUlpSlope * exact_abs + F::kUlpFloor);
      worst = std::max(worst, q);
    }
    EXPECT_LE(worst, Float32LibmUlps::kAtan2);
    std::printf("[ measured ] atan2f worst %.3f ulp-units (table %.1f)\n", worst, Float32LibmUlps::kAtan2);
  }
  mpfr_clears(a, r, y, static_cast<mpfr_ptr>(nullptr));
}

constexpr double kMass = 9.0, kG = 9.8;
constexpr std::array<double, 3> kJ{2.1653, 2.5376, 0.6027};

/// The paper's IAOBS_PAPER set (Table 3 "after", doc 01 s6) with the doc 01 s7 barriers (as the controller tests),
/// the control-oriented plant (no allocation: its LP branches leave boxes undecided).
FlightParams MakeParams() {
  FlightParams p;
  p.allocate = 0;
  controller::ControllerConfig& c = p.controller;
  const controller::ChannelGains pos{1.0, 2.0, 10.0, 0.2};
  const controller::ChannelGains att{7.4261, 4.2764, 1.3285, 0.2265};
  const double kb[6] = {0.5, 1.0, 1.0, 0.35, 0.35, 0.5};
  for (int i = 0; i < 6; ++i) {
    c.channels[i].gains = i < 3 ? pos : att;
    c.channels[i].kb = kb[i];
    c.channels[i].a = i < 3 ? -0.2 / kMass : -0.1 / kJ[i - 3];
  }
  c.mass_kg = kMass;
  c.gravity_m_s2 = kG;
  c.inertia_kg_m2 = kJ;
  return p;
}

/// A hover input near (10, 0, 0), perturbed by `scale` x draw k, rounded to float (so that
/// the float, enclosure and MPFR steps all see the same input); the state is the double
/// controller's initial state there, perturbed likewise.
StepInput<double> HoverInput(const FlightStep<double>& step, const CounterRng& rng, std::uint64_t k,
                             double scale) {
  StepInput<double> in;
  in.dt = 0.01;
  const double spread[12] = {0.3, 0.5, 0.3, 0.5, 0.3, 0.5, 0.1, 0.3, 0.1, 0.3, 0.2, 0.3};
  for (int i = 0; i < 12; ++i) in.y[i] = scale * spread[i] * (2 * rng.Uniform(k, i % 4) - 1) * (1 + i) / 12.0;
  in.y[0] += 10.0;
  in.pos = {10.0, 0.0, 0.0};
  in.yaw = 0.05;
  controller::Reference<double> ref;
  ref.pos = in.pos;
  ref.pos_dot = in.pos_dot;
  ref.yaw = in.yaw;
  in.state = step.InitialState(in.y, ref);
  for (int i = 0; i < kMaxStates; ++i) in.state[i] += scale * 0.05 * (2 * rng.Uniform(k + 7919 * (i + 1), 0) - 1);
  VisitInput(in, [](const char*, double& x) { x = static_cast<double>(static_cast<float>(x)); });
  return in;
}

template <typename T>
StepInput<T> Convert(StepInput<double> in, const std::function<T(double)>& to) {
  StepInput<T> out;
  std::vector<double> flat;
  VisitInput(in, [&](const char*, double& x) { flat.push_back(x); });
  std::size_t i = 0;
  VisitInput(out, [&](const char*, T& x) { x = to(flat[i++]); });
  return out;
}

template <typename T>
std::vector<T> Outputs(StepOutput<T> out, std::vector<std::string>* names = nullptr,
                       std::vector<std::uint32_t>* words = nullptr) {
  std::vector<T> v;
  VisitOutput(
      out,
      [&](const char* name, T& x) {
        v.push_back(x);
        if (names) names->push_back(name);
      },
      [&](const char*, std::uint32_t& w) {
        if (words) words->push_back(w);
      });
  return v;
}

// GIVEN the BLF flight step (no allocation) at random hover points, in float, on the
// enclosure and in MPFR at the same float inputs
// THEN every float output lies in real + err, every MPFR output in real, the status words
// agree, and no comparison was undecided and no hazard raised
TEST(Float32EnclosureTest, FlightStepEnclosesFloatAndMpfrAtPoints) {
  const FlightParams p = MakeParams();
  const FlightStep<double> step_d(p);
  const FlightStep<float> step_f(p);
  const FlightStep<F> step_e(p);
  const FlightStep<Mpfr> step_m(p);
  const CounterRng rng(13, 3);
  // the smallest bound / |float - mpfr| over outputs with a nonzero float error (>= 1)
  double worst_ratio = std::numeric_limits<double>::infinity();
  for (std::uint64_t k = 0; k < 50; ++k) {
    const StepInput<double> in = HoverInput(step_d, rng, k, 1.0);
    ScalarTraits<F>::SetUndecided(false);
    Float32HazardFlags() = 0;
    std::vector<std::string> names;
    std::vector<std::uint32_t> we, wf, wm;
    const auto oe = Outputs(step_e(Convert<F>(in, [](double v) { return F(Interval(v), Interval(0.0)); })),
                            &names, &we);
    EXPECT_FALSE(ScalarTraits<F>::Undecided()) << k;
    EXPECT_EQ(Float32HazardFlags(), 0u) << k;
    const auto of = Outputs(step_f(Convert<float>(in, [](double v) { return static_cast<float>(v); })),
                            nullptr, &wf);
    const auto om = Outputs(step_m(Convert<Mpfr>(in, [](double v) { return Mpfr(v); })), nullptr, &wm);
    EXPECT_EQ(we, wf) << k;
    EXPECT_EQ(we, wm) << k;
    for (std::size_t i = 0; i < oe.size(); ++i) {
      EXPECT_TRUE(In(oe[i].Float(), Mpfr(of[i]), names[i] + " float in real + err")) << k;
      EXPECT_TRUE(In(oe[i].real(), om[i], names[i] + " mpfr in real")) << k;
      EXPECT_TRUE(In(oe[i].err(), Mpfr(of[i]) - om[i], names[i] + " float - mpfr in err")) << k;
      const double d = std::abs(static_cast<double>(Mpfr(of[i]) - om[i]));
      if (d > 0) worst_ratio = std::min(worst_ratio, bn::norm(oe[i].err()) / d);
    }
  }
  std::printf("[ measured ] flight step at 50 points: closest output, bound / |float - mpfr| = %.3g\n",
              worst_ratio);
}

// GIVEN a small box around a hover input
// WHEN Float32Bound encloses the step's float32 error over it
// THEN at 10,000 float points of the box no |float - MPFR| of any output exceeds the bound
// (float - MPFR lies in err), and the bound's tightness is printed
TEST(Float32EnclosureTest, BoundOverHoverBoxHoldsAtSampledPoints) {
  const FlightParams p = MakeParams();
  const FlightStep<double> step_d(p);
  const FlightStep<float> step_f(p);
  const FlightStep<Mpfr> step_m(p);
  const CounterRng rng(13, 4);
  const StepInput<double> centre = HoverInput(step_d, rng, 0, 0.2);
  StepInput<double> lo = centre, hi = centre;
  {
    // half-widths: 1e-3 of each value's magnitude, at least 1e-4 (m, m/s, rad, rad/s); dt,
    // the references and the airspeed exact
    std::vector<double*> lo_p, hi_p;
    VisitInput(lo, [&](const char*, double& x) { lo_p.push_back(&x); });
    VisitInput(hi, [&](const char*, double& x) { hi_p.push_back(&x); });
    std::vector<std::string> names;
    StepInput<double> c = centre;
    VisitInput(c, [&](const char* name, double&) { names.push_back(name); });
    for (std::size_t i = 0; i < lo_p.size(); ++i) {
      const std::string& n = names[i];
      if (n == "dt" || n.rfind("h_d", 0) == 0 || n.rfind("x_d", 0) == 0 || n.rfind("y_d", 0) == 0 ||
          n == "psi_d" || n == "collective_tilt" || n == "airspeed") {
        continue;
      }
      const double w = std::max(1e-4, 1e-3 * std::abs(*lo_p[i]));
      *lo_p[i] = static_cast<double>(static_cast<float>(*lo_p[i] - w));
      *hi_p[i] = static_cast<double>(static_cast<float>(*hi_p[i] + w));
    }
  }
  const Float32BoundResult bound = Float32Bound(p, lo, hi);
  EXPECT_EQ(bound.undecided_fraction, 0.0);
  EXPECT_EQ(bound.hazards, 0u);
  std::printf("[ measured ] hover box: %d evaluations, %d leaves, depth %d\n", bound.boxes_evaluated,
              bound.leaves_decided, bound.deepest);

  std::vector<double> flo, fhi;
  VisitInput(lo, [&](const char*, double& x) { flo.push_back(x); });
  VisitInput(hi, [&](const char*, double& x) { fhi.push_back(x); });
  std::vector<std::string> names;
  std::vector<double> worst(bound.outputs.size(), 0.0);
  int failures = 0;
  constexpr int kSamples = 10000;
  const CounterRng draw(13, 5);
  for (int s = 0; s < kSamples; ++s) {
    StepInput<double> in;
    std::size_t i = 0;
    VisitInput(in, [&](const char*, double& x) {
      x = static_cast<double>(DrawFloat(draw, static_cast<std::uint64_t>(s) * 64 + i / 4, i % 4, flo[i], fhi[i]));
      ++i;
    });
    const auto of = Outputs(step_f(Convert<float>(in, [](double v) { return static_cast<float>(v); })));
    const auto om = Outputs(step_m(Convert<Mpfr>(in, [](double v) { return Mpfr(v); })));
    for (std::size_t j = 0; j < of.size(); ++j) {
      const Mpfr d = Mpfr(of[j]) - om[j];
      const auto ok = In(bound.outputs[j].err, d, bound.outputs[j].name + " float - mpfr in err");
      if (!ok && ++failures <= 5) ADD_FAILURE() << ok.message() << " at sample " << s;
      worst[j] = std::max(worst[j], std::abs(static_cast<double>(d)));
    }
  }
  EXPECT_EQ(failures, 0);
  for (const char* name : {"u1", "Mx", "My", "Mz", "v_phi", "v_theta", "v_psi"}) {
    const Float32OutputBound& o = bound.Output(name);
    std::size_t j = 0;
    while (bound.outputs[j].name != name) ++j;
    const double b = bn::norm(o.err);
    std::printf("[ measured ] %-8s |err| <= %.3e, worst sampled %.3e, ratio %.2f\n", name, b,
                worst[j], worst[j] > 0 ? b / worst[j] : std::numeric_limits<double>::infinity());
    EXPECT_TRUE(std::isfinite(b)) << name;
  }
}

// GIVEN a box that reaches across a branch of the step (|e1| on both sides of the clamp
// fraction of the barrier would do; here a wide attitude box)
// THEN Float32Bound bisects, and what it leaves undecided at its limits is reported
TEST(Float32EnclosureTest, BoundBisectsAndReportsTheUndecidedPart) {
  const FlightParams p = MakeParams();
  const FlightStep<double> step_d(p);
  const StepInput<double> centre = HoverInput(step_d, CounterRng(13, 6), 0, 0.2);
  StepInput<double> lo = centre, hi = centre;
  lo.y[6] -= 0.5;  // roll: +-0.5 rad reaches the attitude limit's clamp and the barrier clamp
  hi.y[6] += 0.5;
  Float32BoundOptions o;
  o.max_depth = 6;
  o.max_boxes = 64;
  const Float32BoundResult r = Float32Bound(p, lo, hi, o);
  EXPECT_GT(r.boxes_evaluated, 1);
  EXPECT_LE(r.boxes_evaluated, o.max_boxes);
  EXPECT_LE(r.deepest, o.max_depth);
  EXPECT_GE(r.undecided_fraction, 0.0);
  EXPECT_LE(r.undecided_fraction, 1.0);
  // a binary tree of E evaluated boxes has (E - 1) / 2 splits and one more leaf
  EXPECT_EQ(r.leaves_decided + r.leaves_undecided, (r.boxes_evaluated - 1) / 2 + 1);
  std::printf("[ measured ] roll box +-0.5 rad: %d evaluations, %d decided leaves, %d undecided "
              "(%.3f of the volume), depth %d\n",
              r.boxes_evaluated, r.leaves_decided, r.leaves_undecided, r.undecided_fraction, r.deepest);
}

// GIVEN a box with lo > hi, and options out of range
// THEN ConfigError names the field
TEST(Float32EnclosureTest, BoundRejectsBadInput) {
  const FlightParams p = MakeParams();
  StepInput<double> lo, hi;
  lo.dt = hi.dt = 0.01;
  lo.y[3] = 1.0;
  try {
    (void)Float32Bound(p, lo, hi);
    ADD_FAILURE() << "no throw";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("x_dot"), std::string::npos) << e.what();
  }
  Float32BoundOptions o;
  o.max_boxes = 0;
  EXPECT_THROW((void)Float32Bound(p, hi, hi, o), ConfigError);
}

}  // namespace
}  // namespace tricert::firmware
