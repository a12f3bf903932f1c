// Tests of common/rng.h: counter-based streams (doc 04: a draw depends only on
// (seed, stream, index)).

#include "common/rng.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <set>
#include <vector>

#include "tests/common/compare.h"

namespace tricert {
namespace {

using ::tricert::testing::CompareNear;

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

}  // namespace
}  // namespace tricert
