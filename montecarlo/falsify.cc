#include "montecarlo/falsify.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>

#include "common/validate.h"

namespace tricert::montecarlo {

namespace {

std::vector<Value> ValuesAt(const Campaign& c, const std::vector<double>& u) {
  std::vector<Value> v;
  for (std::size_t d = 0; d < c.dispersions.size(); ++d) {
    const Dispersion& ds = c.dispersions[d];
    const double x = std::clamp(u[d], 0.0, 1.0);
    if (ds.kind == DistributionKind::kList) {
      const std::size_t n = ds.values.size();
      v.push_back(ds.values[std::min(n - 1, static_cast<std::size_t>(x * static_cast<double>(n)))]);
    } else {
      v.push_back(ds.BoxLo() + x * (ds.BoxHi() - ds.BoxLo()));
    }
  }
  return v;
}

struct Log {
  std::vector<FalsifyEvaluation> history;
  std::uint64_t flights{0};
  double best{kRefusedMargin};
  std::vector<double> best_u;
};

/// The margin of one point (one flight without a record).
struct MarginProblem {
  const Campaign* campaign{nullptr};
  std::shared_ptr<Log> log;
  const std::atomic<bool>* cancel{nullptr};

  pagmo::vector_double fitness(const pagmo::vector_double& u) const {
    const Campaign& c = *campaign;
    FalsifyEvaluation e;
    e.index = log->history.size();
    try {
      const sim::Scenario s = ScenarioWithValues(c, ValuesAt(c, u), 0);
      sim::RunOptions o;
      o.gains = c.controller;
      o.record = false;
      o.cancel = cancel;
      const sim::SimulationResult r = sim::Simulate(s, o);
      if (r.interrupted) throw InterruptedError("interrupted: falsification stopped");
      double m = 1.0;
      for (int i = 0; i < r.num_channels; ++i) m = std::min(m, 1.0 - r.channels[i].max_barrier_ratio);
      if (std::isnan(m)) m = -1e300;  // a flight that diverged to NaN is as far past the barrier as it gets
      e.margin = m;
      ++log->flights;
    } catch (const InvalidDrawError&) {
      e.margin = kRefusedMargin;
      e.refused = true;
    } catch (const ConfigError& err) {
      if (!IsInitialOutsideBarrier(err)) throw;
      e.margin = kRefusedMargin;
      e.refused = true;
    }
    if (e.margin < log->best || log->best_u.empty()) {
      log->best = std::min(log->best, e.margin);
      log->best_u = u;
    }
    e.best = log->best;
    log->history.push_back(e);
    return {e.margin};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    const std::size_t n = campaign->dispersions.size();
    return {pagmo::vector_double(n, 0.0), pagmo::vector_double(n, 1.0)};
  }
};

}  // namespace

std::string PointCampaignText(const Campaign& c, const std::vector<Value>& values) {
  const auto quoted = [](const std::string& s) {
    std::string q = "\"";
    for (char ch : s) q += (ch == '"' || ch == '\\') ? std::string("\\") + ch : std::string(1, ch);
    return q + "\"";
  };
  std::string t = "# One run of campaign " + c.name + " (" + c.hash + ") at a point of its dispersion box, written by\n"
                  "# tricert falsify: `tricert replay THIS_FILE --run 0 --out DIR` re-flies it exactly.\n";
  t += "name = " + quoted(c.name + "_point") + "\n";
  t += "base = " + quoted(std::filesystem::absolute(c.base_file).lexically_normal().string()) + "\n";
  t += "runs = 1\nseed = " + std::to_string(c.seed) + "\n";
  if (!c.controller.empty()) t += "controller = " + quoted(c.controller) + "\n";
  t += std::string("integration_budget = ") + (c.integration_budget ? "true" : "false") + "\n";
  t += std::string("attainability = ") + (c.attainability ? "true" : "false") + "\n";
  if (!c.require.all()) {
    std::string r;
    for (const auto& e : c.require.entries()) r += (r.empty() ? "" : ",") + e;
    t += "require = " + quoted(r) + "\n";
  }
  for (std::size_t d = 0; d < c.dispersions.size(); ++d) {
    const Value& v = values[d];
    t += "\n[[dispersion]]\nfield = " + quoted(c.dispersions[d].field) + "\ndist = \"list\"\npick = \"cycle\"\nvalues = [" +
         (std::holds_alternative<std::string>(v) ? quoted(std::get<std::string>(v)) : FormatNumber(std::get<double>(v))) + "]\n";
  }
  return t;
}

FalsifyResult Falsify(const Campaign& c, const FalsifyOptions& o) {
  if (c.dispersions.empty()) throw ConfigError(c.file.string() + ": falsify: expected at least one [[dispersion]] to search");
  const double dim = static_cast<double>(c.dispersions.size());
  const int pop = o.population > 0 ? o.population : std::max(5, 4 + static_cast<int>(std::floor(3 * std::log(dim))));
  if (o.budget < 2u * static_cast<std::uint64_t>(pop)) {
    throw ConfigError("--budget = " + std::to_string(o.budget) + ": expected at least " + std::to_string(2 * pop) +
                      " (two CMA-ES populations of " + std::to_string(pop) + ")");
  }
  const unsigned gens = static_cast<unsigned>((o.budget - static_cast<std::uint64_t>(pop)) / static_cast<std::uint64_t>(pop));
  auto log = std::make_shared<Log>();
  pagmo::problem prob{MarginProblem{&c, log, o.cancel}};
  const unsigned seed = static_cast<unsigned>(o.seed & 0xffffffffu);
  // sigma0 0.3 of the unit box; ftol, xtol 0: the budget ends the search; bounds forced.
  pagmo::algorithm algo{pagmo::cmaes(gens, -1, -1, -1, -1, 0.3, 0.0, 0.0, false, true, seed)};
  pagmo::population population{prob, static_cast<pagmo::population::size_type>(pop), seed};
  population = algo.evolve(population);

  FalsifyResult r;
  r.history = log->history;
  r.flights = log->flights;
  r.population = pop;
  r.generations = static_cast<int>(gens);
  r.worst_values = ValuesAt(c, log->best_u);
  r.worst_margin = log->best;
  for (const auto& e : r.history) {
    if (e.margin < 0) {
      r.crossed = true;
      r.first_violation_at = e.index;
      break;
    }
  }
  const sim::Scenario s = ScenarioWithValues(c, r.worst_values, 0);
  sim::RunOptions opt;
  opt.gains = c.controller;
  opt.cancel = o.cancel;
  verify::CheckOptions check = RunCheckOptions(c);
  check.threads = 0;
  r.worst = verify::CheckFlight(s, opt, check);
  r.worst.result.samples.clear();
  r.worst.result.samples.shrink_to_fit();
  return r;
}

}  // namespace tricert::montecarlo
