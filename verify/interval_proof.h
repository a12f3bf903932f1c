#pragma once
/// @file
/// Interval branch-and-bound proof of the decay inequality V' + rho V - M <= 0 for one BLF
/// channel (doc 02 s2), with the channel's exact V' (doc 01 s5), and the searches for the
/// largest rho and the smallest M it closes for, whose steps stop early (issue 10 item 3).
///
/// Arithmetic: a proof runs inside one UpwardRoundingScope on the UpwardInterval of
/// common/upward_interval.h (double-precision cos/sin with a proven error bound, the mode set
/// once per proof). DecayMarginEnclosureMpfr keeps the MPFR-rounded Interval of
/// common/interval.h, same expression, as the cross-check of the tests and the benchmark.

#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include "controller/gains.h"
#include "verify/interval.h"

namespace tricert::verify {

/// The inequality and its box: |e1| <= kb (1 - eps), |e2| <= e2_max, |dtilde| <= dtilde_max,
/// |ef| <= ef_max; the exogenous |d'| <= xi, |alpha''| <= r_d, and the input as applied
/// within input_error of the law's: e2' = ... + dv with |dv| <= input_error (issue 13: the
/// float32 or fixed-point error of the computed input term, firmware/float32_bound.h; 0 is
/// the theorem's setting, the input applied exactly as commanded).
struct DecayProblem {
  controller::ChannelGains gains;
  double kb{0.35};
  double eps{0.05};
  double e2_max{1.0};
  double dtilde_max{1.0};
  double ef_max{1.0};
  double xi{0.5};
  double r_d{0.5};
  double input_error{0.0};  ///< nu: |v_applied - v| <= nu [channel's input unit], >= 0
  double rho{0.0};
  double m{0.0};
};

/// The paper's M = xi^2/2 + r_d^2/4 (doc 01 s5).
double PaperM(double xi, double r_d);

/// A point (e1, e2, dtilde, ef).
using DecayPoint = std::array<double, 4>;

/// F = V' + rho V - M at a point with given d', alpha'' and input error dv (e2' gains + dv,
/// so V' gains e2 dv), in the original form of doc 01 s5 (plain double; used to test the
/// rewrite).
double DecayMarginOriginal(const DecayProblem& p, const DecayPoint& x, double dd, double ar,
                           double dv = 0.0);

/// max over |d'| <= xi, |alpha''| <= r_d, |dv| <= input_error of F at a point, in the
/// rewritten form of doc 02 s2 (plain double): the e1 terms as
/// (1/cos^2 s)(-c_a e1^2 + rho (kb^2/pi) sin s cos s), dtilde d' <= |dtilde| xi,
/// -ef alpha'' <= |ef| r_d, e2 dv <= |e2| input_error.
double DecayMarginPoint(const DecayProblem& p, const DecayPoint& x);

/// A box of (e1, e2, dtilde, ef).
struct DecayBox {
  DecayPoint lo{};
  DecayPoint hi{};
  int depth{0};
};

/// Rigorous enclosure of the same maximum over a box (same rewritten form), computed as the
/// proof does (UpwardInterval in its own UpwardRoundingScope; callable from any mode).
Interval DecayMarginEnclosure(const DecayProblem& p, const DecayBox& box);

/// The same enclosure on the MPFR-rounded Interval (MPFR cos/sin, the mode switched per
/// operation): the reference path of the tests and of tricert_bench_proof.
Interval DecayMarginEnclosureMpfr(const DecayProblem& p, const DecayBox& box);

/// Limits of the branch and bound.
struct ProofLimits {
  int max_depth{60};
  std::size_t max_boxes{200000};  ///< enclosures evaluated
  double refute_margin{1e-12};    ///< a point value must exceed this to be a counterexample
  bool keep_leaves{true};         ///< fill ProofResult::boxes (false: the counts only)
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
  bool stopped_at_budget{false};  ///< boxes were left when `evaluated` reached max_boxes
  std::optional<Counterexample> counterexample;
  double seconds{0.0};
  double boxes_per_second{0.0};
  std::vector<BoxRecord> boxes;  ///< the leaves (none kept when ProofLimits::keep_leaves is false)
  bool Proved() const { return refuted == 0 && inconclusive == 0; }
};

/// The branch and bound of doc 02 s2. F is even in e1 and in (e2, dtilde, ef) jointly, so
/// only e1 >= 0, e2 >= 0 is searched. Before branching, a coordinate ascent of the plain F
/// in each of the root's four (dtilde, ef) sign orthants, from its centre and kept inside
/// it, looks for a counterexample (F is concave in each orthant for the gains of interest,
/// so a false inequality is refuted at once instead of after the whole box budget, which
/// the centre-and-corner points of each box missed for values just beyond the boundary);
/// every counterexample is confirmed by a rigorous point enclosure with lower end > 0, so
/// this changes how fast a false inequality is refuted, never what is proved.
/// Stops at the first counterexample (the unexplored boxes count as inconclusive).
ProofResult ProveDecay(const DecayProblem& p, const ProofLimits& limits = {});

/// The early-stop rule of the searches below (issue 10 item 3).
///
/// A bisection step tries a candidate c between the last value that closed, g, and the
/// nearest value that did not. If the step closes, the closing value moves from g to c; so a
/// step that fails to close within its budget although it would have closed with the full
/// one changes the search's result by at most the bracket it leaves, 2 |c - g| (from then on
/// the two searches stay in [g, c] and [c, b], b - g = 2 |c - g|), and always to the safe side:
/// the closing value is still proved. Hence a step gets a box budget in proportion to what
/// it can still gain,
///
///     budget(c) = max_boxes x clamp(|c - g| / scale, floor, 1),
///     scale = tolerance x |g| (relative, the default) or tolerance (absolute),
///
/// (the full budget when scale is 0, e.g. while g = 0). Every step with |c - g| >= scale keeps
/// the full budget, so the closing value differs from the full-budget search's by less than
/// 2 scale (relative default 1e-3: 0.2% of it, the third significant digit); the bound is
/// set by the first truncated step that would have closed. The safe end (the first proof of
/// a search) and ProveChannel's main proof at the paper's (rho, M) keep the full budget.
/// The example scale, the initial bracket (tolerance = |bold - safe|, relative =
/// false), bounds nothing: every step after the first few is cut to the floor, including
/// those that would close. Measured on paper_case1 roll (200k boxes, 12 bisections): floor
/// 0.05, 0.25, 0.5 gave rho 1.68, 1.72, 1.72 and M 0.0745, 0.0737, 0.0736 where the full
/// budget gives 1.73 and 0.0735; this rule (relative 1e-3) keeps the full budget's closing
/// values to 3 digits on all six channels of paper_case1. At 12 bisections the rho steps never come within 0.1% of the closing value (the
/// rule keeps all their budgets) and only the M search's last step is cut; the time goes
/// down mostly by the cheaper boxes and the root ascent (ProveDecay).
struct SearchBudget {
  double tolerance{1e-3};
  bool relative{true};
  double floor{1.0 / 64.0};  ///< smallest budget, as a fraction of max_boxes, in (0, 1]

  /// Every step with the full budget (the search before issue 10).
  static SearchBudget Full() { return {0.0, false, 1.0}; }
};

/// The rule above; at least 1 box.
std::size_t StepBudget(std::size_t max_boxes, double candidate, double last_closing, const SearchBudget& rule);

/// How a bisection step ended.
enum class StepOutcome {
  kProved,          ///< every box proved
  kRefuted,         ///< a counterexample: the inequality is false at this value
  kStoppedAtBudget, ///< boxes left when the step's budget ran out
  kInconclusive,    ///< boxes left at the depth limit (a larger budget would not split them)
};

struct SearchStep {
  double value{0.0};
  std::size_t budget{0};     ///< the step's box budget (StepBudget)
  std::size_t evaluated{0};  ///< enclosures it used
  StepOutcome outcome{StepOutcome::kInconclusive};
  double seconds{0.0};
};

/// A bisection of one parameter of the problem for the boundary the proof still closes at.
struct ProofSearch {
  double value{0.0};       ///< the closing value: the boldest one proved (the safe end if none)
  bool any_proved{false};
  int iterations{0};
  /// The bracket still open, open_lo <= open_hi: between the closing value and the nearest
  /// value that did not close (refuted, stopped at its budget or inconclusive), or the bold
  /// end of the range when every tried value closed (the bold end itself is never tried).
  double open_lo{0.0};
  double open_hi{0.0};
  /// The refuted value nearest the closing one, if any: the inequality is false there, so
  /// the true boundary lies between the closing value and it.
  std::optional<double> refuted;
  std::vector<SearchStep> steps;  ///< the safe end first, then each bisection step
  ProofResult at_value;           ///< the proof at `value` (counts only: its leaves are not kept)
};

/// The largest rho in [rho_lo, rho_hi] the proof closes for at p.m (rho_lo tried first).
ProofSearch LargestClosingRho(DecayProblem p, double rho_lo, double rho_hi, int iterations,
                              const ProofLimits& limits = {}, const SearchBudget& rule = {});

/// The smallest M in [m_lo, m_hi] the proof closes for at p.rho (m_hi tried first). The
/// paper's M = xi^2/2 + r_d^2/4 comes from Young's inequalities; the exact V' needs less.
ProofSearch SmallestClosingM(DecayProblem p, double m_lo, double m_hi, int iterations,
                             const ProofLimits& limits = {}, const SearchBudget& rule = {});

}  // namespace tricert::verify
