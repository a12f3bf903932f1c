#pragma once
/// @file
/// `tricert prove`: one channel's decay inequality V' + rho V - M <= 0 proved by interval
/// branch and bound (verify/interval_proof.h), the largest-rho and smallest-M searches, one
/// continuous-mode flight of the scenario for V(0) and the observed exogenous bounds, and
/// the invariant-set certificates (verify/certificate.h) at the paper's rho and M, at the
/// smallest M and at the largest rho; beside them the tight peak-gain bound
/// (verify/peak_gain.h, issue 16) from the flight's initial state and, on request, the attack
/// (verify/attack.h) that bounds it from below. The one pipeline the CLI calls; reports/
/// writes it.

#include <optional>
#include <string>

#include "controller/gains.h"
#include "sim/scenario.h"
#include "verify/attack.h"
#include "verify/certificate.h"
#include "verify/envelope.h"
#include "verify/interval_proof.h"
#include "verify/peak_gain.h"
#include "verify/verdict.h"

namespace tricert::verify {

/// What to prove (the CLI's flags; defaults doc 02 s2).
struct ProveRequest {
  std::string channel{"roll"};  ///< altitude | x | y | roll | pitch | yaw
  std::string gains;            ///< a BLF gain set ("" = the scenario's default)
  double eps{0.05};             ///< box: |e1| <= kb (1 - eps), in (0, 1)
  double e2_max{1.0}, dtilde_max{1.0}, ef_max{1.0};  ///< box half-widths, > 0
  double xi{0.5};               ///< assumed bound on |d'|, >= 0
  double r_d{0.5};              ///< assumed bound on |alpha''|, >= 0
  /// Assumed bound on |v_applied - v|, the input term's error (e.g. the firmware's float32
  /// error, `tricert numerics`), >= 0; 0 = applied as commanded (the theorem's setting).
  double input_error{0.0};
  std::optional<double> rho;    ///< default: the paper's rho of the gains; >= 0
  std::optional<double> m;      ///< default: the paper's xi^2/2 + r_d^2/4; >= 0
  int max_depth{60};            ///< in [1, 200]
  std::size_t max_boxes{200000};
  int search_iterations{12};    ///< in [0, 60]
  SearchBudget search_budget;   ///< the searches' early-stop rule (verify/interval_proof.h)
  PeakGainOptions peak_gain;    ///< resolution of the tight bound (verify/peak_gain.h)
  bool attack{false};           ///< --attack: also fly the attack families (verify/attack.h)
  AttackOptions attack_options; ///< --attack-seed sets attack_options.seed
};

/// Throws ConfigError naming the flag, its value and the accepted range (NaN and inf
/// rejected), or the channel not in the scenario.
void Validate(const ProveRequest& request, const sim::Scenario& scenario);

struct ChannelProof {
  std::string scenario;
  std::string channel;
  int channel_index{0};
  std::string gains;
  DecayProblem problem;
  controller::GainAnalysis analysis;  ///< the paper's rho of the gains
  ProofResult proof;                  ///< at the paper's (or the given) rho and M: the full box budget
  ProofSearch rho_search;             ///< largest closing rho in [0, 2 c_a] at M (steps stop early)
  ProofSearch m_search;               ///< smallest closing M in [0, M] at rho (steps stop early)
  InvariantCertificate at_rho_m, at_smallest_m, at_largest_rho;
  EnvelopeReport flight;              ///< the continuous-mode flight's envelope of the channel
  AssumptionCheck assumptions;
  DecayPoint x0{};                      ///< the flight's initial (e1, e2, dtilde, ef), whose V is flight.v0
  PeakGainBound tight;                  ///< the peak-gain bound from x0 (always computed)
  std::optional<ChannelAttack> attack;  ///< when ProveRequest::attack
  Verdict verdict{Verdict::kInconclusive};  ///< pass = proved, fail = refuted
};

ChannelProof ProveChannel(const sim::Scenario& scenario, const ProveRequest& request);

}  // namespace tricert::verify
