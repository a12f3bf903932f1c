// Tests of sim/turbulence.h: the Dryden low-altitude model (MIL-F-8785C / MIL-HDBK-1797),
// its exact discretisation, the spectra and variances of the sampled gust, and the gust as
// the full vehicle flies it ([turbulence] in a scenario).

#include "sim/turbulence.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
#include <vector>

#include "common/errors.h"
#include "sim/closed_loop.h"
#include "sim/scenario.h"
#include "sim/simulate.h"
#include "tests/common/compare.h"
#include "tests/common/files.h"

namespace tricert::sim {
namespace {

using testing::CompareNear;
using testing::kSourceDir;

constexpr double kFt = 0.3048;
const std::string kFullHover = kSourceDir + "/scenarios/paper_case1_full_hover.toml";

TEST(DrydenParametersTest, FollowTheLowAltitudeFormulasAndTheStatedRules) {
  // GIVEN W20 = 15 kt (7.72 m/s) at h = 100 ft, V = 20 m/s (reference numbers by hand:
  // 0.2593^-0.4 = 1.7158487, 100 / 0.2593^1.2 = 505.16933)
  TurbulenceConfig c;
  c.wind_speed_20ft_m_s = 15 * 1852.0 / 3600.0;
  const DrydenParameters p = MakeDrydenParameters(c, 100 * kFt, 20.0, 0.3);
  // THEN sigma_w = 0.1 W20, sigma_u = sigma_v = sigma_w / 0.2593^0.4 (= 1.71585 sigma_w),
  // L_w = h, L_u = L_v = h / 0.2593^1.2 (= 505.169 ft): 0.177 + 0.000823 * 100 = 0.2593
  const double sw = 0.1 * c.wind_speed_20ft_m_s;
  EXPECT_TRUE(CompareNear(p.sigma_m_s[2], sw, 1e-15, 0));
  EXPECT_TRUE(CompareNear(p.sigma_m_s[0], 1.7158487 * sw, 1e-7, 0));
  EXPECT_EQ(p.sigma_m_s[0], p.sigma_m_s[1]);
  EXPECT_TRUE(CompareNear(p.length_m[2], 100 * kFt, 1e-15, 0));
  EXPECT_TRUE(CompareNear(p.length_m[0], 505.16933 * kFt, 1e-7, 0));
  EXPECT_EQ(p.length_m[0], p.length_m[1]);
  EXPECT_EQ(p.airspeed_m_s, 20.0);
  EXPECT_EQ(p.heading_rad, 0.3);
  // AND below min_altitude_m (10 ft) the scales use min_altitude_m; below min_airspeed_m_s
  // (5 m/s) V is min_airspeed_m_s; a given airspeed_m_s replaces the nominal one
  EXPECT_EQ(MakeDrydenParameters(c, 1.0, 20.0, 0).altitude_m, 10 * kFt);
  EXPECT_EQ(MakeDrydenParameters(c, 10.0, 0.0, 0).airspeed_m_s, 5.0);
  c.airspeed_m_s = 12.0;
  EXPECT_EQ(MakeDrydenParameters(c, 10.0, 0.0, 0).airspeed_m_s, 12.0);
  // AND each PSD integrates to sigma^2 over [0, inf) (substitution w = V tan(t) / L)
  for (int axis = 0; axis < 3; ++axis) {
    const double l = p.length_m[axis], v = p.airspeed_m_s;
    double integral = 0;
    constexpr int kN = 200000;
    for (int i = 0; i < kN; ++i) {
      const double t = (i + 0.5) * (std::numbers::pi / 2) / kN;
      const double w = v * std::tan(t) / l;
      integral += p.Psd(axis, w) * (v / l) / (std::cos(t) * std::cos(t)) * (std::numbers::pi / 2) / kN;
    }
    EXPECT_TRUE(CompareNear(integral, p.sigma_m_s[axis] * p.sigma_m_s[axis], 1e-8, 0)) << "axis " << axis;
  }
}

/// The Dryden autocorrelation at lag tau: R_u = s^2 e^{-b tau}, R_v,w = s^2 e^{-b tau} (1 - b tau / 2).
double Autocorrelation(int order, double sigma, double beta, double tau) {
  const double e = std::exp(-beta * std::abs(tau));
  return sigma * sigma * e * (order == 1 ? 1.0 : 1.0 - beta * std::abs(tau) / 2);
}

TEST(DrydenFilterTest, TheDiscreteSequenceHasTheContinuousAutocorrelationExactly) {
  // GIVEN first- and second-order filters over corner-to-sample ratios from 2e-5 (a 1000 ft
  // scale at 5 m/s, 1 ms samples) to 2 (a 3 m scale at 60 m/s, 0.1 s)
  struct Case { double length_m, v, t; };
  for (const Case c : {Case{304.8, 5.0, 0.001}, Case{67.4, 15.0, 0.01}, Case{10.0, 5.0, 0.01}, Case{3.0, 60.0, 0.1}}) {
    for (int order : {1, 2}) {
      SCOPED_TRACE("order " + std::to_string(order) + ", L " + std::to_string(c.length_m) + ", T " + std::to_string(c.t));
      const double sigma = 1.3;
      const DrydenFilter f(order, sigma, c.length_m, c.v, c.t);
      const auto& P = f.p();
      const auto& F = f.phi();
      const auto& Q = f.q();
      const auto& C = f.c();
      // WHEN the stationary covariance is propagated one sample: Phi P Phi^T + Q_d
      // THEN it is P again (the discrete noise has the integrated noise's covariance)
      if (order == 1) {
        EXPECT_TRUE(CompareNear(F[0] * P[0] * F[0] + Q[0], P[0], 1e-13, 0));
      } else {
        for (int i = 0; i < 2; ++i) {
          for (int j = 0; j < 2; ++j) {
            double v = Q[2 * i + j];
            for (int a = 0; a < 2; ++a) {
              for (int b = 0; b < 2; ++b) v += F[2 * i + a] * P[2 * a + b] * F[2 * j + b];
            }
            EXPECT_TRUE(CompareNear(v, P[2 * i + j], 1e-12, 1e-13 * P[0] + 1e-13 * P[3])) << i << j;
          }
        }
      }
      // AND the output's lag-k covariance C Phi^k P C^T is R(k T) of the continuous process
      std::array<double, 2> pc = {P[0] * C[0] + P[1] * C[1], P[2] * C[0] + P[3] * C[1]};  // P C^T
      for (int k = 0; k <= 200; ++k) {
        const double cov = C[0] * pc[0] + C[1] * pc[1];
        const double expected = Autocorrelation(order, sigma, c.v / c.length_m, k * c.t);
        ASSERT_TRUE(CompareNear(cov, expected, 1e-11, 1e-12 * sigma * sigma)) << "lag " << k;
        pc = order == 1 ? std::array<double, 2>{F[0] * pc[0], 0.0}
                        : std::array<double, 2>{F[0] * pc[0] + F[1] * pc[1], F[2] * pc[0] + F[3] * pc[1]};
      }
    }
  }
}

/// Welch's averaged periodogram (Hann window, 50% overlap), one-sided, per Hz.
std::vector<double> Welch(const std::vector<double>& x, int segment, double dt) {
  std::vector<double> w(static_cast<std::size_t>(segment)), psd(static_cast<std::size_t>(segment / 2 + 1), 0.0);
  double w2 = 0;
  for (int n = 0; n < segment; ++n) {
    w[n] = 0.5 - 0.5 * std::cos(2 * std::numbers::pi * n / segment);
    w2 += w[n] * w[n];
  }
  int count = 0;
  std::vector<std::complex<double>> tw(static_cast<std::size_t>(segment));
  for (int n = 0; n < segment; ++n) tw[n] = std::polar(1.0, -2 * std::numbers::pi * n / segment);
  for (std::size_t start = 0; start + segment <= x.size(); start += segment / 2, ++count) {
    // radix-2 FFT of the windowed segment
    std::vector<std::complex<double>> a(static_cast<std::size_t>(segment));
    for (int n = 0; n < segment; ++n) a[n] = x[start + n] * w[n];
    for (int i = 1, j = 0; i < segment; ++i) {
      int bit = segment >> 1;
      for (; j & bit; bit >>= 1) j ^= bit;
      j ^= bit;
      if (i < j) std::swap(a[i], a[j]);
    }
    for (int len = 2; len <= segment; len <<= 1) {
      for (int i = 0; i < segment; i += len) {
        for (int k = 0; k < len / 2; ++k) {
          const auto u = a[i + k], v = a[i + k + len / 2] * tw[k * (segment / len)];
          a[i + k] = u + v;
          a[i + k + len / 2] = u - v;
        }
      }
    }
    for (int k = 0; k <= segment / 2; ++k) psd[k] += 2.0 * dt * std::norm(a[k]) / w2;
  }
  for (auto& p : psd) p /= count;
  return psd;
}

TEST(DrydenTurbulenceTest, SpectraMatchTheDrydenPsdsAndVariancesMatchSigma) {
  // GIVEN the moderate low-altitude case the hover test flies (W20 = 15 kt at h = 10 m) at
  // V = 15 m/s, sampled at 100 Hz, 2^18 samples (44 min of flight), seed 2026
  TurbulenceConfig c;
  c.wind_speed_20ft_m_s = 7.72;
  const DrydenParameters p = MakeDrydenParameters(c, 10.0, 15.0, 0.0);
  constexpr double kDt = 0.01;
  constexpr int kN = 1 << 18, kSegment = 4096;
  const DrydenTurbulence turbulence(p, kDt, 2026);
  std::array<std::vector<double>, 3> g;
  for (int k = 0; k < kN; ++k) {
    const auto v = turbulence.GustAxes(k);
    for (int i = 0; i < 3; ++i) g[i].push_back(v[i]);
  }
  for (int axis = 0; axis < 3; ++axis) {
    SCOPED_TRACE("axis " + std::to_string(axis));
    // WHEN the Welch estimate (4096-sample Hann segments, 50% overlap: 127 segments) is
    // averaged over bands of 32 bins from 8 bins (0.195 Hz) to 5 Hz (fs/20)
    const std::vector<double> welch = Welch(g[axis], kSegment, kDt);
    const double df = 1.0 / (kSegment * kDt);
    double worst = 0;
    for (int b = 8; b + 32 <= static_cast<int>(5.0 / df); b += 32) {
      double est = 0, model = 0;
      for (int k = b; k < b + 32; ++k) {
        est += welch[k];
        model += 2 * std::numbers::pi * p.Psd(axis, 2 * std::numbers::pi * k * df);  // per Hz
      }
      worst = std::max(worst, std::abs(est / model - 1));
      if (std::getenv("TRICERT_PRINT_BANDS")) std::printf("  axis %d band %.3f Hz: %+.4f\n", axis, b * df, est / model - 1);
      // THEN each band is within 10% of the analytic Dryden PSD: the band average's standard
      // error is ~2.3% (measured: the 16-bin bands scatter by 3.3% rms; 127 segments, Hann's
      // neighbour correlation), so 10% is > 4 standard errors; aliasing at fs/20 adds < 1% and
      // the window's leakage 8 bins above the u corner (0.035 Hz) < 1e-4
      EXPECT_TRUE(CompareNear(est, model, 0.10, 0)) << "band from " << b * df << " Hz";
    }
    std::printf("axis %d: worst band error %.3f\n", axis, worst);
  }
  // AND the variances over 2^22 samples are sigma^2 within 5 standard errors of the sample
  // variance, SE^2 = (2 / N) sum_k R(k T)^2 (a Gaussian sequence with autocorrelation R)
  constexpr int kLong = 1 << 22;
  std::array<double, 3> sum2{};
  const DrydenTurbulence longer(p, kDt, 7);
  for (int k = 0; k < kLong; ++k) {
    const auto v = longer.GustAxes(k);
    for (int i = 0; i < 3; ++i) sum2[i] += v[i] * v[i];
  }
  for (int axis = 0; axis < 3; ++axis) {
    const double beta = p.airspeed_m_s / p.length_m[axis];
    const double s = p.sigma_m_s[axis];
    double sr2 = 0;
    for (int k = -200000; k <= 200000; ++k) sr2 += std::pow(Autocorrelation(axis == 0 ? 1 : 2, s, beta, k * kDt), 2);
    const double se = std::sqrt(2.0 / kLong * sr2);
    EXPECT_TRUE(CompareNear(sum2[axis] / kLong, s * s, 0, 5 * se)) << "axis " << axis << ", SE " << se;
  }
}

TEST(DrydenTurbulenceTest, TheGustIsAPureFunctionOfSeedAndSample) {
  // GIVEN two instances of one seed and one of another
  TurbulenceConfig c;
  c.wind_speed_20ft_m_s = 7.72;
  const DrydenParameters p = MakeDrydenParameters(c, 10.0, 5.0, 0.7);
  const DrydenTurbulence a(p, 0.01, 11), b(p, 0.01, 11), other(p, 0.01, 12);
  // WHEN one is asked forward and the other backward
  std::vector<std::array<double, 3>> fwd, bwd(50);
  for (int k = 0; k < 50; ++k) fwd.push_back(a.GustNed(k));
  for (int k = 50; k-- > 0;) bwd[k] = b.GustNed(k);
  // THEN every sample is bit-identical, and another seed differs
  for (int k = 0; k < 50; ++k) {
    for (int i = 0; i < 3; ++i) ASSERT_EQ(std::bit_cast<std::uint64_t>(fwd[k][i]), std::bit_cast<std::uint64_t>(bwd[k][i]));
  }
  EXPECT_NE(other.GustNed(10)[0], fwd[10][0]);
  // AND the NED gust is the axes' gust turned by the heading (u along it, v to its right)
  const auto ax = a.GustAxes(20), ned = a.GustNed(20);
  EXPECT_TRUE(CompareNear(ned[0], std::cos(0.7) * ax[0] - std::sin(0.7) * ax[1], 1e-15, 1e-15));
  EXPECT_TRUE(CompareNear(ned[1], std::sin(0.7) * ax[0] + std::cos(0.7) * ax[1], 1e-15, 1e-15));
  EXPECT_EQ(ned[2], ax[2]);
}

// ---- [turbulence] in a scenario ----

std::string Edit(const std::string& from, const std::string& to) {
  return testing::ReadTextWithLine(kFullHover, from, to);
}
/// The full-vehicle hover scenario: paper_case1_full_hover with the circle replaced by a
/// hover at `altitude` from rest at the reference (`initial_h`), plus `extra` before [barrier].
std::string FullHover(const std::string& extra, const std::string& altitude = "altitude_m = 10.0",
                      const std::string& initial_h = "h_m = 10.0") {
  std::string text = Edit("type = \"circle\"\nradius_m = 5.0\nperiod_s = 12.0\naltitude_m = 10.0\n",
                          "type = \"hover\"\n" + altitude + "\n");
  const auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    if (at != std::string::npos) text.replace(at, from.size(), to);
  };
  replace("h_m = 9.7\nx_m = 0.5\ny_m = -0.3\nroll_rad = 0.1\npitch_rad = -0.1\nyaw_rad = 0.2\n",
          initial_h + "\nx_m = 0.0\ny_m = 0.0\n");
  replace("[barrier]", extra + "\n[barrier]");
  return text;
}

std::string LoadError(const std::string& text) {
  try {
    LoadScenarioFromString(text, "turbulence.toml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

void ExpectBitIdentical(const SimulationResult& a, const SimulationResult& b) {
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    for (int i = 0; i < 12; ++i) {
      ASSERT_EQ(std::bit_cast<std::uint64_t>(a.samples[k].x[i]), std::bit_cast<std::uint64_t>(b.samples[k].x[i]))
          << "sample " << k << " state " << i;
    }
    ASSERT_EQ(std::bit_cast<std::uint64_t>(a.samples[k].u1_N), std::bit_cast<std::uint64_t>(b.samples[k].u1_N));
    ASSERT_EQ(std::bit_cast<std::uint64_t>(a.samples[k].airspeed_m_s),
              std::bit_cast<std::uint64_t>(b.samples[k].airspeed_m_s));
  }
}

TEST(TurbulenceScenarioTest, NoGustReproducesTheCalmFlightBitForBit) {
  // GIVEN the full-vehicle hover circle with a steady wind, without [turbulence], with
  // W20 = 0, and with a gust that is disabled
  const std::string wind = "[wind]\nnorth_m_s = 3.0\neast_m_s = -1.0\n";
  RunOptions o;
  o.record = true;
  for (Mode mode : {Mode::kSampled, Mode::kContinuous}) {
    o.mode = mode;
    SCOPED_TRACE(ModeName(mode));
    const std::string base = testing::ReadTextWithLine(kFullHover, "[barrier]", wind + "\n[barrier]");
    const Scenario calm = LoadScenarioFromString(base, "calm.toml");
    const auto with = [&](const std::string& table) {
      return LoadScenarioFromString(testing::ReadTextWithLine(kFullHover, "[barrier]", wind + table + "\n[barrier]"),
                                    "t.toml");
    };
    const Scenario zero = with("[turbulence]\nwind_speed_20ft_m_s = 0.0\n");
    const Scenario off = with("[turbulence]\nwind_speed_20ft_m_s = 7.72\nenabled = false\n");
    EXPECT_FALSE(zero.TurbulenceActive());
    // WHEN each flies
    const SimulationResult r_calm = Simulate(calm, o);
    ASSERT_TRUE(r_calm.integration_ok) << r_calm.integration_message;
    // THEN the flights are bit-identical (the same samples, the same integration)
    ExpectBitIdentical(r_calm, Simulate(zero, o));
    ExpectBitIdentical(r_calm, Simulate(off, o));
  }
}

TEST(TurbulenceScenarioTest, ThePlantFliesTheSteadyWindPlusTheGustOfEachSample) {
  // GIVEN the full hover with a steady wind blowing east and W20 = 15 kt
  const Scenario s = LoadScenarioFromString(
      FullHover("[wind]\neast_m_s = 4.0\n\n[turbulence]\nwind_speed_20ft_m_s = 7.72\n"), "gusty.toml");
  ASSERT_TRUE(s.TurbulenceActive());
  // THEN the model's parameters follow the stated rules: h = 10 m, V = |wind| = 5 m/s (the
  // minimum, the wind being 4 m/s), the gust's u axis along the wind (east)
  const DrydenParameters p = s.Dryden();
  EXPECT_EQ(p.altitude_m, 10.0);
  EXPECT_EQ(p.airspeed_m_s, 5.0);
  EXPECT_TRUE(CompareNear(p.heading_rad, std::numbers::pi / 2, 1e-15, 0));
  // WHEN the closed loop holds the inputs of samples 0..99
  ClosedLoop loop(s, "", s.seed);
  const DrydenTurbulence reference(p, s.integration.sample_period_s, s.seed);
  std::vector<double> x = loop.plant().InitialState();
  std::vector<double> z(static_cast<std::size_t>(loop.controller().num_states()));
  loop.controller().InitialState(loop.Measure(0, loop.plant().ControlView(x.data())), loop.ReferenceAt(0.0), z.data());
  for (std::int64_t k = 0; k < 100; ++k) {
    const auto y = loop.Measure(k, loop.plant().ControlView(x.data()));
    auto out = loop.controller().CalcOutput(y, loop.ReferenceAt(0.01 * k), z.data());
    const HeldInput h = loop.Hold(k, 0.01 * k, x.data(), y, &out);
    // THEN the held wind is [wind] + the gust of sample k, in NED
    const auto g = reference.GustNed(k);
    EXPECT_EQ(h.wind_ned_m_s[0], 0.0 + g[0]);
    EXPECT_EQ(h.wind_ned_m_s[1], 4.0 + g[1]);
    EXPECT_EQ(h.wind_ned_m_s[2], 0.0 + g[2]);
  }
  // AND the reference's known wind is the steady part only (a wind estimator does not see
  // turbulence; only transition scenarios pass it on)
  EXPECT_EQ(loop.ReferenceAt(0.5).wind_ned_m_s, (std::array<double, 3>{}));
}

TEST(TurbulenceScenarioTest, AFullVehicleHoverInModerateTurbulenceFlies) {
  // GIVEN the full vehicle hovering at 10 m from rest at the reference in W20 = 15 kt
  // (7.72 m/s), calm mean wind (V is then the 5 m/s minimum), 12 s, in both modes
  const Scenario s = LoadScenarioFromString(FullHover("[turbulence]\nwind_speed_20ft_m_s = 7.72\n"), "hover_gust.toml");
  const Scenario calm_s = LoadScenarioFromString(FullHover(""), "hover.toml");
  for (Mode mode : {Mode::kSampled, Mode::kContinuous}) {
    SCOPED_TRACE(ModeName(mode));
    RunOptions o;
    o.mode = mode;
    // WHEN it flies, and the calm hover flies
    const SimulationResult r = Simulate(s, o);
    const SimulationResult calm = Simulate(calm_s, o);
    // THEN the integration covers the flight, and the gust moves the vehicle: every position
    // channel's barrier use is larger than in calm air, where the vehicle rests at the reference
    ASSERT_TRUE(r.integration_ok) << r.integration_message;
    ASSERT_TRUE(calm.integration_ok) << calm.integration_message;
    EXPECT_EQ(r.t_end, s.duration_s);
    std::printf("%s: max |e1|/kb per channel (h, x, y, roll, pitch, yaw):", ModeName(mode));
    for (int i = 0; i < r.num_channels; ++i) {
      std::printf(" %.3f (calm %.3f)", r.channels[i].max_barrier_ratio, calm.channels[i].max_barrier_ratio);
    }
    std::printf("\n");
    for (int i = 0; i < 3; ++i) EXPECT_GT(r.channels[i].max_barrier_ratio, calm.channels[i].max_barrier_ratio) << i;
  }
}

TEST(TurbulenceScenarioTest, BadValuesAndOtherPlantsAreRefusedWithFieldValueAndRange) {
  struct Case { std::string text, says; };
  const std::vector<Case> cases = {
      {FullHover("[turbulence]\nwind_speed_20ft_m_s = -1.0\n"),
       "turbulence.wind_speed_20ft_m_s = -1 m/s: expected a value in [0, 30] m/s"},
      {FullHover("[turbulence]\nwind_speed_20ft_m_s = 7.0\nmin_altitude_m = 1.0\n"),
       "turbulence.min_altitude_m = 1 m: expected a value in [3.048, 304.8] m"},
      {FullHover("[turbulence]\nwind_speed_20ft_m_s = 7.0\nairspeed_m_s = 2.0\n"),
       "turbulence.airspeed_m_s = 2 m/s: expected a value in [5, 100] m/s"},
      {FullHover("[turbulence]\nwind_speed_20ft_m_s = 7.0\nmin_airspeed_m_s = 0.0\n"),
       "turbulence.min_airspeed_m_s = 0 m/s: expected a value in [1, 100] m/s"},
      {FullHover("[turbulence]\nwind_speed_20ft_m_s = 7.0\nseed = 3\n"), "unknown field turbulence.seed"},
      {FullHover("[turbulence]\nwind_speed_20ft_m_s = 7.0\n", "altitude_m = 400.0", "h_m = 400.0"),
       "reference.altitude_m = 400 m: expected a value <= 304.8 m"},
      {testing::ReadTextWithLine(testing::kCase1, "[barrier]", "[turbulence]\nwind_speed_20ft_m_s = 7.0\n\n[barrier]"),
       "turbulence.wind_speed_20ft_m_s = 7 m/s: expected no [turbulence]"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.says);
    const std::string m = LoadError(c.text);
    EXPECT_NE(m.find(c.says), std::string::npos) << m;
    EXPECT_NE(m.find("turbulence.toml:"), std::string::npos) << m;  // with the file's line and column
  }
  // AND a scenario built in C++ is refused the same way, naming the field path
  Scenario s = LoadScenario(testing::kCase1);
  s.turbulence = TurbulenceConfig{};
  try {
    ValidateOrThrow(s);
    ADD_FAILURE() << "turbulence accepted on the cascade";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.info().field, "turbulence.wind_speed_20ft_m_s");
  }
}

}  // namespace
}  // namespace tricert::sim
