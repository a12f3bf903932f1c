// Tests of sim/integrators: accuracy on a problem with a known solution, restarts, the
// reported failure, and that the project's vector kernels change no result (bit for bit).

#include "sim/integrators.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <ostream>
#include <string>

#include "common/errors.h"
#include "tests/common/compare.h"
#include "sim/scenario.h"
#include "sim/simulate.h"

namespace tricert::sim {
namespace {

using tricert::testing::CompareNear;

/// y0' = y1, y1' = -y0 (harmonic oscillator): y0 = cos t, y1 = -sin t.
class Oscillator final : public OdeRhs {
 public:
  void operator()(double, const double* y, double* ydot) override {
    ydot[0] = y[1];
    ydot[1] = -y[0];
    ++calls;
  }
  long calls{0};
};

struct Method {
  const char* label;
  bool cvode;
  const char* name;
};

void PrintTo(const Method& m, std::ostream* os) { *os << m.label; }

class IntegratorAccuracyTest : public ::testing::TestWithParam<Method> {};

TEST_P(IntegratorAccuracyTest, TracksTheExactSolutionAcrossRestarts) {
  // GIVEN the oscillator from (1, 0) at rtol 1e-10
  Oscillator f;
  const double y0[2] = {1.0, 0.0};
  IntegratorOptions opt;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  opt.dense_output = false;  // every interval ends at its stop time (as the sampled mode)
  auto integ = GetParam().cvode ? MakeCvode(f, 2, 0.0, y0, GetParam().name, opt)
                                : MakeArkodeErk(f, 2, 0.0, y0, GetParam().name, opt);
  // WHEN it advances to t = 5 in 0.1 s intervals, restarting at each (as the sampled mode)
  double y[2] = {1.0, 0.0};
  for (int k = 1; k <= 50; ++k) {
    if (k > 1) integ->Restart(0.1 * (k - 1), y);
    integ->AdvanceTo(0.1 * k, y, 0.1 * k);
  }
  // THEN it lands on cos 5, -sin 5; the global error of a tolerance-controlled method is a
  // small multiple of rtol over these 50 intervals (1e-7 leaves a margin of ~100 rtol x 10)
  EXPECT_TRUE(CompareNear(y[0], std::cos(5.0), 0.0, 1e-7));
  EXPECT_TRUE(CompareNear(y[1], -std::sin(5.0), 0.0, 1e-7));
  // AND the counters cross the restarts (ReInit resets CVODE's own: they are banked)
  const auto s = integ->stats();
  EXPECT_EQ(s.restarts, 49);
  EXPECT_EQ(s.rhs_evals, f.calls);
  EXPECT_GT(s.steps, 49);
}

INSTANTIATE_TEST_SUITE_P(Methods, IntegratorAccuracyTest,
                         ::testing::Values(Method{"cvode_bdf", true, "bdf"}, Method{"cvode_adams", true, "adams"},
                                           Method{"erk_dormand_prince", false, "dormand_prince"},
                                           Method{"erk_cash_karp", false, "cash_karp"}),
                         [](const auto& info) { return std::string(info.param.label); });

TEST_P(IntegratorAccuracyTest, InterpolatesBetweenItsStepsWithDenseOutput) {
  // GIVEN the oscillator at rtol 1e-10 with dense output and no stop time (the continuous
  // mode without restarts: the integrator steps past the outputs and interpolates there)
  Oscillator f;
  const double y0[2] = {1.0, 0.0};
  IntegratorOptions opt;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  auto integ = GetParam().cvode ? MakeCvode(f, 2, 0.0, y0, GetParam().name, opt)
                                : MakeArkodeErk(f, 2, 0.0, y0, GetParam().name, opt);
  double y[2] = {1.0, 0.0};
  double worst = 0.0;
  // WHEN asked for y every 1 ms up to t = 5
  for (int k = 1; k <= 5000; ++k) {
    const double t = 0.001 * k;
    integ->AdvanceTo(t, y, HUGE_VAL);
    worst = std::max({worst, std::abs(y[0] - std::cos(t)), std::abs(y[1] + std::sin(t))});
  }
  // THEN every output is on the exact solution to a small multiple of rtol, and far fewer
  // steps than outputs were taken (it interpolated)
  EXPECT_TRUE(CompareNear(worst, 0.0, 0.0, 1e-7));
  EXPECT_LT(integ->stats().steps, 2500);
}

TEST(IntegratorTest, FailureCarriesSundialsMessageAndTime) {
  // GIVEN an integrator allowed a single step per call
  Oscillator f;
  const double y0[2] = {1.0, 0.0};
  IntegratorOptions opt;
  opt.max_steps = 1;
  auto integ = MakeArkodeErk(f, 2, 0.0, y0, "dormand_prince", opt);
  double y[2] = {1.0, 0.0};
  // WHEN asked to cross 100 s THEN it throws SimulationError naming ARKODE, the time and
  // SUNDIALS' own text about the step limit
  try {
    integ->AdvanceTo(100.0, y, 100.0);
    FAIL() << "no SimulationError";
  } catch (const SimulationError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("ARKODE"), std::string::npos) << msg;
    EXPECT_NE(msg.find("t = "), std::string::npos) << msg;
    EXPECT_NE(msg.find("mxstep"), std::string::npos) << msg;
  }
}

TEST(IntegratorTest, UnknownMethodsAreRefusedByName) {
  Oscillator f;
  const double y0[2] = {1.0, 0.0};
  EXPECT_THROW(MakeCvode(f, 2, 0.0, y0, "rk4", {}), SimulationError);
  EXPECT_THROW(MakeArkodeErk(f, 2, 0.0, y0, "heun", {}), SimulationError);
}

/// A factory like SundialsFactory but with the library's own vector kernels.
IntegratorFactory LibraryKernelsFactory() {
  return [](OdeRhs& rhs, int n, double t0, const double* y0, const IntegrationConfig& cfg) {
    IntegratorOptions opt{cfg.rtol, cfg.atol, static_cast<long>(cfg.max_steps)};
    opt.optimized_vector_kernels = false;
    if (cfg.mode == Mode::kSampled) {
      opt.dense_output = false;
      return MakeArkodeErk(rhs, n, t0, y0, cfg.sampled_method, opt);
    }
    return IsCvodeMethod(cfg.continuous_method) ? MakeCvode(rhs, n, t0, y0, cfg.continuous_method, opt)
                                                : MakeArkodeErk(rhs, n, t0, y0, cfg.continuous_method, opt);
  };
}

struct KernelCase {
  const char* label;
  const char* file;
  Mode mode;
  const char* continuous_method;
};

void PrintTo(const KernelCase& c, std::ostream* os) { *os << c.label; }

class VectorKernelTest : public ::testing::TestWithParam<KernelCase> {};

TEST_P(VectorKernelTest, ProjectKernelsAreBitIdenticalToTheLibrarys) {
  // GIVEN a shipped scenario
  Scenario s = LoadScenario(std::string(TRICERT_SOURCE_DIR) + "/" + GetParam().file);
  s.integration.continuous_method = GetParam().continuous_method;
  RunOptions opt;
  opt.mode = GetParam().mode;
  // WHEN it is flown with the project's kernels and with SUNDIALS' own
  const auto fast = Simulate(s, opt);
  const auto lib = Simulate(s, opt, LibraryKernelsFactory());
  // THEN every recorded state and input is the same double, and so are the counters
  ASSERT_TRUE(fast.integration_ok && lib.integration_ok);
  ASSERT_EQ(fast.samples.size(), lib.samples.size());
  for (std::size_t k = 0; k < fast.samples.size(); ++k) {
    const auto &a = fast.samples[k], &b = lib.samples[k];
    ASSERT_EQ(std::memcmp(a.x.data(), b.x.data(), sizeof(double) * a.x.size()), 0) << "sample " << k;
    ASSERT_EQ(std::memcmp(&a.u1_N, &b.u1_N, sizeof(double)), 0) << "sample " << k;
  }
  EXPECT_EQ(fast.stats.steps, lib.stats.steps);
  EXPECT_EQ(fast.stats.rhs_evals, lib.stats.rhs_evals);
}

INSTANTIATE_TEST_SUITE_P(
    Scenarios, VectorKernelTest,
    ::testing::Values(KernelCase{"case1_sampled", "scenarios/paper_case1.toml", Mode::kSampled, "bdf"},
                      KernelCase{"case1_bdf", "scenarios/paper_case1.toml", Mode::kContinuous, "bdf"},
                      KernelCase{"case1_adams", "scenarios/paper_case1.toml", Mode::kContinuous, "adams"},
                      KernelCase{"case2_sampled", "scenarios/paper_case2.toml", Mode::kSampled, "bdf"},
                      KernelCase{"case2_erk", "scenarios/paper_case2.toml", Mode::kContinuous, "dormand_prince"},
                      KernelCase{"case1_erk_dense", "scenarios/paper_case1.toml", Mode::kContinuous, "verner"}),
    [](const auto& info) { return std::string(info.param.label); });

}  // namespace
}  // namespace tricert::sim
