/// @file
/// Campaign throughput (issue 12 item 7): runs per second of the shipped Case 2 campaign
/// (scenarios/paper_case2_campaign.toml: every run a checked flight with the envelopes; the
/// file turns the integration budget and attainability off in the runs, and the recheck of
/// the worst runs, montecarlo/recheck.h, is not measured here) on 1 and 2 threads, and their
/// ratio (the scaling; target
/// >= 1.8x on 2 free cores). Not a timing test: it measures, it does not judge. Each
/// iteration flies runs [0, N) through montecarlo::ForEachRun (no files), N = --runs (default
/// 40), after one warm-up run.
///
///   build/tricert_bench_montecarlo [--runs=N] [--benchmark_repetitions=3]
///
/// The MPI scaling is measured with the CLI (scenarios/README.md, "Campaign files").

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "montecarlo/campaign.h"
#include "montecarlo/runner.h"

namespace {

std::uint64_t g_runs = 40;

const tricert::montecarlo::Campaign& Case2() {
  static const tricert::montecarlo::Campaign c =
      tricert::montecarlo::LoadCampaign(std::string(TRICERT_SOURCE_DIR) + "/scenarios/paper_case2_campaign.toml");
  return c;
}

void Campaign(benchmark::State& state) {
  const auto& c = Case2();
  const int threads = static_cast<int>(state.range(0));
  std::vector<std::uint64_t> idx;
  for (std::uint64_t i = 0; i < g_runs; ++i) idx.push_back(i);
  std::uint64_t flown = 0;
  for (auto _ : state) {
    tricert::montecarlo::ForEachRun(c, idx, threads, nullptr, [&](tricert::montecarlo::RunRecord&&) { ++flown; });
  }
  state.counters["runs_per_s"] = benchmark::Counter(static_cast<double>(flown), benchmark::Counter::kIsRate);
  state.counters["threads"] = threads;
}
BENCHMARK(Campaign)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

class ScalingReporter : public benchmark::ConsoleReporter {
 public:
  using benchmark::ConsoleReporter::ConsoleReporter;
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.run_type == Run::RT_Iteration && r.repetitions > 1) continue;
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name != "median") continue;
      const auto it = r.counters.find("runs_per_s");
      if (it != r.counters.end()) rate_[static_cast<int>(r.counters.at("threads").value)] = it->second.value;
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    if (rate_.count(1) && rate_.count(2)) {
      std::printf("paper_case2_campaign: %.1f runs/s on 1 thread, %.1f on 2: scaling %.2fx\n", rate_[1], rate_[2], rate_[2] / rate_[1]);
    }
  }

 private:
  std::map<int, double> rate_;
};

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--runs=", 7) == 0) g_runs = std::strtoull(argv[i] + 7, nullptr, 10);
    else rest.push_back(argv[i]);
  }
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  (void)tricert::montecarlo::FlyRun(Case2(), 0);  // warm-up
  ScalingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
