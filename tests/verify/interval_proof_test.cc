// Tests of the interval proof of V' + rho V - M <= 0 (doc 02 s2, doc 01 s5).

#include "verify/interval_proof.h"

#include <gtest/gtest.h>

#include <cfenv>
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

// Issue 13: an input error |dv| <= nu adds e2 dv to V', whose maximum is nu |e2|; the
// rewrite, the enclosure and the proof all carry it, and it can only make the proof harder.
TEST(IntervalProofTest, InputErrorEntersAsNuAbsE2) {
  DecayProblem p = StatedProblem(IaobsRoll(), 0.3285);
  p.input_error = 0.05;
  std::mt19937_64 gen(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 5000; ++i) {
    const DecayPoint x = RandomPoint(p, gen);
    const double worst = DecayMarginOriginal(p, x, std::copysign(p.xi, x[2]), -std::copysign(p.r_d, x[3]),
                                             std::copysign(p.input_error, x[1]));
    ASSERT_TRUE(CompareNear(DecayMarginPoint(p, x), worst, 1e-12, 1e-12));
    EXPECT_LE(DecayMarginOriginal(p, x, u(gen) * p.xi, u(gen) * p.r_d, u(gen) * p.input_error), worst + 1e-12);
    DecayProblem exact = p;
    exact.input_error = 0.0;
    EXPECT_GE(DecayMarginPoint(p, x), DecayMarginPoint(exact, x));
    const Interval e = DecayMarginEnclosure(p, DecayBox{x, x, 0});
    EXPECT_LE(e.lower(), DecayMarginPoint(p, x) + 1e-12);
    EXPECT_GE(e.upper(), DecayMarginPoint(p, x) - 1e-12);
  }
  // Large enough, the input error refutes what the exact input proves (at the paper's M).
  DecayProblem q = StatedProblem(IaobsRoll(), 0.3285);
  ASSERT_TRUE(ProveDecay(q).Proved());
  q.input_error = 10.0;
  const ProofResult r = ProveDecay(q);
  EXPECT_FALSE(r.Proved());
  EXPECT_TRUE(r.counterexample.has_value());
  q.input_error = -1.0;
  EXPECT_THROW(ProveDecay(q), std::invalid_argument);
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
  Print("IAOBS_PAPER roll, rho 0.3285, M 0.1875", r);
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
  // A 25^4 grid of plain values has F > 0 for rho > 0.963 (BS) and 1.749 (IAOBS_PAPER): above
  // those the proof must not close, and it finds the counterexample.
  EXPECT_LT(bs.value, 0.963);
  EXPECT_TRUE(ProveDecay(StatedProblem(BsRoll(), 1.0)).counterexample.has_value());
  const ProofSearch ia = LargestClosingRho(StatedProblem(IaobsRoll(), 0.0), 0.0, 20.0, 14, limits);
  std::cout << "IAOBS_PAPER roll (paper rho 0.3285): largest closing rho " << ia.value << " at M 0.1875\n";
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

namespace tricert::verify {
namespace {

DecayProblem RollAt(double rho, double m) {
  DecayProblem p;
  p.gains = {7.4261, 4.2764, 1.3285, 0.2265};
  p.rho = rho;
  p.m = m;
  return p;
}

/// A random sub-box of the stated box, sides up to `frac` of the box's.
DecayBox RandomBox(const DecayProblem& p, std::mt19937_64& gen, double frac) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const DecayPoint lo{0.0, 0.0, -p.dtilde_max, -p.ef_max};
  const DecayPoint hi{p.kb * (1.0 - p.eps), p.e2_max, p.dtilde_max, p.ef_max};
  DecayBox b;
  for (int k = 0; k < 4; ++k) {
    const double c = lo[k] + (hi[k] - lo[k]) * u(gen);
    const double h = frac * u(gen) * (hi[k] - lo[k]);
    b.lo[k] = std::max(lo[k], c - h);
    b.hi[k] = std::min(hi[k], c + h);
  }
  return b;
}

TEST(IntervalProofTest, UpwardEnclosureAgreesWithTheMpfrPath) {
  // GIVEN 5000 random boxes of the stated problem at the paper's rho and near the largest
  // closing one, from points to a fifth of the box
  std::mt19937_64 gen(21);
  int failures = 0;
  for (double rho : {0.3285, 1.72}) {
    const DecayProblem p = StatedProblem(IaobsRoll(), rho);
    for (int i = 0; i < 2500; ++i) {
      const DecayBox b = RandomBox(p, gen, i % 5 ? 0.2 : 0.0);
      // WHEN enclosed by the proof's UpwardInterval path and the MPFR-rounded reference
      const Interval fast = DecayMarginEnclosure(p, b);
      const Interval ref = DecayMarginEnclosureMpfr(p, b);
      // THEN both contain the plain value at the centre and at two corners, and the ends
      // agree to within 1e-13 (same expression: only cos/sin's last ulps differ)
      DecayPoint centre{};
      for (int k = 0; k < 4; ++k) centre[k] = 0.5 * (b.lo[k] + b.hi[k]);
      for (const DecayPoint& x : {centre, b.lo, b.hi}) {
        const double v = DecayMarginPoint(p, x);
        if (!(fast.lower() <= v + 1e-12 && v - 1e-12 <= fast.upper())) ++failures;
      }
      if (!CompareNear(fast.upper(), ref.upper(), 1e-13, 1e-13) || !CompareNear(fast.lower(), ref.lower(), 1e-13, 1e-13)) {
        ++failures;
      }
    }
  }
  EXPECT_EQ(failures, 0);
}

TEST(IntervalProofTest, ProofsLeaveTheCallersRoundingModeAndDoNotDependOnIt) {
  // GIVEN a caller rounding downward WHEN it encloses a box and proves THEN it gets the same
  // results as from the default mode, and its mode back
  const DecayProblem p = StatedProblem(IaobsRoll(), 0.3285);
  std::mt19937_64 gen(22);
  const DecayBox b = RandomBox(p, gen, 0.1);
  const Interval nearest = DecayMarginEnclosure(p, b);
  const ProofResult proof_nearest = ProveDecay(p);
  const int saved = std::fegetround();
  std::fesetround(FE_DOWNWARD);
  const Interval downward = DecayMarginEnclosure(p, b);
  const ProofResult proof_downward = ProveDecay(p);
  const int after = std::fegetround();
  std::fesetround(saved);
  EXPECT_EQ(after, FE_DOWNWARD);
  EXPECT_EQ(downward.lower(), nearest.lower());
  EXPECT_EQ(downward.upper(), nearest.upper());
  EXPECT_EQ(proof_downward.evaluated, proof_nearest.evaluated);
  EXPECT_TRUE(proof_downward.Proved());
}

TEST(IntervalProofTest, RootAscentRefutesAFalseStepAtOnce) {
  // GIVEN values just beyond what the exact V' allows: rho 1.7405 (sup F = +5.3e-4) and
  // M 0.07324 (sup F = +1.7e-5), whose corner-and-centre points all have F < 0 down to the
  // 200k-box cap (so each ran the whole budget before the ascent)
  for (const DecayProblem& p : {RollAt(1.7404921875, 0.1875), RollAt(0.3285, 0.0732421875)}) {
    // WHEN proved THEN the root box is refuted by a point whose rigorous enclosure is > 0
    const ProofResult r = ProveDecay(p);
    ASSERT_TRUE(r.counterexample.has_value()) << "rho " << p.rho << " M " << p.m;
    EXPECT_EQ(r.evaluated, 1u);
    EXPECT_GT(r.counterexample->interval_lower, 0.0);
    const DecayPoint& x = r.counterexample->point;
    EXPECT_GT(DecayMarginOriginal(p, x, std::copysign(p.xi, x[2]), -std::copysign(p.r_d, x[3])), 0.0);
    EXPECT_EQ(r.counterexample->value, DecayMarginPoint(p, x));  // reported in the default mode
  }
  // AND just inside (M 0.07335, sup F = -9e-5) nothing is refuted
  EXPECT_FALSE(ProveDecay(RollAt(0.3285, 0.07335), ProofLimits{60, 20000, 1e-12}).counterexample.has_value());
}

TEST(IntervalProofTest, StepBudgetIsInProportionToTheDistanceFromTheLastClosingValue) {
  const SearchBudget rule;  // relative 1e-3, floor 1/64
  // GIVEN last closing value 1 (scale 1e-3) WHEN the candidate is 1e-3 or more away THEN the
  // full budget
  EXPECT_EQ(StepBudget(200000, 1.001, 1.0, rule), 200000u);
  EXPECT_EQ(StepBudget(200000, 0.5, 1.0, rule), 200000u);
  // WHEN closer THEN in proportion (exact binary fractions: 2^-11 of 2^-10 is half)
  const SearchBudget binary{0x1p-10, true, 1.0 / 64};
  EXPECT_EQ(StepBudget(200000, 1.0 + 0x1p-11, 1.0, binary), 100000u);
  EXPECT_EQ(StepBudget(200000, 1.0 - 0x1p-12, 1.0, binary), 50000u);
  // AND never below the floor, nor below one box
  EXPECT_EQ(StepBudget(200000, 1.0 + 0x1p-30, 1.0, rule), 3125u);  // 200000 / 64
  EXPECT_EQ(StepBudget(200000, 1.0, 1.0, rule), 3125u);
  EXPECT_EQ(StepBudget(10, 1.0 + 0x1p-30, 1.0, rule), 1u);
  // AND it is relative to the closing value: the same distance is far from 0.01, near 100
  EXPECT_EQ(StepBudget(1000, 0.0101, 0.01, rule), 1000u);
  EXPECT_EQ(StepBudget(1000, 100.0001, 100.0, rule), 16u);  // ceil(1000 / 64)
  // WHEN the last closing value is 0 (relative scale 0) THEN the full budget
  EXPECT_EQ(StepBudget(200000, 1e-9, 0.0, rule), 200000u);
  // WHEN absolute THEN the tolerance itself is the scale
  const SearchBudget absolute{0x1p-2, false, 1.0 / 64};
  EXPECT_EQ(StepBudget(1024, 0x1p-3, 0.0, absolute), 512u);
  // AND Full() never truncates
  EXPECT_EQ(StepBudget(200000, 1.0 + 1e-15, 1.0, SearchBudget::Full()), 200000u);
  // AND the budget never shrinks as the distance grows
  std::size_t last = 0;
  for (double d = 1e-9; d < 1e-2; d *= 1.3) {
    const std::size_t b = StepBudget(200000, 1.0 + d, 1.0, rule);
    EXPECT_GE(b, last) << d;
    last = b;
  }
  // AND a rule out of range is refused
  EXPECT_THROW(StepBudget(10, 1.0, 0.5, SearchBudget{1e-3, true, 0.0}), std::invalid_argument);
  EXPECT_THROW(StepBudget(10, 1.0, 0.5, SearchBudget{1e-3, true, 1.5}), std::invalid_argument);
  EXPECT_THROW(StepBudget(10, 1.0, 0.5, SearchBudget{-1.0, true, 0.5}), std::invalid_argument);
  EXPECT_THROW(StepBudget(10, 1.0, 0.5, SearchBudget{std::nan(""), true, 0.5}), std::invalid_argument);
}

/// The steps follow the rule and the result states its closing value and open bracket.
void ExpectConsistent(const ProofSearch& s, double safe, double bold, const ProofLimits& lim, const SearchBudget& rule) {
  ASSERT_FALSE(s.steps.empty());
  EXPECT_EQ(s.steps.front().value, safe);
  EXPECT_EQ(s.steps.front().budget, lim.max_boxes);  // the safe end: the full budget
  double good = safe;
  double nearest_open = bold;
  std::optional<double> refuted;
  for (std::size_t i = 1; i < s.steps.size(); ++i) {
    const SearchStep& st = s.steps[i];
    EXPECT_EQ(st.budget, StepBudget(lim.max_boxes, st.value, good, rule)) << i;
    EXPECT_LE(st.evaluated, st.budget);
    if (st.outcome == StepOutcome::kStoppedAtBudget) {
      EXPECT_EQ(st.evaluated, st.budget);
    }
    if (st.outcome == StepOutcome::kProved) {
      good = st.value;
    } else {
      nearest_open = st.value;
      if (st.outcome == StepOutcome::kRefuted) refuted = st.value;
    }
  }
  EXPECT_EQ(s.value, good);
  EXPECT_EQ(s.open_lo, std::min(good, nearest_open));
  EXPECT_EQ(s.open_hi, std::max(good, nearest_open));
  EXPECT_EQ(s.refuted, refuted);
  EXPECT_TRUE(s.at_value.Proved());
}

/// a and b agree to 3 significant digits: they differ by less than one unit of b's third
/// significant digit, which a relative difference below 1e-3 ensures for every leading digit.
/// (Equal %.3g strings would be stricter only by luck: 0.07401 and 0.07406 print as 0.074 and
/// 0.0741.)
::testing::AssertionResult SameToThreeDigits(double a, double b) {
  if (std::abs(a - b) < 1e-3 * std::abs(b)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << a << " vs " << b << ": relative difference " << std::abs(a - b) / std::abs(b);
}

TEST(IntervalProofTest, EarlyStoppingSearchesCloseWhereTheFullBudgetOnesDo) {
  // GIVEN the IAOBS_PAPER roll problem with a 20,000-box cap and 14 bisections of rho in [0, 20]
  // and of M in [0, 0.1875]: fine enough that the last steps lie within 0.1% of the closing
  // value, where the rule truncates them
  ProofLimits lim;
  lim.max_boxes = 20000;
  const SearchBudget rule;
  const DecayProblem p = StatedProblem(IaobsRoll(), 0.3285);
  struct Case {
    const char* name;
    ProofSearch early, full;
    double safe, bold;
  };
  Case cases[] = {
      {"rho", LargestClosingRho(p, 0.0, 20.0, 14, lim, rule), LargestClosingRho(p, 0.0, 20.0, 14, lim, SearchBudget::Full()),
       0.0, 20.0},
      {"M", SmallestClosingM(p, 0.0, p.m, 14, lim, rule), SmallestClosingM(p, 0.0, p.m, 14, lim, SearchBudget::Full()),
       p.m, 0.0},
  };
  for (const Case& c : cases) {
    std::size_t early_boxes = 0, full_boxes = 0, truncated = 0;
    for (const auto& st : c.early.steps) {
      early_boxes += st.evaluated;
      truncated += st.budget < lim.max_boxes;
    }
    for (const auto& st : c.full.steps) full_boxes += st.evaluated;
    std::cout << c.name << ": early " << c.early.value << " [" << c.early.open_lo << ", " << c.early.open_hi << "] in "
              << early_boxes << " enclosures (" << truncated << " steps truncated); full " << c.full.value << " in "
              << full_boxes << "\n";
    // THEN the rule did truncate steps (else the comparison below says nothing)
    EXPECT_GT(truncated, 0u) << c.name;
    // AND the closing values agree to 3 significant digits, within the rule's bound 2 x 1e-3
    // of the value, and the early one is never bolder (it is still a proved value)
    EXPECT_TRUE(SameToThreeDigits(c.early.value, c.full.value)) << c.name;
    EXPECT_TRUE(CompareNear(c.early.value, c.full.value, 2e-3, 0.0)) << c.name;
    if (c.safe < c.bold) {
      EXPECT_LE(c.early.value, c.full.value);
    } else {
      EXPECT_GE(c.early.value, c.full.value);
    }
    // AND both results state their steps, closing value and open bracket consistently
    ExpectConsistent(c.early, c.safe, c.bold, lim, rule);
    ExpectConsistent(c.full, c.safe, c.bold, lim, SearchBudget::Full());
  }
}

TEST(IntervalProofTest, TheIssuesBracketScaledRuleLosesTheThirdDigit) {
  // GIVEN the issue's example scale, the initial bracket (tolerance = |rho_hi - rho_lo|,
  // absolute), with a floor of 1/4: every step after the first is truncated
  ProofLimits lim;
  lim.max_boxes = 20000;
  const DecayProblem p = StatedProblem(IaobsRoll(), 0.3285);
  const ProofSearch full = LargestClosingRho(p, 0.0, 20.0, 14, lim, SearchBudget::Full());
  const ProofSearch bracket = LargestClosingRho(p, 0.0, 20.0, 14, lim, SearchBudget{20.0, false, 0.25});
  std::cout << "rho: full budget " << full.value << ", bracket-scaled " << bracket.value << "\n";
  // THEN its closing value is proved but falls short of the full-budget one by more than
  // the relative rule's bound (why verify/interval_proof.h scales by the closing value)
  EXPECT_TRUE(bracket.at_value.Proved());
  EXPECT_LT(bracket.value, full.value * (1.0 - 2e-3));
}

}  // namespace
}  // namespace tricert::verify
