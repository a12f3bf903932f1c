#include "verify/interval_proof.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "verify/lyapunov.h"

namespace tricert::verify {
namespace {

namespace il = boost::numeric::interval_lib;

Interval Hull(double lo, double hi) { return Interval(lo, hi); }

/// The e1 terms of F: -c_a e1^2/cos(s)^2 + rho (kb^2/pi) tan(s), rewritten (doc 02 s2) as
/// (1/cos^2 s)(-c_a e1^2 + rho (kb^2/pi) sin s cos s), with sin s cos s = sin(2 s)/2.
Interval BarrierTerms(const DecayProblem& p, const Interval& e1) {
  const Interval pi = il::pi<Interval>();
  const Interval kb2 = boost::numeric::square(Interval(p.kb));
  const Interval e1sq = boost::numeric::square(e1);
  const Interval s = pi * e1sq / (2.0 * kb2);
  const Interval c = boost::numeric::cos(s);
  const Interval sc = boost::numeric::sin(2.0 * s) / 2.0;
  return (-p.gains.c_a * e1sq + Interval(p.rho) * (kb2 / pi) * sc) / boost::numeric::square(c);
}

/// Range of g(x) = a |x| + b x^2 over X (a >= 0), tight when b < 0: g is then concave in
/// u = |x|, so its minimum is at an end of |X| and its maximum at an end or at the vertex
/// u* = a / (-2 b), where g = a^2 / (-4 b). Natural evaluation otherwise.
Interval AbsQuadratic(double a, const Interval& b, const Interval& x) {
  using boost::numeric::square;
  if (!(b.upper() < 0.0)) return a * boost::numeric::abs(x) + b * square(x);
  const Interval u = boost::numeric::abs(x);
  auto g = [&](double ui) { return a * Interval(ui) + b * square(Interval(ui)); };
  const Interval g_lo = g(u.lower());
  const Interval g_hi = g(u.upper());
  double upper = std::max(g_lo.upper(), g_hi.upper());
  const Interval vertex = Interval(a) / (-2.0 * b);
  if (boost::numeric::overlap(vertex, u)) {
    upper = std::max(upper, (square(Interval(a)) / (-4.0 * b)).upper());
  }
  return Interval(std::min(g_lo.lower(), g_hi.lower()), upper);
}

/// The (e2, dtilde, ef) terms of F with the exogenous inputs maximised (doc 01 s5):
/// (rho/2 - c_b) e2^2 + e2 (dtilde + ef) + [xi |dtilde| + (rho/2 - l) dtilde^2]
/// + [r_d |ef| + (rho/2 - 1/tau) ef^2]; e2 dtilde + e2 ef is factored (subdistributivity)
/// and each bracket is enclosed as one function of one variable.
Interval QuadraticTerms(const DecayProblem& p, const Interval& e2, const Interval& dt,
                        const Interval& ef) {
  const Interval half_rho = Interval(p.rho) / 2.0;
  return (half_rho - p.gains.c_b) * boost::numeric::square(e2) + e2 * (dt + ef) +
         AbsQuadratic(p.xi, half_rho - p.gains.l, dt) +
         AbsQuadratic(p.r_d, half_rho - Interval(1.0) / p.gains.tau_s, ef);
}

void CheckProblem(const DecayProblem& p) {
  if (!(p.kb > 0.0) || !(p.eps > 0.0 && p.eps < 1.0) || !(p.gains.tau_s > 0.0) ||
      !(p.e2_max >= 0.0 && p.dtilde_max >= 0.0 && p.ef_max >= 0.0) || !(p.xi >= 0.0) ||
      !(p.r_d >= 0.0)) {
    throw std::invalid_argument("DecayProblem: need kb > 0, 0 < eps < 1, tau > 0, box and bounds >= 0");
  }
}

DecayBox InitialBox(const DecayProblem& p) {
  DecayBox b;
  // F is even in e1 (it enters through e1^2 only) and invariant under
  // (e2, dtilde, ef) -> -(e2, dtilde, ef), so e1 >= 0 and e2 >= 0 suffice.
  b.lo = {0.0, 0.0, -p.dtilde_max, -p.ef_max};
  b.hi = {p.kb * (1.0 - p.eps), p.e2_max, p.dtilde_max, p.ef_max};
  return b;
}

/// Largest plain value over the centre and the 16 corners.
std::pair<double, DecayPoint> BestPoint(const DecayProblem& p, const DecayBox& b) {
  DecayPoint best{};
  double best_v = -std::numeric_limits<double>::infinity();
  auto consider = [&](const DecayPoint& x) {
    const double v = DecayMarginPoint(p, x);
    if (v > best_v) {
      best_v = v;
      best = x;
    }
  };
  DecayPoint centre{};
  for (int i = 0; i < 4; ++i) centre[i] = 0.5 * (b.lo[i] + b.hi[i]);
  consider(centre);
  for (int mask = 0; mask < 16; ++mask) {
    DecayPoint x{};
    for (int i = 0; i < 4; ++i) x[i] = (mask >> i & 1) ? b.hi[i] : b.lo[i];
    consider(x);
  }
  return {best_v, best};
}

}  // namespace

double PaperM(double xi, double r_d) { return xi * xi / 2.0 + r_d * r_d / 4.0; }

double DecayMarginOriginal(const DecayProblem& p, const DecayPoint& x, double dd, double ar) {
  const auto [e1, e2, dt, ef] = x;
  const double kb = p.kb;
  const double c = std::cos(TangentBlfArgument(e1, kb));
  const double v = TangentBlfLyapunov(e1, e2, dt, ef, kb);
  const double vdot = -p.gains.c_a * e1 * e1 / (c * c) - p.gains.c_b * e2 * e2 + e2 * dt + e2 * ef +
                      dt * dd - p.gains.l * dt * dt - ef * ef / p.gains.tau_s - ef * ar;
  return vdot + p.rho * v - p.m;
}

double DecayMarginPoint(const DecayProblem& p, const DecayPoint& x) {
  const auto [e1, e2, dt, ef] = x;
  const double kb = p.kb;
  const double s = TangentBlfArgument(e1, kb);
  const double c = std::cos(s);
  const double barrier =
      (-p.gains.c_a * e1 * e1 + p.rho * (kb * kb / std::numbers::pi) * std::sin(s) * c) / (c * c);
  const double half_rho = p.rho / 2.0;
  const double quad = (half_rho - p.gains.c_b) * e2 * e2 + e2 * dt + e2 * ef + p.xi * std::abs(dt) +
                      (half_rho - p.gains.l) * dt * dt + p.r_d * std::abs(ef) +
                      (half_rho - 1.0 / p.gains.tau_s) * ef * ef;
  return barrier + quad - p.m;
}

Interval DecayMarginEnclosure(const DecayProblem& p, const DecayBox& b) {
  return BarrierTerms(p, Hull(b.lo[0], b.hi[0])) +
         QuadraticTerms(p, Hull(b.lo[1], b.hi[1]), Hull(b.lo[2], b.hi[2]), Hull(b.lo[3], b.hi[3])) -
         Interval(p.m);
}

ProofResult ProveDecay(const DecayProblem& p, const ProofLimits& limits) {
  CheckProblem(p);
  const auto start = std::chrono::steady_clock::now();
  ProofResult r;
  const DecayBox root = InitialBox(p);
  std::vector<DecayBox> stack{root};
  auto leaf = [&](const DecayBox& b, BoxStatus st, double upper) {
    r.boxes.push_back({b, st, upper});
    if (st == BoxStatus::kProved) ++r.proved;
    if (st == BoxStatus::kRefuted) ++r.refuted;
    if (st == BoxStatus::kInconclusive) ++r.inconclusive;
  };
  while (!stack.empty()) {
    const DecayBox b = stack.back();
    stack.pop_back();
    if (r.counterexample || r.evaluated >= limits.max_boxes) {
      leaf(b, BoxStatus::kInconclusive, std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    const Interval f = DecayMarginEnclosure(p, b);
    ++r.evaluated;
    if (f.upper() <= 0.0) {
      leaf(b, BoxStatus::kProved, f.upper());
      continue;
    }
    const auto [v, x] = BestPoint(p, b);
    if (v > limits.refute_margin) {
      const Interval fx = DecayMarginEnclosure(p, DecayBox{x, x, b.depth});
      if (fx.lower() > 0.0) {
        r.counterexample = Counterexample{x, v, fx.lower()};
        leaf(b, BoxStatus::kRefuted, f.upper());
        continue;
      }
    }
    // Split the widest dimension, widths relative to the initial box.
    int dim = -1;
    double widest = 0.0;
    for (int i = 0; i < 4; ++i) {
      const double full = root.hi[i] - root.lo[i];
      if (full <= 0.0) continue;
      const double w = (b.hi[i] - b.lo[i]) / full;
      if (w > widest) {
        widest = w;
        dim = i;
      }
    }
    const double mid = dim < 0 ? 0.0 : 0.5 * (b.lo[dim] + b.hi[dim]);
    if (b.depth >= limits.max_depth || dim < 0 || !(mid > b.lo[dim] && mid < b.hi[dim])) {
      leaf(b, BoxStatus::kInconclusive, f.upper());
      continue;
    }
    DecayBox lo_half = b;
    DecayBox hi_half = b;
    lo_half.hi[dim] = mid;
    hi_half.lo[dim] = mid;
    lo_half.depth = hi_half.depth = b.depth + 1;
    stack.push_back(hi_half);
    stack.push_back(lo_half);
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.boxes_per_second = r.seconds > 0.0 ? static_cast<double>(r.evaluated) / r.seconds : 0.0;
  return r;
}

namespace {

/// Bisects p.*field between `safe` (tried first) and `bold` for the boldest value proved.
ProofSearch Bisect(DecayProblem p, double DecayProblem::*field, double safe, double bold, int iterations,
                   const ProofLimits& limits) {
  ProofSearch out;
  out.value = safe;
  p.*field = safe;
  out.at_value = ProveDecay(p, limits);
  out.any_proved = out.at_value.Proved();
  if (!out.any_proved) return out;
  double good = safe;
  double bad = bold;
  for (int i = 0; i < iterations; ++i) {
    p.*field = 0.5 * (good + bad);
    ProofResult r = ProveDecay(p, limits);
    ++out.iterations;
    if (r.Proved()) {
      good = p.*field;
      out.value = good;
      out.at_value = std::move(r);
    } else {
      bad = p.*field;
    }
  }
  return out;
}

}  // namespace

ProofSearch LargestClosingRho(DecayProblem p, double rho_lo, double rho_hi, int iterations,
                              const ProofLimits& limits) {
  return Bisect(p, &DecayProblem::rho, rho_lo, rho_hi, iterations, limits);
}

ProofSearch SmallestClosingM(DecayProblem p, double m_lo, double m_hi, int iterations,
                             const ProofLimits& limits) {
  return Bisect(p, &DecayProblem::m, m_hi, m_lo, iterations, limits);
}

}  // namespace tricert::verify
