/// @file
/// Tests of firmware/fixed_point.h (issue 13; doc 05 "Number types"): saturation and its
/// counting, the rounding of each mode at ties, division by zero, exact conversions, every
/// math function against MPFR within its stated bound (FixedMathErrorBound), and the
/// cross-check against Debian's libfixmath for Q16.16.

#include "firmware/fixed_point.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "common/mpfr_scalar.h"

#if defined(TRICERT_HAVE_LIBFIXMATH)
#include <fix16.h>
#endif

namespace tricert::firmware {
namespace {

using Mp = ::tricert::Mpfr;
constexpr std::int32_t kMax = std::numeric_limits<std::int32_t>::max();
constexpr std::int32_t kMin = std::numeric_limits<std::int32_t>::min();

/// Resets this thread's counters and returns the events counted since, on demand.
struct EventProbe {
  EventProbe() { FixedEventCounters().Reset(); }
  const FixedEvents& operator()() const { return FixedEventCounters(); }
};

// --- saturation -------------------------------------------------------------------------

TEST(FixedSaturationTest, EveryOperationSaturatesAtBothEndsAndCounts) {
  // GIVEN Q15.16 values at the ends of the range
  // WHEN an operation's exact result lies beyond the range
  // THEN it is the nearest end (not a wrapped value) and one overflow event is counted
  const Q16 max = Q16::Max(), low = Q16::Lowest(), one(1), two(2);
  const std::vector<std::pair<std::string, std::function<Q16()>>> high = {
      {"max + 1", [&] { return max + one; }},         {"1 - lowest", [&] { return one - low; }},
      {"max * 2", [&] { return max * two; }},         {"lowest * lowest", [&] { return low * low; }},
      {"max / 0.5", [&] { return max / Q16(0.5); }},  {"-lowest", [&] { return -low; }},
      {"Q16(40000.0)", [] { return Q16(40000.0); }},  {"Q16(1e300)", [] { return Q16(1e300); }},
      {"Q16(40000)", [] { return Q16(40000); }},      {"Q16(~0ull)", [] { return Q16(~0ull); }},
      {"Q16(inf)", [] { return Q16(std::numeric_limits<double>::infinity()); }},
      {"exp(11)", [] { return exp(Q16(11)); }},
      {"tan just below pi/2", [] { return tan(Q16::FromRaw(102943)); }},  // tan = 1.5e5
  };
  for (const auto& [what, op] : high) {
    EventProbe events;
    EXPECT_EQ(op().raw(), kMax) << what;
    EXPECT_EQ(events().overflow, 1u) << what;
  }
  const std::vector<std::pair<std::string, std::function<Q16()>>> below = {
      {"lowest - 1", [&] { return low - one; }},      {"lowest + lowest", [&] { return low + low; }},
      {"max * -2", [&] { return max * Q16(-2); }},     {"lowest / 0.25", [&] { return low / Q16(0.25); }},
      {"Q16(-32768.75)", [] { return Q16(-32768.75); }},
      {"Q16(-40000)", [] { return Q16(-40000); }},
      {"tan just above pi/2", [] { return tan(Q16::FromRaw(102944)); }},  // tan = -2.2e5
      {"Q16(-inf)", [] { return Q16(-std::numeric_limits<double>::infinity()); }},
  };
  for (const auto& [what, op] : below) {
    EventProbe events;
    EXPECT_EQ(op().raw(), kMin) << what;
    EXPECT_EQ(events().overflow, 1u) << what;
  }
  // The ends themselves are values, not events.
  EventProbe events;
  EXPECT_EQ(Q16(32767.99998474121).raw(), kMax);
  EXPECT_EQ(Q16(-32768.0).raw(), kMin);
  EXPECT_EQ((max - Q16()).raw(), kMax);
  EXPECT_EQ((low + Q16()).raw(), kMin);
  EXPECT_EQ((-max).raw(), -kMax);
  EXPECT_EQ(events().Total(), 0u);
}

TEST(FixedSaturationTest, CountersArePerThread) {
  EventProbe events;
  (void)(Q16::Max() + Q16(1));
  std::uint64_t other = 99;
  std::thread t([&] {
    (void)(Q16(1) / Q16());
    other = FixedEventCounters().Total();
  });
  t.join();
  EXPECT_EQ(other, 1u);
  EXPECT_EQ(events().overflow, 1u);
  EXPECT_EQ(events().division_by_zero, 0u);
}

// --- rounding ---------------------------------------------------------------------------

TEST(FixedRoundingTest, EachModeAtTies) {
  // GIVEN results exactly half an LSB from two neighbours (+-0.5 LSB, +-1.5 LSB)
  // THEN kNearest goes toward +inf (add half, shift) and kTruncate toward -inf
  using N = Fixed<16, FixedRounding::kNearest>;
  using T = Fixed<16, FixedRounding::kTruncate>;
  constexpr double lsb = 1.0 / 65536;
  const double ties[] = {0.5, -0.5, 1.5, -1.5, 2.5, -2.5};
  const std::int32_t nearest[] = {1, 0, 2, -1, 3, -2};
  const std::int32_t truncate[] = {0, -1, 1, -2, 2, -3};
  for (int i = 0; i < 6; ++i) {
    const double v = ties[i] * lsb;
    EXPECT_EQ(N(v).raw(), nearest[i]) << "from double " << ties[i];
    EXPECT_EQ(T(v).raw(), truncate[i]) << "from double " << ties[i];
    // The product (2 ties[i] LSB) * 0.5 and the quotient (2 ties[i] LSB) / 2 are the tie.
    const auto twice = static_cast<std::int32_t>(2 * ties[i]);
    EXPECT_EQ((N::FromRaw(twice) * N(0.5)).raw(), nearest[i]) << "product " << ties[i];
    EXPECT_EQ((T::FromRaw(twice) * T(0.5)).raw(), truncate[i]) << "product " << ties[i];
    EXPECT_EQ((N::FromRaw(twice) / N(2)).raw(), nearest[i]) << "quotient " << ties[i];
    EXPECT_EQ((T::FromRaw(twice) / T(2)).raw(), truncate[i]) << "quotient " << ties[i];
    EXPECT_EQ((N::FromRaw(-twice) / N(-2)).raw(), nearest[i]) << "quotient by -2 " << ties[i];
    EXPECT_EQ((T::FromRaw(-twice) / T(-2)).raw(), truncate[i]) << "quotient by -2 " << ties[i];
  }
  // Off ties: to nearest, and truncation is floor for both signs.
  EXPECT_EQ(N(0.49 * lsb).raw(), 0);
  EXPECT_EQ(N(-0.51 * lsb).raw(), -1);
  EXPECT_EQ(T(0.99 * lsb).raw(), 0);
  EXPECT_EQ(T(-0.01 * lsb).raw(), -1);
  EXPECT_EQ((N(1) / N(3)).raw(), 21845);   // 65536/3 = 21845.33
  EXPECT_EQ((N(2) / N(3)).raw(), 43691);   // 43690.67
  EXPECT_EQ((T(2) / T(3)).raw(), 43690);
  EXPECT_EQ((T(-2) / T(3)).raw(), -43691);
}

// --- division by zero -------------------------------------------------------------------

TEST(FixedDivisionTest, ByZeroSaturatesAndCounts) {
  EventProbe events;
  EXPECT_EQ((Q16(3) / Q16()).raw(), kMax);
  EXPECT_EQ((Q16(-3) / Q16()).raw(), kMin);
  EXPECT_EQ((Q16() / Q16()).raw(), 0);
  EXPECT_EQ(events().division_by_zero, 3u);
  EXPECT_EQ(events().overflow, 0u);
}

// --- conversions ------------------------------------------------------------------------

template <typename Fx>
class FixedConversionTest : public ::testing::Test {};
using ConversionTypes = ::testing::Types<Fixed<1>, Fixed<16>, Fixed<30>, Fixed<16, FixedRounding::kTruncate>>;
TYPED_TEST_SUITE(FixedConversionTest, ConversionTypes);

TYPED_TEST(FixedConversionTest, RoundTripsAreExact) {
  // GIVEN random raw words and the ends
  // THEN raw -> double -> Fixed is the identity, double(x) is raw 2^-F exactly, float(x) is
  // that value rounded once, and int n -> Fixed -> double is n
  using Fx = TypeParam;
  std::mt19937_64 rng(13);
  EventProbe events;
  for (int i = 0; i < 20000; ++i) {
    const auto raw = static_cast<std::int32_t>(i < 2 ? (i == 0 ? kMax : kMin) : static_cast<std::int32_t>(rng()));
    const Fx x = Fx::FromRaw(raw);
    const double d = static_cast<double>(x);
    ASSERT_EQ(d, std::ldexp(static_cast<double>(raw), -Fx::kFractionBits));
    ASSERT_EQ(Fx(d).raw(), raw) << d;
    ASSERT_EQ(static_cast<float>(x), static_cast<float>(d));
  }
  const std::int64_t limit = std::int64_t{1} << (31 - Fx::kFractionBits);
  for (std::int64_t n : {std::int64_t{0}, std::int64_t{1}, std::int64_t{-1}, limit - 1, -limit}) {
    EXPECT_EQ(static_cast<double>(Fx(n)), static_cast<double>(n)) << n;
  }
  EXPECT_EQ(events().Total(), 0u);
  EXPECT_EQ(Fx(std::numeric_limits<double>::quiet_NaN()).raw(), 0);
  EXPECT_EQ(events().domain, 1u);
}

TEST(FixedMulQ62Test, HostAndPortableProductsAgreeBitForBit) {
  // GIVEN random Q.62 operands (|a| < 2, |b| < 1/2 as the polynomials use them, and edges)
  // THEN the host's 128-bit product and the 32-bit-halves product the Cortex-M uses agree
  std::mt19937_64 rng(62);
  for (int i = 0; i < 100000; ++i) {
    const auto a = static_cast<std::int64_t>(rng()) >> static_cast<int>(1 + rng() % 40);
    const auto b = static_cast<std::int64_t>(rng()) >> static_cast<int>(2 + rng() % 40);
    ASSERT_EQ(fixed_detail::MulQ62(a, b), fixed_detail::MulQ62Portable(a, b)) << a << " " << b;
  }
  const std::int64_t half = std::int64_t{1} << 61, one = std::int64_t{1} << 62;
  for (std::int64_t a : {std::int64_t{0}, std::int64_t{1}, std::int64_t{-1}, half, -half, one, -one, one + 1}) {
    for (std::int64_t b : {std::int64_t{1}, std::int64_t{-1}, std::int64_t{3}, half, -half, half + 1}) {
      EXPECT_EQ(fixed_detail::MulQ62(a, b), fixed_detail::MulQ62Portable(a, b)) << a << " " << b;
    }
  }
}

// --- math against MPFR --------------------------------------------------------------------

/// What one function did over the sampled points.
struct MathStats {
  double worst_lsb = 0;      // the largest |computed - exact| [LSB] in range
  double worst_ratio = 0;    // the largest error / bound
  int in_range = 0, saturated = 0;
};

/// Checks computed against exact (MPFR) within b; an exact value beyond the range must give
/// the end it lies beyond and count an overflow event (`overflowed`).
template <typename Fx>
void CheckPoint(const char* name, const FixedErrorBound& b, Fx computed, const Mp& exact, bool overflowed,
                const std::string& where, MathStats* stats) {
  const int f = Fx::kFractionBits;
  const Mp scaled = ldexp(exact, f);
  if (scaled >= Mp(2147483648.0) || scaled < Mp(-2147483649.0)) {
    ++stats->saturated;
    EXPECT_EQ(computed.raw(), scaled > 0 ? kMax : kMin) << name << where;
    EXPECT_TRUE(overflowed) << name << where << ": a saturated result not counted";
    return;
  }
  ++stats->in_range;
  const double err_lsb = static_cast<double>(abs(Mp(computed.raw()) - scaled));
  const double bound_lsb = b.abs_lsb + b.rel * std::abs(static_cast<double>(scaled));
  stats->worst_lsb = std::max(stats->worst_lsb, err_lsb);
  stats->worst_ratio = std::max(stats->worst_ratio, err_lsb / bound_lsb);
  EXPECT_LE(err_lsb, bound_lsb) << name << where << ": computed " << static_cast<double>(computed)
                                << " exact " << static_cast<double>(exact);
}

/// Random raw words over the whole range: half uniform, half log-uniform in magnitude (so
/// that small arguments are sampled too), plus the given edge words.
std::vector<std::int32_t> Sample(std::mt19937_64& rng, int n, std::vector<std::int64_t> edges) {
  std::vector<std::int32_t> out;
  for (std::int64_t e : edges) {
    if (e >= kMin && e <= kMax) out.push_back(static_cast<std::int32_t>(e));
  }
  for (int i = 0; i < n; ++i) {
    const auto w = static_cast<std::uint32_t>(rng());
    const int shift = static_cast<int>(rng() % 32);
    out.push_back(i % 2 == 0 ? static_cast<std::int32_t>(w) : static_cast<std::int32_t>(w) >> shift);
  }
  return out;
}

template <typename Fx>
class FixedMathTest : public ::testing::Test {};
using MathTypes = ::testing::Types<Fixed<16>, Fixed<16, FixedRounding::kTruncate>, Fixed<30>, Fixed<8>>;
TYPED_TEST_SUITE(FixedMathTest, MathTypes);

TYPED_TEST(FixedMathTest, EveryFunctionWithinItsBoundAgainstMpfr) {
  // GIVEN >= 10,000 random arguments over each function's whole domain plus edge points
  // (0, +-1 LSB, the ends, +-1, multiples of pi/2 and their neighbours)
  // WHEN each function runs in Q.F and in MPFR (168 bits) on the same exact argument
  // THEN |error| <= abs_lsb + rel |exact| of FixedMathErrorBound<F, R>, and a result beyond
  // the range saturates and is counted
  using Fx = TypeParam;
  constexpr int f = Fx::kFractionBits;
  using Bound = FixedMathErrorBound<f, Fx::kRounding>;
  constexpr std::int64_t one = std::int64_t{1} << f;
  std::vector<std::int64_t> edges = {0, 1, -1, kMax, kMin, one, -one, one - 1, -one + 1, 2 * one};
  for (int k = -40; k <= 40; ++k) {
    const auto c = static_cast<std::int64_t>(std::llround(std::ldexp(k * std::numbers::pi / 2, f)));
    for (int d = -2; d <= 2; ++d) edges.push_back(c + d);
  }
  std::mt19937_64 rng(1300 + f);
  const int n = 12000;
  const std::string tag = " (F = " + std::to_string(f) + ")";
  const auto run = [&](const char* name, const FixedErrorBound& b, const std::vector<std::int32_t>& xs,
                       const std::function<Fx(Fx)>& fx, const std::function<Mp(const Mp&)>& mp) {
    MathStats stats;
    for (std::int32_t raw : xs) {
      const Fx x = Fx::FromRaw(raw);
      EventProbe events;
      const Fx y = fx(x);
      CheckPoint(name, b, y, mp(Mp(static_cast<double>(x))), events().overflow == 1,
                 " at x = " + std::to_string(static_cast<double>(x)) + tag, &stats);
      EXPECT_EQ(events().domain + events().division_by_zero, 0u) << name << " at raw " << raw;
    }
    std::printf("%-5s F=%2d %s: %d points in range, %d saturated, worst %.6f LSB (bound %.6f + %.3g |y|)\n",
                name, f, Fx::kRounding == FixedRounding::kNearest ? "nearest " : "truncate", stats.in_range,
                stats.saturated, stats.worst_lsb, b.abs_lsb, b.rel);
    EXPECT_GE(stats.in_range, n / 4) << name;
  };
  const auto all = Sample(rng, n, edges);
  run("sin", Bound::kSin, all, [](Fx x) { return sin(x); }, [](const Mp& x) { return sin(x); });
  run("cos", Bound::kCos, all, [](Fx x) { return cos(x); }, [](const Mp& x) { return cos(x); });
  run("tan", Bound::kTan, all, [](Fx x) { return tan(x); }, [](const Mp& x) { return tan(x); });
  run("atan", Bound::kAtan, all, [](Fx x) { return atan(x); }, [](const Mp& x) { return atan(x); });
  run("exp", Bound::kExp, all, [](Fx x) { return exp(x); }, [](const Mp& x) { return exp(x); });
  std::vector<std::int32_t> nonneg, unit;
  for (std::int32_t r : all) {
    if (r >= 0) nonneg.push_back(r);
    else if (r != kMin) nonneg.push_back(-r);
    unit.push_back(static_cast<std::int32_t>(r % (one + 1)));
  }
  run("sqrt", Bound::kSqrt, nonneg, [](Fx x) { return sqrt(x); }, [](const Mp& x) { return sqrt(x); });
  run("asin", Bound::kAsin, unit, [](Fx x) { return asin(x); }, [](const Mp& x) { return asin(x); });

  // atan2 over pairs, with the axes and the diagonals.
  MathStats stats;
  const auto ys = Sample(rng, n, edges);
  for (std::size_t i = 0; i < ys.size(); ++i) {
    const std::int32_t xr = i < 8 ? std::int32_t{0} : all[(i * 7919) % all.size()];
    const std::int32_t yr = i < 4 ? std::int32_t{0} : (i < 12 ? xr : ys[i]);
    const Fx y = Fx::FromRaw(yr), x = Fx::FromRaw(i < 8 ? static_cast<std::int32_t>((i % 2) ? -one : one) : xr);
    EventProbe events;
    const Fx a = atan2(y, x);
    CheckPoint("atan2", Bound::kAtan2, a, atan2(Mp(static_cast<double>(y)), Mp(static_cast<double>(x))),
               events().overflow == 1, " at (" + std::to_string(static_cast<double>(y)) + ", " +
               std::to_string(static_cast<double>(x)) + ")" + tag, &stats);
  }
  std::printf("atan2 F=%2d: %d points in range, %d saturated, worst %.6f LSB (bound %.6f)\n", f,
              stats.in_range, stats.saturated, stats.worst_lsb, Bound::kAtan2.abs_lsb);
  EXPECT_EQ(atan2(Fx(), Fx()).raw(), 0);
}

TEST(FixedMathDomainTest, DomainErrorsAreCountedAndGiveTheStatedValue) {
  EventProbe events;
  EXPECT_EQ(sqrt(Q16(-1)).raw(), 0);
  EXPECT_EQ(asin(Q16(1.5)).raw(), asin(Q16(1)).raw());
  EXPECT_EQ(asin(Q16(-2)).raw(), asin(Q16(-1)).raw());
  EXPECT_EQ(events().domain, 3u);
  EXPECT_EQ(events().overflow, 0u);
  // asin(+-1) = +-pi/2 to nearest (102943.7 LSB), exp of a very negative x is 0: no events.
  EXPECT_EQ(asin(Q16(1)).raw(), 102944);
  EXPECT_EQ(asin(Q16(-1)).raw(), -102944);
  EXPECT_EQ(exp(Q16(-40)).raw(), 0);
  EXPECT_EQ(events().Total(), 3u);
}

// --- libfixmath cross-check (Q16.16) -------------------------------------------------------

#if defined(TRICERT_HAVE_LIBFIXMATH)
TEST(FixedLibfixmathTest, Q16WithinItsBoundAndNotWorseThanLibfixmath) {
  // GIVEN random Q16.16 arguments (uniform raw words and log-uniform magnitudes)
  // WHEN + - * / sqrt sin cos tan atan2 run in Q16 and in libfixmath's fix16_*, both
  // against MPFR, at the points where the exact result is in range and libfixmath did not
  // report an overflow (fix16_overflow)
  // THEN ours is within its bound and its worst error is at most libfixmath's + 1 LSB;
  // libfixmath's measured errors are printed (the reference, doc 05)
  using Bound = FixedMathErrorBound<16>;
  std::mt19937_64 rng(16);
  const auto a = Sample(rng, 30000, {0, 1, -1, 65536, -65536, kMax, kMin + 1});
  const auto b = Sample(rng, 30000, {1, -1, 65536, 3, kMax, kMin + 1, 0});
  struct Op {
    const char* name;
    FixedErrorBound bound;
    std::function<Q16(Q16, Q16)> ours;
    std::function<fix16_t(fix16_t, fix16_t)> theirs;
    std::function<Mp(const Mp&, const Mp&)> exact;
    bool (*valid)(double, double);
    // Where libfixmath is accurate (its own argument reduction loses accuracy beyond
    // |x| ~ pi for sin/cos, near the poles for tan, and its atan2 overflows internally for
    // large operands): the not-worse-than comparison is made there.
    bool (*accurate)(double, double);
  };
  const auto any = +[](double, double) { return true; };
  const auto turn = +[](double x, double) { return std::abs(x) <= std::numbers::pi; };
  const FixedErrorBound half{0.5, 0.0};
  const std::vector<Op> ops = {
      {"+", half, [](Q16 x, Q16 y) { return x + y; }, fix16_add, [](const Mp& x, const Mp& y) { return x + y; }, any, any},
      {"-", half, [](Q16 x, Q16 y) { return x - y; }, fix16_sub, [](const Mp& x, const Mp& y) { return x - y; }, any, any},
      {"*", half, [](Q16 x, Q16 y) { return x * y; }, fix16_mul, [](const Mp& x, const Mp& y) { return x * y; }, any, any},
      {"/", half, [](Q16 x, Q16 y) { return x / y; }, fix16_div, [](const Mp& x, const Mp& y) { return x / y; },
       +[](double, double y) { return y != 0; }, any},
      {"sqrt", Bound::kSqrt, [](Q16 x, Q16) { return sqrt(x); }, [](fix16_t x, fix16_t) { return fix16_sqrt(x); },
       [](const Mp& x, const Mp&) { return sqrt(x); }, +[](double x, double) { return x >= 0; }, any},
      {"sin", Bound::kSin, [](Q16 x, Q16) { return sin(x); }, [](fix16_t x, fix16_t) { return fix16_sin(x); },
       [](const Mp& x, const Mp&) { return sin(x); }, any, turn},
      {"cos", Bound::kCos, [](Q16 x, Q16) { return cos(x); }, [](fix16_t x, fix16_t) { return fix16_cos(x); },
       [](const Mp& x, const Mp&) { return cos(x); }, any, turn},
      {"tan", Bound::kTan, [](Q16 x, Q16) { return tan(x); }, [](fix16_t x, fix16_t) { return fix16_tan(x); },
       [](const Mp& x, const Mp&) { return tan(x); }, any,
       +[](double x, double) { return std::abs(x) <= 1.4; }},
      {"atan2", Bound::kAtan2, [](Q16 x, Q16 y) { return atan2(x, y); }, fix16_atan2,
       [](const Mp& x, const Mp& y) { return atan2(x, y); }, any,
       +[](double x, double y) { return std::abs(x) <= 100 && std::abs(y) <= 100; }},
  };
  for (const Op& op : ops) {
    double ours_worst = 0, theirs_worst = 0, theirs_sum = 0;
    double ours_acc = 0, theirs_acc = 0;
    int points = 0, acc_points = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      // sin/cos/tan/sqrt use one argument; the binary ones the pair.
      const Q16 x = Q16::FromRaw(a[i]), y = Q16::FromRaw(b[i]);
      const double xd = static_cast<double>(x), yd = static_cast<double>(y);
      if (!op.valid(xd, yd)) continue;
      const Mp exact = ldexp(op.exact(Mp(xd), Mp(yd)), 16);
      if (exact >= Mp(2147483647.0) || exact <= Mp(-2147483647.0)) continue;
      const fix16_t t = op.theirs(a[i], b[i]);
      if (t == fix16_overflow) continue;
      const double e_ours = static_cast<double>(abs(Mp(op.ours(x, y).raw()) - exact));
      const double e_theirs = static_cast<double>(abs(Mp(t) - exact));
      const double bound = op.bound.abs_lsb + op.bound.rel * std::abs(static_cast<double>(exact));
      EXPECT_LE(e_ours, bound) << op.name << " at (" << xd << ", " << yd << ")";
      ours_worst = std::max(ours_worst, e_ours);
      theirs_worst = std::max(theirs_worst, e_theirs);
      theirs_sum += e_theirs;
      ++points;
      if (op.accurate(xd, yd)) {
        ours_acc = std::max(ours_acc, e_ours);
        theirs_acc = std::max(theirs_acc, e_theirs);
        ++acc_points;
      }
    }
    std::printf("%-5s %5d points: Q16 worst %.4f LSB; libfixmath worst %.4f LSB, mean %.4f LSB; "
                "where libfixmath is accurate (%d points): Q16 %.4f, libfixmath %.4f LSB\n",
                op.name, points, ours_worst, theirs_worst, theirs_sum / points, acc_points, ours_acc,
                theirs_acc);
    EXPECT_GE(points, 10000) << op.name;
    EXPECT_GE(acc_points, 2000) << op.name;
    EXPECT_LE(ours_acc, theirs_acc + 1.0) << op.name;
  }
}
#endif

}  // namespace
}  // namespace tricert::firmware
