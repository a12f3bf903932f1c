/// @file
/// The attainable moment set (verify/attainability.h, doc 02 s4): the time to build one set
/// (slices, Minkowski sum, CGAL hull, facets) and the rate of margin queries against it, at
/// the default vehicle's operating points:
///
///   Build/hover/N    a_c = 0, u1 = m g = 88.2 N, Va = 0 (rotors only), N delta samples
///   Build/tilt60/N   a_c = 60 deg, u1 = m g, Va = 15 m/s (elevons added), N delta samples
///   Query/hover      SignedDistance of 4096 moments (uniform in a box 1.5 times the set's),
///   Query/tilt60     items_processed = moments, so items_per_second is queries per second
///   Bound            HausdorffBound from a_c = 55 deg, u1 = m g, 15 m/s to an operating point
///                    1e-3 rad, 0.01 N and 0.01 m/s away (bound_Nm: the bound)
///   Flight/NAME      the attainability check of a whole recorded flight (the sampled
///                    mode's nominal flight of scenarios/NAME.toml, flown once before timing):
///                    items_processed = samples, so 1 / items_per_second is the cost per
///                    sample (issue 10's target: <= 2 us per sample on paper_case2); counters
///                    sets (sets built) and bounded (samples served by a reused set)
///   Flight/NAME/sign_only   the same without pinning the worst margin (resolution 1e9 N m):
///                    the inside/outside decisions and per-sample bounds alone
///   Flight/NAME/cgal_every_sample   the same with a CGAL hull at every change of operating
///                    point (reuse_fraction 0, no transport: what the check cost before
///                    issue 10), for the ratio in the same run
///
/// Counters: points (generating points), vertices, facets of the set built.
///
///   build/tricert_bench_attainability --benchmark_repetitions=5
///       --benchmark_report_aggregates_only=true   (one line)

#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <numbers>
#include <vector>

#include <string>

#include "common/rng.h"
#include "controller/allocation.h"
#include "model/vehicle_params.h"
#include "sim/scenario.h"
#include "sim/simulate.h"
#include "verify/attainability.h"
#include "verify/flight_attainability.h"

namespace {

namespace v = tricert::verify;

const tricert::model::VehicleParams kVehicle{};
const tricert::controller::AllocationConfig kConfig = tricert::controller::FromVehicle(kVehicle);
const double kWeightN = kVehicle.mass_kg * kVehicle.gravity_m_s2;
const v::OperatingPoint kHover{0.0, kWeightN, 0.0};
const v::OperatingPoint kTilt60{60.0 * std::numbers::pi / 180.0, kWeightN, 15.0};

void Counters(benchmark::State& state, const v::AttainableMomentSet& set) {
  state.counters["points"] = static_cast<double>(set.PointCount());
  state.counters["vertices"] = static_cast<double>(set.Vertices().size());
  state.counters["facets"] = static_cast<double>(set.FacetCount());
}

void BM_Build(benchmark::State& state, const v::OperatingPoint* op) {
  v::AttainabilityOptions options;
  options.delta_samples = static_cast<int>(state.range(0));
  for (auto _ : state) {
    v::AttainableMomentSet set(kConfig, *op, options);
    benchmark::DoNotOptimize(set.FacetCount());
  }
  Counters(state, v::AttainableMomentSet(kConfig, *op, options));
}

void BM_Query(benchmark::State& state, const v::OperatingPoint* op) {
  const v::AttainableMomentSet set(kConfig, *op);
  std::array<double, 3> lo{}, hi{};
  const auto vertices = set.Vertices();
  lo = hi = vertices.front();
  for (const auto& p : vertices) {
    for (int j = 0; j < 3; ++j) {
      lo[j] = std::min(lo[j], p[j]);
      hi[j] = std::max(hi[j], p[j]);
    }
  }
  const tricert::CounterRng rng(2026, 51);
  std::vector<std::array<double, 3>> moments(4096);
  for (std::size_t k = 0; k < moments.size(); ++k) {
    for (int j = 0; j < 3; ++j) {
      const double mid = 0.5 * (lo[j] + hi[j]), half = 0.75 * (hi[j] - lo[j]);
      moments[k][j] = mid + half * (2.0 * rng.Uniform(k, static_cast<std::uint64_t>(j)) - 1.0);
    }
  }
  for (auto _ : state) {
    double sum = 0.0;
    for (const auto& m : moments) sum += set.SignedDistance(m);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(moments.size()));
  Counters(state, set);
}

void BM_Bound(benchmark::State& state) {
  const v::OperatingPoint at{55.0 * std::numbers::pi / 180.0, kWeightN, 15.0};
  const v::AttainableMomentSet set(kConfig, at);
  const v::OperatingPoint near{at.collective_tilt_rad + 1e-3, at.thrust_N + 0.01, at.airspeed_m_s + 0.01};
  for (auto _ : state) benchmark::DoNotOptimize(set.HausdorffBound(near));
  state.counters["bound_Nm"] = set.HausdorffBound(near);
}

enum class Check { kDefault, kSignOnly, kCgalEverySample };

void BM_Flight(benchmark::State& state, const char* name, Check check) {
  namespace sim = tricert::sim;
  const sim::Scenario sc = sim::LoadScenario(std::string(TRICERT_SOURCE_DIR) + "/scenarios/" + name + ".toml");
  sim::RunOptions o;
  o.mode = sim::Mode::kSampled;
  const sim::SimulationResult r = sim::Simulate(sc, o);
  v::TrajectoryCheckOptions options;
  if (check == Check::kCgalEverySample) {
    options.reuse_fraction = 0.0;
    options.transport = false;
  }
  if (check == Check::kSignOnly) options.worst_margin_resolution_Nm = 1e9;  // no refinement of the worst
  v::TrajectoryAttainability a;
  for (auto _ : state) {
    a = v::CheckFlightAttainability(sc, r, options);
    benchmark::DoNotOptimize(a.worst_margin_Nm);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(a.samples.size()));
  state.counters["sets"] = static_cast<double>(a.sets_built);
  state.counters["bounded"] = static_cast<double>(a.samples_bounded);
  state.counters["transported"] = static_cast<double>(a.sets_transported);
}

BENCHMARK(BM_Bound)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Flight, paper_case2, "paper_case2", Check::kDefault)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Flight, paper_case2/sign_only, "paper_case2", Check::kSignOnly)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Flight, paper_case1, "paper_case1", Check::kDefault)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Flight, paper_case1_full_hover, "paper_case1_full_hover", Check::kDefault)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Flight, paper_case2/cgal_every_sample, "paper_case2", Check::kCgalEverySample)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Flight, paper_case1/cgal_every_sample, "paper_case1", Check::kCgalEverySample)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Flight, paper_case1_full_hover/cgal_every_sample, "paper_case1_full_hover", Check::kCgalEverySample)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Build, hover, &kHover)->Arg(17)->Arg(65)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Build, tilt60, &kTilt60)->Arg(17)->Arg(65)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Query, hover, &kHover)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Query, tilt60, &kTilt60)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
