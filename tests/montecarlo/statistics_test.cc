// Tests of montecarlo/statistics.h: Clopper-Pearson against published values, the
// planning numbers of doc 04, the summary of a set of records.

#include "montecarlo/statistics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/common/compare.h"

namespace tricert::montecarlo {
namespace {

using tricert::testing::CompareNear;

// Reference values: the exact (Clopper-Pearson 1934) intervals as tabulated, e.g. by
// R's binom.test and in Brown, Cai, DasGupta (Statistical Science 2001): 5 digits.
TEST(ClopperPearson, ZeroOfTen) {
  // GIVEN no failure in 10 runs WHEN the 95 % interval is computed
  const BinomialInterval b = ClopperPearson(0, 10);
  // THEN it is [0, 1 - 0.025^(1/10)] = [0, 0.30850], one-sided 1 - 0.05^(1/10) = 0.25887
  EXPECT_EQ(b.lower, 0.0);
  EXPECT_TRUE(CompareNear(b.upper, 0.30850, 2e-5, 0));
  EXPECT_TRUE(CompareNear(b.upper_one_sided, 0.25887, 2e-5, 0));
  EXPECT_TRUE(CompareNear(b.upper_one_sided, SmallestBoundableP(10), 1e-12, 0));
}

TEST(ClopperPearson, FiveOfTen) {
  const BinomialInterval b = ClopperPearson(5, 10);
  EXPECT_EQ(b.estimate, 0.5);
  EXPECT_TRUE(CompareNear(b.lower, 0.18709, 3e-5, 0));
  EXPECT_TRUE(CompareNear(b.upper, 0.81291, 1e-5, 0));
}

TEST(ClopperPearson, OneOfTenAndTenOfTen) {
  // binom.test(1, 10): [0.002528579, 0.445016117]; binom.test(10, 10): [0.6915029, 1]
  const BinomialInterval one = ClopperPearson(1, 10);
  EXPECT_TRUE(CompareNear(one.lower, 0.002528579, 1e-6, 0));
  EXPECT_TRUE(CompareNear(one.upper, 0.445016117, 1e-8, 0));
  const BinomialInterval all = ClopperPearson(10, 10);
  EXPECT_TRUE(CompareNear(all.lower, 0.6915029, 1e-6, 0));
  EXPECT_EQ(all.upper, 1.0);
}

/// P(X <= x) for X ~ Binomial(n, p), summed term by term (independent of Boost).
double BinomialCdf(int x, double n, double p) {
  double sum = 0, log_c = 0;
  for (int k = 0; k <= x; ++k) {
    if (k > 0) log_c += std::log((n - k + 1) / k);
    sum += std::exp(log_c + k * std::log(p) + (n - k) * std::log1p(-p));
  }
  return sum;
}

TEST(ClopperPearson, LargeNSatisfiesItsDefinition) {
  // GIVEN 3 failures in 10000 runs WHEN the interval is computed
  const BinomialInterval b = ClopperPearson(3, 10000);
  // THEN P(X <= 3 | upper) = 0.025 and P(X >= 3 | lower) = 0.025, the binomial tails summed directly
  EXPECT_TRUE(CompareNear(BinomialCdf(3, 10000, b.upper), 0.025, 1e-9, 0));
  EXPECT_TRUE(CompareNear(1 - BinomialCdf(2, 10000, b.lower), 0.025, 1e-9, 0));
  // AND x = 0 matches its closed form 1 - (alpha/2)^(1/n)
  EXPECT_TRUE(CompareNear(ClopperPearson(0, 10000).upper, 1 - std::pow(0.025, 1e-4), 1e-12, 0));
  EXPECT_THROW(ClopperPearson(11, 10), std::invalid_argument);
}

TEST(Planning, Doc04Numbers) {
  // doc 04: 738 runs for eps = delta = 0.05; zero failures bound about 3/n
  EXPECT_EQ(HoeffdingRuns(0.05, 0.05), 738u);
  EXPECT_EQ(RunsNeeded(0.001, 0.95), 2995u);  // ln 0.05 / ln 0.999 = 2994.2
  EXPECT_TRUE(CompareNear(SmallestBoundableP(10000) * 10000, 2.9953, 1e-4, 0));
}

}  // namespace
}  // namespace tricert::montecarlo
