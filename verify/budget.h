#pragma once
/// @file
/// The integration error budget (doc 02 s3, issue 4): a flight's barrier verdict counts only
/// if the integration error cannot have decided it. The same flight is rerun with the
/// tolerances tightened (IntegrationConfig::budget_tighten, default 100x) and with a second
/// SUNDIALS method (continuous: CVODE BDF <-> Adams; sampled-data: ARKODE Dormand-Prince <->
/// Verner, any other table -> Dormand-Prince); the largest difference of the recorded
/// states and of each channel's e1 against the nominal flight is the error estimate. The
/// verdict stands when, in every channel, |kb - max|e1|| > budget_factor x that difference;
/// otherwise a pass becomes inconclusive (verify/barrier.h). A failure stands if some crossing exceeds
/// budget_factor x the e1 difference up to that instant, or if both reruns fail as well
/// (an unstable flight amplifies any difference; a family of integrations that all fail is
/// the evidence); otherwise it too becomes inconclusive. The other mode (continuous vs
/// sampled-data) is flown too and its difference reported: that is a model difference
/// (the controller's discretisation), not integration error, and does not enter the verdict.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "sim/simulate.h"

namespace tricert::verify {

/// One rerun against the nominal flight.
struct RerunComparison {
  std::string label;       ///< "tightened", "second_method", "other_mode"
  std::string integrator;  ///< its method name
  sim::Mode mode{sim::Mode::kSampled};
  double rtol{0}, atol{0};
  bool ok{true};            ///< integrated over the compared span without failure
  std::string message;      ///< SUNDIALS' message if not
  bool crossed{false};      ///< some channel of the rerun reached its barrier
  double t_compared{0};     ///< the common span [0, t_compared] of both records
  double max_state_diff{0};              ///< max |x - x_nominal| over the 12 recorded states
  std::array<double, 6> max_e1_diff{};   ///< per channel, max |e1 - e1_nominal|
};

struct IntegrationBudget {
  double tighten{100.0};
  double factor{10.0};
  RerunComparison tightened, second_method;
  std::optional<RerunComparison> other_mode;
  std::array<double, 6> e1_error{};   ///< max of the two integration reruns' e1 differences
  double state_error{0};              ///< likewise for the states
  std::array<double, 6> margin{};     ///< |kb - max|e1|| of the nominal flight
  bool checked{true};   ///< both reruns ran to the nominal's end
  bool decisive{true};  ///< checked and margin > factor x e1_error in every channel
  std::string summary;  ///< one sentence for the reasons
};

/// Reruns and compares (the nominal's options with its mode/seed/gains). `other_mode`
/// false skips the continuous-vs-sampled comparison.
IntegrationBudget CheckIntegrationBudget(const sim::Scenario& scenario, const sim::RunOptions& options,
                                         const sim::SimulationResult& nominal, bool other_mode = true,
                                         const sim::IntegratorFactory& factory = sim::SundialsFactory());

/// The second method for a configuration (see the file comment).
std::string SecondMethod(const sim::IntegrationConfig& cfg, sim::Mode mode);

}  // namespace tricert::verify
