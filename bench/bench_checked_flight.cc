/// @file
/// What the checks cost against the flight they check (issue 10 target: a checked flight
/// <= 5x the nominal flight for paper_case1 and paper_case2). In one process, for
/// scenarios/paper_case1.toml, paper_case2.toml and paper_case1_full_hover.toml, each in
/// its file's mode and default gain set:
///
///   CheckedFlight/<scenario>/nominal              sim::Simulate with record (the flight alone)
///   CheckedFlight/<scenario>/checked              verify::CheckFlight, every default check
///                                                 (envelopes, integration budget,
///                                                 attainability: at once on the free cores)
///   CheckedFlight/<scenario>/checked_sequential   the same, the checks one after another
///                                                 (CheckOptions::threads = 1)
///   CheckedFlight/<scenario>/checked_no_attain    the attainability check off (so that its
///                                                 share is visible), at once ...
///   CheckedFlight/<scenario>/checked_no_attain_sequential
///                                                 ... and one after another
///
/// Wall time (the reruns run on other threads) and the process's CPU time over all threads.
/// Counters: rhs (the nominal's RHS calls), reruns (the budget's). At the end, from the
/// medians (or the single runs without --benchmark_repetitions): checked / nominal per
/// scenario and variant, in wall and in CPU time.
///
///   build/tricert_bench_checked_flight --benchmark_repetitions=5
///       --benchmark_report_aggregates_only=true   (one line)

#include <benchmark/benchmark.h>

#include <unistd.h>

#include <array>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "bench/console_color.h"
#include "sim/scenario.h"
#include "sim/simulate.h"
#include "verify/check_flight.h"

namespace {

namespace sim = tricert::sim;
namespace verify = tricert::verify;

const char* const kScenarios[] = {"paper_case1", "paper_case2", "paper_case1_full_hover"};

struct Variant {
  const char* name;
  bool checked;
  bool attainability;
  int threads;  ///< CheckOptions::threads (0: up to the hardware's)
};
const Variant kVariants[] = {{"nominal", false, false, 0},
                             {"checked", true, true, 0},
                             {"checked_sequential", true, true, 1},
                             {"checked_no_attain", true, false, 0},
                             {"checked_no_attain_sequential", true, false, 1}};

void BM_Flight(benchmark::State& state, const sim::Scenario* s, const Variant* v) {
  sim::RunOptions o;
  o.record = true;  // as CheckFlight flies it
  verify::CheckOptions c;
  c.attainability = v->attainability;
  c.threads = v->threads;
  long rhs = 0, reruns = 0;
  for (auto _ : state) {
    if (v->checked) {
      verify::CheckedFlight f = verify::CheckFlight(*s, o, c);
      rhs = f.result.stats.rhs_evals;
      reruns = f.budget ? f.budget->tightened.ok + f.budget->second_method.ok : 0;
      benchmark::DoNotOptimize(f);
    } else {
      sim::SimulationResult r = sim::Simulate(*s, o);
      rhs = r.stats.rhs_evals;
      benchmark::DoNotOptimize(r);
    }
  }
  state.counters["rhs"] = static_cast<double>(rhs);
  state.counters["reruns_ok"] = static_cast<double>(reruns);
}

/// The console output plus, at the end, checked / nominal from the medians.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  using ConsoleReporter::ConsoleReporter;
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const auto& r : runs) {
      const bool median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
      if (median || (r.run_type == Run::RT_Iteration && r.repetitions <= 1)) {
        std::string name = r.run_name.str();  // "CheckedFlight/<scenario>/<variant>/process_time/real_time"
        name = name.substr(0, name.find("/process_time"));
        ms_[name] = {r.GetAdjustedRealTime(), r.GetAdjustedCPUTime()};
      }
    }
  }
  void Finalize() override {
    auto& os = GetOutputStream();
    for (const char* sc : kScenarios) {
      const auto nominal = ms_.find(std::string("CheckedFlight/") + sc + "/nominal");
      if (nominal == ms_.end()) continue;
      for (const Variant& v : kVariants) {
        if (!v.checked) continue;
        const auto it = ms_.find(std::string("CheckedFlight/") + sc + "/" + v.name);
        if (it == ms_.end()) continue;
        char line[320];
        std::snprintf(line, sizeof line,
                      "ratio %s / nominal (%s): wall %.2f / %.3f ms = %.2f, cpu (all threads) %.2f / %.3f ms = %.2f\n",
                      v.name, sc, it->second[0], nominal->second[0], it->second[0] / nominal->second[0],
                      it->second[1], nominal->second[1], it->second[1] / nominal->second[1]);
        os << line;
      }
    }
    ConsoleReporter::Finalize();
  }

 private:
  std::map<std::string, std::array<double, 2>> ms_;
};

}  // namespace

int main(int argc, char** argv) {
  const bool color = tricert::bench::ConsoleColor(argc, argv);  // before Initialize consumes the flag
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;

  static std::vector<sim::Scenario> scenarios;
  for (const char* sc : kScenarios) {
    scenarios.push_back(sim::LoadScenario(std::string(TRICERT_SOURCE_DIR "/scenarios/") + sc + ".toml"));
  }
  for (std::size_t k = 0; k < scenarios.size(); ++k) {
    for (const Variant& v : kVariants) {
      benchmark::RegisterBenchmark((std::string("CheckedFlight/") + kScenarios[k] + "/" + v.name).c_str(), BM_Flight,
                                   &scenarios[k], &v)
          ->Unit(benchmark::kMillisecond)
          ->MeasureProcessCPUTime()
          ->UseRealTime();
    }
  }
  RatioReporter reporter(color ? benchmark::ConsoleReporter::OO_ColorTabular : benchmark::ConsoleReporter::OO_Tabular);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
