// Tests of sim/simulate.h: closed-loop flights of the paper's cases (doc 01 s6-7), the
// barrier monitor's summaries, determinism, integration failures and a reference answer.
//
// Every full flight costs ~10 ms (Case 1, Case 2 sampled) to ~300 ms (Case 2 continuous
// with held noise: one CVODE restart per sample) in Release, ~20x that under ASan+UBSan
// Debug, so the flights below are few and each test flies only what it checks.

#include "sim/simulate.h"
#include "verify/check_flight.h"

#include <gtest/gtest.h>

#include <bit>
#include <complex>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "model/control_plant.h"
#include "tests/common/compare.h"
#include "tests/common/files.h"
#include "sim/scenario.h"

namespace tricert::sim {
namespace {

using tricert::testing::CompareNear;
using tricert::testing::kCase1;
using tricert::testing::kCase2;
using tricert::testing::kSourceDir;
using tricert::testing::ReadText;
using tricert::testing::ScenarioText;

const std::string kReferenceAnswer = kSourceDir + "/tests/sim/data/paper_case1_iaobs_paper_sampled.json";


/// Case 1 with one integrator step allowed per sample interval: its integration must fail.
Scenario CaseOneWithOneStepPerSample() {
  std::string text = ScenarioText(kCase1);
  const std::string from = "rtol = 1e-8\n";
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos);
  if (at != std::string::npos) text.replace(at, from.size(), from + "max_steps = 1\n");
  return LoadScenarioFromString(text, "paper_case1_max_steps_1.toml");
}

SimulationResult Fly(const Scenario& s, const std::string& gains, Mode mode,
                     bool record = false) {
  RunOptions opt;
  opt.gains = gains;
  opt.mode = mode;
  opt.record = record;
  return Simulate(s, opt);
}

// ---------------------------------------------------------------------------------------
// Both paper cases, both modes, every BLF gain set keeps every channel inside its barrier.

struct FlightCase {
  const char* label;
  const char* file;
  Mode mode;
  const char* gains;
};

void PrintTo(const FlightCase& fc, std::ostream* os) { *os << fc.label; }

class BarrierTest : public ::testing::TestWithParam<FlightCase> {};

TEST_P(BarrierTest, EveryChannelStaysInsideItsBarrier) {
  const FlightCase& fc = GetParam();
  // GIVEN the shipped scenario file
  const Scenario s = LoadScenario(kSourceDir + "/" + fc.file);
  // WHEN it is flown with the gain set in the mode
  const SimulationResult r = Fly(s, fc.gains, fc.mode, /*record=*/true);
  // THEN the integration reached the end and every channel kept |e1| < kb
  ASSERT_TRUE(r.integration_ok) << r.integration_message;
  for (int i = 0; i < r.num_channels; ++i) EXPECT_FALSE(r.channels[i].first_violation_s) << i;
  EXPECT_EQ(r.gains, fc.gains);
  EXPECT_EQ(r.mode, fc.mode);
  EXPECT_TRUE(CompareNear(r.t_end, s.duration_s, 1e-12, 0.0));
  const auto n_samples = std::llround(s.duration_s / s.integration.sample_period_s) + 1;
  EXPECT_EQ(static_cast<long long>(r.samples.size()), n_samples);
  ASSERT_EQ(r.num_channels, s.NumChannels());
  for (int i = 0; i < r.num_channels; ++i) {
    const auto& c = r.channels[i];
    SCOPED_TRACE(model::ChannelName(i));
    EXPECT_FALSE(c.first_violation_s.has_value()) << "at t = " << *c.first_violation_s;
    EXPECT_TRUE(std::isfinite(c.max_barrier_ratio));
    EXPECT_LT(c.max_barrier_ratio, 1.0);
    EXPECT_GE(c.max_barrier_ratio, 0.0);
    EXPECT_TRUE(std::isfinite(c.rms_error));
  }
  if (s.plant == model::PlantKind::kCascade && std::string(fc.gains) != "IAOBS") {
    // Case 1 starts off the reference: h 0.3 m below (0.6 kb), x 0.5 m off (0.5 kb). Doc 01
    // s6: with the paper's sets these initial values are the worst utilisations of the
    // flight (the tool-tuned IAOBS's x, tau_s = 0.011 s, overshoots to 0.549 kb: its own
    // bound is checked by the tuner's barrier term and above).
    EXPECT_TRUE(CompareNear(r.channels[model::kAltitude].max_barrier_ratio, 0.6, 1e-12, 0.0));
    EXPECT_TRUE(CompareNear(r.channels[model::kX].max_barrier_ratio, 0.5, 1e-12, 0.0));
  }
}

INSTANTIATE_TEST_SUITE_P(
    PaperCases, BarrierTest,
    ::testing::Values(
        FlightCase{"case1_continuous_IAOBS_PAPER", "scenarios/paper_case1.toml", Mode::kContinuous, "IAOBS_PAPER"},
        FlightCase{"case1_continuous_BS", "scenarios/paper_case1.toml", Mode::kContinuous, "BS"},
        FlightCase{"case1_sampled_IAOBS_PAPER", "scenarios/paper_case1.toml", Mode::kSampled, "IAOBS_PAPER"},
        FlightCase{"case1_sampled_BS", "scenarios/paper_case1.toml", Mode::kSampled, "BS"},
        FlightCase{"case2_continuous_IAOBS_PAPER", "scenarios/paper_case2.toml", Mode::kContinuous, "IAOBS_PAPER"},
        FlightCase{"case2_continuous_BS", "scenarios/paper_case2.toml", Mode::kContinuous, "BS"},
        FlightCase{"case2_sampled_IAOBS_PAPER", "scenarios/paper_case2.toml", Mode::kSampled, "IAOBS_PAPER"},
        FlightCase{"case2_sampled_BS", "scenarios/paper_case2.toml", Mode::kSampled, "BS"},
        // The tool-tuned default set (scenarios/gains/paper_case1_iaobs*.toml).
        FlightCase{"case1_continuous_IAOBS", "scenarios/paper_case1.toml", Mode::kContinuous, "IAOBS"},
        FlightCase{"case1_sampled_IAOBS", "scenarios/paper_case1.toml", Mode::kSampled, "IAOBS"},
        FlightCase{"case2_continuous_IAOBS", "scenarios/paper_case2.toml", Mode::kContinuous, "IAOBS"},
        FlightCase{"case2_sampled_IAOBS", "scenarios/paper_case2.toml", Mode::kSampled, "IAOBS"}),
    [](const ::testing::TestParamInfo<FlightCase>& info) { return std::string(info.param.label); });

// ---------------------------------------------------------------------------------------
// IAOBS_PAPER tracks the Case 1 circle better than BS after the transient.

TEST(SimulateTest, IaobsPaperHasSmallerSteadyPositionErrorThanBsInCase1) {
  // Measured (rms_error_steady after t = 4 s, seed 1; doc 01 s6's independent simulation:
  // x 0.045 vs 0.084 m, y 0.050 vs 0.097 m):
  //   sampled:    x 0.04449 (IAOBS_PAPER) vs 0.08358 m (BS), y 0.04996 vs 0.09649 m
  //   continuous: x 0.04445 (IAOBS_PAPER) vs 0.08361 m (BS), y 0.04994 vs 0.09648 m
  // i.e. BS/IAOBS_PAPER = 1.88 (x) and 1.93 (y); "about half" is checked as a ratio above 1.5.
  // GIVEN Case 1
  const Scenario s = LoadScenario(kCase1);
  for (Mode mode : {Mode::kSampled, Mode::kContinuous}) {
    SCOPED_TRACE(ModeName(mode));
    // WHEN it is flown with both gain sets
    const auto ia = Fly(s, "IAOBS_PAPER", mode);
    const auto bs = Fly(s, "BS", mode);
    ASSERT_TRUE(ia.integration_ok && bs.integration_ok);
    // THEN IAOBS_PAPER has the smaller steady RMS position error in x and y
    for (int ch : {model::kX, model::kY}) {
      SCOPED_TRACE(model::ChannelName(ch));
      const double e_ia = ia.channels[ch].rms_error_steady.value();
      const double e_bs = bs.channels[ch].rms_error_steady.value();
      std::printf("[ measured ] %s %s rms_error_steady: IAOBS_PAPER %.5f m, BS %.5f m\n", ModeName(mode),
                  model::ChannelName(ch), e_ia, e_bs);
      EXPECT_GT(e_ia, 0.0);
      EXPECT_LT(e_ia, e_bs);
      EXPECT_GT(e_bs / e_ia, 1.5);
      // Same magnitude as the independent simulation (0.045-0.050 m).
      EXPECT_TRUE(CompareNear(e_ia, 0.0475, 0.0, 0.01));
    }
  }
}

// ---------------------------------------------------------------------------------------
// Case 2: the observer tracks the injected d4, d5, d6.

/// paper_case2.toml's text without its [noise] table.
::testing::AssertionResult WithoutNoiseTable(std::string* text) {
  const auto begin = text->find("\n[noise]");
  if (begin == std::string::npos) return ::testing::AssertionFailure() << "no [noise] table";
  const auto next = text->find("\n[", begin + 1);
  text->erase(begin + 1, next == std::string::npos ? std::string::npos : next - begin);
  if (text->find("position_std_m") != std::string::npos) {
    return ::testing::AssertionFailure() << "[noise] keys left after the removal";
  }
  return ::testing::AssertionSuccess();
}

/// The RMS over the recorded samples t >= t0 of the observer's steady-state estimate error
/// for dhat' = l (d - dhat) (doc 01 s5): per term a cos(w t) + b sin(w t) = Re[D e^(iwt)]
/// with D = a - i b, the error d - dhat is Re[D (i w / (i w + l)) e^(iwt)].
double PredictedObserverRms(const std::vector<SinusoidTerm>& terms, double l, double t0,
                            double t1, double dt) {
  double sum = 0.0;
  long n = 0;
  for (long k = std::lround(t0 / dt); k <= std::lround(t1 / dt); ++k) {
    const double t = static_cast<double>(k) * dt;
    double e = 0.0;
    for (const auto& term : terms) {
      const std::complex<double> d(term.cos_amp, -term.sin_amp);
      const std::complex<double> iw(0.0, term.w_rad_s);
      e += std::real(d * iw / (iw + l) * std::exp(iw * t));
    }
    sum += e * e;
    ++n;
  }
  return std::sqrt(sum / static_cast<double>(n));
}

TEST(SimulateTest, Case2ObserverTracksTheInjectedDisturbances) {
  // Observer RMS estimate error |dhat - d| after t = 2 s, IAOBS_PAPER (l = 10), seed 1 (doc 01 s7:
  // an independent simulation without noise reached 0.06-0.08 m/s^2). Measured here:
  //   without noise, sampled:    altitude 0.0578, x 0.0782, y 0.0636 m/s^2
  //   without noise, continuous: altitude 0.0608, x 0.0823, y 0.0668 m/s^2
  //   with the file's noise (std 0.01, bias 0.01 m), sampled: 0.0582, 0.0850, 0.0681 m/s^2
  // The continuous values are the steady-state error of the first-order lag
  // dhat' = l (d - dhat) to 1.2e-7 relative (PredictedObserverRms): the observer lags the
  // disturbance, it does not mis-estimate it. Bounds: 0.1 without noise, 0.15 with it.
  constexpr double kBoundNoNoise = 0.1;   // m/s^2
  constexpr double kBoundWithNoise = 0.15;
  constexpr double kPredictionRelTol = 1e-5;  // measured: <= 1.2e-7
  // GIVEN Case 2 without its noise
  std::string text = ScenarioText(kCase2);
  ASSERT_TRUE(WithoutNoiseTable(&text));
  const Scenario quiet = LoadScenarioFromString(text, "paper_case2_no_noise.toml");
  ASSERT_FALSE(quiet.noise.Any());
  ASSERT_EQ(quiet.noise.position_bias_m, 0.0);
  for (Mode mode : {Mode::kSampled, Mode::kContinuous}) {
    SCOPED_TRACE(ModeName(mode));
    // WHEN it is flown with IAOBS_PAPER
    const auto r = Fly(quiet, "IAOBS_PAPER", mode);
    ASSERT_TRUE(r.integration_ok) << r.integration_message;
    for (int i = 0; i < r.num_channels; ++i) EXPECT_FALSE(r.channels[i].first_violation_s) << i;
    // THEN the observer's estimate error is below the bound in altitude, x and y
    for (int ch : {model::kAltitude, model::kX, model::kY}) {
      const double e = r.channels[ch].observer_rms_vs_injected.value();
      std::printf("[ measured ] no noise, %s, %s: observer RMS %.4f m/s^2\n", ModeName(mode),
                  model::ChannelName(ch), e);
      EXPECT_GT(e, 0.0) << model::ChannelName(ch);
      EXPECT_LT(e, kBoundNoNoise) << model::ChannelName(ch);
      const double predicted =
          PredictedObserverRms(quiet.disturbance.terms[ch], quiet.Gains("IAOBS_PAPER").channel[ch].l,
                               quiet.observer_after_s, quiet.duration_s, quiet.integration.sample_period_s);
      std::printf("[ measured ] predicted by the first-order lag: %.4f m/s^2\n", predicted);
      if (mode == Mode::kContinuous) {
        // The continuous observer is exactly that lag, and the transient from dhat(0) = 0
        // has decayed by e^(-l t0) = e^(-20) at t0 = 2 s.
        EXPECT_TRUE(CompareNear(e, predicted, kPredictionRelTol, 0.0)) << model::ChannelName(ch);
      }
    }
  }
  // GIVEN the file as shipped (noise on inputs and h, x, y, bias 0.01 m)
  const Scenario noisy = LoadScenario(kCase2);
  ASSERT_TRUE(noisy.noise.Any());
  // WHEN it is flown sampled (the file's mode) THEN the estimate stays below the looser bound
  const auto r = Fly(noisy, "IAOBS_PAPER", Mode::kSampled);
  ASSERT_TRUE(r.integration_ok) << r.integration_message;
  for (int ch : {model::kAltitude, model::kX, model::kY}) {
    const double e = r.channels[ch].observer_rms_vs_injected.value();
    std::printf("[ measured ] with noise, sampled, %s: observer RMS %.4f m/s^2\n",
                model::ChannelName(ch), e);
    EXPECT_LT(e, kBoundWithNoise) << model::ChannelName(ch);
  }
}

// ---------------------------------------------------------------------------------------
// Determinism: a run depends only on its seed.

std::uint64_t Bits(double v) { return std::bit_cast<std::uint64_t>(v); }

/// Every field of two samples, bit for bit; names the first field that differs.
::testing::AssertionResult BitIdentical(const Sample& a, const Sample& b) {
  auto same = [](const double* x, const double* y, int n) {
    for (int i = 0; i < n; ++i) {
      if (Bits(x[i]) != Bits(y[i])) return i;
    }
    return -1;
  };
  struct Field {
    const char* name;
    const double* a;
    const double* b;
    int n;
  } fields[] = {{"t", &a.t, &b.t, 1},
                {"x", a.x.data(), b.x.data(), 12},
                {"ref", a.ref.data(), b.ref.data(), 6},
                {"attitude_cmd", a.attitude_cmd.data(), b.attitude_cmd.data(), 3},
                {"e1_true", a.e1_true.data(), b.e1_true.data(), 6},
                {"e1_meas", a.e1_meas.data(), b.e1_meas.data(), 6},
                {"u1_N", &a.u1_N, &b.u1_N, 1},
                {"ux", &a.ux, &b.ux, 1},
                {"uy", &a.uy, &b.uy, 1},
                {"moment_Nm", a.moment_Nm.data(), b.moment_Nm.data(), 3},
                {"d_injected", a.d_injected.data(), b.d_injected.data(), 6},
                {"d_hat", a.d_hat.data(), b.d_hat.data(), 6},
                {"d_effective", a.d_effective.data(), b.d_effective.data(), 6}};
  for (const auto& f : fields) {
    if (const int i = same(f.a, f.b, f.n); i >= 0) {
      std::ostringstream os;
      os.precision(17);
      os << "at t = " << a.t << ": " << f.name << "[" << i << "] " << f.a[i] << " vs " << f.b[i];
      return ::testing::AssertionFailure() << os.str();
    }
  }
  if (a.status != b.status) return ::testing::AssertionFailure() << "status differs at t = " << a.t;
  return ::testing::AssertionSuccess();
}

TEST(SimulateTest, SameSeedIsBitIdenticalAndAnotherSeedDiffers) {
  // GIVEN Case 2 (noise on inputs and measurements)
  const Scenario s = LoadScenario(kCase2);
  RunOptions opt;
  opt.seed = 7;
  // WHEN it is flown twice with the same seed
  const auto a = Simulate(s, opt);
  const auto b = Simulate(s, opt);
  // THEN every recorded sample is bit-identical
  ASSERT_EQ(a.seed, 7u);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  ASSERT_FALSE(a.samples.empty());
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    ASSERT_TRUE(BitIdentical(a.samples[k], b.samples[k])) << "sample " << k;
  }
  for (int i = 0; i < a.num_channels; ++i) {
    EXPECT_EQ(Bits(a.channels[i].rms_error), Bits(b.channels[i].rms_error));
    EXPECT_EQ(Bits(a.channels[i].observer_rms_vs_injected.value()), Bits(b.channels[i].observer_rms_vs_injected.value()));
  }
  // WHEN it is flown with another seed
  opt.seed = 8;
  const auto c = Simulate(s, opt);
  // THEN the measurements differ from the first sample on, and so does the flight
  ASSERT_EQ(a.samples.size(), c.samples.size());
  EXPECT_NE(Bits(a.samples[0].e1_meas[model::kAltitude]), Bits(c.samples[0].e1_meas[model::kAltitude]));
  std::size_t differing = 0;
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    if (!BitIdentical(a.samples[k], c.samples[k])) ++differing;
  }
  EXPECT_GT(differing, a.samples.size() / 2);
  EXPECT_NE(Bits(a.channels[model::kX].rms_error), Bits(c.channels[model::kX].rms_error));
  // The true start is the same: only the noise changed.
  for (int i = 0; i < model::kPlantStateSize; ++i) {
    EXPECT_EQ(Bits(a.samples[0].x[i]), Bits(c.samples[0].x[i])) << "x[" << i << "]";
  }
}

// ---------------------------------------------------------------------------------------
// The continuous controller and its 100 Hz sampled form fly Case 1 alike.

TEST(SimulateTest, ContinuousAndSampledCase1AgreeOnBarrierUse) {
  // Measured |max ratio (continuous) - max ratio (sampled)|, seed 1: the largest is pitch,
  // 0.0213 (IAOBS_PAPER: 0.3098 vs 0.3311) and 0.0230 (BS: 0.3336 vs 0.3566; doc 01 s6's
  // independent simulation: 0.31 vs 0.33 and 0.34 vs 0.36); yaw 0.011 and 0.012; altitude
  // and x 0 (their initial values). Bound 0.05.
  constexpr double kAgreement = 0.05;
  // GIVEN Case 1
  const Scenario s = LoadScenario(kCase1);
  for (const char* gains : {"IAOBS_PAPER", "BS"}) {
    SCOPED_TRACE(gains);
    // WHEN it is flown in both modes
    const auto c = Fly(s, gains, Mode::kContinuous);
    const auto d = Fly(s, gains, Mode::kSampled);
    ASSERT_TRUE(c.integration_ok && d.integration_ok);
    // THEN the max barrier ratios agree within the bound in every channel
    double worst = 0.0;
    for (int i = 0; i < 6; ++i) {
      const double ci = c.channels[i].max_barrier_ratio;
      const double di = d.channels[i].max_barrier_ratio;
      worst = std::max(worst, std::abs(ci - di));
      EXPECT_TRUE(CompareNear(ci, di, 0.0, kAgreement)) << model::ChannelName(i);
    }
    std::printf("[ measured ] %s: max |continuous - sampled| barrier ratio %.4f\n", gains, worst);
  }
}

// ---------------------------------------------------------------------------------------
// An integration failure is a result, not an exception.

TEST(SimulateTest, IntegrationFailureIsReportedNotThrown) {
  // GIVEN Case 1 with one integrator step allowed per sample interval
  const Scenario s = CaseOneWithOneStepPerSample();
  ASSERT_EQ(s.integration.max_steps, 1);
  for (Mode mode : {Mode::kSampled, Mode::kContinuous}) {
    SCOPED_TRACE(ModeName(mode));
    // WHEN it is flown
    SimulationResult r;
    EXPECT_NO_THROW(r = Fly(s, "IAOBS_PAPER", mode));
    // THEN the result says the integration failed, with SUNDIALS' text and the time
    EXPECT_FALSE(r.integration_ok);
    EXPECT_LT(r.t_end, s.duration_s);
    EXPECT_NE(r.integration_message.find("mxstep steps taken before reaching tout"), std::string::npos)
        << r.integration_message;
    EXPECT_NE(r.integration_message.find("failed at t = "), std::string::npos) << r.integration_message;
    // AND the checked flight is inconclusive in every barrier it did not cross, and says why
    verify::CheckOptions c;
    c.integration_budget = false;
    c.attainability = false;
    sim::RunOptions o;
    o.gains = "IAOBS_PAPER";
    o.mode = mode;
    const verify::CheckedFlight f = verify::CheckFlight(s, o, c);
    EXPECT_EQ(verify::BarrierVerdict(f), verify::Verdict::kInconclusive);
    bool said = false;
    for (const auto& why : f.reasons) said = said || why.find("integration failed at t = ") != std::string::npos;
    EXPECT_TRUE(said);
  }
}

TEST(SimulateTest, IntegrationFailureKeepsTheIntegratorStatistics) {
  // GIVEN Case 1 with one integrator step per sample interval
  const Scenario s = CaseOneWithOneStepPerSample();
  // WHEN it fails THEN the statistics say what the integrator did before failing (it
  // evaluated the right-hand side at least to choose its first step)
  const auto r = Fly(s, "IAOBS_PAPER", Mode::kSampled);
  ASSERT_FALSE(r.integration_ok);
  EXPECT_EQ(r.integrator, "ARKODE ERK dormand_prince");
  // (the statistics are copied after the try block, so a failed run keeps them)
  EXPECT_GT(r.stats.steps, 0);
  EXPECT_GT(r.stats.rhs_evals, 0);
}

TEST(SimulateTest, UnknownGainSetThrowsConfigErrorListingTheKnownSets) {
  // GIVEN Case 1 WHEN flown with a gain set it does not define THEN ConfigError names them
  const Scenario s = LoadScenario(kCase1);
  RunOptions opt;
  opt.gains = "NOPE";
  try {
    Simulate(s, opt);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("\"NOPE\""), std::string::npos) << msg;
    EXPECT_NE(msg.find("expected one of"), std::string::npos) << msg;
    EXPECT_NE(msg.find("IAOBS_PAPER"), std::string::npos) << msg;
    EXPECT_NE(msg.find("BS"), std::string::npos) << msg;
  }
}

// ---------------------------------------------------------------------------------------
// Reference answer (house style: SUNDIALS examples' .out files).
//
// tests/sim/data/paper_case1_iaobs_paper_sampled.json holds the per-channel summaries and the
// actuator peaks of scenarios/paper_case1.toml flown with IAOBS_PAPER, sampled, seed 1. To
// regenerate it after an intended change of the results (say why in the commit):
//
//   TRICERT_REGENERATE_REFERENCE=1 build/tests/verify/verify_simulate_test
//       --gtest_filter='SimulateTest.Case1IaobsPaperSampledMatchesReferenceAnswer'
//
// (one command line; the test then writes the file into the source tree and skips), and
// review the diff.
//
// Tolerance: 1e-6 relative (6 digits) plus 1e-9 absolute (m or rad; 10 x atol, for the
// channels whose steady error is ~1e-6). The integration's own error is far below: at the
// scenario's rtol 1e-8 / atol 1e-10, tightening to 1e-10 / 1e-12 moves these numbers by
// <= 3e-12 relative, and another ERK table (Verner 8(5)6) at the same tolerances by <= 4.5e-8
// relative (roll max ratio) -- which is the size of change a reordering of floating-point
// operations (an optimised right-hand side, another compiler or libm) can cause through the
// adaptive step choice. 1e-6 leaves a factor > 20 above that and still catches small real
// changes: raising the attitude c_a from 7.4261 to 7.4268 (1e-4 relative) moves the
// attitude channels' numbers by 7e-6 to 2e-4 relative.
constexpr double kReferenceRelTol = 1e-6;
constexpr double kReferenceAbsTol = 1e-9;

nlohmann::ordered_json Summaries(const Scenario& s, const SimulationResult& r) {
  nlohmann::ordered_json ch = nlohmann::ordered_json::object();
  for (int i = 0; i < r.num_channels; ++i) {
    const auto& c = r.channels[i];
    ch[model::ChannelName(i)] = {{"max_barrier_ratio", c.max_barrier_ratio},
                                 {"rms_error", c.rms_error},
                                 {"rms_error_steady", c.rms_error_steady.value()}};
  }
  return {{"about", "Reference answer of tests/sim/simulate_test.cc (Case1IaobsPaperSampledMatchesReferenceAnswer); "
                    "regenerate as described there"},
          {"scenario", "scenarios/paper_case1.toml"},
          {"gains", r.gains},
          {"mode", ModeName(r.mode)},
          {"seed", r.seed},
          {"rtol", s.integration.rtol},
          {"atol", s.integration.atol},
          {"channels", ch},
          {"peak_thrust_N", r.peak_thrust_N},
          {"peak_moment_Nm", r.peak_moment_Nm}};
}

TEST(SimulateTest, Case1IaobsPaperSampledMatchesReferenceAnswer) {
  // GIVEN Case 1 WHEN flown with IAOBS_PAPER, sampled, seed 1
  const Scenario s = LoadScenario(kCase1);
  RunOptions opt;
  opt.gains = "IAOBS_PAPER";
  opt.mode = Mode::kSampled;
  opt.seed = 1;
  opt.record = false;
  const auto r = Simulate(s, opt);
  ASSERT_TRUE(r.integration_ok) << r.integration_message;
  const auto got = Summaries(s, r);
  if (const char* env = std::getenv("TRICERT_REGENERATE_REFERENCE"); env && std::string(env) == "1") {
    std::ofstream out(kReferenceAnswer, std::ios::binary);
    // 17 significant digits: the file round-trips the doubles exactly.
    out << got.dump(2) << "\n";
    ASSERT_TRUE(out.good()) << "cannot write " << kReferenceAnswer;
    std::printf("[ regenerated ] %s\n", kReferenceAnswer.c_str());  // and compared below, as always
  }
  // THEN every number matches the checked-in answer to the stated tolerance
  std::ifstream in(kReferenceAnswer);
  ASSERT_TRUE(in.good()) << "missing " << kReferenceAnswer;
  const auto want = nlohmann::json::parse(in);
  EXPECT_EQ(want["gains"], "IAOBS_PAPER");
  EXPECT_EQ(want["mode"], "sampled");
  EXPECT_EQ(want["seed"], 1);
  ASSERT_EQ(want["channels"].size(), 6u);
  for (int i = 0; i < 6; ++i) {
    const char* name = model::ChannelName(i);
    for (const char* key : {"max_barrier_ratio", "rms_error", "rms_error_steady"}) {
      EXPECT_TRUE(CompareNear(got["channels"][name][key].get<double>(),
                              want["channels"][name][key].get<double>(), kReferenceRelTol,
                              kReferenceAbsTol))
          << name << "." << key;
    }
  }
  EXPECT_TRUE(CompareNear(r.peak_thrust_N, want["peak_thrust_N"].get<double>(), kReferenceRelTol, 0.0));
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(CompareNear(r.peak_moment_Nm[i], want["peak_moment_Nm"][i].get<double>(),
                            kReferenceRelTol, 0.0))
        << "peak_moment_Nm[" << i << "]";
  }
}

}  // namespace
}  // namespace tricert::sim

namespace tricert::sim {
namespace {

TEST(SimulateTest, AnInterruptedFlightStopsAndItsEmptyWindowsHaveNoSamples) {
  // GIVEN Case 1 and a cancel flag already set (SIGINT before the first step)
  const Scenario s = LoadScenario(kCase1);
  const std::atomic<bool> cancel{true};
  RunOptions opt;
  opt.cancel = &cancel;
  // WHEN flown THEN it stops after the first sample and says so
  const SimulationResult r = Simulate(s, opt);
  EXPECT_TRUE(r.interrupted);
  EXPECT_EQ(r.t_end, 0.0);
  ASSERT_EQ(r.samples.size(), 1u);
  // AND the steady-state and observer windows (from 4 s and 2 s) hold no sample: no
  // samples, never an RMS of 0
  for (int i = 0; i < r.num_channels; ++i) {
    EXPECT_FALSE(r.channels[i].rms_error_steady.has_value()) << i;
    EXPECT_FALSE(r.channels[i].observer_rms_vs_injected.has_value()) << i;
  }
}

}  // namespace
}  // namespace tricert::sim
