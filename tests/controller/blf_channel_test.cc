// Tests of controller/blf_channel.h: one BLF backstepping channel (doc 01 s5).
//
// The channel is driven in its continuous form (CalcOutput, then CalcStateDerivative with
// the input as applied) on the model x1' = x2, x2' = a x2 + v + d(t), integrated by a
// fixed-step RK4 written here, so that the closed-loop error dynamics of doc 01 s5 can be
// checked term by term against the right-hand side, not against finite differences.

#include "controller/blf_channel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <numbers>
#include <string>
#include <utility>

#include "common/rng.h"
#include "common/scalars.h"
#include "controller/status.h"
#include "tests/common/compare.h"
#include "tests/common/scalar_types.h"

namespace tricert::controller {
namespace {

using ::tricert::testing::CompareNear;
using ::tricert::testing::Tolerance;

// The channel's step never throws (doc 00), for every scalar of the list.
template <typename T>
constexpr bool kChannelIsNoexcept =
    noexcept(std::declval<const BlfChannel<T>&>().CalcOutput(
        std::declval<const ChannelInput<T>&>(), std::declval<const ChannelState<T>&>())) &&
    noexcept(std::declval<const BlfChannel<T>&>().CalcStateDerivative(
        std::declval<const ChannelInput<T>&>(), std::declval<const ChannelOutput<T>&>(),
        std::declval<const T&>())) &&
    noexcept(std::declval<const BlfChannel<T>&>().InitialState(std::declval<const ChannelInput<T>&>()));
static_assert(kChannelIsNoexcept<double>);
static_assert(kChannelIsNoexcept<float>);

// ---- The test problem: reference, disturbance and their derivatives (closed form) ----

double Ref(double t) { return std::sin(0.5 * t); }
double RefDot(double t) { return 0.5 * std::cos(0.5 * t); }
double RefDdot(double t) { return -0.25 * std::sin(0.5 * t); }
double RefDddot(double t) { return -0.125 * std::cos(0.5 * t); }
/// d = 0.4 cos t + 0.6 sin 2t (doc 01 s7's d5).
double Dist(double t) { return 0.4 * std::cos(t) + 0.6 * std::sin(2 * t); }
double DistDot(double t) { return -0.4 * std::sin(t) + 1.2 * std::cos(2 * t); }

/// The exact solution of dtilde' = d'(t) - l dtilde, dtilde(0) = dtilde0. For each
/// harmonic A sin(wt) + B cos(wt) of d', the particular solution is P sin(wt) + Q cos(wt)
/// with l P - w Q = A, w P + l Q = B, i.e. P = (l A + w B)/(l^2 + w^2),
/// Q = (l B - w A)/(l^2 + w^2); the homogeneous part decays as exp(-l t).
double DtildeExact(double t, double l, double dtilde0) {
  struct Harmonic { double w, a, b; };
  constexpr Harmonic kH[] = {{1.0, -0.4, 0.0}, {2.0, 0.0, 1.2}};  // d' above
  double yp = 0.0, yp0 = 0.0;
  for (const auto& h : kH) {
    const double den = l * l + h.w * h.w;
    const double p = (l * h.a + h.w * h.b) / den, q = (l * h.b - h.w * h.a) / den;
    yp += p * std::sin(h.w * t) + q * std::cos(h.w * t);
    yp0 += q;
  }
  return yp + (dtilde0 - yp0) * std::exp(-l * t);
}

/// The barrier term of doc 01 s5, computed here independently of the channel.
double BarrierTerm(double e1, double kb) {
  const double c = std::cos(std::numbers::pi * e1 * e1 / (2 * kb * kb));
  return e1 / (c * c);
}

/// Closed loop of one channel: z = (x1, x2, xc, p).
using Z = std::array<double, 4>;

struct Loop {
  BlfChannel<double> channel;
  double a;
  ChannelInput<double> In(double t, const Z& z) const { return {z[0], z[1], Ref(t), RefDot(t)}; }
  Z Rhs(double t, const Z& z) const {
    const auto in = In(t, z);
    const auto out = channel.CalcOutput(in, {z[2], z[3]});
    const auto ds = channel.CalcStateDerivative(in, out, out.v);
    return {z[1], a * z[1] + out.v + Dist(t), ds.xc, ds.p};
  }
};

Z Axpy(const Z& z, double h, const Z& k) {
  Z r;
  for (int i = 0; i < 4; ++i) r[i] = z[i] + h * k[i];
  return r;
}

/// One classical RK4 step.
Z Rk4Step(const Loop& loop, double t, const Z& z, double h) {
  const Z k1 = loop.Rhs(t, z);
  const Z k2 = loop.Rhs(t + h / 2, Axpy(z, h / 2, k1));
  const Z k3 = loop.Rhs(t + h / 2, Axpy(z, h / 2, k2));
  const Z k4 = loop.Rhs(t + h, Axpy(z, h, k3));
  Z r;
  for (int i = 0; i < 4; ++i) r[i] = z[i] + h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  return r;
}

ChannelConfig TestConfig() {
  ChannelConfig c;
  c.gains = {2.0, 3.0, 10.0, 0.2};  // c_a, c_b, l, tau_s: rho = min(2, 2.5, 9, 2.25) = 2
  c.kb = 1.0;
  c.a = -0.3;
  return c;
}

TEST(BlfChannelTest, ClosedLoopErrorDynamicsHoldExactly) {
  // GIVEN one channel x1' = x2, x2' = a x2 + v + d(t) with d = 0.4 cos t + 0.6 sin 2t,
  // tracking r = sin(t/2) from e1(0) = 0.4 kb, x2(0) = -0.2, the controller started by
  // InitialState (xc' = 0, dhat = 0, so dtilde(0) = d(0))
  const ChannelConfig cfg = TestConfig();
  const double c_a = cfg.gains.c_a, c_b = cfg.gains.c_b, l = cfg.gains.l, tau = cfg.gains.tau_s;
  const double kb = cfg.kb, a = cfg.a;
  const Loop loop{BlfChannel<double>(cfg), a};
  Z z{0.4, -0.2, 0.0, 0.0};
  {
    const auto s0 = loop.channel.InitialState(loop.In(0.0, z));
    z[2] = s0.xc;
    z[3] = s0.p;
  }
  const double dtilde0 = Dist(0.0) - loop.channel.CalcOutput(loop.In(0.0, z), {z[2], z[3]}).dhat;
  ASSERT_EQ(dtilde0, Dist(0.0));

  // WHEN the loop is integrated by RK4 with dt = 1e-4 s over 10 s and sampled every 0.1 s
  constexpr double kDt = 1e-4;
  constexpr int kSteps = 100000, kSampleEvery = 1000;
  double p_scale = 0.0;     // max |p| + l |x2|: the size of the numbers that form dhat
  double worst_dtilde = 0.0, max_e1 = 0.0;
  int samples = 0;
  for (int n = 0; n <= kSteps; ++n) {
    const double t = n * kDt;
    p_scale = std::max(p_scale, std::abs(z[3]) + l * std::abs(z[1]));
    if (n % kSampleEvery == 0) {
      ++samples;
      const auto in = loop.In(t, z);
      const auto out = loop.channel.CalcOutput(in, {z[2], z[3]});
      const auto ds = loop.channel.CalcStateDerivative(in, out, out.v);
      const Z f = loop.Rhs(t, z);
      ASSERT_EQ(out.status, kStatusOk) << "t=" << t << ": the identities assume no clamp";
      max_e1 = std::max(max_e1, std::abs(out.e1));

      // THEN (a) the observer error dtilde = d - dhat is the closed-form solution of
      // dtilde' = d' - l dtilde. RK4 acts on the linear combination dhat = p + l x2 exactly
      // as on the scalar ODE dhat' = l (d - dhat), whose truncation error at h = 1e-4,
      // l = 10 is ~h^5 l^5 |dtilde| / 120 per step (< 1e-16): roundoff dominates. Each step
      // rounds p and x2 (<= eps/2 (|p| + l |x2|)) and the error contracts by (1 - l h) per
      // step, so it stays below eps/2 P / (l h); the final p + l x2 and d - dhat add 2 eps P.
      // Allowed: eps P (1/(l h) + 2) with P = max(|p| + l |x2|) measured along the run.
      const double dtilde = Dist(t) - out.dhat;
      const double exact = DtildeExact(t, l, dtilde0);
      const double tol_dtilde = Tolerance<double>::Rel(1) * p_scale * (1.0 / (l * kDt) + 2.0);
      EXPECT_TRUE(CompareNear(dtilde, exact, 0.0, tol_dtilde)) << "t=" << t;
      worst_dtilde = std::max(worst_dtilde, std::abs(dtilde - exact));

      // THEN (b) the algebraic identities of doc 01 s5, from the right-hand side:
      const double e1 = out.e1, e2 = out.e2;
      const double e1_dot = f[0] - RefDot(t);                 // x1' - r'
      const double alpha_dot = RefDdot(t) - c_a * e1_dot;     // alpha = r' - c_a e1
      const double e2_dot = f[1] - alpha_dot;                 // x2' - alpha'
      const double ef = out.xc_dot - alpha_dot;               // filter error
      const double barrier = BarrierTerm(e1, kb);
      // Each side is a sum of a handful of terms with a few roundings each: allow 8 eps
      // of the sum of the magnitudes that enter (including those inside v).
      const double scale_v = std::abs(a * z[1]) + std::abs(out.dhat) + std::abs(out.xc_dot) +
                             c_b * std::abs(e2) + std::abs(barrier) + std::abs(Dist(t));
      //   e1' = e2 - c_a e1
      EXPECT_TRUE(CompareNear(e1_dot, e2 - c_a * e1, 0.0,
                              Tolerance<double>::Rel(8) * (std::abs(z[1]) + std::abs(RefDot(t)) +
                                                           std::abs(e2) + c_a * std::abs(e1))))
          << "t=" << t;
      //   e2' = dtilde + ef - c_b e2 - e1 / cos(s)^2
      EXPECT_TRUE(CompareNear(e2_dot, dtilde + ef - c_b * e2 - barrier, 0.0,
                              Tolerance<double>::Rel(8) * (scale_v + std::abs(alpha_dot) +
                                                           std::abs(RefDdot(t)) + c_a * std::abs(e1_dot))))
          << "t=" << t;
      //   dtilde' = d' - l dtilde, with dhat' = p' + l x2' from the right-hand side
      const double dhat_dot = ds.p + l * f[1];
      EXPECT_TRUE(CompareNear(DistDot(t) - dhat_dot, DistDot(t) - l * dtilde, 0.0,
                              Tolerance<double>::Rel(8) * l * (scale_v + std::abs(z[3]) + l * std::abs(z[1]))))
          << "t=" << t;
      //   ef' = -ef/tau - alpha'': xc'' = (alpha' - xc')/tau with xc' the state derivative
      const double e1_ddot = f[1] - RefDdot(t);
      const double alpha_ddot = RefDddot(t) - c_a * e1_ddot;
      const double ef_dot = (alpha_dot - ds.xc) / tau - alpha_ddot;
      EXPECT_TRUE(CompareNear(ef_dot, -ef / tau - alpha_ddot, 0.0,
                              Tolerance<double>::Rel(8) * (std::abs(alpha_dot) + std::abs(out.xc_dot)) / tau))
          << "t=" << t;
    }
    if (n < kSteps) z = Rk4Step(loop, t, z, kDt);
  }
  EXPECT_EQ(samples, 101);
  // AND the run stayed inside the barrier (the theorem's claim; e1(0) = 0.4 kb)
  EXPECT_LT(max_e1, kb);
  std::cout << "[ measured ] worst |dtilde - exact| = " << worst_dtilde
            << ", max |e1|/kb = " << max_e1 / kb << "\n";
}

TEST(BlfChannelTest, LawMatchesDocumentedFormula) {
  // GIVEN an arbitrary state inside the barrier
  const ChannelConfig cfg = TestConfig();
  const BlfChannel<double> ch(cfg);
  const ChannelInput<double> in{0.7, -0.4, 0.3, 0.2};
  const ChannelState<double> st{0.5, 1.5};
  // WHEN the law is evaluated
  const auto out = ch.CalcOutput(in, st);
  // THEN each intermediate and v follow doc 01 s5 (computed here from the formulas):
  const double c_a = 2.0, c_b = 3.0, l = 10.0, tau = 0.2, a = -0.3;
  const double e1 = 0.7 - 0.3, alpha = 0.2 - c_a * e1, e2 = -0.4 - alpha;
  const double xc_dot = (alpha - 0.5) / tau, dhat = 1.5 + l * -0.4;
  const double barrier = BarrierTerm(e1, 1.0);
  const double v = -a * -0.4 - dhat + xc_dot - c_b * e2 - barrier;
  // (a few roundings of numbers below 10: 8 eps of 10)
  const double tol = Tolerance<double>::Rel(8) * 10.0;
  EXPECT_TRUE(CompareNear(out.e1, e1, 0.0, tol));
  EXPECT_TRUE(CompareNear(out.alpha, alpha, 0.0, tol));
  EXPECT_TRUE(CompareNear(out.e2, e2, 0.0, tol));
  EXPECT_TRUE(CompareNear(out.xc_dot, xc_dot, 0.0, tol));
  EXPECT_TRUE(CompareNear(out.dhat, dhat, 0.0, tol));
  EXPECT_TRUE(CompareNear(out.barrier, barrier, 0.0, tol));
  EXPECT_TRUE(CompareNear(out.v, v, 0.0, tol));
  EXPECT_EQ(out.status, kStatusOk);
}

TEST(BlfChannelTest, InitialStateStartsFilterAtAlphaAndObserverAtZero) {
  // GIVEN a first measurement off the reference
  const BlfChannel<double> ch(TestConfig());
  const ChannelInput<double> in{0.3, 0.8, -0.1, 0.4};
  // WHEN the channel is initialised and evaluated
  const auto out = ch.CalcOutput(in, ch.InitialState(in));
  // THEN xc' = 0 (xc = alpha(0)) and dhat = 0, both up to one rounding of their terms
  EXPECT_TRUE(CompareNear(out.xc_dot, 0.0, 0.0, 0.0));
  EXPECT_TRUE(CompareNear(out.dhat, 0.0, 0.0, Tolerance<double>::Rel(1) * 10.0 * 0.8));
}

TEST(BlfChannelTest, ObserverUsesTheAppliedInputNotTheCommand) {
  // GIVEN an output v and a different, applied (saturated) input
  const ChannelConfig cfg = TestConfig();
  const BlfChannel<double> ch(cfg);
  const ChannelInput<double> in{0.2, 0.5, 0.0, 0.0};
  const ChannelState<double> st{0.1, -3.0};
  const auto out = ch.CalcOutput(in, st);
  const double v_applied = out.v - 2.0;
  // WHEN the state derivative is taken with the applied input
  const auto ds = ch.CalcStateDerivative(in, out, v_applied);
  // THEN p' = -l (a x2 + v_applied + dhat) and xc' is the output's filter derivative
  const double expected = -cfg.gains.l * (cfg.a * 0.5 + v_applied + out.dhat);
  EXPECT_TRUE(CompareNear(ds.p, expected, 0.0, Tolerance<double>::Rel(4) * 10.0 * 20.0));
  EXPECT_EQ(ds.xc, out.xc_dot);
  // AND it differs from the command's by l * 2
  const auto ds_cmd = ch.CalcStateDerivative(in, out, out.v);
  EXPECT_TRUE(CompareNear(ds.p - ds_cmd.p, cfg.gains.l * 2.0, 0.0, Tolerance<double>::Rel(4) * 200.0));
}

// ---- Barrier clamp (doc 01 s5: clamp the error used in the barrier term) ----

class BarrierClampTest : public ::testing::TestWithParam<double> {};

TEST_P(BarrierClampTest, ClampsAtTheFractionWithoutSignFlip) {
  // GIVEN kb = 0.5, the default clamp 0.95 kb, and a measured |e1| of GetParam() kb
  ChannelConfig cfg = TestConfig();
  cfg.kb = 0.5;
  const BlfChannel<double> ch(cfg);
  const double ratio = GetParam();
  // The barrier term at 0.95 kb; its condition (d ln B / d ln e1 = 1 + 4 s tan s, s =
  // pi 0.95^2 / 2) is ~38, and s itself carries 3 roundings (x 2 s tan s each): allow
  // (7 + 10 s tan s) eps relative
  const double e95 = 0.95 * cfg.kb;
  const double s95 = std::numbers::pi * 0.95 * 0.95 / 2;
  const double b95 = BarrierTerm(e95, cfg.kb);
  const double tol = Tolerance<double>::Rel(7 + 10 * s95 * std::tan(s95));
  for (const double sign : {1.0, -1.0}) {
    // WHEN the measured error is sign * ratio * kb (r = 0, so e1 = x1 exactly)
    const double e1 = sign * ratio * cfg.kb;
    const auto out = ch.CalcOutput({e1, 0.0, 0.0, 0.0}, {0.0, 0.0});
    ASSERT_EQ(out.e1, e1);
    // THEN the output is finite, both clamp bits are right, and the barrier term is the
    // value at 0.95 kb with the sign of e1
    EXPECT_TRUE(std::isfinite(out.v)) << out.v;
    EXPECT_TRUE(out.status & kBarrierClamped) << "status " << out.status;
    EXPECT_EQ((out.status & kBarrierCrossed) != 0, ratio >= 1.0) << "status " << out.status;
    EXPECT_TRUE(CompareNear(out.barrier, sign * b95, tol, 0.0)) << "e1/kb = " << sign * ratio;
    // AND the control pushes back toward the reference: v has the sign of -e1
    EXPECT_LT(sign * out.v, 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(MeasuredRatios, BarrierClampTest, ::testing::Values(0.96, 0.999, 1.0, 1.5, 10.0),
                         [](const ::testing::TestParamInfo<double>& info) {
                           // "0.96" -> "Kb0_96"
                           std::string n = "Kb" + std::to_string(info.param);
                           n.erase(n.find_last_not_of('0') + 1);
                           if (n.back() == '.') n.pop_back();
                           for (char& c : n) c = c == '.' ? '_' : c;
                           return n;
                         });

TEST(BlfChannelTest, BarrierTermBelowTheClampIsTheTangentBarrier) {
  // GIVEN kb = 0.5 and |e1| from 0 to the clamp (0.95 kb itself is not clamped)
  ChannelConfig cfg = TestConfig();
  cfg.kb = 0.5;
  const BlfChannel<double> ch(cfg);
  for (const double ratio : {0.0, 0.1, 0.5, 0.8, 0.9, 0.94, 0.95}) {
    for (const double sign : {1.0, -1.0}) {
      const double e1 = sign * ratio * cfg.kb;
      // WHEN evaluated
      const auto out = ch.CalcOutput({e1, 0.0, 0.0, 0.0}, {0.0, 0.0});
      // THEN no status bit, and the term is e1 / cos(pi e1^2 / (2 kb^2))^2 within its
      // condition (7 + 10 s tan s roundings, see the clamp test)
      const double s = std::numbers::pi * ratio * ratio / 2;
      EXPECT_EQ(out.status, kStatusOk) << ratio;
      EXPECT_TRUE(CompareNear(out.barrier, BarrierTerm(e1, cfg.kb),
                              Tolerance<double>::Rel(7 + 10 * s * std::tan(s)), 0.0))
          << "e1/kb = " << sign * ratio;
    }
  }
}

TEST(BlfChannelTest, BarrierTermIsMonotoneUpToTheClampAndFlatBeyond) {
  // GIVEN 2000 errors from 0 to 2 kb WHEN evaluated THEN the term never decreases (no
  // sign flip past kb, where cos(s) would cross zero) and is constant above the clamp
  ChannelConfig cfg = TestConfig();
  cfg.kb = 0.35;
  const BlfChannel<double> ch(cfg);
  double prev = -1.0;
  const double at_clamp = ch.CalcOutput({0.95 * 0.35, 0.0, 0.0, 0.0}, {0.0, 0.0}).barrier;
  for (int i = 0; i <= 2000; ++i) {
    const double e1 = 2.0 * cfg.kb * i / 2000;
    const double b = ch.CalcOutput({e1, 0.0, 0.0, 0.0}, {0.0, 0.0}).barrier;
    EXPECT_GE(b, prev) << "e1 = " << e1;
    if (e1 > 0.95 * cfg.kb) {
      EXPECT_EQ(b, at_clamp) << "e1 = " << e1;
    }
    prev = b;
  }
}

TEST(BlfChannelTest, ClampFractionIsConfigurable) {
  // GIVEN a clamp at 0.8 kb WHEN |e1| = 0.85 kb THEN clamped, to the value at 0.8 kb
  ChannelConfig cfg = TestConfig();
  cfg.barrier_clamp_fraction = 0.8;
  const BlfChannel<double> ch(cfg);
  const auto out = ch.CalcOutput({0.85, 0.0, 0.0, 0.0}, {0.0, 0.0});
  EXPECT_EQ(out.status, static_cast<std::uint32_t>(kBarrierClamped));
  const double s = std::numbers::pi * 0.64 / 2;
  EXPECT_TRUE(CompareNear(out.barrier, BarrierTerm(0.8, 1.0), Tolerance<double>::Rel(7 + 10 * s * std::tan(s)), 0.0));
}

// ---- float vs double (doc 08 sketch) ----

template <typename T>
class BlfChannelScalarTest : public ::testing::Test {};
TYPED_TEST_SUITE(BlfChannelScalarTest, ::tricert::testing::ReducedPrecisionScalars);

TYPED_TEST(BlfChannelScalarTest, MatchesDoubleReference) {
  using T = TypeParam;
  // GIVEN the paper's roll gains (IAOBS_PAPER, Table 3), kb = 0.35 rad, and 1000 seeded random states
  // with |e1| <= 0.9 kb. The inputs are drawn as T values and given to both channels, so
  // only the arithmetic and the rounding of the gains differ.
  ChannelConfig cfg;
  cfg.gains = {7.4261, 4.2764, 1.3285, 0.2265};
  cfg.kb = 0.35;
  cfg.a = -0.1 / 2.1653;
  const BlfChannel<T> ch_t(cfg);
  const BlfChannel<double> ch_d(cfg);
  const CounterRng rng(8, 1);
  auto uni = [&](std::uint64_t k, std::uint64_t j, double lo, double hi) {
    return lo + (hi - lo) * rng.Uniform(k, j);
  };
  double worst_rel = 0.0, worst_ratio = 0.0;
  for (std::uint64_t k = 0; k < 1000; ++k) {
    const T r = static_cast<T>(uni(k, 0, -1.0, 1.0));
    // |e1| <= 0.9 kb (1 - 1e-6): the margin 3e-7 covers the rounding of r + e to T
    const T x1 = static_cast<T>(static_cast<double>(r) + uni(k, 1, -0.9, 0.9) * (1 - 1e-6) * cfg.kb);
    const T x2 = static_cast<T>(uni(k, 2, -2.0, 2.0));
    const T r_dot = static_cast<T>(uni(k + 500000, 0, -1.0, 1.0));
    const double alpha_d = static_cast<double>(r_dot) - cfg.gains.c_a * (static_cast<double>(x1) - r);
    const T xc = static_cast<T>(alpha_d + uni(k + 500000, 1, -0.5, 0.5));
    const T p = static_cast<T>(uni(k + 500000, 2, -2.0, 2.0) - cfg.gains.l * static_cast<double>(x2));
    // WHEN both evaluate the law
    const auto out_t = ch_t.CalcOutput({x1, x2, r, r_dot}, {xc, p});
    const auto out_d = ch_d.CalcOutput({x1, x2, r, r_dot}, {xc, p});
    ASSERT_EQ(out_d.status, kStatusOk);
    ASSERT_EQ(out_t.status, kStatusOk);
    // THEN v agrees within a first-order rounding bound (u = eps_T / 2 the unit roundoff):
    //   e1 = x1 - r: 1 rounding; alpha = r' - c_a e1: c_a, product, difference (4 with e1);
    //   e2, xc' = (alpha - xc)/tau, dhat = p + l x2, a x2, c_b e2: at most 7 roundings each
    //   of the magnitudes S = |a x2| + |p| + |l x2| + (|alpha| + |xc|)/tau
    //   + c_b (|x2| + |r'| + |c_a e1|) that enter them (before any cancellation);
    //   the barrier B = e1 / cos(s)^2, s = k e1^2: e1's error amplified by its condition
    //   1 + 4 s tan s, the 3 roundings of s by 2 s tan s each, cos (1 ulp = 2u) by 2,
    //   the square and the division: (7 + 10 s tan s) u |B|;
    //   the 4 additions of v: 4 u (S + |B|).
    // Bound: u (11 S + (11 + 10 s tan s) |B|); we allow twice that, i.e. Rel(1) = 2u.
    const double e1 = out_d.e1, s = std::numbers::pi * e1 * e1 / (2 * cfg.kb * cfg.kb);
    const double S = std::abs(cfg.a * x2) + std::abs(static_cast<double>(p)) +
                     std::abs(cfg.gains.l * x2) +
                     (std::abs(out_d.alpha) + std::abs(static_cast<double>(xc))) / cfg.gains.tau_s +
                     cfg.gains.c_b * (std::abs(static_cast<double>(x2)) + std::abs(static_cast<double>(r_dot)) +
                                      cfg.gains.c_a * std::abs(e1));
    const double cond_b = 11 + 10 * s * std::tan(s);
    const double tol = Tolerance<T>::Rel(1) * (11 * S + cond_b * std::abs(out_d.barrier));
    const double v_t = static_cast<double>(out_t.v);
    EXPECT_TRUE(CompareNear(v_t, out_d.v, 0.0, tol)) << "k=" << k << " e1/kb=" << e1 / cfg.kb;
    // AND the barrier term alone within its own condition (7 + 10 s tan s, doubled)
    EXPECT_TRUE(CompareNear(static_cast<double>(out_t.barrier), out_d.barrier,
                            Tolerance<T>::Rel(7 + 10 * s * std::tan(s)), 0.0))
        << "k=" << k;
    worst_rel = std::max(worst_rel, std::abs(v_t - out_d.v) / std::abs(out_d.v));
    worst_ratio = std::max(worst_ratio, std::abs(v_t - out_d.v) / tol);
  }
  std::cout << "[ measured ] float vs double v: worst relative error " << worst_rel
            << " (eps_float = " << Epsilon<T>() << "), worst error / bound " << worst_ratio << "\n";
}

// ---- Every scalar of the list (double, float, interval, MPFR) vs the double reference ----

template <typename T>
class BlfChannelEveryScalarTest : public ::testing::Test {};
TYPED_TEST_SUITE(BlfChannelEveryScalarTest, ::tricert::testing::ControllerScalars);

TYPED_TEST(BlfChannelEveryScalarTest, MatchesDoubleReferenceWithinTheTypesTolerance) {
  using T = TypeParam;
  using ::tricert::testing::FromDouble;
  using ::tricert::testing::ToDouble;
  // GIVEN the shipped roll gains and 1000 seeded states with |e1| <= 0.9 kb, each value
  // drawn as a T and given to both channels as the same number
  ChannelConfig cfg;
  cfg.gains = {7.4261, 4.2764, 1.3285, 0.2265};
  cfg.kb = 0.35;
  cfg.a = -0.1 / 2.1653;
  const BlfChannel<T> ch_t(cfg);
  const BlfChannel<double> ch_d(cfg);
  const CounterRng rng(8, 2);
  for (std::uint64_t k = 0; k < 1000; ++k) {
    auto draw = [&](std::uint64_t j, double lo, double hi) {
      return FromDouble<T>(lo + (hi - lo) * rng.Uniform(k * 2 + j / 4, j % 4));
    };
    const T r = draw(0, -1.0, 1.0);
    const T x1 = FromDouble<T>(ToDouble(r) + (-0.9 + 1.8 * rng.Uniform(k * 2, 1)) * (1 - 1e-6) * cfg.kb);
    const T x2 = draw(2, -2.0, 2.0), r_dot = draw(3, -1.0, 1.0);
    const double alpha = ToDouble(r_dot) - cfg.gains.c_a * (ToDouble(x1) - ToDouble(r));
    const T xc = FromDouble<T>(alpha + (-0.5 + rng.Uniform(k * 2 + 1, 0)));
    const T p = FromDouble<T>(-2.0 + 4.0 * rng.Uniform(k * 2 + 1, 1) - cfg.gains.l * ToDouble(x2));
    // WHEN both evaluate the law
    const auto out_t = ch_t.CalcOutput({x1, x2, r, r_dot}, {xc, p});
    const ChannelInput<double> in_d{ToDouble(x1), ToDouble(x2), ToDouble(r), ToDouble(r_dot)};
    const auto out_d = ch_d.CalcOutput(in_d, {ToDouble(xc), ToDouble(p)});
    // THEN both decided every branch alike (an interval too: the inputs are points)
    ASSERT_EQ(out_t.status, out_d.status) << "k=" << k;
    ASSERT_EQ(out_t.status, kStatusOk) << "k=" << k;
    // AND v and the barrier term agree within the first-order bound of MatchesDoubleReference
    // above, u (11 S + (11 + 10 s tan s) |B|), with u from the coarser of T and double
    // (Tolerance::VsDouble: 2u, and twice that for an interval's ends)
    const double e1 = out_d.e1, s = std::numbers::pi * e1 * e1 / (2 * cfg.kb * cfg.kb);
    const double S = std::abs(cfg.a * ToDouble(x2)) + std::abs(ToDouble(p)) +
                     std::abs(cfg.gains.l * ToDouble(x2)) +
                     (std::abs(out_d.alpha) + std::abs(ToDouble(xc))) / cfg.gains.tau_s +
                     cfg.gains.c_b * (std::abs(ToDouble(x2)) + std::abs(ToDouble(r_dot)) +
                                      cfg.gains.c_a * std::abs(e1));
    const double cond_b = 11 + 10 * s * std::tan(s);
    const double tol = Tolerance<T>::VsDouble(1) * (11 * S + cond_b * std::abs(out_d.barrier));
    EXPECT_TRUE(CompareNear(out_t.v, out_d.v, 0.0, tol)) << "k=" << k;
    EXPECT_TRUE(CompareNear(out_t.barrier, out_d.barrier, Tolerance<T>::VsDouble(7 + 10 * s * std::tan(s)), 0.0))
        << "k=" << k;
    // AND the state derivative with the input as applied (v itself) likewise
    const auto d_t = ch_t.CalcStateDerivative({x1, x2, r, r_dot}, out_t, out_t.v);
    const auto d_d = ch_d.CalcStateDerivative(in_d, out_d, out_d.v);
    EXPECT_TRUE(CompareNear(d_t.p, d_d.p, 0.0, cfg.gains.l * (tol + Tolerance<T>::VsDouble(4) * (std::abs(out_d.v) + S))))
        << "k=" << k;
  }
}

}  // namespace
}  // namespace tricert::controller
