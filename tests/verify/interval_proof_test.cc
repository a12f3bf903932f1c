// Tests of the interval proof of V' + rho V - M <= 0 (doc 02 s2, doc 01 s5).

#include "verify/interval_proof.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "tests/common/compare.h"

namespace tricert::verify {
namespace {

using tricert::testing::CompareNear;

controller::ChannelGains IaobsRoll() { return {7.4261, 4.2764, 1.3285, 0.2265}; }
controller::ChannelGains BsRoll() { return {10.0, 5.0, 1.0, 0.5}; }

/// The stated box: kb 0.35, eps 0.05, E2 = D = F = 1, xi = r_d = 0.5, M = paper's.
DecayProblem StatedProblem(const controller::ChannelGains& g, double rho) {
  DecayProblem p;
  p.gains = g;
  p.rho = rho;
  p.m = PaperM(p.xi, p.r_d);
  return p;
}

DecayPoint RandomPoint(const DecayProblem& p, std::mt19937_64& gen) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return {u(gen) * p.kb * (1.0 - p.eps), u(gen) * p.e2_max, u(gen) * p.dtilde_max, u(gen) * p.ef_max};
}

void Print(const char* what, const ProofResult& r) {
  std::cout << what << ": proved " << r.proved << " refuted " << r.refuted << " inconclusive "
            << r.inconclusive << " evaluated " << r.evaluated << " in " << r.seconds << " s ("
            << r.boxes_per_second << " boxes/s)\n";
  if (r.counterexample) {
    const auto& c = *r.counterexample;
    std::cout.precision(9);
    std::cout << "  counterexample (e1, e2, dtilde, ef) = (" << c.point[0] << ", " << c.point[1] << ", "
              << c.point[2] << ", " << c.point[3] << "): F = " << c.value << ", rigorous lower "
              << c.interval_lower << "\n";
  }
}

TEST(IntervalProofTest, RewriteEqualsOriginalAtPoints) {
  const DecayProblem p = StatedProblem(IaobsRoll(), 0.3285);
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 10000; ++i) {
    const DecayPoint x = RandomPoint(p, gen);
    // The maximising exogenous inputs: d' = xi sign(dtilde), alpha'' = -r_d sign(ef).
    const double worst = DecayMarginOriginal(p, x, std::copysign(p.xi, x[2]), -std::copysign(p.r_d, x[3]));
    ASSERT_TRUE(CompareNear(DecayMarginPoint(p, x), worst, 1e-12, 1e-12));
    // Any other admissible inputs give no more.
    EXPECT_LE(DecayMarginOriginal(p, x, u(gen) * p.xi, u(gen) * p.r_d), worst + 1e-12);
  }
}

TEST(IntervalProofTest, EnclosureContainsPointValues) {
  const DecayProblem p = StatedProblem(IaobsRoll(), 0.3285);
  std::mt19937_64 gen(12);
  std::uniform_real_distribution<double> w(0.0, 0.05);
  for (int i = 0; i < 2000; ++i) {
    const DecayPoint x = RandomPoint(p, gen);
    DecayBox b{x, x, 0};
    for (int k = 0; k < 4; ++k) {
      b.lo[k] -= w(gen);
      b.hi[k] += w(gen);
    }
    b.hi[0] = std::min(b.hi[0], p.kb * (1.0 - p.eps));
    b.lo[0] = std::max(b.lo[0], -p.kb * (1.0 - p.eps));
    const double v = DecayMarginPoint(p, x);
    const Interval f = DecayMarginEnclosure(p, b);
    EXPECT_LE(f.lower(), v + 1e-12);
    EXPECT_GE(f.upper(), v - 1e-12);
    const Interval fx = DecayMarginEnclosure(p, DecayBox{x, x, 0});
    EXPECT_TRUE(CompareNear(fx.lower(), v, 1e-9, 1e-12));
    EXPECT_TRUE(CompareNear(fx.upper(), v, 1e-9, 1e-12));
  }
}

TEST(IntervalProofTest, IaobsRollProvesWithPaperRhoAndM) {
  const double rho = controller::AnalyzeGains(IaobsRoll()).rho;
  EXPECT_TRUE(CompareNear(rho, 0.3285, 1e-12, 1e-12));
  const ProofResult r = ProveDecay(StatedProblem(IaobsRoll(), rho));
  Print("IAOBS roll, rho 0.3285, M 0.1875", r);
  EXPECT_TRUE(r.Proved());
  EXPECT_FALSE(r.counterexample.has_value());
  EXPECT_EQ(r.boxes.size(), r.proved);
}

TEST(IntervalProofTest, RhoAboveTwiceCaRefutedNearZeroError) {
  // Near e1 = 0 the e1 terms are (rho/2 - c_a) e1^2 + O(e1^6): positive for rho > 2 c_a.
  // Only e1 is free (|e1| <= 0.1 kb, the other errors 0) and M = 0.
  DecayProblem p = StatedProblem(IaobsRoll(), 3.0 * 7.4261);
  p.eps = 0.9;
  p.e2_max = p.dtilde_max = p.ef_max = 0.0;
  p.m = 0.0;
  const ProofResult r = ProveDecay(p);
  Print("rho = 3 c_a, e1 only, M 0", r);
  ASSERT_TRUE(r.counterexample.has_value());
  EXPECT_LE(std::abs(r.counterexample->point[0]), 0.1 * p.kb);
  EXPECT_GT(r.counterexample->interval_lower, 0.0);
  // Also on the full stated box with the paper's M.
  const ProofResult full = ProveDecay(StatedProblem(IaobsRoll(), 3.0 * 7.4261));
  Print("rho = 3 c_a, stated box", full);
  ASSERT_TRUE(full.counterexample.has_value());
  const DecayPoint& x = full.counterexample->point;
  const DecayProblem q = StatedProblem(IaobsRoll(), 3.0 * 7.4261);
  EXPECT_GT(DecayMarginOriginal(q, x, std::copysign(q.xi, x[2]), -std::copysign(q.r_d, x[3])), 0.0);
}

TEST(IntervalProofTest, IndefiniteObserverCouplingRefuted) {
  // c_b l = 0.1 < 1/4: -c_b e2^2 + e2 dtilde - l dtilde^2 is indefinite, so F > 0 somewhere
  // even without exogenous inputs (xi = r_d = 0) and with a small M.
  controller::ChannelGains g = IaobsRoll();
  g.c_b = 0.2;
  g.l = 0.5;
  DecayProblem p = StatedProblem(g, 0.01);
  p.xi = p.r_d = 0.0;
  p.m = 0.05;
  const ProofResult r = ProveDecay(p);
  Print("c_b 0.2, l 0.5, rho 0.01, xi = r_d = 0, M 0.05", r);
  ASSERT_TRUE(r.counterexample.has_value());
  const DecayPoint& x = r.counterexample->point;
  EXPECT_GT(DecayMarginOriginal(p, x, 0.0, 0.0), 0.0);
  EXPECT_GT(r.counterexample->interval_lower, 0.0);
  // Control: c_b 0.6 (c_b l = 0.3, and the 3x3 form is definite) proves on the same box.
  p.gains.c_b = 0.6;
  const ProofResult ok = ProveDecay(p);
  Print("c_b 0.6, l 0.5, same box", ok);
  EXPECT_TRUE(ok.Proved());
}

TEST(IntervalProofTest, LargestClosingRho) {
  ProofLimits limits;
  limits.max_boxes = 20000;
  const ProofSearch bs = LargestClosingRho(StatedProblem(BsRoll(), 0.0), 0.0, 20.0, 14, limits);
  std::cout << "BS roll (paper rho 0): largest closing rho " << bs.value << " at M 0.1875\n";
  Print("  proof at it", bs.at_value);
  EXPECT_TRUE(bs.any_proved);
  EXPECT_GT(bs.value, 0.0);
  EXPECT_TRUE(bs.at_value.Proved());
  // A 25^4 grid of plain values has F > 0 for rho > 0.963 (BS) and 1.749 (IAOBS): above
  // those the proof must not close, and it finds the counterexample.
  EXPECT_LT(bs.value, 0.963);
  EXPECT_TRUE(ProveDecay(StatedProblem(BsRoll(), 1.0)).counterexample.has_value());
  const ProofSearch ia = LargestClosingRho(StatedProblem(IaobsRoll(), 0.0), 0.0, 20.0, 14, limits);
  std::cout << "IAOBS roll (paper rho 0.3285): largest closing rho " << ia.value << " at M 0.1875\n";
  Print("  proof at it", ia.at_value);
  EXPECT_GT(ia.value, 0.3285);  // the paper's rho is conservative (doc 02 s2)
  EXPECT_LT(ia.value, 1.749);
  EXPECT_TRUE(ProveDecay(StatedProblem(IaobsRoll(), 1.8)).counterexample.has_value());
}

}  // namespace
}  // namespace tricert::verify

namespace tricert::verify {
namespace {

/// True if the symmetric 3x3 S is positive definite (Cholesky by hand, an independent
/// computation from the proof's).
bool PositiveDefinite(const double s[3][3]) {
  const double l00 = s[0][0];
  if (!(l00 > 0)) return false;
  const double a = std::sqrt(l00);
  const double l10 = s[1][0] / a, l20 = s[2][0] / a;
  const double d1 = s[1][1] - l10 * l10;
  if (!(d1 > 0)) return false;
  const double b = std::sqrt(d1);
  const double l21 = (s[2][1] - l20 * l10) / b;
  return s[2][2] - l20 * l20 - l21 * l21 > 0;
}

TEST(IntervalProofTest, LargestRhoMatchesTheQuadraticFormAnalytically) {
  // GIVEN no exogenous inputs (xi = r_d = 0): F = V' + rho V - M splits into the e1 terms,
  // <= 0 for rho <= 2 c_a, and the quadratic form x^T (A + rho/2 I) x in x = (e2, dtilde, ef)
  // with A = [[-c_b, 1/2, 1/2], [1/2, -l, 0], [1/2, 0, -1/tau]] (doc 01 s5's V'). So the
  // inequality holds on the box for rho up to rho* = -2 lambda_max(A) (c_a large), and for
  // rho = rho* + delta it fails on the box's boundary once delta > 2 M max_i v_i^2 (v the
  // unit eigenvector, box half-width 1): the largest closing rho is known in closed form.
  const controller::ChannelGains g = IaobsRoll();
  auto definite = [&](double rho) {  // -(A + rho/2 I) > 0
    const double s[3][3] = {{g.c_b - rho / 2, -0.5, -0.5}, {-0.5, g.l - rho / 2, 0.0}, {-0.5, 0.0, 1 / g.tau_s - rho / 2}};
    return PositiveDefinite(s);
  };
  double lo = 0.0, hi = 2 * g.c_a;
  for (int i = 0; i < 60; ++i) (definite(0.5 * (lo + hi)) ? lo : hi) = 0.5 * (lo + hi);
  const double rho_star = lo;
  ASSERT_LT(rho_star, 2 * g.c_a);
  DecayProblem p = StatedProblem(g, 0.0);
  p.xi = p.r_d = 0.0;
  p.m = 0.01;
  ProofLimits lim;
  lim.max_boxes = 100000;
  const ProofSearch s = LargestClosingRho(p, 0.0, 2 * g.c_a, 12, lim);
  std::cout << "rho* = " << rho_star << " (paper rho " << controller::AnalyzeGains(g).rho
            << "); largest closing rho at M 0.01: " << s.value << "\n";
  // THEN the search lands in [rho* - 2 %, rho* + 2 M] (max v_i^2 <= 1): it can never
  // prove above (the inequality is false there), and gets within the box budget below
  EXPECT_TRUE(s.any_proved);
  EXPECT_LE(s.value, rho_star + 2 * p.m);
  EXPECT_GE(s.value, 0.98 * rho_star);
  // and just above the upper end a counterexample exists
  p.rho = rho_star + 2 * p.m + 0.05;
  EXPECT_TRUE(ProveDecay(p, lim).counterexample.has_value());
}

}  // namespace
}  // namespace tricert::verify
