/// @file
/// One closed-loop flight of a scenario (default scenarios/paper_case1.toml with its default
/// gain set, IAOBS: 12 s, 100 Hz control) per mode and integrator, through the same Simulate()
/// the tool runs (doc 02 s3), at the scenario's tolerances (rtol 1e-8, atol 1e-10):
///
///   continuous/cvode_bdf, continuous/cvode_adams  SUNDIALS CVODE, one run with dense output
///   sampled/arkode_dp                             ARKODE ERKStep Dormand-Prince, restarted at
///                                                 every sample instant
///   sampled/odeint_dp5                            the speed peer: Boost.Odeint's controlled
///                                                 runge_kutta_dopri5 (make_controlled(atol,
///                                                 rtol)) on the SAME right-hand side and loop,
///                                                 an Integrator passed to Simulate through its
///                                                 IntegratorFactory
///   sampled/odeint_dp5_rtolX                      the same at the loosest rtol at which it is
///                                                 as accurate as ARKODE (equal accuracy)
///
/// Each runs with RunOptions.record = true (every sample kept, as `tricert simulate` does) and
/// record = false (summaries only). Counters per flight: rhs (right-hand-side calls), steps,
/// restarts, err (max |plant state difference| over all samples against a reference flight of
/// the same mode at rtol 1e-12, atol 1e-14, computed once at start-up, also printed to stderr)
/// and rtf (real-time factor: flight seconds per wall second). At the end: ARKODE / Odeint
/// from the medians. Paired/...: ARKODE and the equal-accuracy Odeint row flown back to back
/// in each iteration (BM_Paired): the ratio to quote on a shared machine.
///
///   build-h3/tricert_bench_closed_loop --benchmark_repetitions=5
///       --benchmark_report_aggregates_only=true [--scenario=FILE]   (one line)

#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <unistd.h>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/errors.h"
#include "sim/integrators.h"
#include "bench/console_color.h"
#include "sim/scenario.h"
#include "sim/simulate.h"

namespace {

namespace v = tricert::sim;
namespace odeint = boost::numeric::odeint;

// ---------------------------------------------------------------------------------------------
// The Boost.Odeint peer.

/// Odeint's controlled dopri5 (embedded 5(4) Dormand-Prince, FSAL) behind tricert's Integrator
/// interface, mirroring the ARKODE wrapper: Restart() drops all history (the FSAL derivative is
/// re-evaluated at the restart point, 1 RHS call), the step size is carried across restarts,
/// AdvanceTo() steps adaptively and lands exactly on tout (the last step is shortened; the
/// unshortened step is what is carried on). Odeint has no dense output here, so it never steps
/// past tout whatever `stop` says. Its error test is Odeint's own, a max norm with weights
/// atol + rtol (|y| + h |y'|), not SUNDIALS' WRMS norm with atol + rtol |y|: in Case 1 the
/// h |y'| term lets the first interval (states at rest, large derivatives) through with an
/// error of 7e-9 at rtol 1e-8, where ARKODE's is 7e-15. Hence the accuracy column and the
/// equal-accuracy row.
template <class State>
class OdeintDopri5 final : public v::Integrator {
 public:
  OdeintDopri5(v::OdeRhs& rhs, int n, double t0, const double* y0, const v::IntegratorOptions& opt)
      : rhs_(rhs),
        n_(n),
        max_steps_(opt.max_steps),
        stepper_(odeint::make_controlled(opt.atol, opt.rtol, odeint::runge_kutta_dopri5<State>())) {
    Resize(x_), Resize(dxdt_);
    Restart(t0, y0);
    stats_.restarts = 0;  // the first start is not a restart
  }

  void Restart(double t, const double* y) override {
    t_ = t;
    std::copy(y, y + n_, x_.begin());
    Eval(x_, dxdt_, t_);  // the held input jumped: the FSAL derivative is stale
    stats_.restarts += 1;
  }

  void AdvanceTo(double tout, double* y, double /*tstop: always lands on tout*/) override {
    auto sys = [this](const State& x, State& dxdt, double t) { Eval(x, dxdt, t); };
    long steps = 0;
    while (t_ < tout) {
      const bool last = t_ + dt_ >= tout;
      double dt = last ? tout - t_ : dt_;
      const double t_before = t_;
      if (odeint::success == stepper_.try_step(sys, x_, dxdt_, t_, dt)) {
        stats_.steps += 1;
        if (last) {
          t_ = tout;                 // exactly, not t + (tout - t)
          dt_ = std::max(dt, dt_);   // carry the unshortened step (or Odeint's larger proposal)
        } else {
          dt_ = dt;
        }
      } else {
        stats_.error_test_failures += 1;
        dt_ = dt;
      }
      if (++steps > max_steps_ || t_ + dt_ == t_before) {
        throw tricert::SimulationError("Odeint dopri5: too many steps or step size underflow at t = " +
                                       std::to_string(t_) + " s");
      }
    }
    std::copy(x_.begin(), x_.begin() + n_, y);
  }

  v::IntegratorStats stats() const override { return stats_; }
  std::string name() const override { return "Boost.Odeint runge_kutta_dopri5 (controlled)"; }

 private:
  void Eval(const State& x, State& dxdt, double t) {
    rhs_(t, x.data(), dxdt.data());
    stats_.rhs_evals += 1;
  }
  void Resize(State& s) const {
    if constexpr (requires { s.resize(std::size_t{0}); }) s.resize(static_cast<std::size_t>(n_));
  }

  using Controlled =
      typename odeint::result_of::make_controlled<odeint::runge_kutta_dopri5<State>>::type;

  v::OdeRhs& rhs_;
  int n_;
  long max_steps_;
  Controlled stepper_;
  State x_{}, dxdt_{};
  double t_{0};
  double dt_{1e-4};  ///< first trial step of the flight; Odeint shrinks it if too large
  v::IntegratorStats stats_;
};

/// Builds the peer from the scenario's tolerances; `static_size` picks std::array for the two
/// state sizes Simulate uses (12: sampled plant, 30: continuous loop), else std::vector
/// (measured: the same speed on Case 1, 0.83 vs 0.85 ms per flight).
v::IntegratorFactory OdeintFactory(bool static_size) {
  return [static_size](v::OdeRhs& rhs, int n, double t0, const double* y0,
                       const v::IntegrationConfig& cfg) -> std::unique_ptr<v::Integrator> {
    const v::IntegratorOptions opt{cfg.rtol, cfg.atol, static_cast<long>(cfg.max_steps)};
    if (static_size && n == tricert::model::kPlantStateSize) {
      return std::make_unique<OdeintDopri5<std::array<double, tricert::model::kPlantStateSize>>>(rhs, n, t0, y0, opt);
    }
    // 30: the continuous loop with the BLF controller (12 plant + 18 controller states).
    constexpr int kBlfContinuous = tricert::model::kPlantStateSize + 18;
    if (static_size && n == kBlfContinuous) {
      return std::make_unique<OdeintDopri5<std::array<double, kBlfContinuous>>>(rhs, n, t0, y0, opt);
    }
    return std::make_unique<OdeintDopri5<std::vector<double>>>(rhs, n, t0, y0, opt);
  };
}

// ---------------------------------------------------------------------------------------------
// The methods and their accuracy.

struct Method {
  std::string name;
  v::Mode mode;
  std::string cvode_method;  ///< continuous mode: "bdf" | "adams"
  bool odeint{false};        ///< the Boost.Odeint peer instead of SUNDIALS
  double rtol{0};            ///< 0: the scenario's; else rtol (and atol = rtol / 100)
};

v::IntegratorFactory FactoryFor(const Method& m) {
  return m.odeint ? OdeintFactory(true) : v::SundialsFactory();
}

/// The scenario as `m` flies it (the integrator choice lives in [integration]).
v::Scenario ScenarioFor(const v::Scenario& base, const Method& m) {
  v::Scenario s = base;
  s.integration.mode = m.mode;
  if (!m.cvode_method.empty()) s.integration.continuous_method = m.cvode_method;
  if (m.rtol > 0) s.integration.rtol = m.rtol, s.integration.atol = m.rtol * 1e-2;
  return s;
}

v::SimulationResult Fly(const v::Scenario& s, const v::IntegratorFactory& f, bool record = true) {
  v::RunOptions opt;
  opt.record = record;
  auto r = v::Simulate(s, opt, f);
  if (!r.integration_ok) throw tricert::SimulationError(r.integrator + ": " + r.integration_message);
  return r;
}

/// max over samples and plant states of |a - b|.
double MaxStateDiff(const v::SimulationResult& a, const v::SimulationResult& b) {
  if (a.samples.size() != b.samples.size()) throw tricert::SimulationError("sample counts differ");
  double d = 0;
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    for (int i = 0; i < tricert::model::kPlantStateSize; ++i) {
      d = std::max(d, std::abs(a.samples[k].x[i] - b.samples[k].x[i]));
    }
  }
  return d;
}

struct Setup {
  v::Scenario scenario;
  std::vector<Method> methods;
  std::map<std::string, double> err;  ///< method name -> max state difference vs reference
};

const char* kArkode = "sampled/arkode_dp";
const char* kOdeint = "sampled/odeint_dp5";

/// Reference flights at rtol 1e-12, atol 1e-14, one per mode, each cross-checked against
/// another method at the same tolerances (the difference is the floor below which errors are
/// not resolved); then every method's error against its mode's reference. The Odeint peer is
/// measured twice: at the scenario's tolerances, and at the loosest rtol (1e-8, 1e-9, ...)
/// at which it is at least as accurate as ARKODE at the scenario's (the equal-accuracy
/// comparison). Printed to stderr.
Setup MakeSetup(const std::string& path) {
  Setup st{v::LoadScenario(path), {}, {}};
  const auto& ic = st.scenario.integration;
  const double duration = st.scenario.duration_s;
  auto reference = [&](v::Mode mode, const char* cvode_method, bool odeint) {
    const Method m{"", mode, cvode_method, odeint, 1e-12};
    return Fly(ScenarioFor(st.scenario, m), FactoryFor(m));
  };
  const auto ref_cont = reference(v::Mode::kContinuous, "bdf", false);
  const auto ref_cont_check = reference(v::Mode::kContinuous, "adams", false);
  const auto ref_samp = reference(v::Mode::kSampled, "", false);        // ARKODE Dormand-Prince
  const auto ref_samp_check = reference(v::Mode::kSampled, "", true);   // Odeint dopri5

  st.methods = {
      {"continuous/cvode_bdf", v::Mode::kContinuous, "bdf"},
      {"continuous/cvode_adams", v::Mode::kContinuous, "adams"},
      {kArkode, v::Mode::kSampled, ""},
      {kOdeint, v::Mode::kSampled, "", true},
  };
  std::fprintf(stderr, "scenario %s (%s), gains %s, %.6g s, rtol %g, atol %g, record = true\n",
               st.scenario.name.c_str(), path.c_str(), ref_samp.gains.c_str(), duration, ic.rtol, ic.atol);
  std::fprintf(stderr, "reference continuous: CVODE bdf, rtol 1e-12, atol 1e-14 (vs CVODE adams there: %.2e)\n",
               MaxStateDiff(ref_cont, ref_cont_check));
  std::fprintf(stderr, "reference sampled:    ARKODE ERK dormand_prince, rtol 1e-12, atol 1e-14 (vs Odeint dopri5 there: %.2e)\n",
               MaxStateDiff(ref_samp, ref_samp_check));
  std::fprintf(stderr, "%-32s %10s %8s %8s %6s  (err: max |x - x_ref| over samples and plant states)\n",
               "method", "err", "rhs", "steps", "etf");
  auto measure = [&](const Method& m) {
    const auto r = Fly(ScenarioFor(st.scenario, m), FactoryFor(m));
    const double e = MaxStateDiff(r, m.mode == v::Mode::kSampled ? ref_samp : ref_cont);
    std::fprintf(stderr, "%-32s %10.2e %8ld %8ld %6ld\n", m.name.c_str(), e, r.stats.rhs_evals, r.stats.steps,
                 r.stats.error_test_failures);
    return st.err[m.name] = e;
  };
  for (const auto& m : st.methods) measure(m);
  for (double rtol = ic.rtol / 10; rtol >= 1e-12 * 0.99; rtol /= 10) {
    char name[64];
    std::snprintf(name, sizeof name, "%s_rtol%.0e", kOdeint, rtol);
    const Method m{name, v::Mode::kSampled, "", true, rtol};
    if (measure(m) <= st.err.at(kArkode) || rtol < 1e-12 * 9.9) {
      st.methods.push_back(m);  // the equal-accuracy peer
      break;
    }
  }
  return st;
}

void BM_Flight(benchmark::State& state, const Setup* st, const Method* m, bool record) {
  const v::Scenario s = ScenarioFor(st->scenario, *m);
  const auto factory = FactoryFor(*m);
  v::IntegratorStats stats;
  for (auto _ : state) {
    auto r = Fly(s, factory, record);
    stats = r.stats;
    benchmark::DoNotOptimize(r);
  }
  state.counters["rhs"] = static_cast<double>(stats.rhs_evals);
  state.counters["steps"] = static_cast<double>(stats.steps);
  state.counters["restarts"] = static_cast<double>(stats.restarts);
  state.counters["err"] = st->err.at(m->name);
  // Real-time factor: flight seconds per wall second (the benchmark uses real time).
  state.counters["rtf"] = benchmark::Counter(s.duration_s, benchmark::Counter::kIsIterationInvariantRate);
}

/// CPU time of the calling thread [s].
double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// ARKODE and the equal-accuracy Odeint peer flown back to back in every iteration, each
/// timed on the thread's CPU clock: on a shared machine whose speed drifts from second to
/// second (other builds, frequency), the two benchmarks above are measured at different
/// moments and their ratio wanders (1.2 to 2.3 in one afternoon); a pair shares the moment.
/// Counters: arkode_ms, odeint_ms (the mean per flight), ratio (of the sums) and
/// ratio_median (the median of the per-pair ratios).
void BM_Paired(benchmark::State& state, const Setup* st, const Method* ark, const Method* peer) {
  const v::Scenario sa = ScenarioFor(st->scenario, *ark), sp = ScenarioFor(st->scenario, *peer);
  const auto fa = FactoryFor(*ark), fp = FactoryFor(*peer);
  double ta = 0, tp = 0;
  std::vector<double> ratios;
  // One record alive at a time, as in BM_Flight: two (1.7 MB for Case 1) freed together
  // let glibc trim the heap, and every flight then paid ~2 ms of page faults (this VM).
  const auto timed = [](const v::Scenario& s, const v::IntegratorFactory& f) {
    const double t0 = ThreadCpuSeconds();
    auto r = Fly(s, f, true);
    const double t1 = ThreadCpuSeconds();
    benchmark::DoNotOptimize(r);
    return t1 - t0;
  };
  for (auto _ : state) {
    const double a = timed(sa, fa);
    const double p = timed(sp, fp);
    ta += a;
    tp += p;
    ratios.push_back(a / p);
  }
  std::sort(ratios.begin(), ratios.end());
  const auto n = static_cast<double>(state.iterations());
  state.counters["arkode_ms"] = 1e3 * ta / n;
  state.counters["odeint_ms"] = 1e3 * tp / n;
  state.counters["ratio"] = ta / tp;
  state.counters["ratio_median"] = ratios.empty() ? 0.0 : ratios[ratios.size() / 2];
  state.counters["err_arkode"] = st->err.at(ark->name);
  state.counters["err_odeint"] = st->err.at(peer->name);
}

/// The console output plus, at the end, ARKODE / each Odeint row from the medians (or the
/// single runs without --benchmark_repetitions), in real and in CPU time.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  RatioReporter(OutputOptions opts, std::vector<std::string> peers)
      : ConsoleReporter(opts), peers_(std::move(peers)) {}
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const auto& r : runs) {
      const bool median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
      if (median || (r.run_type == Run::RT_Iteration && r.repetitions <= 1)) {
        std::string name = r.run_name.str();  // "Flight/<method>/record:N/real_time"
        name = name.substr(0, name.find("/real_time"));
        ms_[name] = {r.GetAdjustedRealTime(), r.GetAdjustedCPUTime()};  // unit: ms
      }
    }
  }
  void Finalize() override {
    auto& os = GetOutputStream();
    for (const char* rec : {"record:1", "record:0"}) {
      const auto ark = ms_.find(std::string("Flight/") + kArkode + "/" + rec);
      if (ark == ms_.end()) continue;
      for (const auto& peer : peers_) {
        const auto od = ms_.find("Flight/" + peer + "/" + rec);
        if (od == ms_.end()) continue;
        char line[256];
        std::snprintf(line, sizeof line, "ratio ARKODE / %s (%s): real %.3f / %.3f ms = %.2f, cpu %.3f / %.3f ms = %.2f\n",
                      peer.c_str(), rec, ark->second[0], od->second[0], ark->second[0] / od->second[0],
                      ark->second[1], od->second[1], ark->second[1] / od->second[1]);
        os << line;
      }
    }
    ConsoleReporter::Finalize();
  }

 private:
  std::vector<std::string> peers_;
  std::map<std::string, std::array<double, 2>> ms_;
};

}  // namespace

int main(int argc, char** argv) {
  const bool color = tricert::bench::ConsoleColor(argc, argv);  // before Initialize consumes the flag
  benchmark::Initialize(&argc, argv);
  std::string path = TRICERT_SOURCE_DIR "/scenarios/paper_case1.toml";
  int rest = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--scenario=", 0) == 0) {
      path = a.substr(11);
    } else {
      argv[rest++] = argv[i];
    }
  }
  argc = rest;
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;

  static const Setup setup = MakeSetup(path);
  std::vector<std::string> peers;
  for (const auto& m : setup.methods) {
    if (m.odeint) peers.push_back(m.name);
    for (bool record : {true, false}) {
      benchmark::RegisterBenchmark(("Flight/" + m.name + "/record:" + (record ? "1" : "0")).c_str(),
                                   BM_Flight, &setup, &m, record)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    }
  }
  // The pair: ARKODE against the equal-accuracy peer (the last Odeint row MakeSetup added).
  const Method* ark = nullptr;
  const Method* equal = nullptr;
  for (const auto& m : setup.methods) {
    if (m.name == kArkode) ark = &m;
    if (m.odeint && m.rtol > 0) equal = &m;
  }
  if (ark != nullptr && equal != nullptr) {
    benchmark::RegisterBenchmark(("Paired/" + ark->name + "_vs_" + equal->name).c_str(), BM_Paired, &setup, ark, equal)
        ->Unit(benchmark::kMillisecond)
        ->MinTime(2.0);
  }
  RatioReporter reporter(color ? benchmark::ConsoleReporter::OO_ColorTabular : benchmark::ConsoleReporter::OO_Tabular,
                         peers);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
