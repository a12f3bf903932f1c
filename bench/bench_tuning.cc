/// @file
/// The gain tuner's throughput (issue 15 item 6): evaluations per second of the roll
/// tuning objective of paper_case1 (optimize/tuning.h: one sampled closed-loop flight per
/// evaluation) through the optimiser's Evaluator, a batch of 30 candidates (the population)
/// per iteration, on 1 and 2 threads; and the wall time of one 3,000-evaluation roll tuning
/// (IAO, seed 1) on 1 and 2 threads. The 2-thread / 1-thread ratios are printed at the end.
/// Not a timing test: it measures, it does not judge.
///
///   build/tricert_bench_tuning [--benchmark_filter=Batch] [--benchmark_repetitions=3]

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "model/control_plant.h"
#include "optimize/optimizer.h"
#include "optimize/tuning.h"
#include "sim/scenario.h"

namespace {

using namespace tricert;

const sim::Scenario& Case1() {
  static const sim::Scenario s = sim::LoadScenario(std::string(TRICERT_SOURCE_DIR) + "/scenarios/paper_case1.toml");
  return s;
}

/// 30 candidates spread over the roll box (a fixed low-discrepancy set: the same every run).
std::vector<std::vector<double>> Candidates(const optimize::Box& box) {
  std::vector<std::vector<double>> xs(30, std::vector<double>(4));
  for (int i = 0; i < 30; ++i) {
    for (int d = 0; d < 4; ++d) {
      const double u = std::fmod(0.5 + (i + 1) * (0.6180339887498949 + 0.1 * d), 1.0);
      xs[i][d] = box.lower[d] + u * (box.upper[d] - box.lower[d]);
    }
  }
  return xs;
}

void Batch(benchmark::State& state) {
  const sim::Scenario& s = Case1();
  const int threads = static_cast<int>(state.range(0));
  auto objective = std::make_shared<const optimize::ChannelObjective>(s, model::kRoll, s.Gains("BS"));
  const optimize::Box box = optimize::ToBox(s.tune->box[model::kRoll]);
  optimize::StopRule stop;
  stop.budget = std::int64_t{1} << 40;
  optimize::Evaluator ev([objective](std::span<const double> x) { return (*objective)(x); }, box, stop, threads);
  std::vector<double> fx;
  std::int64_t evaluations = 0;
  for (auto _ : state) {
    auto xs = Candidates(box);
    evaluations += static_cast<std::int64_t>(ev.Evaluate(xs, fx));
    benchmark::DoNotOptimize(fx.data());
  }
  state.counters["evals_per_s"] = benchmark::Counter(static_cast<double>(evaluations), benchmark::Counter::kIsRate);
  state.counters["threads"] = threads;
}
BENCHMARK(Batch)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void RollTuning3000(benchmark::State& state) {
  const sim::Scenario& s = Case1();
  optimize::TuneOptions o;
  o.budget = 3000;
  o.seed = 1;
  o.threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    const optimize::ChannelTuning t = optimize::TuneChannel(s, model::kRoll, s.Gains("BS"), o);
    benchmark::DoNotOptimize(t.after_eval.objective);
    state.counters["best_objective"] = t.after_eval.objective;
  }
  state.counters["threads"] = o.threads;
}
BENCHMARK(RollTuning3000)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

class ScalingReporter : public benchmark::ConsoleReporter {
 public:
  using benchmark::ConsoleReporter::ConsoleReporter;
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.run_type == Run::RT_Iteration && r.repetitions > 1) continue;
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name != "median") continue;
      const int threads = static_cast<int>(r.counters.at("threads").value);
      const auto it = r.counters.find("evals_per_s");
      if (it != r.counters.end()) rate_[threads] = it->second.value;
      if (r.run_name.function_name == "RollTuning3000") wall_[threads] = r.GetAdjustedRealTime();
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    if (rate_.count(1) && rate_.count(2)) {
      std::printf("roll objective (paper_case1): %.1f evaluations/s on 1 thread, %.1f on 2: ratio %.2fx\n", rate_[1],
                  rate_[2], rate_[2] / rate_[1]);
    }
    if (wall_.count(1) && wall_.count(2)) {
      std::printf("3000-evaluation roll tuning: %.2f s on 1 thread, %.2f s on 2: speed-up %.2fx\n", wall_[1], wall_[2],
                  wall_[1] / wall_[2]);
    }
  }

 private:
  std::map<int, double> rate_, wall_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  ScalingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
