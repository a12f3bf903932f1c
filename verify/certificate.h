#pragma once
/// @file
/// The invariant-set certificate that a closed decay proof gives (issue 4, item 2): if
/// V' + rho V - M <= 0 is proved (rigorously, verify/interval_proof.h) over a box that
/// contains the sublevel set {V <= c} with c = max(V(0), M/rho), then that set is forward
/// invariant, so
///     |e1(t)| <= kb sqrt((2/pi) atan(pi c / kb^2)) < kb   for all t >= 0.
/// Why: on the box V' <= -rho V + M, so while the state stays in the box V(t) <= c by the
/// comparison lemma; and {V <= c} lies inside the box, so the state never leaves it.
///
/// Assumptions, stated with every certificate: the channel's closed loop is exactly that of
/// doc 01 s5 (the control-oriented model, the continuous-time law, inputs never saturated);
/// |d'(t)| <= xi and |alpha''(t)| <= r_d for all t (they depend on the closed loop, so a
/// flight is checked against them: CheckAssumptions); V(0) is that of the given initial
/// state. It holds for every disturbance within those bounds, not only the simulated one.

#include <string>

#include "verify/envelope.h"
#include "verify/interval_proof.h"

namespace tricert::verify {

struct InvariantCertificate {
  double v0{0};
  double level{0};          ///< c = max(V(0), M/rho)
  double e1_extent{0};      ///< max |e1| on {V <= c}: the tangent bound of c
  double other_extent{0};   ///< max |e2|, |dtilde|, |ef| on {V <= c}: sqrt(2 c)
  bool proved{false};       ///< the proof closed (every box proved)
  bool contained{false};    ///< {V <= c} lies inside the proved box
  bool certified{false};    ///< proved and contained and rho > 0
  double e1_bound{0};       ///< the certified bound (= e1_extent) when certified
  double e1_bound_log_paper{0};  ///< the paper's printed log-BLF bound at c, for contrast
  std::string why;          ///< in words: what holds, or what is missing
};

/// The certificate for problem p whose proof result is `proof`, from V(0) = v0.
InvariantCertificate CertifyInvariantSet(const DecayProblem& p, const ProofResult& proof, double v0);

/// Whether a flight kept the certificate's assumptions on the exogenous signals.
struct AssumptionCheck {
  double xi_assumed{0}, xi_observed{0};
  double r_d_assumed{0}, r_d_observed{0};
  /// sup |v_applied - v| along the flight, against the problem's input_error (the theorem
  /// assumes 0: the law's input applied; issue 13 bounds the firmware's rounding of it).
  double input_mismatch_assumed{0};
  double input_mismatch_observed{0};
  double v0_flight{0};  ///< V(0) of the flight
  /// xi and r_d within their assumed values, mismatch <= max(input_error, 1e-9)
  bool held{false};
};
AssumptionCheck CheckAssumptions(const DecayProblem& p, const EnvelopeReport& flight);

}  // namespace tricert::verify
