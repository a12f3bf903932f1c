#include "verify/interval_proof.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "verify/lyapunov.h"

namespace tricert::verify {
namespace {

namespace il = boost::numeric::interval_lib;

// The transcendental functions per interval type: MPFR bounds through Boost for the
// reference Interval, the double-precision ones of common/upward_interval.h for the proof's.
Interval CosOf(const Interval& x) { return boost::numeric::cos(x); }
Interval SinOf(const Interval& x) { return boost::numeric::sin(x); }
UpwardInterval CosOf(const UpwardInterval& x) { return Cos(x); }
UpwardInterval SinOf(const UpwardInterval& x) { return Sin(x); }

/// Range of g(x) = a |x| + b x^2 over X (a >= 0), tight when b < 0: g is then concave in
/// u = |x|, so its minimum is at an end of |X| and its maximum at an end or at the vertex
/// u* = a / (-2 b), where g = a^2 / (-4 b). Natural evaluation otherwise. The vertex and its
/// value depend on (a, b) only: computed once per problem.
template <typename I>
struct AbsQuadratic {
  AbsQuadratic(double a_in, const I& b_in)
      : a(a_in), b(b_in), concave(b_in.upper() < 0.0),
        vertex(concave ? I(a_in) / (-2.0 * b_in) : I(0.0)),
        vertex_upper(concave ? (boost::numeric::square(I(a_in)) / (-4.0 * b_in)).upper() : 0.0) {}

  I operator()(const I& x) const {
    using boost::numeric::square;
    if (!concave) return a * boost::numeric::abs(x) + b * square(x);
    const I u = boost::numeric::abs(x);
    auto g = [&](double ui) { return a * I(ui) + b * square(I(ui)); };
    const I g_lo = g(u.lower());
    const I g_hi = g(u.upper());
    double upper = std::max(g_lo.upper(), g_hi.upper());
    if (boost::numeric::overlap(vertex, u)) upper = std::max(upper, vertex_upper);
    return I(std::min(g_lo.lower(), g_hi.lower()), upper);
  }

  double a;
  I b;
  bool concave;
  I vertex;
  double vertex_upper;
};

/// The enclosure of F over a box in the interval type I, with the problem's constants
/// computed once (the same operations on the same values as when they were computed per
/// box, so the same intervals). For UpwardInterval: build and use inside an
/// UpwardRoundingScope.
template <typename I>
class MarginTerms {
 public:
  explicit MarginTerms(const DecayProblem& p)
      : p_(p),
        pi_(il::pi<I>()),
        kb2_(boost::numeric::square(I(p.kb))),
        two_kb2_(2.0 * kb2_),
        rho_kb2_over_pi_(I(p.rho) * (kb2_ / pi_)),
        half_rho_(I(p.rho) / 2.0),
        e2_coef_(half_rho_ - p.gains.c_b),
        dtilde_(p.xi, half_rho_ - p.gains.l),
        ef_(p.r_d, half_rho_ - I(1.0) / p.gains.tau_s),
        nu_(p.input_error),
        m_(p.m) {}

  /// The e1 terms of F: -c_a e1^2/cos(s)^2 + rho (kb^2/pi) tan(s), rewritten (doc 02 s2) as
  /// (1/cos^2 s)(-c_a e1^2 + rho (kb^2/pi) sin s cos s), with sin s cos s = sin(2 s)/2.
  I Barrier(const I& e1) const {
    const I e1sq = boost::numeric::square(e1);
    const I s = pi_ * e1sq / two_kb2_;
    const I c = CosOf(s);
    const I sc = SinOf(2.0 * s) / 2.0;
    return (-p_.gains.c_a * e1sq + rho_kb2_over_pi_ * sc) / boost::numeric::square(c);
  }

  /// The (e2, dtilde, ef) terms of F with the exogenous inputs maximised (doc 01 s5):
  /// (rho/2 - c_b) e2^2 + e2 (dtilde + ef) + [xi |dtilde| + (rho/2 - l) dtilde^2]
  /// + [r_d |ef| + (rho/2 - 1/tau) ef^2] + nu |e2|; e2 dtilde + e2 ef is factored
  /// (subdistributivity) and each bracket is enclosed as one function of one variable.
  I Quadratic(const I& e2, const I& dt, const I& ef) const {
    return e2_coef_ * boost::numeric::square(e2) + e2 * (dt + ef) + dtilde_(dt) + ef_(ef) +
           nu_ * boost::numeric::abs(e2);
  }

  I Margin(const DecayBox& b) const { return Margin(Barrier(I(b.lo[0], b.hi[0])), b); }

  /// The same with the e1 terms given (Barrier of the box's e1 range).
  I Margin(const I& barrier, const DecayBox& b) const {
    return barrier + Quadratic(I(b.lo[1], b.hi[1]), I(b.lo[2], b.hi[2]), I(b.lo[3], b.hi[3])) - m_;
  }

 private:
  const DecayProblem& p_;
  I pi_, kb2_, two_kb2_, rho_kb2_over_pi_, half_rho_, e2_coef_;
  AbsQuadratic<I> dtilde_, ef_;
  I nu_, m_;
};

void CheckProblem(const DecayProblem& p) {
  if (!(p.kb > 0.0) || !(p.eps > 0.0 && p.eps < 1.0) || !(p.gains.tau_s > 0.0) ||
      !(p.e2_max >= 0.0 && p.dtilde_max >= 0.0 && p.ef_max >= 0.0) || !(p.xi >= 0.0) ||
      !(p.r_d >= 0.0) || !(p.input_error >= 0.0 && std::isfinite(p.input_error))) {
    throw std::invalid_argument("DecayProblem: need kb > 0, 0 < eps < 1, tau > 0, box and bounds >= 0, finite input_error");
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

/// The e1 terms and the (e2, dtilde, ef) terms of the plain F (DecayMarginPoint is their
/// sum minus M, in this order).
double BarrierPoint(const DecayProblem& p, double e1) {
  const double kb = p.kb;
  const double s = TangentBlfArgument(e1, kb);
  const double c = std::cos(s);
  return (-p.gains.c_a * e1 * e1 + p.rho * (kb * kb / std::numbers::pi) * std::sin(s) * c) / (c * c);
}

double QuadraticPoint(const DecayProblem& p, double e2, double dt, double ef) {
  const double half_rho = p.rho / 2.0;
  return (half_rho - p.gains.c_b) * e2 * e2 + e2 * dt + e2 * ef + p.xi * std::abs(dt) +
         (half_rho - p.gains.l) * dt * dt + p.r_d * std::abs(ef) + (half_rho - 1.0 / p.gains.tau_s) * ef * ef +
         p.input_error * std::abs(e2);
}

/// A memo of a function of the box's e1 range: F's e1 terms depend on e1 only, and a box split
/// in e2, dtilde or ef keeps its e1 range, so in the depth-first search most boxes ask again
/// for a range asked for just before. Direct-mapped, keyed by the exact bits of both ends: a
/// hit returns what the function returned for the same doubles, so results are unchanged.
template <typename V>
class E1Memo {
 public:
  template <typename F>
  const V& Get(double lo, double hi, F&& compute) {
    const std::uint64_t a = std::bit_cast<std::uint64_t>(lo);
    const std::uint64_t b = std::bit_cast<std::uint64_t>(hi);
    Entry& e = entries_[((a * 0x9E3779B97F4A7C15ull) ^ (b * 0xC2B2AE3D27D4EB4Full)) >> (64 - kBits)];
    if (!(e.used && e.lo == a && e.hi == b)) e = {a, b, compute(), true};
    return e.value;
  }

 private:
  static constexpr int kBits = 7;
  struct Entry {
    std::uint64_t lo{0}, hi{0};
    V value{};
    bool used{false};
  };
  std::array<Entry, std::size_t{1} << kBits> entries_{};
};

/// Largest plain value over the centre and the 16 corners (the e1 terms taken once for each
/// of the three e1 values, through `barrier`, the rest once for each of the nine
/// (e2, dtilde, ef) points).
template <typename Barrier>
std::pair<double, DecayPoint> BestPoint(const DecayProblem& p, const DecayBox& b, Barrier&& barrier) {
  DecayPoint centre{};
  for (int i = 0; i < 4; ++i) centre[i] = 0.5 * (b.lo[i] + b.hi[i]);
  const double barrier_centre = barrier(centre[0]);
  const double barrier_end[2] = {barrier(b.lo[0]), barrier(b.hi[0])};
  DecayPoint best = centre;
  double best_v = barrier_centre + QuadraticPoint(p, centre[1], centre[2], centre[3]) - p.m;
  double quadratic[8];
  for (int mask = 0; mask < 8; ++mask) {
    quadratic[mask] = QuadraticPoint(p, (mask & 1) ? b.hi[1] : b.lo[1], (mask & 2) ? b.hi[2] : b.lo[2],
                                     (mask & 4) ? b.hi[3] : b.lo[3]);
  }
  for (int mask = 0; mask < 16; ++mask) {
    const double v = barrier_end[mask & 1] + quadratic[mask >> 1] - p.m;
    if (v > best_v) {
      best_v = v;
      for (int i = 0; i < 4; ++i) best[i] = (mask >> i & 1) ? b.hi[i] : b.lo[i];
    }
  }
  return {best_v, best};
}

/// Coordinate ascent of the plain F over the box from x: each coordinate stepped both ways
/// by h times its side while that gains, h halving from 1/4 to 2^-40.
std::pair<double, DecayPoint> Ascend(const DecayProblem& p, const DecayBox& b, DecayPoint x) {
  double v = DecayMarginPoint(p, x);
  for (double h = 0.25; h >= 0x1p-40; h *= 0.5) {
    for (int sweep = 0; sweep < 64; ++sweep) {
      bool moved = false;
      for (int i = 0; i < 4; ++i) {
        const double side = b.hi[i] - b.lo[i];
        if (!(side > 0.0)) continue;
        for (double dir : {-1.0, 1.0}) {
          DecayPoint y = x;
          y[i] = std::clamp(x[i] + dir * h * side, b.lo[i], b.hi[i]);
          const double vy = DecayMarginPoint(p, y);
          if (vy > v) {
            v = vy;
            x = y;
            moved = true;
          }
        }
      }
      if (!moved) break;
    }
  }
  return {v, x};
}

/// The best of the ascents in each of the box's (dtilde, ef) sign orthants, each from the
/// orthant's centre and kept inside it: F is concave in each for the gains of interest, and
/// the kinks of |dtilde| and |ef| separate them (an ascent let free can cross a kink at
/// e2 = 0, where F is even in dtilde, into the wrong orthant and stay there).
std::pair<double, DecayPoint> AscentCandidate(const DecayProblem& p, const DecayBox& b) {
  std::pair<double, DecayPoint> best{-std::numeric_limits<double>::infinity(), {}};
  for (int orthant = 0; orthant < 4; ++orthant) {
    DecayBox part = b;
    for (int i : {2, 3}) {
      const bool upper = (orthant >> (i - 2)) & 1;
      if (upper) part.lo[i] = std::max(b.lo[i], 0.0);
      else part.hi[i] = std::min(b.hi[i], 0.0);
      if (part.lo[i] > part.hi[i]) part.lo[i] = part.hi[i] = upper ? b.hi[i] : b.lo[i];  // missed: its nearest face
    }
    DecayPoint centre{};
    for (int i = 0; i < 4; ++i) centre[i] = 0.5 * (part.lo[i] + part.hi[i]);
    const auto found = Ascend(p, part, centre);
    if (found.first > best.first) best = found;
  }
  return best;
}

StepOutcome OutcomeOf(const ProofResult& r) {
  if (r.counterexample) return StepOutcome::kRefuted;
  if (r.Proved()) return StepOutcome::kProved;
  return r.stopped_at_budget ? StepOutcome::kStoppedAtBudget : StepOutcome::kInconclusive;
}

/// The branch and bound of ProveDecay, inside its UpwardRoundingScope, from `root` (the
/// initial box, computed in the default mode: kb (1 - eps) rounded to nearest).
void BranchAndBound(const DecayProblem& p, const DecayBox& root, const ProofLimits& limits, ProofResult& r) {
  assert(RoundingIsUpward());
  const MarginTerms<UpwardInterval> terms(p);
  E1Memo<UpwardInterval> barrier_enclosures;
  E1Memo<double> barrier_values;
  auto margin = [&](const DecayBox& b) {
    const UpwardInterval& barrier = barrier_enclosures.Get(
        b.lo[0], b.hi[0], [&] { return terms.Barrier(UpwardInterval(b.lo[0], b.hi[0])); });
    return terms.Margin(barrier, b);
  };
  auto barrier_point = [&](double e1) {
    return barrier_values.Get(e1, e1, [&] { return BarrierPoint(p, e1); });
  };
  std::vector<DecayBox> stack{root};
  auto leaf = [&](const DecayBox& b, BoxStatus st, double upper) {
    if (limits.keep_leaves) r.boxes.push_back({b, st, upper});
    if (st == BoxStatus::kProved) ++r.proved;
    if (st == BoxStatus::kRefuted) ++r.refuted;
    if (st == BoxStatus::kInconclusive) ++r.inconclusive;
  };
  while (!stack.empty()) {
    const DecayBox b = stack.back();
    stack.pop_back();
    if (r.counterexample || r.evaluated >= limits.max_boxes) {
      if (!r.counterexample) r.stopped_at_budget = true;
      leaf(b, BoxStatus::kInconclusive, std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    const UpwardInterval f = margin(b);
    ++r.evaluated;
    if (f.upper() <= 0.0) {
      leaf(b, BoxStatus::kProved, f.upper());
      continue;
    }
    auto [v, x] = BestPoint(p, b, barrier_point);
    if (b.depth == 0 && r.evaluated == 1) {  // the root: also the ascent (ProveDecay's comment)
      const auto ascent = AscentCandidate(p, b);
      if (ascent.first > v) std::tie(v, x) = ascent;
    }
    if (v > limits.refute_margin) {
      const UpwardInterval fx = terms.Margin(DecayBox{x, x, b.depth});
      if (fx.lower() > 0.0) {
        r.counterexample = Counterexample{x, v, fx.lower()};
        leaf(b, BoxStatus::kRefuted, f.upper());
        continue;
      }
    }
    // Split the widest dimension, widths relative to the initial box. (This runs rounded
    // upward too: a split point or a tie between equal relative widths can fall one ulp
    // otherwise than in the default mode, so a tree may differ from the MPFR path's by a few
    // percent of its boxes; both halves share the split point, so the box stays covered.)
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
}

}  // namespace

double PaperM(double xi, double r_d) { return xi * xi / 2.0 + r_d * r_d / 4.0; }

double DecayMarginOriginal(const DecayProblem& p, const DecayPoint& x, double dd, double ar, double dv) {
  const auto [e1, e2, dt, ef] = x;
  const double kb = p.kb;
  const double c = std::cos(TangentBlfArgument(e1, kb));
  const double v = TangentBlfLyapunov(e1, e2, dt, ef, kb);
  const double vdot = -p.gains.c_a * e1 * e1 / (c * c) - p.gains.c_b * e2 * e2 + e2 * dt + e2 * ef +
                      dt * dd - p.gains.l * dt * dt - ef * ef / p.gains.tau_s - ef * ar + e2 * dv;
  return vdot + p.rho * v - p.m;
}

double DecayMarginPoint(const DecayProblem& p, const DecayPoint& x) {
  return BarrierPoint(p, x[0]) + QuadraticPoint(p, x[1], x[2], x[3]) - p.m;
}

Interval DecayMarginEnclosure(const DecayProblem& p, const DecayBox& b) {
  const UpwardRoundingScope upward;
  return ToInterval(MarginTerms<UpwardInterval>(p).Margin(b));
}

Interval DecayMarginEnclosureMpfr(const DecayProblem& p, const DecayBox& b) {
  return MarginTerms<Interval>(p).Margin(b);
}

ProofResult ProveDecay(const DecayProblem& p, const ProofLimits& limits) {
  CheckProblem(p);
  const auto start = std::chrono::steady_clock::now();
  ProofResult r;
  const DecayBox root = InitialBox(p);
  {
    const UpwardRoundingScope upward;  // the one mode switch of the proof
    BranchAndBound(p, root, limits, r);
  }
  // The reported value in the default mode (the search saw it rounded upward).
  if (r.counterexample) r.counterexample->value = DecayMarginPoint(p, r.counterexample->point);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.boxes_per_second = r.seconds > 0.0 ? static_cast<double>(r.evaluated) / r.seconds : 0.0;
  return r;
}

std::size_t StepBudget(std::size_t max_boxes, double candidate, double last_closing, const SearchBudget& rule) {
  if (!(rule.tolerance >= 0.0) || !(rule.floor > 0.0 && rule.floor <= 1.0)) {
    throw std::invalid_argument("SearchBudget: need tolerance >= 0 and floor in (0, 1]");
  }
  const double scale = rule.relative ? rule.tolerance * std::abs(last_closing) : rule.tolerance;
  const double fraction = std::abs(candidate - last_closing) / scale;
  if (!(scale > 0.0) || !(fraction < 1.0)) return max_boxes;  // also NaN: the full budget
  const double boxes = std::ceil(std::max(fraction, rule.floor) * static_cast<double>(max_boxes));
  return std::clamp<std::size_t>(static_cast<std::size_t>(boxes), 1, max_boxes);
}

namespace {

/// Bisects p.*field between `safe` (tried first, with the full budget) and `bold` for the
/// boldest value proved, each step with the budget of the early-stop rule.
ProofSearch Bisect(DecayProblem p, double DecayProblem::*field, double safe, double bold, int iterations,
                   const ProofLimits& limits, const SearchBudget& rule) {
  ProofSearch out;
  out.value = out.open_lo = out.open_hi = safe;
  auto attempt = [&](double value, std::size_t budget) {
    p.*field = value;
    ProofLimits step = limits;
    step.max_boxes = budget;
    step.keep_leaves = false;  // only the counts are reported; the leaves of a 200k-box step
                               // are ~9 MB of first-touch pages
    ProofResult r = ProveDecay(p, step);
    out.steps.push_back({value, budget, r.evaluated, OutcomeOf(r), r.seconds});
    if (r.counterexample) out.refuted = value;  // each later step lies nearer the closing value
    return r;
  };
  out.at_value = attempt(safe, limits.max_boxes);
  out.any_proved = out.at_value.Proved();
  if (!out.any_proved) return out;
  double good = safe;
  double bad = bold;
  for (int i = 0; i < iterations; ++i) {
    const double candidate = 0.5 * (good + bad);
    ProofResult r = attempt(candidate, StepBudget(limits.max_boxes, candidate, good, rule));
    ++out.iterations;
    if (r.Proved()) {
      good = candidate;
      out.value = good;
      out.at_value = std::move(r);
    } else {
      bad = candidate;
    }
  }
  out.open_lo = std::min(good, bad);
  out.open_hi = std::max(good, bad);
  return out;
}

}  // namespace

ProofSearch LargestClosingRho(DecayProblem p, double rho_lo, double rho_hi, int iterations,
                              const ProofLimits& limits, const SearchBudget& rule) {
  return Bisect(p, &DecayProblem::rho, rho_lo, rho_hi, iterations, limits, rule);
}

ProofSearch SmallestClosingM(DecayProblem p, double m_lo, double m_hi, int iterations,
                             const ProofLimits& limits, const SearchBudget& rule) {
  return Bisect(p, &DecayProblem::m, m_hi, m_lo, iterations, limits, rule);
}

}  // namespace tricert::verify
