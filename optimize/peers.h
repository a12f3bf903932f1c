#pragma once
/// @file
/// Every optimiser of the benchmark behind one call (doc 03 "Peers in the same run"):
/// our IAO, AO and random search (optimize/aquila.h) and pagmo2's DE, SADE, PSO, CMA-ES,
/// ABC and GWO (Debian libpagmo-dev 2.18), each given exactly the same budget in function
/// evaluations and returning an OptimizeResult with the convergence history.
///
/// How a pagmo algorithm is held to the budget: the objective is wrapped in a pagmo problem
/// whose copies (pagmo copies problems freely) share one counter. Evaluation k <= budget is
/// recorded (best so far, history[k - 1]); the algorithm is run for enough generations to
/// spend the budget (the initial population counts), and evaluations past it, the rest of
/// the last generation, are computed for the algorithm but never count towards the best,
/// the history or the result. So history.size() == evaluations == budget for every
/// algorithm, and the comparison is at equal evaluations.
///
/// Per generation: DE, SADE, PSO, GWO and CMA-ES evaluate NP candidates, ABC 2 NP (employed
/// and onlooker bees; a scout replaces one employed bee's evaluation). Should an algorithm
/// end before the budget (none does with the settings below), it is evolved again from
/// its population until the budget is spent.
///
/// Settings (all pagmo defaults except the ones named):
///  - population 30 for IAO, AO, DE, SADE, PSO, ABC and GWO: the seed paper's N = 30 for AO
///    and IAO, and the same for every peer so that none is favoured by its population;
///  - CMA-ES: lambda = 4 + floor(3 ln D) (Hansen's default, 10 at D = 10, 14 at D = 30: its
///    learning rates are derived for it), sigma0 = 0.3 of the box width (Hansen's advice for
///    an optimum anywhere in the box), bounds forced (clipped) as pagmo offers;
///  - DE: rand/1/exp, F = 0.8, CR = 0.9; SADE: rand/1/exp with jDE self-adaptation; PSO:
///    canonical constriction (variant 5, chi = 0.7298, c1 = c2 = 2.05), lbest ring of 4,
///    max velocity 0.5 of the box; ABC: limit 20; GWO: no parameter;
///  - every stopping tolerance (DE/SADE/CMA-ES ftol, xtol) 0: only the budget ends a run;
///  - random search: batches of 30 uniform points.
/// Seeds: pagmo takes 32-bit seeds; the population's and the algorithm's are two different
/// SplitMix64 mixes of the 64-bit seed (pagmo's population and algorithm each own a Mersenne
/// twister, and one seed for both would make their streams identical).

#include <atomic>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "optimize/optimizer.h"

namespace tricert::optimize {

/// The algorithm names in table order: IAO, AO, random, DE, SADE, PSO, CMA-ES, ABC, GWO.
const std::vector<std::string>& AlgorithmNames();
bool IsAlgorithmName(std::string_view name);
/// The population (or batch, or lambda) `name` uses at dimension `dim`.
int AlgorithmPopulation(std::string_view name, int dim);
/// One line on the algorithm and its settings, for the reports.
std::string AlgorithmDescription(std::string_view name);

/// Runs algorithm `name` on f over the box with exactly `budget` evaluations, single
/// threaded, seeded: the same (name, f, box, budget, seed) gives the same result bit for
/// bit. history.size() == evaluations == budget (unless `cancel` stops it: then
/// InterruptedError). Throws ConfigError for an unknown name (listing the names), a bad box
/// or budget < 1.
OptimizeResult RunAlgorithm(std::string_view name, const Objective& f, const Box& box, std::int64_t budget,
                            std::uint64_t seed, const std::atomic<bool>* cancel = nullptr);

}  // namespace tricert::optimize
