#pragma once
/// @file
/// The one checked-flight pipeline (doc 00, doc 02): every command that flies a scenario
/// (`simulate`, `run`, `compare`, and later campaigns and reports) calls CheckFlight, which
/// flies it (sim::Simulate), runs the checks beside it (the Lyapunov envelopes, the
/// integration error budget, the attainable moment set; at once, on the free cores:
/// CheckOptions::threads), states each requirement with its verdict, and decides the
/// flight's verdict once from the requirements the user selected.
///
/// Requirement ids (CH = altitude, x, y, roll, pitch, yaw; doc 02 s5):
///   BLF-CH      the true |e1| stayed below kb (the paper's Theorem 1: the errors never leave
///               the barrier); inconclusive when the integration failed or its error budget
///               is not met
///   LYAP-CH     V(t) <= B(t) with rho from the gains and M from the observed bounds
///               (Theorem 1's decay claim); BLF gain sets only
///   GAIN-CH     rho > 0 (Theorem 1's gain conditions); BLF gain sets only
///   INT-BUDGET  the integration error cannot have decided the barrier verdicts (doc 02 s3)
///   ALLOC       every commanded input was produced (no thrust or moment saturation; on the
///               full vehicle, no allocation shortfall): the theory assumes unlimited inputs
///   ATTAIN      every commanded moment inside the attainable moment set (doc 02 s4)
///   TRANS       scenarios with [transition]: the transition completed within its bounds
/// A check that was switched off is kNotRun; not applicable ones (LYAP, GAIN for PID; TRANS
/// without a transition) are absent.

#include <optional>
#include <string>
#include <vector>

#include "sim/scenario.h"
#include "sim/simulate.h"
#include "verify/attainability.h"
#include "verify/barrier.h"
#include "verify/budget.h"
#include "verify/envelope.h"
#include "verify/verdict.h"

namespace tricert::verify {

struct CheckOptions {
  bool integration_budget{true};  ///< rerun tightened and with a second method (doc 02 s3)
  /// Also fly the other mode (continuous vs sampled) and report the difference: a model
  /// difference, not in the verdict; off unless asked for (`--compare-modes`).
  bool compare_modes{false};
  /// The checks beside the flight (the budget's reruns, the envelopes, the attainability
  /// check: each reads only the nominal record) run at once on up to this many threads:
  /// 0 = std::thread::hardware_concurrency(), 1 = one after another. The results are
  /// bit-identical whatever the count.
  int threads{0};
  bool attainability{true};       ///< commanded moments against the attainable set
  RequirementFilter require;      ///< which requirements decide (default all)
};

/// A flight with its checks, its requirements and its one verdict.
struct CheckedFlight {
  sim::SimulationResult result;   ///< the nominal flight (always recorded)
  /// Per channel (BLF gain sets only; empty for PID): the Lyapunov envelope monitor. A
  /// channel released to another loop has its envelope up to its release.
  std::vector<EnvelopeReport> envelopes;
  std::optional<IntegrationBudget> budget;
  std::optional<TrajectoryAttainability> attainability;
  std::vector<Requirement> requirements;
  Verdict verdict{Verdict::kNotRun};  ///< Decide(requirements): the flight's verdict
  std::vector<std::string> reasons;   ///< the flight's findings in words, worst first
};

/// Flies and checks. Integration failures do not throw (the requirements say so); throws
/// ConfigError for an unknown gain set.
CheckedFlight CheckFlight(const sim::Scenario& scenario, const sim::RunOptions& options,
                          const CheckOptions& check = {});

/// The Lyapunov envelope monitor on every channel of a recorded BLF flight (empty for PID
/// or fewer than 3 samples).
std::vector<EnvelopeReport> MonitorFlightEnvelopes(const sim::Scenario& scenario, const sim::SimulationResult& r);

/// The worst verdict of the BLF-* requirements: the barrier verdict the console shows
/// beside the flight's verdict.
inline Verdict BarrierVerdict(const CheckedFlight& f) { return WorstOfKind(f.requirements, RequirementKind::kBarrier); }

/// The process exit code of a verdict (README): 0 pass, 1 fail, 3 inconclusive or a
/// required check not run (2 is bad input, raised before any verdict).
int ExitCode(Verdict v) noexcept;

}  // namespace tricert::verify
