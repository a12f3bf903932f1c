// Tests of common/rng.h: counter-based streams (doc 04: a draw depends only on
// (seed, stream, index)).

#include "common/rng.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <vector>

#include "tests/common/compare.h"

namespace tricert {
namespace {

using ::tricert::testing::CompareNear;

TEST(Philox4x32Test, MatchesRandom123KnownAnswers) {
  // GIVEN the three "philox4x32 10" lines of Random123's tests/kat_vectors (D. E. Shaw
  // Research; columns: counter[4], key[2], expected[4]; the same lines are reproduced by
  // independent implementations): zeros, all ones, and the digits of pi
  struct Kat {
    std::array<std::uint32_t, 4> ctr;
    std::array<std::uint32_t, 2> key;
    std::array<std::uint32_t, 4> expected;
  };
  const Kat kats[] = {
      {{0, 0, 0, 0}, {0, 0}, {0x6627e8d5, 0xe169c58d, 0xbc57ac4c, 0x9b00dbd8}},
      {{0xffffffff, 0xffffffff, 0xffffffff, 0xffffffff}, {0xffffffff, 0xffffffff},
       {0x408f276d, 0x41c83b0e, 0xa20bc7c6, 0x6d5451fd}},
      {{0x243f6a88, 0x85a308d3, 0x13198a2e, 0x03707344}, {0xa4093822, 0x299f31d0},
       {0xd16cfe09, 0x94fdcceb, 0x5001e420, 0x24126ea1}},
  };
  for (const Kat& kat : kats) {
    // WHEN the 10-round block function is applied
    const r123::Philox4x32::ctr_type c = {{kat.ctr[0], kat.ctr[1], kat.ctr[2], kat.ctr[3]}};
    const r123::Philox4x32::key_type k = {{kat.key[0], kat.key[1]}};
    const auto out = Philox4x32_10(c, k);
    // THEN every output word is the published one
    for (int i = 0; i < 4; ++i) EXPECT_EQ(out.v[i], kat.expected[i]) << "word " << i << " of counter " << kat.ctr[0];
  }
}

TEST(CounterRngTest, BitsAreTheDocumentedPhiloxBlock) {
  // GIVEN a seed and a stream with bits in both 32-bit halves
  const std::uint64_t seed = 0x0123456789abcdefULL, stream = 0xfedcba9876543210ULL;
  const CounterRng rng(seed, stream);
  for (const std::uint64_t k : {std::uint64_t{0}, std::uint64_t{1}, std::uint64_t{0x1234567890ULL},
                                CounterRng::kMaxDraws - 1}) {
    for (std::uint64_t j = 0; j < 4; ++j) {
      // WHEN draw (k, j) is taken
      // THEN it is words 0 and 1 of Philox4x32-10 at key (seed lo, seed hi) and counter
      // (k lo, k hi + j 2^30, stream lo, stream hi), as rng.h states (the layout is the
      // reproducibility contract of every campaign)
      const r123::Philox4x32::ctr_type c = {{static_cast<std::uint32_t>(k),
                                             static_cast<std::uint32_t>((k >> 32) + (j << 30)), 0x76543210u,
                                             0xfedcba98u}};
      const auto out = Philox4x32_10(c, {{0x89abcdefu, 0x01234567u}});
      EXPECT_EQ(rng.Bits(k, j), (std::uint64_t{out.v[1]} << 32) | out.v[0]) << "k " << k << " j " << j;
    }
  }
}

TEST(SplitMix64Test, MatchesPublishedReferenceOutput) {
  // GIVEN the reference splitmix64.c of Vigna (state += golden gamma, then the mix)
  // WHEN the state starts at 0
  // THEN the first outputs are the published ones (this pins the bits of every stream)
  EXPECT_EQ(SplitMix64(0), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(SplitMix64(0x9E3779B97F4A7C15ULL), 0x6E789E6AA1B965F4ULL);
  EXPECT_EQ(SplitMix64(2 * 0x9E3779B97F4A7C15ULL), 0x06C45D188009454FULL);
}

TEST(CounterRngTest, SameSeedStreamAndIndexGiveSameBits) {
  // GIVEN two generators built independently from the same (seed, stream)
  const CounterRng a(20260214, 3);
  const CounterRng b(20260214, 3);
  // WHEN draw k is asked for in opposite orders
  std::vector<std::uint64_t> forward, backward(1000);
  for (std::uint64_t k = 0; k < 1000; ++k) forward.push_back(a.Bits(k, k % 4));
  for (std::uint64_t k = 1000; k-- > 0;) backward[k] = b.Bits(k, k % 4);
  // THEN every draw is bit-identical (no hidden state, no order dependence)
  EXPECT_EQ(forward, backward);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a.Normal(77)), std::bit_cast<std::uint64_t>(b.Normal(77)));
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a.Uniform(5, 2)),
            std::bit_cast<std::uint64_t>(b.Uniform(5, 2)));
}

TEST(CounterRngTest, DifferentStreamsSeedsAndSubDrawsDiffer) {
  // GIVEN 64 streams of one seed, 64 seeds of one stream, and the 4 sub-draws of a draw
  std::set<std::uint64_t> seen;
  int draws = 0;
  for (std::uint64_t s = 0; s < 64; ++s) {
    for (std::uint64_t k = 0; k < 16; ++k) {
      seen.insert(CounterRng(1, s).Bits(k));
      seen.insert(CounterRng(s + 100, 0).Bits(k));
      draws += 2;
    }
  }
  for (std::uint64_t j = 0; j < 4; ++j) {
    seen.insert(CounterRng(1, 0).Bits(999, j));
    ++draws;
  }
  // THEN no two of those 64-bit draws coincide (a collision among ~2000 draws has
  // probability ~2000^2 / 2^65, about 1e-13, for a good generator)
  EXPECT_EQ(static_cast<int>(seen.size()), draws);

  // AND two neighbouring streams are uncorrelated bit for bit: over 4096 draws x 64 bits the
  // number of equal bits is Binomial(262144, 1/2), mean 131072, sd 256; allow 5 sd.
  const CounterRng s0(7, 0), s1(7, 1);
  long equal_bits = 0;
  for (std::uint64_t k = 0; k < 4096; ++k) {
    equal_bits += 64 - std::popcount(s0.Bits(k) ^ s1.Bits(k));
  }
  EXPECT_TRUE(CompareNear(static_cast<double>(equal_bits), 131072.0, 0.0, 5 * 256.0));
}

TEST(CounterRngTest, UniformStaysStrictlyInsideTheUnitInterval) {
  // GIVEN the lowest and the highest bit patterns
  const double lo = ToOpenUnit(0);
  const double hi = ToOpenUnit(~std::uint64_t{0});
  // WHEN mapped to (0, 1)
  // THEN neither end is reached (Normal takes log(u1); a caller's log(1 - u) must be
  // finite too), and the extremes are symmetric cell centres: lo == 1 - hi exactly
  EXPECT_GT(lo, 0.0);
  EXPECT_LT(hi, 1.0);
  EXPECT_EQ(lo, 1.0 - hi);
  EXPECT_TRUE(std::isfinite(std::log(lo)));
  EXPECT_TRUE(std::isfinite(std::log1p(-hi)));
  // AND the map is monotone in the bits
  EXPECT_LT(ToOpenUnit(std::uint64_t{1} << 62), ToOpenUnit(std::uint64_t{1} << 63));
  EXPECT_LT(ToOpenUnit(std::uint64_t{1} << 63), hi);
}

TEST(CounterRngTest, NormalHasUnitMomentsWithinSamplingError) {
  // GIVEN 200000 standard normal draws of one stream
  constexpr int kN = 200000;
  const CounterRng rng(12345, 9);
  double sum = 0.0, sum_sq = 0.0, sum_4 = 0.0;
  int within_one_sd = 0;
  for (int k = 0; k < kN; ++k) {
    const double z = rng.Normal(static_cast<std::uint64_t>(k));
    ASSERT_TRUE(std::isfinite(z)) << "draw " << k;
    sum += z;
    sum_sq += z * z;
    sum_4 += z * z * z * z;
    within_one_sd += std::abs(z) < 1.0;
  }
  // WHEN the sample mean, standard deviation, fourth moment and 1-sd mass are formed
  const double mean = sum / kN;
  const double var = sum_sq / kN - mean * mean;
  const double std_dev = std::sqrt(var);
  const double m4 = sum_4 / kN;
  const double p1 = static_cast<double>(within_one_sd) / kN;
  // THEN each is within 5 standard errors of its exact value:
  //   mean: sd 1/sqrt(N); std: sd ~ 1/sqrt(2N) (var(s^2) = 2/N for a normal);
  //   E z^4 = 3 with sd sqrt((E z^8 - 9)/N) = sqrt(96/N);
  //   P(|z| < 1) = erf(1/sqrt 2) = 0.682689..., sd sqrt(p (1 - p) / N).
  const double n = kN;
  EXPECT_TRUE(CompareNear(mean, 0.0, 0.0, 5.0 / std::sqrt(n)));
  EXPECT_TRUE(CompareNear(std_dev, 1.0, 0.0, 5.0 / std::sqrt(2.0 * n)));
  EXPECT_TRUE(CompareNear(m4, 3.0, 0.0, 5.0 * std::sqrt(96.0 / n)));
  const double p_exact = std::erf(1.0 / std::sqrt(2.0));
  EXPECT_TRUE(CompareNear(p1, p_exact, 0.0, 5.0 * std::sqrt(p_exact * (1 - p_exact) / n)));
}

/// The distance in units in the last place between two finite doubles (0 when equal).
std::uint64_t UlpDistance(double a, double b) {
  if (a == b) return 0;
  const auto key = [](double x) {  // monotone map of the doubles onto the integers
    const auto i = std::bit_cast<std::int64_t>(x);
    return i < 0 ? std::numeric_limits<std::int64_t>::min() - i : i;
  };
  const std::int64_t ka = key(a), kb = key(b);
  return ka > kb ? static_cast<std::uint64_t>(ka) - static_cast<std::uint64_t>(kb)
                 : static_cast<std::uint64_t>(kb) - static_cast<std::uint64_t>(ka);
}

TEST(LogIeeeTest, WithinOneUlpOfStdLogOverTheWholeRange) {
  // GIVEN x over every binade of the doubles (subnormal to the largest, 64 mantissas each),
  // x densely around 1 (where log x -> 0), and x at fdlibm's branch points (the 2^-20 band
  // around 1, the half-square band [1.38, 1.42] and the reduction threshold near sqrt 2)
  std::vector<double> xs;
  const CounterRng rng(2026, 77);
  std::uint64_t draw = 0;
  for (int e = -1074; e <= 1023; ++e) {
    for (int i = 0; i < 64; ++i) xs.push_back(std::ldexp(1.0 + rng.Uniform(draw++), e));
  }
  for (int i = -20000; i <= 20000; ++i) {
    xs.push_back(1.0 + i * 0x1p-45);
    xs.push_back(1.0 + i * 0x1p-25);
    xs.push_back(1.0 + i * 0x1p-15);
  }
  for (double c : {1.0 + 0x1p-20, 1.0 - 0x1p-21, 1.38, 1.0 + 0x6147a * 0x1p-20, 1.0 + 0x6b851 * 0x1p-20, 1.42,
                   1.0 + 0x6a09c * 0x1p-20, std::sqrt(2.0), std::sqrt(0.5)}) {
    double x = c;
    for (int i = 0; i < 200; ++i) x = std::nextafter(x, 0.0);
    for (int i = 0; i < 400; ++i, x = std::nextafter(x, 2.0)) xs.push_back(x);
  }
  xs.push_back(std::numeric_limits<double>::denorm_min());
  xs.push_back(std::numeric_limits<double>::max());
  // WHEN LogIeee and the platform's std::log are compared
  std::uint64_t worst = 0;
  double worst_x = 0;
  for (double x : xs) {
    const std::uint64_t d = UlpDistance(LogIeee(x), std::log(x));
    if (d > worst) {
      worst = d;
      worst_x = x;
    }
  }
  // THEN they differ by at most 1 ulp everywhere (fdlibm's bound is < 1 ulp from the exact
  // value; glibc's log is correctly rounded in all but rare cases)
  EXPECT_LE(worst, 1u) << "at x = " << worst_x << " of " << xs.size() << " points";
  // AND the special values are IEEE's
  EXPECT_EQ(LogIeee(1.0), 0.0);
  EXPECT_EQ(LogIeee(0.0), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(LogIeee(std::numeric_limits<double>::infinity()), std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(LogIeee(-1.0)));
  EXPECT_TRUE(std::isnan(LogIeee(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_EQ(LogIeee(2.0), 0.6931471805599453);  // ln 2 rounded to nearest
}

TEST(NormalQuantileTest, MatchesBoostMathQuantileTo1e15Relative) {
  // GIVEN p over the whole range a draw can take: both extreme cells of ToOpenUnit, a
  // geometric sweep from 2^-53 to 1/2 and its mirror 1 - p, a uniform grid, and both sides
  // of AS241's region boundaries (|q| = 0.425, r = 5)
  std::vector<double> ps = {ToOpenUnit(0), ToOpenUnit(~std::uint64_t{0}), 0.075, 0.925,
                            std::nextafter(0.075, 0.0), std::nextafter(0.925, 1.0)};
  for (double lg = -53.0; lg < -1.0; lg += 1.0 / 64) {
    ps.push_back(std::exp2(lg));
    ps.push_back(1.0 - std::exp2(lg));
  }
  for (int i = 1; i < 4096; ++i) ps.push_back(i / 4096.0 + 1.0 / 8192);
  const double p5 = std::exp(-25.0);  // r = sqrt(-log p) = 5
  for (double p : {p5 * 0.999999, p5 * 1.000001}) ps.push_back(p);
  // WHEN NormalQuantile is compared with Boost.Math's quantile in long double (64-bit
  // mantissa: its own error is far below double's)
  const boost::math::normal_distribution<long double> normal;
  double worst = 0, worst_p = 0;
  for (double p : ps) {
    const long double ref = boost::math::quantile(normal, static_cast<long double>(p));
    const double z = NormalQuantile(p);
    const double rel = static_cast<double>(std::abs((static_cast<long double>(z) - ref) / ref));
    ASSERT_TRUE(std::isfinite(z)) << "p = " << p;
    if (rel > worst) {
      worst = rel;
      worst_p = p;
    }
  }
  // THEN the relative error stays within 1e-15 (AS241: "accurate to about 1 part in 10^16";
  // the rest is the double evaluation's rounding)
  EXPECT_LE(worst, 1e-15) << "at p = " << worst_p;
  // AND the extremes are symmetric and the centre is 0
  EXPECT_EQ(NormalQuantile(ToOpenUnit(0)), -NormalQuantile(ToOpenUnit(~std::uint64_t{0})));
  EXPECT_EQ(NormalQuantile(0.5), 0.0);
  EXPECT_TRUE(std::isnan(NormalQuantile(0.0)));
  EXPECT_TRUE(std::isnan(NormalQuantile(1.0)));
}

/// The Kolmogorov-Smirnov statistic D_n = sup |F_n - F| of sorted draws against a CDF.
template <typename Cdf>
double KolmogorovSmirnov(std::vector<double> v, Cdf cdf) {
  std::sort(v.begin(), v.end());
  const double n = static_cast<double>(v.size());
  double d = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double f = cdf(v[i]);
    d = std::max({d, f - static_cast<double>(i) / n, static_cast<double>(i + 1) / n - f});
  }
  return d;
}

TEST(CounterRngTest, UniformAndNormalPassKolmogorovSmirnov) {
  // GIVEN 100000 uniforms and 100000 normals of one fixed stream
  constexpr int kN = 100000;
  const CounterRng rng(20260301, 5);
  std::vector<double> u, z;
  for (int k = 0; k < kN; ++k) {
    u.push_back(rng.Uniform(static_cast<std::uint64_t>(k), 3));
    z.push_back(rng.Normal(static_cast<std::uint64_t>(k)));
  }
  // WHEN their KS statistics against U(0, 1) and Phi are formed
  const double du = KolmogorovSmirnov(u, [](double x) { return x; });
  const double dz = KolmogorovSmirnov(z, [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); });
  // THEN both are below the 0.1% critical value 1.9495 / sqrt(n) (for a sound generator a
  // fixed seed exceeds it with probability 0.001)
  const double critical = 1.9495 / std::sqrt(static_cast<double>(kN));
  EXPECT_LT(du, critical);
  EXPECT_LT(dz, critical);
}

TEST(CounterRngTest, StreamsOfNearbySeedsAndStreamsAreUncorrelated) {
  // GIVEN pairs of streams that differ in the stream id by one, in the seed by one, with seed
  // and stream swapped, and with a high bit of the stream set; and one stream against itself
  // one draw later
  constexpr int kN = 100000;
  struct Pair {
    CounterRng a, b;
    std::uint64_t lag;
    const char* what;
  };
  const Pair pairs[] = {{CounterRng(7, 100), CounterRng(7, 101), 0, "stream + 1"},
                        {CounterRng(7, 100), CounterRng(8, 100), 0, "seed + 1"},
                        {CounterRng(7, 100), CounterRng(100, 7), 0, "seed and stream swapped"},
                        {CounterRng(7, 100), CounterRng(7, 100 | (std::uint64_t{1} << 40)), 0, "stream bit 40"},
                        {CounterRng(7, 100), CounterRng(7, 100), 1, "lag 1"}};
  for (const Pair& p : pairs) {
    // WHEN the sample correlation of their normal draws is formed
    double sab = 0, saa = 0, sbb = 0;
    for (int k = 0; k < kN; ++k) {
      const double a = p.a.Normal(static_cast<std::uint64_t>(k));
      const double b = p.b.Normal(static_cast<std::uint64_t>(k) + p.lag);
      sab += a * b;
      saa += a * a;
      sbb += b * b;
    }
    const double rho = sab / std::sqrt(saa * sbb);
    // THEN it is within 5 standard errors (1/sqrt(N)) of 0
    EXPECT_TRUE(CompareNear(rho, 0.0, 0.0, 5.0 / std::sqrt(static_cast<double>(kN)))) << p.what;
  }
}

}  // namespace
}  // namespace tricert
