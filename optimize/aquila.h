#pragma once
/// @file
/// The Aquila Optimizer (Abualigah et al., Computers & Industrial Engineering 157, 2021)
/// exactly as doc 03 states its equations, and the seed paper's improvement (section 5.2):
/// the chaotic elite opposition-based initialisation. Deviations from the equations, all
/// named here and in doc 03's list of pitfalls:
///  - synchronous update: every agent's candidate of iteration t is made from the
///    population, Xbest and XM of the start of t (the paper's X(t+1) = f(X(t))), so the
///    population is evaluated at once on the pool; the authors' MATLAB updates Xbest after
///    each agent;
///  - T = the iterations the budget allows after the initialisation, floor((B - B0) / N);
///    a last partial iteration uses the evaluations left; with T = 1, X4's exponent
///    (2 rand - 1) / (1 - T)^2 is taken as 0 (QF = 1) instead of dividing by zero;
///  - candidates are clamped to the box before the evaluation that decides (doc 03), and
///    the greedy rule keeps X_i unless the candidate is strictly better.
/// Random numbers: one Philox stream (common/rng.h) keyed by the seed and drawn in a fixed
/// order on the calling thread: the result does not depend on the number of threads.

#include <cstdint>

#include "optimize/optimizer.h"

namespace tricert::optimize {

enum class Initialisation {
  kRandom,                    ///< plain AO: N uniform points
  kChaoticEliteOpposition,    ///< the paper's IAO: random, chaotic and opposite, best N kept
};

struct AquilaOptions {
  int population{30};         ///< N, in [4, 10000]
  Initialisation init{Initialisation::kChaoticEliteOpposition};
  double opposition_k{1.0};   ///< lens-imaging scale k > 0 (k = 1: x* = a + b - x)
  std::uint64_t seed{1};
  int threads{1};             ///< evaluation threads (0 = the machine's)
};
void ValidateOrThrow(const AquilaOptions& o, std::string_view where);

/// Minimises f over the box until the stop rule holds. "IAO" or "AO" in the result.
OptimizeResult Aquila(const Objective& f, const Box& box, const StopRule& stop, const AquilaOptions& options);

/// Uniform random search: batches of `batch` uniform points (the same budget, threads and
/// seed rules as Aquila), the honest floor any optimiser must beat.
OptimizeResult RandomSearch(const Objective& f, const Box& box, const StopRule& stop, std::uint64_t seed,
                            int threads, int batch = 30);

/// The Chebyshev polynomial T3, m -> 4 m^3 - 3 m (the "cubic map" of the paper's eq. in
/// s5.2), mapping [-1, 1] onto itself; the result is clamped to [-1, 1] against rounding.
double ChebyshevT3(double m) noexcept;
/// True when m is within `tol` of a point whose orbit ends on a fixed point of T3
/// (0, +-1, +-1/2, +-sqrt(3)/2): a chaotic sequence must not start there.
bool NearChebyshevTrap(double m, double tol = 1e-6) noexcept;
/// The lens-imaging opposite (a + b)/2 + (a + b)/(2k) - x/k of x in [a, b], clamped to
/// [a, b] (k = 1: a + b - x).
double LensOpposite(double x, double a, double b, double k) noexcept;
/// Levy flight step of D dimensions (doc 03: s u sigma / |v|^(1/beta), beta = 1.5, s = 0.01)
/// from normals u[d], v[d].
inline constexpr double kLevyBeta = 1.5, kLevyScale = 0.01;
double LevySigma();  ///< ((Gamma(1+b) sin(pi b/2)) / (Gamma((1+b)/2) b 2^((b-1)/2)))^(1/b)

}  // namespace tricert::optimize
