// Tests of verify/metrics.h: per-channel performance metrics of a recorded flight and the
// controller comparison table.
//
// The reference answers are closed forms of hand-made error signals; each tolerance is the
// discretisation error of the rule the metric uses (trapezoid: (h^2/12) [f'(T) - f'(0)] +
// O(h^4); linear interpolation of a crossing: (h^2/8) max|e''| / |e'|; a sampled maximum:
// max|e''| (h/2)^2 / 2), not a guessed slack.

#include "verify/metrics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/common/compare.h"

namespace tricert::verify {
namespace {

using ::tricert::testing::CompareNear;

/// Uniform sample times 0, h, ..., n h.
std::vector<double> Times(double h, int n) {
  std::vector<double> t(n + 1);
  for (int k = 0; k <= n; ++k) t[k] = k * h;
  return t;
}
template <class F>
std::vector<double> Eval(const std::vector<double>& t, F f) {
  std::vector<double> e;
  for (double tk : t) e.push_back(f(tk));
  return e;
}

// ---- e(t) = e0 exp(-t) on [0, T] ----

constexpr double kE0 = 0.5, kT = 6.0, kH = 0.01;
constexpr int kN = 600;

TEST(MetricsTest, ExponentialDecayIntegralsMatchTheClosedFormsToTheTrapezoidError) {
  // GIVEN e(t) = e0 exp(-t) sampled every h = 0.01 s on [0, 6]
  const auto t = Times(kH, kN);
  const auto e = Eval(t, [](double s) { return kE0 * std::exp(-s); });
  // WHEN its metrics are computed
  const ChannelMetrics m = ComputeChannelMetrics(t, e, 0.0, 0.02);
  // THEN IAE = e0 (1 - e^-T), plus the trapezoid error (h^2/12) [f'(T) - f'(0)] with
  // f' = -e0 e^-t; the remainder is O(h^4) ~ 1e-10, allowed 1e-9
  const double eT = std::exp(-kT);
  const double iae = kE0 * (1 - eT);
  const double iae_err = kH * kH / 12 * (kE0 * (1 - eT));
  EXPECT_TRUE(CompareNear(m.iae, iae + iae_err, 0.0, 1e-9));
  // AND the trapezoid error is really there (the check is sharp: without it, it fails)
  EXPECT_FALSE(CompareNear(m.iae, iae, 0.0, 1e-9));
  // AND ITAE = int t e0 e^-t = e0 (1 - (1 + T) e^-T), trapezoid error with
  // f' = e0 (1 - t) e^-t: (h^2/12) e0 [(1 - T) e^-T - 1]
  const double itae = kE0 * (1 - (1 + kT) * eT);
  const double itae_err = kH * kH / 12 * kE0 * ((1 - kT) * eT - 1);
  EXPECT_TRUE(CompareNear(m.itae, itae + itae_err, 0.0, 1e-9));
  // AND RMS^2 T = int e0^2 e^-2t = e0^2 (1 - e^-2T)/2, trapezoid error with
  // f' = -2 e0^2 e^-2t: (h^2/12) 2 e0^2 (1 - e^-2T); the square root's is half relative
  const double ise = kE0 * kE0 * (1 - eT * eT) / 2 + kH * kH / 12 * 2 * kE0 * kE0 * (1 - eT * eT);
  EXPECT_TRUE(CompareNear(m.rms, std::sqrt(ise / kT), 0.0, 1e-9));
  // AND max |e| = e0 (the first sample), and it never crosses zero: no overshoot
  EXPECT_EQ(m.max_abs, kE0);
  EXPECT_EQ(m.e0, kE0);
  ASSERT_TRUE(m.overshoot.has_value());
  EXPECT_EQ(*m.overshoot, 0.0);
}

TEST(MetricsTest, ExponentialDecaySettlesWhereItCrossesTheBand) {
  // GIVEN the same decay WHEN the band is 2 % of e0 (floor 1 mm below it)
  const auto t = Times(kH, kN);
  const auto e = Eval(t, [](double s) { return kE0 * std::exp(-s); });
  const ChannelMetrics m = ComputeChannelMetrics(t, e, 0.001, 0.02);
  // THEN the band is 0.01 and the settling time is ln(50), within the linear interpolation
  // error (h^2/8) max|e''|/|e'| = h^2/8 (e'' = -e' = e for an exponential; 1 % margin for
  // the variation over one step)
  EXPECT_EQ(m.settling_band, 0.02 * kE0);
  ASSERT_TRUE(m.settling_time_s.has_value());
  EXPECT_TRUE(CompareNear(*m.settling_time_s, std::log(50.0), 0.0, 1.01 * kH * kH / 8));
  // AND with a floor above 2 % (5 cm) the floor is the band: t_s = ln(0.5 / 0.05) = ln(10)
  const ChannelMetrics mf = ComputeChannelMetrics(t, e, 0.05, 0.02);
  EXPECT_EQ(mf.settling_band, 0.05);
  ASSERT_TRUE(mf.settling_time_s.has_value());
  EXPECT_TRUE(CompareNear(*mf.settling_time_s, std::log(10.0), 0.0, 1.01 * kH * kH / 8));
}

// ---- A second-order step response: known overshoot and settling ----

/// Error of the unit-step response of wn^2/(s^2 + 2 zeta wn s + wn^2) scaled by e0:
/// e = e0 e^(-sigma t) (cos(wd t) + (sigma/wd) sin(wd t)), sigma = zeta wn.
struct SecondOrder {
  double e0{-0.5}, zeta{0.3}, wn{2.0};
  double sigma() const { return zeta * wn; }
  double wd() const { return wn * std::sqrt(1 - zeta * zeta); }
  double e(double t) const {
    return e0 * std::exp(-sigma() * t) * (std::cos(wd() * t) + sigma() / wd() * std::sin(wd() * t));
  }
  double e_dot(double t) const { return -e0 * wn * wn / wd() * std::exp(-sigma() * t) * std::sin(wd() * t); }
  double e_ddot(double t) const {
    return -e0 * wn * wn / wd() * std::exp(-sigma() * t) *
           (wd() * std::cos(wd() * t) - sigma() * std::sin(wd() * t));
  }
  /// Classical overshoot exp(-pi zeta / sqrt(1 - zeta^2)), at t_p = pi / wd.
  double overshoot() const { return std::exp(-std::numbers::pi * zeta / std::sqrt(1 - zeta * zeta)); }
};

TEST(MetricsTest, StepResponseOvershootIsTheClassicalOne) {
  // GIVEN the error of a zeta = 0.3, wn = 2 rad/s step response (overshoot 37.2 %), starting
  // below its reference (e0 = -0.5 m), sampled every h = 0.013 s (t_p = 1.6467 s falls
  // between samples) for 10 s
  const SecondOrder so;
  const double h = 0.013;
  const auto t = Times(h, 770);
  const auto e = Eval(t, [&](double s) { return so.e(s); });
  // WHEN its metrics are computed
  const ChannelMetrics m = ComputeChannelMetrics(t, e, 0.001, 0.02);
  // THEN the overshoot is exp(-pi zeta / sqrt(1 - zeta^2)) less the sampled maximum's
  // shortfall, at most |e''(t_p)| (h/2)^2 / 2 / |e0| = wn^2 OS h^2 / 8
  ASSERT_TRUE(m.overshoot.has_value());
  const double os = so.overshoot();
  const double shortfall = so.wn * so.wn * os * h * h / 8;
  EXPECT_LE(*m.overshoot, os);
  EXPECT_GE(*m.overshoot, os - shortfall);
  std::cout << "[ measured ] overshoot " << *m.overshoot << " vs " << os << " (allowed shortfall "
            << shortfall << ")\n";
  // AND max |e| = |e0|: the overshoot peak (0.186 m) is below the initial error
  EXPECT_EQ(m.max_abs, 0.5);
}

TEST(MetricsTest, DecayingOscillationSettlesAtItsLastBandCrossing) {
  // GIVEN the same oscillation and the 2 % band (1 cm)
  const SecondOrder so;
  const double b = 0.02 * 0.5;
  // AND its exact settling time: the last t with |e(t)| = b, found here on the analytic
  // function (scan back from 10 s at 1e-4 s, then bisection to 1e-13 s)
  double hi = 10.0, lo = 10.0;
  while (std::abs(so.e(lo)) <= b) lo -= 1e-4;
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (std::abs(so.e(mid)) > b ? lo : hi) = mid;
  }
  const double ts_exact = hi;
  ASSERT_GT(ts_exact, 4.0);
  ASSERT_LT(ts_exact, 8.0);
  // WHEN sampled every h = 0.013 s and the metrics computed
  const double h = 0.013;
  const auto t = Times(h, 770);
  const auto e = Eval(t, [&](double s) { return so.e(s); });
  const ChannelMetrics m = ComputeChannelMetrics(t, e, 0.001, 0.02);
  // THEN the settling time is the exact one within the linear-interpolation error
  // (h^2/8) max|e''| / |e'| around the crossing (max over +-h of it)
  double e2 = 0.0;
  for (double s = ts_exact - h; s <= ts_exact + h; s += h / 20) e2 = std::max(e2, std::abs(so.e_ddot(s)));
  const double slope = std::abs(so.e_dot(ts_exact));
  ASSERT_GT(slope, 0.01);  // a clean crossing, not a grazing peak
  ASSERT_TRUE(m.settling_time_s.has_value());
  EXPECT_TRUE(CompareNear(*m.settling_time_s, ts_exact, 0.0, h * h / 8 * e2 / slope));
  std::cout << "[ measured ] settling " << *m.settling_time_s << " s vs exact " << ts_exact << " s\n";
  // AND the IAE of the oscillating error matches the analytic one within the trapezoid
  // bound T h^2/12 max|e''| (the sign changes add nodes; each lobe is integrated exactly
  // from the antiderivative of e between consecutive zeros of e)
  double iae_exact = 0.0;
  {
    // The primitive of e, from int e^(at) cos(bt) and int e^(at) sin(bt) with a = -sigma,
    // b = wd, a^2 + b^2 = wn^2:
    //   P(t) = e0 e^(-sigma t) (-2 sigma cos(wd t) + (wd - sigma^2/wd) sin(wd t)) / wn^2
    // (P' = e, checked by a central difference: its error ~ 1e-12 h^2 e''' plus rounding
    // 1e-16 / 1e-6, allowed 1e-8)
    const double sg = so.sigma(), wd = so.wd(), wn2 = so.wn * so.wn;
    auto P = [&](double s) {
      return so.e0 * std::exp(-sg * s) * (-2 * sg * std::cos(wd * s) + (wd - sg * sg / wd) * std::sin(wd * s)) / wn2;
    };
    for (double s : {0.3, 1.0, 2.7}) {
      EXPECT_TRUE(CompareNear((P(s + 1e-6) - P(s - 1e-6)) / 2e-6, so.e(s), 0.0, 1e-8)) << s;
    }
    double a = 0.0;
    const double t_end = t.back();
    // zeros of e: tan(wd t) = -wd / sigma
    const double z0 = (std::numbers::pi - std::atan(so.wd() / so.sigma())) / so.wd();
    for (int k = 0;; ++k) {
      const double z = z0 + k * std::numbers::pi / so.wd();
      const double bnd = std::min(z, t_end);
      iae_exact += std::abs(P(bnd) - P(a));
      a = bnd;
      if (z >= t_end) break;
    }
  }
  double e2max = 0.0;
  for (double s = 0; s <= t.back(); s += 1e-3) e2max = std::max(e2max, std::abs(so.e_ddot(s)));
  EXPECT_TRUE(CompareNear(m.iae, iae_exact, 0.0, t.back() * h * h / 12 * e2max));
}

TEST(MetricsTest, ZeroCrossingIsANodeOfTheAbsoluteIntegrals) {
  // GIVEN e = 1, -1 one second apart (e_lin crosses zero at 0.5 s)
  // WHEN the metrics are computed
  const ChannelMetrics m = ComputeChannelMetrics({0.0, 1.0}, {1.0, -1.0}, 0.0, 0.02);
  // THEN IAE is the two triangles' 0.25 + 0.25 (not the plain trapezoid's 1), and ITAE is
  // the trapezoid with the node at 0.5: 0.5 (0 * 1 * 0.5) + 0.5 (1 * 1 * 0.5) = 0.25
  EXPECT_EQ(m.iae, 0.5);
  EXPECT_EQ(m.itae, 0.25);
  // AND RMS is the plain trapezoid's sqrt((1 + 1)/2 / 1) = 1, overshoot 100 %
  EXPECT_EQ(m.rms, 1.0);
  ASSERT_TRUE(m.overshoot.has_value());
  EXPECT_EQ(*m.overshoot, 1.0);
  // AND it has not settled (the last sample is outside the 2 % band)
  EXPECT_FALSE(m.settling_time_s.has_value());
}

TEST(MetricsTest, EdgeCasesOfOvershootAndSettling) {
  // GIVEN an error that starts on the reference (e0 = 0, e.g. behind a command filter)
  const ChannelMetrics m0 = ComputeChannelMetrics({0.0, 1.0, 2.0}, {0.0, 0.002, 0.001}, 0.005, 0.02);
  // THEN the overshoot is undefined and the flight settled at once (every sample in band)
  EXPECT_FALSE(m0.overshoot.has_value());
  ASSERT_TRUE(m0.settling_time_s.has_value());
  EXPECT_EQ(*m0.settling_time_s, 0.0);
  // GIVEN one sample THEN the integrals are 0 and the RMS is |e0|
  const ChannelMetrics m1 = ComputeChannelMetrics({3.0}, {-0.2}, 0.0, 0.02);
  EXPECT_EQ(m1.iae, 0.0);
  EXPECT_EQ(m1.rms, 0.2);
  EXPECT_FALSE(m1.settling_time_s.has_value());
  // GIVEN a diverged sample (NaN) THEN it counts as infinite, never as a pass
  const ChannelMetrics mn = ComputeChannelMetrics({0.0, 1.0, 2.0}, {0.1, std::nan(""), 0.0}, 0.01, 0.02);
  EXPECT_TRUE(std::isinf(mn.iae));
  EXPECT_TRUE(std::isinf(mn.max_abs));
  EXPECT_TRUE(std::isinf(mn.rms));
  ASSERT_TRUE(mn.settling_time_s.has_value());
  EXPECT_EQ(*mn.settling_time_s, 2.0);  // settled only from the sample after the NaN
}

TEST(MetricsTest, InvalidInputsThrowWithWhatWasExpected) {
  auto msg = [](auto f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(msg([] { ComputeChannelMetrics({}, {}, 0.0, 0.02); }),
            "ComputeChannelMetrics: expected at least one sample, got 0");
  EXPECT_EQ(msg([] { ComputeChannelMetrics({0.0, 1.0}, {0.0}, 0.0, 0.02); }),
            "ComputeChannelMetrics: expected as many errors as times, got 1 and 2");
  EXPECT_EQ(msg([] { ComputeChannelMetrics({0.0, 1.0, 1.0}, {0.0, 0.0, 0.0}, 0.0, 0.02); }),
            "ComputeChannelMetrics: expected strictly increasing times, got t[2] = 1 after 1");
  EXPECT_EQ(msg([] { ComputeChannelMetrics({std::nan(""), 1.0}, {0.0, 0.0}, 0.0, 0.02); }),
            "ComputeChannelMetrics: expected finite times, got t[0] = nan");
  EXPECT_EQ(msg([] { ComputeChannelMetrics({0.0}, {0.0}, -1.0, 0.02); }),
            "ComputeChannelMetrics: expected a settling floor >= 0, got -1");
  MetricsOptions o;
  o.num_channels = 7;
  EXPECT_EQ(msg([&] { ComputeMetrics({sim::Sample{}}, o, "x"); }),
            "ComputeMetrics: expected num_channels in [1, 6], got 7");
  o = MetricsOptions{};
  o.window_start_s = 5.0;
  EXPECT_EQ(msg([&] { ComputeMetrics({sim::Sample{}}, o, "x"); }),
            "ComputeMetrics: expected at least one sample at t >= 5, got none of 1");
  o = MetricsOptions{};
  o.thrust_limit_N = 0.0;
  EXPECT_EQ(msg([&] { ComputeMetrics({sim::Sample{}}, o, "x"); }),
            "ComputeMetrics: expected a thrust limit > 0, got 0");
}

// ---- A recorded flight ----

/// A hand-made flight: altitude error e0 exp(-t), x error 0.3 exp(-2t), the rest zero;
/// u1 = 100 - 10 t, moments peaking at known values.
std::vector<sim::Sample> MakeFlight(double h, int n) {
  std::vector<sim::Sample> s(n + 1);
  for (int k = 0; k <= n; ++k) {
    const double t = k * h;
    s[k].t = t;
    s[k].e1_true[0] = kE0 * std::exp(-t);
    s[k].e1_true[1] = 0.3 * std::exp(-2 * t);
    s[k].e1_meas = s[k].e1_true;
    s[k].u1_N = 100.0 - 10.0 * t;
    s[k].moment_Nm = {k == 3 ? -12.0 : 1.0, k == 7 ? 6.0 : 0.0, -0.5};
  }
  return s;
}

TEST(MetricsTest, FlightMetricsPerChannelAndActuators) {
  // GIVEN the hand-made flight over [0, 6] s at 100 Hz and limits 225 N, (30, 30, 10) N m
  const auto s = MakeFlight(kH, kN);
  MetricsOptions o;
  o.thrust_limit_N = 225.0;
  o.moment_limit_Nm = std::array<double, 3>{30.0, 30.0, 10.0};
  // WHEN its metrics are computed
  const FlightMetrics f = ComputeMetrics(s, o, "PID");
  // THEN each channel's are ComputeChannelMetrics' of its e1_true
  std::vector<double> t, e;
  for (const auto& smp : s) {
    t.push_back(smp.t);
    e.push_back(smp.e1_true[1]);
  }
  const ChannelMetrics cx = ComputeChannelMetrics(t, e, o.settling_floor[1], o.settling_fraction);
  EXPECT_EQ(f.channels[1].iae, cx.iae);
  EXPECT_EQ(f.channels[1].settling_time_s, cx.settling_time_s);
  // AND x's IAE is 0.3 (1 - e^-12)/2 plus its trapezoid error (h^2/12) 0.6 (1 - e^-12)
  EXPECT_TRUE(CompareNear(f.channels[1].iae, 0.15 * (1 - std::exp(-12.0)) + kH * kH / 12 * 0.6 * (1 - std::exp(-12.0)),
                          0.0, 1e-9));
  // AND a channel with zero error has zero metrics and no overshoot
  EXPECT_EQ(f.channels[4].iae, 0.0);
  EXPECT_FALSE(f.channels[4].overshoot.has_value());
  // AND the actuator peaks and their fractions
  EXPECT_EQ(f.peak_thrust_N, 100.0);
  EXPECT_EQ(f.peak_moment_Nm[0], 12.0);
  EXPECT_EQ(f.peak_moment_Nm[1], 6.0);
  EXPECT_EQ(f.peak_moment_Nm[2], 0.5);
  ASSERT_TRUE(f.peak_thrust_fraction.has_value());
  EXPECT_TRUE(CompareNear(*f.peak_thrust_fraction, 100.0 / 225.0, 1e-15, 0.0));
  ASSERT_TRUE(f.peak_moment_fraction.has_value());
  EXPECT_TRUE(CompareNear((*f.peak_moment_fraction)[0], 0.4, 1e-15, 0.0));
  EXPECT_TRUE(CompareNear((*f.peak_moment_fraction)[2], 0.05, 1e-15, 0.0));
  EXPECT_EQ(f.num_samples, s.size());
  EXPECT_EQ(f.t_end, s.back().t);
}

TEST(MetricsTest, WindowStartsTheMetricsLater) {
  // GIVEN the flight and a window from t = 4 s
  const auto s = MakeFlight(kH, kN);
  MetricsOptions o;
  o.window_start_s = 4.0 - 1e-9;
  const FlightMetrics f = ComputeMetrics(s, o, "PID");
  // THEN t0 = 4, e0 = e0 e^-4, IAE = e0 (e^-4 - e^-6) plus its trapezoid error, ITAE is
  // measured from t0, and the peak thrust is that of the window (100 - 40)
  EXPECT_TRUE(CompareNear(f.t0, 4.0, 1e-14, 0.0));
  EXPECT_TRUE(CompareNear(f.channels[0].e0, kE0 * std::exp(-4.0), 1e-12, 0.0));
  const double a = std::exp(-4.0), b = std::exp(-6.0);
  EXPECT_TRUE(CompareNear(f.channels[0].iae, kE0 * (a - b) + kH * kH / 12 * kE0 * (a - b), 0.0, 1e-12));
  // int_0^2 tau e0 e^-4 e^-tau = e0 e^-4 (1 - 3 e^-2); trapezoid error (h^2/12) e0 e^-4 ((1-2) e^-2 - 1)
  const double itae = kE0 * a * (1 - 3 * std::exp(-2.0)) + kH * kH / 12 * kE0 * a * (-std::exp(-2.0) - 1);
  EXPECT_TRUE(CompareNear(f.channels[0].itae, itae, 0.0, 1e-11));
  EXPECT_TRUE(CompareNear(f.peak_thrust_N, 60.0, 1e-12, 0.0));
}

}  // namespace
}  // namespace tricert::verify
