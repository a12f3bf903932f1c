// Tests of verify/peak_gain.h: the rigorous L1 norm of c e^(At) b, its exponential
// enclosures against MPFR at 256 bits, the verified contraction, the sector bound and the
// channel's tight bound (issue 16 part 1).

#include "verify/peak_gain.h"

#include <gtest/gtest.h>

#include <boost/multiprecision/mpfr.hpp>

#include <cmath>
#include <numbers>
#include <vector>

#include "common/errors.h"
#include "common/rng.h"
#include "controller/gains.h"
#include "tests/common/compare.h"
#include "verify/certificate.h"
#include "verify/lyapunov.h"

namespace tricert::verify {
namespace {

using tricert::testing::CompareNear;
/// 78 decimal digits: 262 bits.
using Mp = boost::multiprecision::number<boost::multiprecision::mpfr_float_backend<78>, boost::multiprecision::et_off>;
using MpMat = std::vector<Mp>;

constexpr controller::ChannelGains kIaobsAttitude{7.4261, 4.2764, 1.3285, 0.2265};
constexpr controller::ChannelGains kBsAttitude{10.0, 5.0, 1.0, 0.5};
constexpr controller::ChannelGains kIaobsPosition{1.0, 2.0, 10.0, 0.2};

SquareMatrix Diagonal(std::vector<double> d) {
  SquareMatrix a(static_cast<int>(d.size()));
  for (int i = 0; i < a.n; ++i) a(i, i) = d[static_cast<std::size_t>(i)];
  return a;
}

/// A random Hurwitz matrix of order n: -shift I plus entries uniform in [-spread, spread].
SquareMatrix RandomHurwitz(int n, double shift, double spread, std::uint64_t stream) {
  const CounterRng rng(7, stream);
  SquareMatrix a(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) a(i, j) = spread * (2.0 * rng.Uniform(static_cast<std::uint64_t>(i * n + j)) - 1.0);
    a(i, i) -= shift;
  }
  return a;
}

MpMat MpProduct(const MpMat& x, const MpMat& y, int n) {
  MpMat z(static_cast<std::size_t>(n * n), Mp(0));
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j) {
        z[static_cast<std::size_t>(i * n + j)] += x[static_cast<std::size_t>(i * n + k)] * y[static_cast<std::size_t>(k * n + j)];
      }
  return z;
}

/// sum_k A^k t^(k + shift) / (k + shift)! at 262 bits, to 1e-75 (shift 0: e^(At); shift 1:
/// int_0^t e^(As) ds). @pre ||A t|| <= 4.
MpMat MpSeries(const SquareMatrix& a, double t, int shift) {
  const int n = a.n;
  MpMat at(static_cast<std::size_t>(n * n)), power(static_cast<std::size_t>(n * n), Mp(0)), sum(static_cast<std::size_t>(n * n), Mp(0));
  for (int i = 0; i < n * n; ++i) at[static_cast<std::size_t>(i)] = Mp(a.v[static_cast<std::size_t>(i)]) * Mp(t);
  for (int i = 0; i < n; ++i) power[static_cast<std::size_t>(i * n + i)] = Mp(1);
  Mp coef = shift == 0 ? Mp(1) : Mp(t);  // t^shift / shift! (over the power of t in `at`)
  for (int k = 0; k < 400; ++k) {
    Mp biggest = 0;
    for (std::size_t e = 0; e < sum.size(); ++e) {
      const Mp term = power[e] * coef;
      sum[e] += term;
      biggest = std::max(biggest, Mp(abs(term)));
    }
    if (k > 4 && biggest < Mp("1e-75")) break;
    power = MpProduct(power, at, n);
    coef /= Mp(k + 1 + shift);
  }
  return sum;
}

/// sum_k |c G x_k| on [0, t_end], x_k = e^(A k dt) b and G = int_0^dt e^(As) ds at 262 bits,
/// each step where c x changes sign cut into 64 sub-steps: below int_0^t_end |c e^(At) b| dt
/// (each term is |int over its step|), and within ~|h'| (dt/64)^2 / 4 of it per sign change.
Mp FineGridLowerBound(const SquareMatrix& a, const std::vector<double>& c, const std::vector<double>& b, double dt,
                      double t_end) {
  const int n = a.n;
  const auto un = static_cast<std::size_t>(n);
  constexpr int kSub = 64;
  const MpMat e = MpSeries(a, dt, 0), g = MpSeries(a, dt, 1);
  const MpMat e_sub = MpSeries(a, dt / kSub, 0), g_sub = MpSeries(a, dt / kSub, 1);
  const auto times = [&](const MpMat& m, const std::vector<Mp>& x) {
    std::vector<Mp> y(un, Mp(0));
    for (std::size_t i = 0; i < un; ++i)
      for (std::size_t j = 0; j < un; ++j) y[i] += m[i * un + j] * x[j];
    return y;
  };
  const auto dot = [&](const std::vector<Mp>& x) {
    Mp s = 0;
    for (std::size_t i = 0; i < un; ++i) s += Mp(c[i]) * x[i];
    return s;
  };
  std::vector<Mp> x(b.begin(), b.end());
  Mp lower = 0;
  const auto steps = static_cast<long>(std::ceil(t_end / dt));
  for (long k = 0; k < steps; ++k) {
    std::vector<Mp> next = times(e, x);
    const Mp h0 = dot(x), h1 = dot(next);
    if ((h0 > 0) != (h1 > 0)) {
      std::vector<Mp> xs = x;
      for (int q = 0; q < kSub; ++q) {
        lower += abs(dot(times(g_sub, xs)));
        xs = times(e_sub, xs);
      }
    } else {
      lower += abs(dot(times(g, x)));
    }
    x.swap(next);
  }
  return lower;
}

::testing::AssertionResult Contains(const Interval& x, const Mp& v) {
  if (Mp(x.lower()) <= v && v <= Mp(x.upper())) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "[" << x.lower() << ", " << x.upper() << "] does not contain " << v.str(20);
}

TEST(PeakGainTest, ExpEnclosuresContainTheMpfrExponential) {
  // GIVEN the IAOBS_PAPER roll channel's A, a random 5x5 and a random 8x8 Hurwitz matrix
  const std::vector<SquareMatrix> matrices{ChannelErrorMatrix(kIaobsAttitude), RandomHurwitz(5, 1.0, 2.0, 1),
                                           RandomHurwitz(8, 2.0, 1.5, 2)};
  for (const SquareMatrix& a : matrices) {
    for (double dt : {1e-4, 1e-2, 0.2}) {
      for (int order : {12, 30}) {
        SCOPED_TRACE("n " + std::to_string(a.n) + ", dt " + std::to_string(dt) + ", K " + std::to_string(order));
        // WHEN both interval types enclose e^(A dt), e^(A s) over [0, dt] and the integral
        const ExpEnclosure up = EncloseExp(a, dt, order);
        const ExpEnclosure mp = EncloseExpMpfr(a, dt, order);
        const MpMat e = MpSeries(a, dt, 0), g = MpSeries(a, dt, 1);
        const MpMat e_third = MpSeries(a, dt / 3.0, 0);
        // THEN every entry of the 262-bit values lies in both enclosures
        for (std::size_t q = 0; q < e.size(); ++q) {
          for (const ExpEnclosure* x : {&up, &mp}) {
            EXPECT_TRUE(Contains(x->at_step.v[q], e[q]));
            EXPECT_TRUE(Contains(x->over_step.v[q], e[q]));
            EXPECT_TRUE(Contains(x->over_step.v[q], e_third[q]));
            EXPECT_TRUE(Contains(x->over_step.v[q], Mp(q % static_cast<std::size_t>(a.n + 1) == 0 ? 1 : 0)));  // s = 0
            EXPECT_TRUE(Contains(x->integral.v[q], g[q]));
          }
          // AND the step's enclosure is tight where the remainder is negligible (a few ulps)
          if (up.remainder < 1e-17) {
            const Interval& x = up.at_step.v[q];
            EXPECT_LE(x.upper() - x.lower(), 1e-14 * std::max(1.0, std::abs(x.lower()))) << q;
          }
        }
      }
    }
  }
  // AND a step whose ||A dt|| reaches K + 2 is refused
  EXPECT_THROW(EncloseExp(ChannelErrorMatrix(kIaobsAttitude), 2.0, 12), std::invalid_argument);
}

TEST(PeakGainTest, ContractionIsVerifiedForHurwitzAndRefusedOtherwise) {
  // GIVEN a stable diagonal, the channel's A for both shipped attitude sets, and unstable ones
  const Contraction diag = CertifyContraction(Diagonal({-1.0, -2.0}));
  ASSERT_TRUE(diag.verified) << diag.why;
  // THEN mu is positive and at most the slowest rate (P = diag(1/2, 1/4): mu = 1 exactly at best)
  EXPECT_GT(diag.mu, 0.99);
  EXPECT_LE(diag.mu, 1.0);
  EXPECT_LE(diag.lambda_min_lower, 0.25);
  EXPECT_GE(diag.lambda_max_upper, 0.5);
  for (const auto& g : {kIaobsAttitude, kBsAttitude, kIaobsPosition}) {
    const SquareMatrix a = ChannelErrorMatrix(g);
    const Contraction k = CertifyContraction(a);
    ASSERT_TRUE(k.verified) << k.why;
    // AND the claimed contraction holds at sample states and times (double, 1e-12 slack)
    const CounterRng rng(3, 1);
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<double> v(4);
      for (std::size_t i = 0; i < 4; ++i) v[i] = 2.0 * rng.Uniform(static_cast<std::uint64_t>(trial * 4) + i) - 1.0;
      const auto pnorm = [&](const std::vector<double>& x) {
        double s = 0.0;
        for (int i = 0; i < 4; ++i)
          for (int j = 0; j < 4; ++j) s += x[static_cast<std::size_t>(i)] * k.p(i, j) * x[static_cast<std::size_t>(j)];
        return std::sqrt(s);
      };
      for (double t : {0.01, 0.3, 2.0}) {
        const SquareMatrix e = ExpDouble(a, t);
        std::vector<double> y(4, 0.0);
        for (int i = 0; i < 4; ++i)
          for (int j = 0; j < 4; ++j) y[static_cast<std::size_t>(i)] += e(i, j) * v[static_cast<std::size_t>(j)];
        EXPECT_LE(pnorm(y), std::exp(-k.mu * t) * pnorm(v) * (1 + 1e-12));
      }
    }
  }
  // AND a non-Hurwitz A is refused, with the reason
  const Contraction unstable = CertifyContraction(Diagonal({0.1}));
  EXPECT_FALSE(unstable.verified);
  EXPECT_NE(unstable.why.find("not Hurwitz"), std::string::npos) << unstable.why;
  SquareMatrix saddle = Diagonal({1.0, -1.0});
  saddle(0, 1) = 0.5;
  EXPECT_FALSE(CertifyContraction(saddle).verified);
  // (the observer gain l = 0: dtilde' = d', an eigenvalue 0)
  const Contraction no_observer = CertifyContraction(ChannelErrorMatrix({7.4261, 4.2764, 0.0, 0.2265}));
  EXPECT_FALSE(no_observer.verified);
  EXPECT_NE(no_observer.why.find("Hurwitz"), std::string::npos) << no_observer.why;
  // (an oscillator on the imaginary axis)
  SquareMatrix rotation(2);
  rotation(0, 1) = 1.0;
  rotation(1, 0) = -1.0;
  EXPECT_FALSE(CertifyContraction(rotation).verified);
  // AND BoundResponse says so instead of bounding
  const ResponseBound r = BoundResponse(Diagonal({0.1}), unstable, std::vector<double>{1.0}, std::vector<double>{1.0});
  EXPECT_FALSE(r.certified);
  EXPECT_NE(r.why.find("no verified contraction"), std::string::npos);
}

TEST(PeakGainTest, ScalarExponentialHasL1NormOneOverA) {
  // GIVEN h = e^(-a t) WHEN bounded THEN int |h| = 1/a and sup |h| = 1, from above, within
  // the tail fraction (1e-6) and, for the sup, the step's second-order term (step_scale^2 / 2
  // = 2e-6 relative: the first-order part's range is exact)
  for (double a : {0.05, 1.0, 3.0, 40.0}) {
    SCOPED_TRACE(a);
    const SquareMatrix m = Diagonal({-a});
    const Contraction k = CertifyContraction(m);
    ASSERT_TRUE(k.verified) << k.why;
    const ResponseBound r = BoundResponse(m, k, std::vector<double>{1.0}, std::vector<double>{1.0});
    ASSERT_TRUE(r.certified) << r.why;
    EXPECT_GE(r.l1_upper, 1.0 / a);
    EXPECT_TRUE(CompareNear(r.l1_upper, 1.0 / a, 2e-6, 0.0));
    EXPECT_GE(r.sup_upper, 1.0);
    EXPECT_TRUE(CompareNear(r.sup_upper, 1.0, 2.1e-6, 0.0));
    EXPECT_TRUE(CompareNear(r.l1_estimate, 1.0 / a, 2e-6, 0.0));  // the trapezoid, from below by the tail
    EXPECT_EQ(r.sign_change_steps, 0u);
  }
}

TEST(PeakGainTest, SecondOrderSystemsMatchTheirClosedFormL1Norms) {
  // GIVEN h = e^(-sigma t) sin(omega t) (A = [[-sigma, omega], [-omega, -sigma]], c = e1,
  // b = e2): int |h| = omega / (sigma^2 + omega^2) coth(sigma pi / (2 omega)), sup |h| at
  // tan(omega t) = omega / sigma
  struct Case {
    double sigma, omega;
  };
  for (const Case& cs : {Case{0.3, 2.0}, Case{1.0, 0.5}, Case{0.2, 6.0}}) {
    SCOPED_TRACE(cs.sigma);
    SquareMatrix a(2);
    a(0, 0) = a(1, 1) = -cs.sigma;
    a(0, 1) = cs.omega;
    a(1, 0) = -cs.omega;
    const Contraction k = CertifyContraction(a);
    ASSERT_TRUE(k.verified) << k.why;
    const ResponseBound r = BoundResponse(a, k, std::vector<double>{1.0, 0.0}, std::vector<double>{0.0, 1.0});
    ASSERT_TRUE(r.certified) << r.why;
    const double l1 = cs.omega / (cs.sigma * cs.sigma + cs.omega * cs.omega) / std::tanh(cs.sigma * std::numbers::pi / (2 * cs.omega));
    const double t_peak = std::atan(cs.omega / cs.sigma) / cs.omega;
    const double sup = std::exp(-cs.sigma * t_peak) * std::sin(cs.omega * t_peak);
    // THEN both from above, the integral within 5e-6 (the tail's 1e-6 and the steps where h
    // changes sign), the sup within 3e-6 (the step's second-order term)
    EXPECT_GE(r.l1_upper, l1);
    EXPECT_TRUE(CompareNear(r.l1_upper, l1, 5e-6, 0.0));
    EXPECT_GE(r.sup_upper, sup);
    EXPECT_TRUE(CompareNear(r.sup_upper, sup, 3e-6, 0.0));
    EXPECT_GT(r.sign_change_steps, 0u);
  }
  // AND h = e^(-t) - e^(-2t) (>= 0, no sign change): int h = 1/2, sup h = 1/4 at t = ln 2
  const SquareMatrix d = Diagonal({-1.0, -2.0});
  const ResponseBound r = BoundResponse(d, CertifyContraction(d), std::vector<double>{1.0, -1.0}, std::vector<double>{1.0, 1.0});
  ASSERT_TRUE(r.certified) << r.why;
  EXPECT_GE(r.l1_upper, 0.5);
  EXPECT_TRUE(CompareNear(r.l1_upper, 0.5, 2e-6, 0.0));
  EXPECT_GE(r.sup_upper, 0.25);
  EXPECT_TRUE(CompareNear(r.sup_upper, 0.25, 3e-6, 0.0));
}

TEST(PeakGainTest, ChannelL1NormsBoundTheMpfrFineGridFromAboveTightly) {
  // GIVEN the IAOBS_PAPER attitude channel (real poles) and position channel (complex poles, sign
  // changes), each input column and the e1 and e2 rows
  for (const auto& g : {kIaobsAttitude, kIaobsPosition}) {
    const SquareMatrix a = ChannelErrorMatrix(g);
    const Contraction k = CertifyContraction(a);
    ASSERT_TRUE(k.verified) << k.why;
    const auto cols = ChannelInputColumns();
    for (const std::vector<double>& c : {std::vector<double>{1, 0, 0, 0}, std::vector<double>{0, 1, 0, 0}}) {
      for (std::size_t i = 0; i < cols.size(); ++i) {
        SCOPED_TRACE("c_a " + std::to_string(g.c_a) + ", row e" + std::to_string(c[0] > 0 ? 1 : 2) + ", input " + kChannelInputNames[i]);
        const std::vector<double> b(cols[i].begin(), cols[i].end());
        const ResponseBound r = BoundResponse(a, k, c, b);
        ASSERT_TRUE(r.certified) << r.why;
        // WHEN the 262-bit sum of |int over each step| (a lower bound) is taken over 20 s, where
        // the response has decayed below 1e-11 of its integral
        const Mp lower = FineGridLowerBound(a, c, b, 4e-3, 20.0);
        const double lo = lower.convert_to<double>();
        // THEN the rigorous bound is above it, within 4e-6 relative (the tail's 1e-6 and the
        // sign changes; the issue asks for a stated small gap)
        EXPECT_GE(r.l1_upper, lo);
        EXPECT_LE(r.l1_upper / lo - 1.0, 4e-6) << r.l1_upper << " vs " << lo;
        // AND the plain trapezoid estimate agrees with it to 1e-6
        EXPECT_TRUE(CompareNear(r.l1_estimate, lo, 1e-6, 0.0));
      }
    }
  }
}

TEST(PeakGainTest, EightStateCascadeLikeSystemIsBounded) {
  // GIVEN an 8-state system: the IAOBS_PAPER attitude channel feeding the position channel's e2 row
  // (the shape of issue 16 part 2), c = the position e1 row, b = the attitude d' column
  SquareMatrix a(8);
  const SquareMatrix att = ChannelErrorMatrix(kIaobsAttitude), pos = ChannelErrorMatrix(kIaobsPosition);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      a(i, j) = att(i, j);
      a(4 + i, 4 + j) = pos(i, j);
    }
  }
  a(5, 0) = 9.81;  // the attitude error tilts the thrust: the position e2' gains g e1_att
  const Contraction k = CertifyContraction(a);
  ASSERT_TRUE(k.verified) << k.why;
  std::vector<double> c(8, 0.0), b(8, 0.0);
  c[4] = 1.0;
  b[2] = 1.0;
  const ResponseBound r = BoundResponse(a, k, c, b);
  ASSERT_TRUE(r.certified) << r.why;
  // THEN it bounds a finer double grid's trapezoid from above, within 1e-5
  const double dt = r.dt / 4.0;
  const SquareMatrix e = ExpDouble(a, dt);
  std::vector<double> x = b, y(8);
  double est = 0.0, h_prev = 0.0;
  for (double t = 0.0; t < r.t_final; t += dt) {
    for (int i = 0; i < 8; ++i) {
      y[static_cast<std::size_t>(i)] = 0.0;
      for (int j = 0; j < 8; ++j) y[static_cast<std::size_t>(i)] += e(i, j) * x[static_cast<std::size_t>(j)];
    }
    x.swap(y);
    est += 0.5 * dt * (std::abs(h_prev) + std::abs(x[4]));
    h_prev = x[4];
  }
  EXPECT_GE(r.l1_upper, est);
  EXPECT_LE(r.l1_upper / est - 1.0, 1e-5) << r.l1_upper << " vs " << est;
  // AND orders outside [1, kMaxPeakGainOrder] are refused
  EXPECT_THROW(CertifyContraction(SquareMatrix(kMaxPeakGainOrder + 1)), std::invalid_argument);
}

TEST(PeakGainTest, SectorBoundEnclosesDeltaAndIsInfiniteAtTheBarrier) {
  const double kb = 0.35;
  double prev = 0.0;
  for (double e = 0.0; e < kb; e += 0.0137) {
    const double d = SectorBoundUpper(e, kb);
    const double t = std::tan(std::numbers::pi * e * e / (2 * kb * kb));
    // (above the double value up to its rounding, amplified near the barrier by tan' / tan ~ 15)
    EXPECT_GE(d, e * t * t * (1 - 1e-13)) << e;
    EXPECT_TRUE(CompareNear(d, e * t * t, 1e-13, 1e-300)) << e;
    EXPECT_GE(d, prev);  // monotone in E
    prev = d;
  }
  EXPECT_EQ(SectorBoundUpper(kb, kb), HUGE_VAL);
  EXPECT_EQ(SectorBoundUpper(2 * kb, kb), HUGE_VAL);
}

DecayProblem Problem(const controller::ChannelGains& g, double kb, double xi, double r_d) {
  DecayProblem p;
  p.gains = g;
  p.kb = kb;
  p.xi = xi;
  p.r_d = r_d;
  return p;
}

TEST(PeakGainTest, HoverRollBoundIsTwentyTimesTighterThanTheInvariantSet) {
  // GIVEN the IAOBS_PAPER (Table 3) roll channel of hover_certify.toml (kb 0.35, |d'|,
  // |alpha''| <= 0.5), at rest
  const PeakGainBound b = TightChannelBound(Problem(kIaobsAttitude, 0.35, 0.5, 0.5), DecayPoint{});
  ASSERT_TRUE(b.certified) << b.why;
  // THEN E = 0.0149469 (checked-in answer, 5 digits) with E* < E < kb, E/kb = 0.0427
  EXPECT_TRUE(CompareNear(b.e1_bound, 0.0149469, 1e-5, 0.0));
  EXPECT_LT(b.e1_fixed_point, b.e1_bound);
  EXPECT_LE(b.e1_bound, b.e1_fixed_point * (1 + 2e-9));
  EXPECT_GE(b.e1_fixed_point, b.linear_bound);
  // AND the sector term is tiny here: delta(E) = E tan(pi E^2 / (2 kb^2))^2 ~ 1.2e-7
  EXPECT_TRUE(CompareNear(b.delta, 1.23e-7, 0.01, 0.0));
  // AND the linear bound is the sum of the L1 norms times the bounds
  const double sum = 0.5 * b.e1.inputs[0].l1_upper + 0.5 * b.e1.inputs[1].l1_upper;
  EXPECT_TRUE(CompareNear(b.linear_bound, sum, 1e-12, 0.0));
  EXPECT_EQ(b.e1.initial.sup_upper, 0.0);
  // AND e2 has its bound too, and the invariant-set certificate's 0.3092 is 20x looser
  EXPECT_GT(b.e2_bound, 0.0);
  EXPECT_GT(0.3092 / b.e1_bound, 20.0);
  EXPECT_NE(b.why.find("not the paper's rho"), std::string::npos) << b.why;
}

TEST(PeakGainTest, BsGainsGetABoundWithoutRho) {
  // GIVEN the BS attitude gains (l = 1: the paper's rho is 0, no Lyapunov certificate)
  ASSERT_EQ(controller::AnalyzeGains(kBsAttitude).rho, 0.0);
  const DecayProblem p = Problem(kBsAttitude, 0.35, 0.5, 0.5);
  EXPECT_FALSE(CertifyInvariantSet(p, ProofResult{}, 0.0).certified);
  // WHEN bounded by the peak gain THEN it is certified: only A Hurwitz is needed
  const PeakGainBound b = TightChannelBound(p, DecayPoint{});
  ASSERT_TRUE(b.certified) << b.why;
  EXPECT_TRUE(CompareNear(b.e1_bound, 0.0147059, 1e-5, 0.0));
  EXPECT_GT(b.contraction.mu, 0.0);
}

TEST(PeakGainTest, BoundIsRefusedWhenEReachesKb) {
  // GIVEN inputs so large that the linear part alone reaches kb
  const PeakGainBound huge = TightChannelBound(Problem(kIaobsAttitude, 0.35, 100.0, 0.5), DecayPoint{});
  EXPECT_FALSE(huge.certified);
  EXPECT_NE(huge.why.find("reaches kb"), std::string::npos) << huge.why;
  // GIVEN the linear part at 97% of kb: delta(0.97 kb) ~ 110 kb, the fixed point reaches kb
  const PeakGainBound ref = TightChannelBound(Problem(kIaobsAttitude, 0.35, 1.0, 0.0), DecayPoint{});
  ASSERT_TRUE(ref.certified);
  const double xi = 0.97 * 0.35 / ref.e1.inputs[0].l1_upper;
  const PeakGainBound near = TightChannelBound(Problem(kIaobsAttitude, 0.35, xi, 0.0), DecayPoint{});
  EXPECT_FALSE(near.certified);
  EXPECT_LT(near.linear_bound, 0.35);
  EXPECT_NE(near.why.find("fixed point"), std::string::npos) << near.why;
  // AND a non-Hurwitz channel (l = 0) and a start at the barrier are refused, with the reason
  const PeakGainBound no_obs = TightChannelBound(Problem({7.4261, 4.2764, 0.0, 0.2265}, 0.35, 0.5, 0.5), DecayPoint{});
  EXPECT_FALSE(no_obs.certified);
  EXPECT_NE(no_obs.why.find("not verified Hurwitz"), std::string::npos) << no_obs.why;
  const PeakGainBound at_kb = TightChannelBound(Problem(kIaobsAttitude, 0.35, 0.5, 0.5), DecayPoint{0.35, 0, 0, 0});
  EXPECT_FALSE(at_kb.certified);
  // AND invalid options name the field
  PeakGainOptions bad;
  bad.step_scale = 0.0;
  try {
    (void)TightChannelBound(Problem(kIaobsAttitude, 0.35, 0.5, 0.5), DecayPoint{}, bad);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("peak_gain.step_scale = 0"), std::string::npos) << e.what();
  }
}

TEST(PeakGainTest, InitialStateEntersThroughTheJointPeak) {
  // GIVEN a start off the origin WHEN bounded THEN E is at least |e1(0)|, sup|z0| and the
  // inputs' part, and below their sum: z0 peaks early, the inputs' part late, and the bound
  // takes sup_t (|z0(t)| + sum_i bound_i int_0^t |h_i|), not the sum of the two sups
  const DecayPoint x0{0.05, 0.2, -0.1, 0.3};
  const PeakGainBound b = TightChannelBound(Problem(kIaobsAttitude, 0.35, 0.5, 0.5), x0);
  ASSERT_TRUE(b.certified) << b.why;
  const double inputs = 0.5 * b.e1.inputs[0].l1_upper + 0.5 * b.e1.inputs[1].l1_upper;
  EXPECT_GE(b.e1.initial.sup_upper, 0.05);
  EXPECT_GE(b.linear_bound, b.e1.initial.sup_upper);
  EXPECT_GE(b.linear_bound, inputs);
  EXPECT_LT(b.linear_bound, b.e1.initial.sup_upper + inputs);
  EXPECT_GT(b.e1_bound, b.linear_bound);
  EXPECT_GE(b.e2.initial.sup_upper, 0.2);
  EXPECT_GE(b.e2_bound, b.e2.initial.sup_upper);
  // AND the step records that served it are dropped
  EXPECT_TRUE(b.e1.initial.step_sup.empty());
  EXPECT_TRUE(b.e1.inputs[0].partial_l1.empty());
}

}  // namespace
}  // namespace tricert::verify
