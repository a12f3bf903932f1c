/// @file
/// The interval proof of V' + rho V - M <= 0 for the IAOBS roll channel (doc 02 s2; issue 4
/// item 7, issue 10 item 3), on the stated box (kb 0.35, |e1| <= 0.95 kb, |e2|, |dtilde|,
/// |ef| <= 1, xi = r_d = 0.5, M = 0.1875):
///
///   prove/paper_case1_roll  tricert prove's pipeline end to end (verify::ProveChannel on
///                           scenarios/paper_case1.toml, roll): the main proof, the largest-rho
///                           and smallest-M searches (early-stopping steps), the continuous
///                           flight and the certificates; counters: the searches' enclosures
///                           and closing values
///   prove/paper_rho         the whole branch and bound at the paper's rho 0.3285
///   prove/rho_1.7           the same just below the largest closing rho (~1.73): the hard case.
///                           Both keep their leaves (ProofLimits::keep_leaves, as the main proof
///                           does; search steps do not): on this VM the first-touch page faults
///                           of that ~1 MB vector, given back to the OS by glibc's free at every
///                           iteration, dominate rho_1.7 (measured 7.5 ms, 1.4 ms with
///                           MALLOC_TRIM_THRESHOLD_=134217728 MALLOC_TOP_PAD_=67108864)
///   enclosure               one enclosure of the box's maximum over the whole box as the proof
///                           computes it (UpwardInterval, double cos/sin; one rounding scope per
///                           call here, one per proof in ProveDecay)
///   enclosure/mpfr          the same expression on the MPFR-rounded Interval (MPFR cos/sin, the
///                           mode switched per operation): the path before issue 10
///   cos_sin/double          cos and sin of an interval of the proof's range, double precision,
///                           inside one UpwardRoundingScope (as in a proof)
///   cos_sin/mpfr            the same on the MPFR-rounded Interval
///   point (baseline)        one plain-double evaluation of the same maximum at a point: what a
///                           sampling check would pay per sample, measured in the same run
///   tight/<set>/<channel>   the tight peak-gain bound of issue 16 (verify::TightChannelBound) of
///                           one channel of scenarios/hover_certify.toml from rest, xi = r_d = 0.5:
///                           the contraction, eight rigorous L1 norms / sups (e1 and e2 rows) and
///                           the fixed point; counters E and E/kb
///
/// items_processed = enclosures (boxes evaluated), so the "items_per_second" column is boxes
/// per second. At the end, from the medians (or the single runs): MPFR / double for the
/// enclosure and for cos+sin, and enclosure / point (the price of rigour per evaluation).
///
///   build/tricert_bench_proof --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>

#include "sim/scenario.h"
#include "sim/simulate.h"
#include "verify/cascade_certificate.h"
#include "verify/interval_proof.h"
#include "model/control_plant.h"
#include "verify/peak_gain.h"
#include "verify/prove.h"

namespace {

namespace v = tricert::verify;

v::DecayProblem Stated(double rho) {
  v::DecayProblem p;
  p.gains = {7.4261, 4.2764, 1.3285, 0.2265};
  p.rho = rho;
  p.m = v::PaperM(p.xi, p.r_d);
  return p;
}

void Prove(benchmark::State& state, double rho) {
  const v::DecayProblem p = Stated(rho);
  std::size_t evaluated = 0, proved = 0;
  for (auto _ : state) {
    const v::ProofResult r = v::ProveDecay(p);
    benchmark::DoNotOptimize(r.proved);
    evaluated += r.evaluated;
    proved = r.Proved() ? 1 : 0;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(evaluated));
  state.counters["closed"] = static_cast<double>(proved);
  state.counters["boxes"] = static_cast<double>(evaluated) / static_cast<double>(state.iterations());
}
void BM_ProvePaperRho(benchmark::State& s) { Prove(s, 0.3285); }
void BM_ProveRho17(benchmark::State& s) { Prove(s, 1.7); }

void BM_ProveChannelRoll(benchmark::State& state) {
  const tricert::sim::Scenario s = tricert::sim::LoadScenario(TRICERT_SOURCE_DIR "/scenarios/paper_case1.toml");
  v::ProveRequest q;
  q.channel = "roll";
  std::size_t evaluated = 0;
  double rho = 0.0, m = 0.0, search_seconds = 0.0;
  for (auto _ : state) {
    const v::ChannelProof c = v::ProveChannel(s, q);
    benchmark::DoNotOptimize(c.verdict);
    evaluated += c.proof.evaluated;
    for (const v::ProofSearch* search : {&c.rho_search, &c.m_search}) {
      for (const auto& st : search->steps) {
        evaluated += st.evaluated;
        search_seconds += st.seconds;
      }
    }
    rho = c.rho_search.value;
    m = c.m_search.value;
  }
  const double n = static_cast<double>(state.iterations());
  state.SetItemsProcessed(static_cast<std::int64_t>(evaluated));
  state.counters["boxes"] = static_cast<double>(evaluated) / n;
  state.counters["search_s"] = search_seconds / n;
  state.counters["largest_rho"] = rho;
  state.counters["smallest_M"] = m;
}

v::DecayBox WholeBox() {
  v::DecayBox box;
  box.lo = {0.0, 0.0, -1.0, -1.0};
  box.hi = {0.3325, 1.0, 1.0, 1.0};
  return box;
}

void BM_Enclosure(benchmark::State& state) {
  const v::DecayProblem p = Stated(0.3285);
  const v::DecayBox box = WholeBox();
  for (auto _ : state) benchmark::DoNotOptimize(v::DecayMarginEnclosure(p, box));
  state.SetItemsProcessed(state.iterations());
}

void BM_EnclosureMpfr(benchmark::State& state) {
  const v::DecayProblem p = Stated(0.3285);
  const v::DecayBox box = WholeBox();
  for (auto _ : state) benchmark::DoNotOptimize(v::DecayMarginEnclosureMpfr(p, box));
  state.SetItemsProcessed(state.iterations());
}

/// s over a sixteenth of the proof's e1 range and 2 s: the arguments of one box's cos and sin.
constexpr double kS = 0.7;
constexpr double kW = 0.05;

void BM_CosSinDouble(benchmark::State& state) {
  const tricert::UpwardRoundingScope upward;
  tricert::UpwardInterval s(kS, kS + kW);
  for (auto _ : state) {
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(tricert::Cos(s));
    benchmark::DoNotOptimize(tricert::Sin(2.0 * s));
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_CosSinMpfr(benchmark::State& state) {
  tricert::Interval s(kS, kS + kW);
  for (auto _ : state) {
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(boost::numeric::cos(s));
    benchmark::DoNotOptimize(boost::numeric::sin(2.0 * s));
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_PointBaseline(benchmark::State& state) {
  const v::DecayProblem p = Stated(0.3285);
  v::DecayPoint x{0.2, 0.3, -0.4, 0.5};
  for (auto _ : state) {
    benchmark::DoNotOptimize(x);
    benchmark::DoNotOptimize(v::DecayMarginPoint(p, x));
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_TightBound(benchmark::State& state, const char* gains, const char* channel) {
  static const tricert::sim::Scenario s = tricert::sim::LoadScenario(TRICERT_SOURCE_DIR "/scenarios/hover_certify.toml");
  int ch = 0;
  while (std::string(tricert::model::ChannelName(ch)) != channel) ++ch;
  v::DecayProblem p;
  p.gains = s.Gains(gains).channel[static_cast<std::size_t>(ch)];
  p.kb = s.kb[static_cast<std::size_t>(ch)];
  double e = 0.0;
  for (auto _ : state) {
    const v::PeakGainBound b = v::TightChannelBound(p, v::DecayPoint{});
    benchmark::DoNotOptimize(b.e1_bound);
    e = b.e1_bound;
  }
  state.counters["E"] = e;
  state.counters["E_over_kb"] = e / p.kb;
}
BENCHMARK_CAPTURE(BM_TightBound, IAOBS_altitude, "IAOBS", "altitude")->Name("tight/IAOBS/altitude")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TightBound, IAOBS_x, "IAOBS", "x")->Name("tight/IAOBS/x")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TightBound, IAOBS_y, "IAOBS", "y")->Name("tight/IAOBS/y")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TightBound, IAOBS_roll, "IAOBS", "roll")->Name("tight/IAOBS/roll")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TightBound, IAOBS_pitch, "IAOBS", "pitch")->Name("tight/IAOBS/pitch")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TightBound, IAOBS_yaw, "IAOBS", "yaw")->Name("tight/IAOBS/yaw")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TightBound, BS_altitude, "BS", "altitude")->Name("tight/BS/altitude")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TightBound, BS_roll, "BS", "roll")->Name("tight/BS/roll")->Unit(benchmark::kMillisecond);

/// `tricert certify` without the file I/O (issue 16 part 2), and its baseline: one
/// continuous-mode flight of the same scenario, what `tricert simulate --mode continuous`
/// waits for. The ratio is printed at the end.
void BM_Certify(benchmark::State& state, const char* file) {
  const tricert::sim::Scenario s = tricert::sim::LoadScenario(std::string(TRICERT_SOURCE_DIR "/scenarios/") + file);
  int closed = 0;
  for (auto _ : state) {
    const v::CascadeCertificate c = v::CertifyCascade(s, {});
    benchmark::DoNotOptimize(c.iterations);
    closed = c.closed ? 1 : 0;
  }
  state.counters["closed"] = closed;
}
void BM_Flight(benchmark::State& state, const char* file) {
  const tricert::sim::Scenario s = tricert::sim::LoadScenario(std::string(TRICERT_SOURCE_DIR "/scenarios/") + file);
  tricert::sim::RunOptions o;
  o.mode = tricert::sim::Mode::kContinuous;
  for (auto _ : state) {
    const tricert::sim::SimulationResult r = tricert::sim::Simulate(s, o);
    benchmark::DoNotOptimize(r.t_end);
  }
}
BENCHMARK_CAPTURE(BM_Certify, hover_certify, "hover_certify.toml")->Name("certify/hover_certify")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Flight, hover_certify, "hover_certify.toml")->Name("flight/hover_certify")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Certify, paper_case2, "paper_case2.toml")->Name("certify/paper_case2")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Flight, paper_case2, "paper_case2.toml")->Name("flight/paper_case2")->Unit(benchmark::kMillisecond);

BENCHMARK(BM_ProveChannelRoll)->Name("prove/paper_case1_roll")->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_ProvePaperRho)->Name("prove/paper_rho")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ProveRho17)->Name("prove/rho_1.7")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Enclosure)->Name("enclosure");
BENCHMARK(BM_EnclosureMpfr)->Name("enclosure/mpfr");
BENCHMARK(BM_CosSinDouble)->Name("cos_sin/double");
BENCHMARK(BM_CosSinMpfr)->Name("cos_sin/mpfr");
BENCHMARK(BM_PointBaseline)->Name("point_baseline");

/// The console output plus, at the end, the ratios from the medians (or the single runs):
/// all in nanoseconds per evaluation.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name != "median") continue;
      ns_[r.run_name.function_name] = r.GetAdjustedRealTime();
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    Ratio("enclosure, MPFR / double", "enclosure/mpfr", "enclosure");
    Ratio("cos+sin, MPFR / double", "cos_sin/mpfr", "cos_sin/double");
    Ratio("enclosure / point baseline", "enclosure", "point_baseline");
    Ratio("certify / one continuous flight, hover_certify", "certify/hover_certify", "flight/hover_certify", "ms");
    Ratio("certify / one continuous flight, paper_case2", "certify/paper_case2", "flight/paper_case2", "ms");
  }

 private:
  void Ratio(const char* what, const std::string& num, const std::string& den, const char* unit = "ns per evaluation") {
    if (ns_.count(num) && ns_.count(den) && ns_[den] > 0) {
      std::printf("%s: %.1f (%.1f vs %.1f %s)\n", what, ns_[num] / ns_[den], ns_[num], ns_[den], unit);
    }
  }
  std::map<std::string, double> ns_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
