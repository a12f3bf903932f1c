#include "optimize/aquila.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <vector>

#include "common/rng.h"
#include "common/validate.h"

namespace tricert::optimize {

namespace {

/// The stream of every draw of one run, taken in a fixed order on the calling thread. AO,
/// IAO and random search share the stream id, so AO's and IAO's random population and random
/// search's first batch are the same points (common random numbers: a fairer comparison).
class Draws {
 public:
  explicit Draws(std::uint64_t seed) : rng_(seed, 0x41514F /* "AQO" */) {}
  double U() { return rng_.Uniform(k_++); }
  double N() { return rng_.Normal(k_++); }

 private:
  CounterRng rng_;
  std::uint64_t k_{0};
};

using Population = std::vector<std::vector<double>>;

std::vector<double> UniformPoint(const Box& box, Draws& rnd) {
  std::vector<double> x(box.lower.size());
  for (std::size_t d = 0; d < x.size(); ++d) x[d] = box.lower[d] + rnd.U() * (box.upper[d] - box.lower[d]);
  return x;
}

/// A start of the chaotic sequence away from the traps of T3.
double ChaoticStart(Draws& rnd) {
  for (;;) {
    const double m = 2.0 * rnd.U() - 1.0;
    if (!NearChebyshevTrap(m)) return m;
  }
}

/// Levy(D) of doc 03: s u sigma / |v|^(1/beta).
std::vector<double> Levy(int dim, double sigma, Draws& rnd) {
  std::vector<double> step(static_cast<std::size_t>(dim));
  for (double& s : step) {
    const double u = rnd.N() * sigma;
    const double v = rnd.N();
    s = kLevyScale * u / std::pow(std::abs(v), 1.0 / kLevyBeta);
  }
  return step;
}

// Constants of doc 03 (Abualigah et al. 2021, eqs. (5)-(14)).
constexpr double kSpiralR1 = 10.0, kSpiralU = 0.00565, kSpiralOmega = 0.005;
constexpr double kAlpha = 0.1, kDelta = 0.1;

}  // namespace

double ChebyshevT3(double m) noexcept { return std::clamp(4.0 * m * m * m - 3.0 * m, -1.0, 1.0); }

bool NearChebyshevTrap(double m, double tol) noexcept {
  const double s3 = std::sqrt(3.0) / 2.0;
  for (double p : {0.0, 1.0, -1.0, 0.5, -0.5, s3, -s3}) {
    if (std::abs(m - p) <= tol) return true;
  }
  return !(m > -1.0 && m < 1.0);
}

double LensOpposite(double x, double a, double b, double k) noexcept {
  return std::clamp((a + b) / 2.0 + (a + b) / (2.0 * k) - x / k, a, b);
}

double LevySigma() {
  const double b = kLevyBeta;
  return std::pow(std::tgamma(1.0 + b) * std::sin(std::numbers::pi * b / 2.0) /
                      (std::tgamma((1.0 + b) / 2.0) * b * std::pow(2.0, (b - 1.0) / 2.0)),
                  1.0 / b);
}

void ValidateOrThrow(const AquilaOptions& o, std::string_view where) {
  CheckInteger(where, "population", o.population, 4, 10000);
  Check(where, "opposition_k", o.opposition_k, Range::Positive());
  CheckInteger(where, "threads", o.threads, 0, 64);
}

OptimizeResult Aquila(const Objective& f, const Box& box, const StopRule& stop, const AquilaOptions& o) {
  ValidateOrThrow(o, "aquila");
  Evaluator ev(f, box, stop, o.threads);
  const int dim = box.Dim();
  const std::size_t n_pop = static_cast<std::size_t>(o.population);
  const bool improved = o.init == Initialisation::kChaoticEliteOpposition;
  const std::string name = improved ? "IAO" : "AO";
  Draws rnd(o.seed);

  // Initial population.
  Population pop;
  std::vector<double> fit;
  for (std::size_t i = 0; i < n_pop; ++i) pop.push_back(UniformPoint(box, rnd));
  if (!improved) {
    const std::size_t n = ev.Evaluate(pop, fit);
    pop.resize(n);
    fit.resize(n);
  } else {
    // Paper s5.2: (1) X random, (2) Y chaotic by T3 from one random vector m (eq. in s5.2:
    // m_{i+1} = 4 m_i^3 - 3 m_i, x = lb + (ub - lb)(m + 1)/2), (3) Z the lens-imaging
    // opposite of X, (4) the best N of X, Y and Z. All 3N evaluations count in the budget.
    Population all = pop;
    std::vector<double> m(static_cast<std::size_t>(dim));
    for (double& md : m) md = ChaoticStart(rnd);
    for (std::size_t i = 0; i < n_pop; ++i) {
      std::vector<double> x(static_cast<std::size_t>(dim));
      for (int d = 0; d < dim; ++d) {
        x[d] = box.lower[d] + (box.upper[d] - box.lower[d]) * (m[d] + 1.0) / 2.0;
        m[d] = ChebyshevT3(m[d]);
        // A rounding that lands the orbit on a trap would repeat one value from then on (the
        // points next to +-1 are not traps: T3 moves them away, 9 times as far per step).
        if (NearChebyshevTrap(m[d], 1e-12)) m[d] = ChaoticStart(rnd);
      }
      all.push_back(std::move(x));
    }
    for (std::size_t i = 0; i < n_pop; ++i) {
      std::vector<double> z(static_cast<std::size_t>(dim));
      for (int d = 0; d < dim; ++d) z[d] = LensOpposite(pop[i][d], box.lower[d], box.upper[d], o.opposition_k);
      all.push_back(std::move(z));
    }
    std::vector<double> all_fit;
    const std::size_t n = ev.Evaluate(all, all_fit);
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return all_fit[a] < all_fit[b]; });
    order.resize(std::min(n, n_pop));
    pop.clear();
    fit.clear();
    for (std::size_t k : order) {
      pop.push_back(all[k]);
      fit.push_back(all_fit[k]);
    }
  }
  if (ev.Done() || pop.size() < n_pop) return ev.Finish(name);

  // T: the iterations the budget leaves, the last one possibly partial.
  const std::int64_t iterations = (ev.Remaining() + static_cast<std::int64_t>(n_pop) - 1) / static_cast<std::int64_t>(n_pop);
  const double T = static_cast<double>(iterations);
  const double sigma = LevySigma();
  std::vector<double> spiral(static_cast<std::size_t>(dim));  // y - x of the spiral (doc 03, X2)
  for (int d = 0; d < dim; ++d) {
    const double d1 = d + 1.0;
    const double r = kSpiralR1 + kSpiralU * d1;
    const double theta = -kSpiralOmega * d1 + 3.0 * std::numbers::pi / 2.0;
    spiral[d] = r * std::cos(theta) - r * std::sin(theta);
  }
  Population cand(n_pop, std::vector<double>(static_cast<std::size_t>(dim)));
  std::vector<double> cand_fit;
  std::vector<double> mean(static_cast<std::size_t>(dim));
  for (std::int64_t it = 1; it <= iterations && !ev.Done(); ++it) {
    const double t = static_cast<double>(it);
    const std::size_t ib = static_cast<std::size_t>(std::min_element(fit.begin(), fit.end()) - fit.begin());
    const std::vector<double> best = pop[ib];
    for (int d = 0; d < dim; ++d) {
      double s = 0.0;
      for (const auto& x : pop) s += x[d];
      mean[d] = s / static_cast<double>(n_pop);
    }
    for (std::size_t i = 0; i < n_pop; ++i) {
      std::vector<double>& c = cand[i];
      if (t <= (2.0 / 3.0) * T) {
        if (rnd.U() < 0.5) {  // X1, expanded exploration
          const double r = rnd.U();
          for (int d = 0; d < dim; ++d) c[d] = best[d] * (1.0 - t / T) + (mean[d] - best[d] * r);
        } else {  // X2, narrowed exploration: Levy flight around Xbest, a random other member, the spiral
          const std::vector<double> levy = Levy(dim, sigma, rnd);
          std::size_t other = static_cast<std::size_t>(rnd.U() * static_cast<double>(n_pop - 1));
          other = std::min(other, n_pop - 2);
          if (other >= i) ++other;
          const double r = rnd.U();
          for (int d = 0; d < dim; ++d) c[d] = best[d] * levy[d] + pop[other][d] + spiral[d] * r;
        }
      } else {
        if (rnd.U() < 0.5) {  // X3, expanded exploitation
          const double r1 = rnd.U(), r2 = rnd.U();
          for (int d = 0; d < dim; ++d) {
            c[d] = (best[d] - mean[d]) * kAlpha - r1 + ((box.upper[d] - box.lower[d]) * r2 + box.lower[d]) * kDelta;
          }
        } else {  // X4, narrowed exploitation: the quality function and the Levy flight
          const double u_qf = rnd.U();
          const double exponent = T > 1.0 ? (2.0 * u_qf - 1.0) / ((1.0 - T) * (1.0 - T)) : 0.0;
          const double qf = std::pow(t, exponent);
          const double g1 = 2.0 * rnd.U() - 1.0;
          const double g2 = 2.0 * (1.0 - t / T);
          const std::vector<double> levy = Levy(dim, sigma, rnd);
          const double r1 = rnd.U(), r2 = rnd.U();
          for (int d = 0; d < dim; ++d) c[d] = qf * best[d] - g1 * pop[i][d] * r1 - g2 * levy[d] + r2 * g1;
        }
      }
    }
    const std::size_t n = ev.Evaluate(cand, cand_fit);
    for (std::size_t i = 0; i < n; ++i) {  // greedy: only a strictly better candidate replaces X_i
      if (cand_fit[i] < fit[i]) {
        pop[i] = cand[i];
        fit[i] = cand_fit[i];
      }
    }
  }
  return ev.Finish(name);
}

OptimizeResult RandomSearch(const Objective& f, const Box& box, const StopRule& stop, std::uint64_t seed, int threads,
                            int batch) {
  CheckInteger("random_search", "batch", batch, 1, 100000);
  Evaluator ev(f, box, stop, threads);
  Draws rnd(seed);
  Population xs(static_cast<std::size_t>(batch));
  std::vector<double> fx;
  while (!ev.Done()) {
    for (auto& x : xs) x = UniformPoint(box, rnd);
    ev.Evaluate(xs, fx);
  }
  return ev.Finish("random");
}

}  // namespace tricert::optimize
