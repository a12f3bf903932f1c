/// @file
/// The interval proof of V' + rho V - M <= 0 for the IAOBS roll channel (doc 02 s2; issue 4
/// item 7), on the stated box (kb 0.35, |e1| <= 0.95 kb, |e2|, |dtilde|, |ef| <= 1,
/// xi = r_d = 0.5, M = 0.1875):
///
///   prove/paper_rho      the whole branch and bound at the paper's rho 0.3285
///   prove/rho_1.7        the same just below the largest closing rho (~1.73): the hard case
///   enclosure            one MPFR-rounded enclosure of the box's maximum over the whole box
///   point (baseline)     one plain-double evaluation of the same maximum at a point: what a
///                        sampling check would pay per sample, measured in the same run
///
/// items_processed = enclosures (boxes evaluated), so the "items_per_second" column is boxes
/// per second. At the end: the enclosure / point ratio (the price of rigour per evaluation).
///
///   build/tricert_bench_proof --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>

#include "verify/interval_proof.h"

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

void BM_Enclosure(benchmark::State& state) {
  const v::DecayProblem p = Stated(0.3285);
  v::DecayBox box;
  box.lo = {0.0, 0.0, -1.0, -1.0};
  box.hi = {0.3325, 1.0, 1.0, 1.0};
  for (auto _ : state) benchmark::DoNotOptimize(v::DecayMarginEnclosure(p, box));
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

BENCHMARK(BM_ProvePaperRho)->Name("prove/paper_rho")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ProveRho17)->Name("prove/rho_1.7")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Enclosure)->Name("enclosure");
BENCHMARK(BM_PointBaseline)->Name("point_baseline");

/// The console output plus, at the end, enclosure / point from the medians (or the single
/// runs): both are in nanoseconds per evaluation.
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
    if (ns_.count("enclosure") && ns_.count("point_baseline") && ns_["point_baseline"] > 0) {
      std::printf("enclosure / point baseline: %.1f (%.0f ns vs %.1f ns per evaluation)\n",
                  ns_["enclosure"] / ns_["point_baseline"], ns_["enclosure"], ns_["point_baseline"]);
    }
  }

 private:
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
