#pragma once
/// @file
/// The integration error budget (doc 02 s3, issue 4): a flight's barrier verdict counts only
/// if the integration error cannot have decided it. The same flight is rerun with the
/// tolerances tightened (IntegrationConfig::budget_tighten, default 100x) with the SAME
/// method as the nominal (SimulationResult::method: "auto" as it resolved), and with a second
/// method at the nominal's tolerances (SecondMethod below: always a different one); the
/// largest difference of the recorded states and of each channel's e1 against the nominal
/// flight is the error estimate. The
/// verdict stands when, in every channel, |kb - max|e1|| > budget_factor x that difference;
/// otherwise a pass becomes inconclusive (verify/barrier.h). A failure stands if some crossing exceeds
/// budget_factor x the e1 difference up to that instant, or if both reruns fail as well
/// (an unstable flight amplifies any difference; a family of integrations that all fail is
/// the evidence); otherwise it too becomes inconclusive. On request (BudgetOptions::
/// other_mode, `--compare-modes`) the other mode (continuous vs sampled) is flown too and its
/// difference reported: that is a model difference (the controller's discretisation), not
/// integration error, and does not enter the verdict.
///
/// The reruns are independent flights: they run at once on up to
/// std::thread::hardware_concurrency() threads (BudgetOptions::threads), each with its own
/// loop, integrator and SUNDIALS context, and are compared only after all have ended, so the
/// budget is bit-identical whatever the thread count.

#include <array>
#include <atomic>
#include <functional>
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
  /// false: not needed, so not flown to its end (its numbers are 0): the tightened rerun
  /// when the second-method rerun could not cover the flight (BudgetReruns).
  bool flown{true};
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

/// The budget in two steps, so that a caller can fly the reruns beside other work
/// (CheckFlight does, with the envelopes and the attainability check): Tasks() are the
/// reruns (each writes only its own record), Finish() compares once all ran. The tightened
/// rerun flies the nominal's method, the second one SecondMethod's.
///
/// The second-method rerun gates the tightened one: if it does not cover the flight (an
/// integration failure, or a record shorter than the nominal's), the budget is not checked
/// whatever the tightened rerun gives, so that one is moot: not started, or stopped
/// (RunOptions::stop) if it runs beside, and reported as not flown (RerunComparison::flown).
/// The outcome depends only on the second rerun, never on which ended first, so the budget
/// stays bit-identical whatever the thread count. (The full-vehicle BS circle flown with
/// BDF: its 100x tighter rerun took 20 s to fail at 8.49 s where Adams had failed at 7.35 s.)
class BudgetReruns {
 public:
  /// Keeps references to `scenario` and `nominal`: they must outlive this object.
  BudgetReruns(const sim::Scenario& scenario, const sim::RunOptions& options, const sim::SimulationResult& nominal,
               bool other_mode, const sim::IntegratorFactory& factory = sim::SundialsFactory());
  BudgetReruns(const BudgetReruns&) = delete;  // the tasks refer to this object
  BudgetReruns& operator=(const BudgetReruns&) = delete;

  /// The reruns: second method, tightened, other mode if asked for (the second first: it
  /// gates the tightened one, and it is the cheaper of the two).
  std::vector<std::function<void()>> Tasks();
  /// The comparisons and the decision, once every task has run.
  IntegrationBudget Finish() const;

 private:
  const sim::Scenario& scenario_;
  sim::RunOptions options_;
  const sim::SimulationResult& nominal_;
  sim::IntegratorFactory factory_;
  bool other_mode_;
  sim::Scenario tight_, second_;
  sim::RunOptions other_options_;
  sim::SimulationResult tightened_, second_method_, other_;
  std::atomic<bool> tightened_moot_{false};  ///< set by the second rerun's task
};

struct BudgetOptions {
  bool other_mode{false};  ///< also fly and compare the other mode (reported, not in the verdict)
  /// Reruns flown at once: 0 = one thread per rerun up to std::thread::hardware_concurrency(),
  /// 1 = one after another (the same numbers, bit for bit).
  int threads{0};
};

/// Reruns and compares (the nominal's options with its mode/seed/gains). Polls
/// options.cancel like any flight; an exception of a rerun (e.g. std::bad_alloc) is
/// rethrown once every rerun that started has ended.
IntegrationBudget CheckIntegrationBudget(const sim::Scenario& scenario, const sim::RunOptions& options,
                                         const sim::SimulationResult& nominal, const BudgetOptions& budget = {},
                                         const sim::IntegratorFactory& factory = sim::SundialsFactory());

/// The second method (doc 02 s3: a different method, same tolerances) of a flight flown in
/// `mode` with `flown` (SimulationResult::method) where the scenario asked for `configured`:
///   sampled, or an ERK table in continuous mode: dormand_prince -> verner, any other table
///     -> dormand_prince;
///   continuous, a CVODE method named in the scenario: bdf <-> adams (as before "auto");
///   continuous, "auto" (sim/stiffness.h): bdf (stiff) -> adams; adams (not stiff) ->
///     dormand_prince, the one-step family: no Newton iteration and no dense Jacobian on a
///     loop that is not stiff (measured as the second method: Case 1 10 ms where BDF took
///     5.6 ms, the full hover circle 0.10 s vs 0.18 s, the chattering BS full circle 4.6 s vs
///     6.7 s).
std::string SecondMethod(sim::Mode mode, const std::string& configured, const std::string& flown);

}  // namespace tricert::verify
