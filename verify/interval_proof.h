#pragma once
/// @file
/// Interval branch-and-bound proof of the decay inequality V' + rho V - M <= 0 for one BLF
/// channel (doc 02 s2), with the channel's exact V' (doc 01 s5), and the search for the
/// largest rho it closes for.

#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include "controller/gains.h"
#include "verify/interval.h"

namespace tricert::verify {

/// The inequality and its box: |e1| <= kb (1 - eps), |e2| <= e2_max, |dtilde| <= dtilde_max,
/// |ef| <= ef_max; the exogenous |d'| <= xi, |alpha''| <= r_d.
struct DecayProblem {
  controller::ChannelGains gains;
  double kb{0.35};
  double eps{0.05};
  double e2_max{1.0};
  double dtilde_max{1.0};
  double ef_max{1.0};
  double xi{0.5};
  double r_d{0.5};
  double rho{0.0};
  double m{0.0};
};

/// The paper's M = xi^2/2 + r_d^2/4 (doc 01 s5).
double PaperM(double xi, double r_d);

/// A point (e1, e2, dtilde, ef).
using DecayPoint = std::array<double, 4>;

/// F = V' + rho V - M at a point with given d', alpha'', in the original form of doc 01 s5
/// (plain double; used to test the rewrite).
double DecayMarginOriginal(const DecayProblem& p, const DecayPoint& x, double dd, double ar);

/// max over |d'| <= xi, |alpha''| <= r_d of F at a point, in the rewritten form of doc 02 s2
/// (plain double): the e1 terms as (1/cos^2 s)(-c_a e1^2 + rho (kb^2/pi) sin s cos s),
/// dtilde d' <= |dtilde| xi, -ef alpha'' <= |ef| r_d.
double DecayMarginPoint(const DecayProblem& p, const DecayPoint& x);

/// A box of (e1, e2, dtilde, ef).
struct DecayBox {
  DecayPoint lo{};
  DecayPoint hi{};
  int depth{0};
};

/// Rigorous enclosure of the same maximum over a box (same rewritten form).
Interval DecayMarginEnclosure(const DecayProblem& p, const DecayBox& box);

/// Limits of the branch and bound.
struct ProofLimits {
  int max_depth{60};
  std::size_t max_boxes{200000};  ///< enclosures evaluated
  double refute_margin{1e-12};    ///< a point value must exceed this to be a counterexample
};

enum class BoxStatus { kProved, kRefuted, kInconclusive };

/// A leaf of the search, for the JSON report.
struct BoxRecord {
  DecayBox box;
  BoxStatus status{BoxStatus::kInconclusive};
  double upper{0.0};  ///< upper end of the enclosure (NaN if never evaluated)
};

/// A point where the inequality is false: the plain value and the rigorous lower end.
struct Counterexample {
  DecayPoint point{};
  double value{0.0};
  double interval_lower{0.0};
};

struct ProofResult {
  std::size_t proved{0};
  std::size_t refuted{0};
  std::size_t inconclusive{0};
  std::size_t evaluated{0};  ///< enclosures evaluated
  std::optional<Counterexample> counterexample;
  double seconds{0.0};
  double boxes_per_second{0.0};
  std::vector<BoxRecord> boxes;  ///< the leaves
  bool Proved() const { return refuted == 0 && inconclusive == 0; }
};

/// The branch and bound of doc 02 s2. F is even in e1 and in (e2, dtilde, ef) jointly, so
/// only e1 >= 0, e2 >= 0 is searched.
/// Stops at the first counterexample (the unexplored boxes count as inconclusive).
ProofResult ProveDecay(const DecayProblem& p, const ProofLimits& limits = {});

/// A bisection of one parameter of the problem for the boundary the proof still closes at:
/// `value` is the best proved one (the safe end if none was proved).
struct ProofSearch {
  double value{0.0};
  bool any_proved{false};
  int iterations{0};
  ProofResult at_value;  ///< the proof at `value`
};

/// The largest rho in [rho_lo, rho_hi] the proof closes for at p.m (rho_lo tried first).
ProofSearch LargestClosingRho(DecayProblem p, double rho_lo, double rho_hi, int iterations,
                              const ProofLimits& limits = {});

/// The smallest M in [m_lo, m_hi] the proof closes for at p.rho (m_hi tried first). The
/// paper's M = xi^2/2 + r_d^2/4 comes from Young's inequalities; the exact V' needs less.
ProofSearch SmallestClosingM(DecayProblem p, double m_lo, double m_hi, int iterations,
                             const ProofLimits& limits = {});

}  // namespace tricert::verify
