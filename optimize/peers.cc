#include "optimize/peers.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>

#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/bee_colony.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/algorithms/gwo.hpp>
#include <pagmo/algorithms/pso.hpp>
#include <pagmo/algorithms/sade.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>

#include "common/errors.h"
#include "common/rng.h"
#include "common/validate.h"
#include "optimize/aquila.h"

namespace tricert::optimize {

namespace {

constexpr int kPopulation = 30;  // N of every population-based algorithm but CMA-ES (peers.h)

/// The budget's bookkeeping, shared by every copy pagmo makes of the problem.
struct Counter {
  Objective f;
  Box box;
  std::int64_t budget{0};
  const std::atomic<bool>* cancel{nullptr};
  std::int64_t made{0};  ///< evaluations made, those past the budget included
  double best{std::numeric_limits<double>::infinity()};
  std::vector<double> best_x, history;
};

/// The objective as a pagmo user-defined problem: clamps to the box (as Evaluator does),
/// NaN counts as +inf, and only the first `budget` evaluations are recorded.
struct BudgetProblem {
  std::shared_ptr<Counter> counter;

  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    Counter& c = *counter;
    if (c.cancel != nullptr && c.cancel->load()) throw InterruptedError("interrupted: optimiser stopped");
    std::vector<double> xc(x);
    Clamp(c.box, xc);
    double v = c.f(std::span<const double>(xc));
    if (std::isnan(v)) v = std::numeric_limits<double>::infinity();
    ++c.made;
    if (c.made <= c.budget) {
      if (c.best_x.empty() || v < c.best) {
        c.best = v;
        c.best_x = xc;
      }
      c.history.push_back(c.best);
    }
    return {v};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const { return {counter->box.lower, counter->box.upper}; }
};

enum class Kind { kIao, kAo, kRandom, kDe, kSade, kPso, kCmaes, kAbc, kGwo };
struct AlgorithmSpec {
  const char* name;
  Kind kind;
  const char* description;
};
constexpr AlgorithmSpec kAlgorithms[] = {
    {"IAO", Kind::kIao, "improved Aquila Optimizer (chaotic elite opposition initialisation), N = 30"},
    {"AO", Kind::kAo, "Aquila Optimizer (paper's equations), N = 30"},
    {"random", Kind::kRandom, "uniform random search, batches of 30"},
    {"DE", Kind::kDe, "pagmo de: rand/1/exp, F = 0.8, CR = 0.9, NP = 30"},
    {"SADE", Kind::kSade, "pagmo sade: rand/1/exp, jDE self-adaptation, NP = 30"},
    {"PSO", Kind::kPso, "pagmo pso: constriction (variant 5), lbest ring of 4, NP = 30"},
    {"CMA-ES", Kind::kCmaes, "pagmo cmaes: lambda = 4 + floor(3 ln D), sigma0 = 0.3 box width, bounds clipped"},
    {"ABC", Kind::kAbc, "pagmo bee_colony: limit 20, NP = 30 (2 NP evaluations per generation)"},
    {"GWO", Kind::kGwo, "pagmo gwo: NP = 30"},
};

const AlgorithmSpec& Find(std::string_view name) {
  for (const auto& a : kAlgorithms) {
    if (name == a.name) return a;
  }
  std::string list;
  for (const auto& a : kAlgorithms) list += (list.empty() ? "" : ", ") + std::string(a.name);
  FailField("", "algorithms", Quoted(name), "one of " + list);
}

/// pagmo's algorithm of `kind` for `gens` generations.
pagmo::algorithm MakePagmo(Kind kind, unsigned gens, unsigned seed) {
  switch (kind) {
    case Kind::kDe: return pagmo::algorithm{pagmo::de(gens, 0.8, 0.9, 2u, 0.0, 0.0, seed)};
    case Kind::kSade: return pagmo::algorithm{pagmo::sade(gens, 2u, 1u, 0.0, 0.0, false, seed)};
    case Kind::kPso: return pagmo::algorithm{pagmo::pso(gens, 0.7298, 2.05, 2.05, 0.5, 5u, 2u, 4u, false, seed)};
    case Kind::kCmaes: return pagmo::algorithm{pagmo::cmaes(gens, -1, -1, -1, -1, 0.3, 0.0, 0.0, false, true, seed)};
    case Kind::kAbc: return pagmo::algorithm{pagmo::bee_colony(gens, 20u, seed)};
    case Kind::kGwo: return pagmo::algorithm{pagmo::gwo(gens, seed)};
    default: break;
  }
  throw std::logic_error("MakePagmo: not a pagmo algorithm");
}

OptimizeResult RunPagmo(const AlgorithmSpec& spec, const Objective& f, const Box& box, std::int64_t budget,
                        std::uint64_t seed, const std::atomic<bool>* cancel) {
  const double t0 = NowS();
  auto counter = std::make_shared<Counter>();
  counter->f = f;
  counter->box = box;
  counter->budget = budget;
  counter->cancel = cancel;
  counter->history.reserve(static_cast<std::size_t>(budget));
  const std::int64_t np = AlgorithmPopulation(spec.name, box.Dim());
  const std::int64_t per_gen = spec.kind == Kind::kAbc ? 2 * np : np;
  const unsigned pop_seed = static_cast<unsigned>(SplitMix64(2 * seed));
  const unsigned algo_seed = static_cast<unsigned>(SplitMix64(2 * seed + 1));
  pagmo::population pop{pagmo::problem{BudgetProblem{counter}}, static_cast<pagmo::population::size_type>(np), pop_seed};
  // Generations to spend what the initial population left; again from the evolved
  // population should an algorithm stop early (peers.h).
  for (int round = 0; counter->made < budget; ++round) {
    const std::int64_t before = counter->made;
    const std::int64_t gens = (budget - counter->made + per_gen - 1) / per_gen;
    const unsigned g = static_cast<unsigned>(std::min<std::int64_t>(gens, std::numeric_limits<unsigned>::max()));
    pop = MakePagmo(spec.kind, g, algo_seed + static_cast<unsigned>(round)).evolve(pop);
    if (counter->made == before) {
      throw std::logic_error(std::string(spec.name) + ": pagmo's evolve made no evaluation with " +
                             std::to_string(budget - before) + " of the budget left");
    }
  }
  OptimizeResult r;
  r.algorithm = spec.name;
  r.best_x = counter->best_x;
  r.best_f = counter->best;
  r.evaluations = static_cast<std::int64_t>(counter->history.size());
  r.history = std::move(counter->history);
  r.stop = StopReason::kBudget;
  r.wall_s = NowS() - t0;
  return r;
}

}  // namespace

const std::vector<std::string>& AlgorithmNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& a : kAlgorithms) v.emplace_back(a.name);
    return v;
  }();
  return names;
}

bool IsAlgorithmName(std::string_view name) {
  return std::any_of(std::begin(kAlgorithms), std::end(kAlgorithms), [&](const AlgorithmSpec& a) { return name == a.name; });
}

int AlgorithmPopulation(std::string_view name, int dim) {
  if (Find(name).kind == Kind::kCmaes) return 4 + static_cast<int>(std::floor(3.0 * std::log(static_cast<double>(dim))));
  return kPopulation;
}

std::string AlgorithmDescription(std::string_view name) { return Find(name).description; }

OptimizeResult RunAlgorithm(std::string_view name, const Objective& f, const Box& box, std::int64_t budget,
                            std::uint64_t seed, const std::atomic<bool>* cancel) {
  const AlgorithmSpec& spec = Find(name);
  ValidateOrThrow(box, "box");
  CheckInteger("", "budget", budget, 1, std::int64_t{1} << 32);
  StopRule stop;
  stop.budget = budget;
  stop.cancel = cancel;
  OptimizeResult r;
  switch (spec.kind) {
    case Kind::kIao:
    case Kind::kAo: {
      AquilaOptions o;
      o.population = kPopulation;
      o.init = spec.kind == Kind::kIao ? Initialisation::kChaoticEliteOpposition : Initialisation::kRandom;
      o.seed = seed;
      o.threads = 1;
      r = Aquila(f, box, stop, o);
      break;
    }
    case Kind::kRandom: r = RandomSearch(f, box, stop, seed, 1, kPopulation); break;
    default: return RunPagmo(spec, f, box, budget, seed, cancel);
  }
  if (r.stop == StopReason::kCancelled) throw InterruptedError("interrupted: optimiser stopped");
  return r;
}

}  // namespace tricert::optimize
