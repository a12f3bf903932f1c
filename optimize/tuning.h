#pragma once
/// @file
/// Gain tuning with the (improved) Aquila Optimizer (issue 15, doc 03 "Controller tuning
/// objective"; the paper's Table 3 for roll). One evaluation is one closed-loop flight of
/// the scenario (sim::Simulate, sampled mode, the scenario's integration) with the
/// candidate gains in the tuned channel and the base gains elsewhere; the optimiser's pool
/// evaluates the population at once (optimize/optimizer.h Evaluator), and the objective
/// reads nothing but its candidate, so a seed gives the same gains whatever the threads.
///
/// The objective of candidate g in channel i (the boxes and weights are the scenario's
/// [tune] table, sim/tune_config.h):
///
///     J(g) = ITAE_i(g) / ITAE_i(base) + w E_i(g) / E_i(base)          (the flight cost)
///
/// ITAE_i = int t |e1_i| dt of the true error (verify/metrics.h); E_i = int u_i^2 dt of the
/// channel's input as held over each sample (zero-order hold, so the sum of u_k^2 dt_k is
/// exact): for roll, pitch, yaw the commanded moment Mx, My, Mz [N m] after its limits; for
/// altitude, x, y the law's virtual input v (sim::Sample::v) [m/s^2], the acceleration it
/// asks for net of gravity. Both are divided by their value on the base flight (the
/// channel flying its base gains), so the base scores 1 + w and w (effort_weight) weighs
/// the effort against the tracking, both dimensionless.
///
/// Penalties, each P (1 + severity) with P = [tune] penalty (severities capped, see below),
/// added to min(flight cost, P) (a penalised candidate is never better than P, and its
/// landscape is not flat):
///   gains        rho <= 0 (controller::AnalyzeGains of the candidate's channel): not flown;
///                P (705 - rho / (1/s)) plus P for the flight cost, above every flown
///                candidate (at most 704 P: every penalty below at its largest severity),
///                so that the search never escapes a flight's penalties into rho <= 0
///   integration  the flight's integration failed: severity 1 - t_end / duration
///   barrier      a true |e1| >= kb in ANY channel: severity sum over the violating
///                channels of (max |e1|/kb - 1), each ratio capped at 100, plus
///                1 - t_first / duration (how far and how soon)
///   saturation   max(thrust, moment, allocation-shortfall seconds) beyond
///                allowed_saturation_s: severity (excess) / duration
/// and where [tune] switches them on (the default on plant = "full", the full-vehicle
/// objective):
///   attainability a commanded moment outside the attainable moment set (ATTAIN,
///                verify/flight_attainability.h): severity time outside / duration
///   certificate  no invariant-set certificate (verify/certificate.h) at the candidate's
///                rho and M = xi^2/2 + r_d^2/4 ([tune] certificate_xi, certificate_r_d), in
///                two steps: the static check (the level c = max(V(0), M/rho) must give
///                |e1| <= kb (1 - eps) and sqrt(2c) <= 1, the box of `tricert prove`'s
///                defaults, eps = 0.05; severity the larger relative excess, V(0) from the
///                flight), and when it holds the interval proof of the decay inequality
///                (verify/interval_proof.h) within certificate_max_boxes (severity 1 when
///                it does not close). Measured on paper_case1 roll: the proof at the
///                paper's rho closes in 135 to 650 boxes, 0.1 to 1 ms, under a tenth of a
///                flight, so it runs per evaluation; the box budget bounds an inconclusive
///                one. The tuned gains' certificate is then redone with `tricert prove`'s
///                box budget (ChannelTuning::certificate).
///
/// Order of TuneAll: roll, pitch, yaw first (the inner loops: the position loop acts
/// through them, so its gains are tuned against the attitude loop it will fly with), then
/// altitude, x, y; each channel's base is the before set with the channels tuned so far.

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "controller/gains.h"
#include "optimize/aquila.h"
#include "optimize/optimizer.h"
#include "sim/scenario.h"
#include "verify/certificate.h"
#include "verify/interval_proof.h"

namespace tricert::optimize {

/// The paper's Table 3 (roll): the gains after IAO (c1, c2, l1, tau1).
inline constexpr controller::ChannelGains kPaperTable3RollAfter{7.4261, 4.2764, 1.3285, 0.2265};
/// ... and before (the BS set).
inline constexpr controller::ChannelGains kPaperTable3RollBefore{10.0, 5.0, 1.0, 0.5};

/// A candidate as the optimiser sees it: (c_a, c_b, l, tau_s).
std::array<double, 4> ToVector(const controller::ChannelGains& g);
controller::ChannelGains FromVector(std::span<const double> x);
/// The optimiser's box of a channel's gain box.
Box ToBox(const sim::GainBox& box);

/// The certificate term of a candidate.
struct CertificateCheck {
  double v0{0};            ///< V(0) of the flight (the channel's tangent BLF)
  double m{0};             ///< xi^2/2 + r_d^2/4
  double level{0};         ///< c = max(V(0), M/rho)
  double e1_extent{0};     ///< max |e1| on {V <= c}
  double other_extent{0};  ///< sqrt(2 c)
  bool contained{false};   ///< the static check: {V <= c} inside the proof's box
  bool proof_run{false};   ///< the interval proof ran (only once contained)
  bool proved{false};      ///< ... and closed within certificate_max_boxes
  std::size_t boxes{0};    ///< enclosures it evaluated
  bool certified() const { return contained && proved; }
};

/// What a candidate scored and why.
struct TuneEvaluation {
  controller::ChannelGains gains;
  controller::GainAnalysis analysis;  ///< the paper's rho of the candidate
  bool flown{false};                  ///< false: refused before flying (rho <= 0)
  double itae{0};                     ///< ITAE of the channel's e1 [m s^2 or rad s^2]
  double effort{0};                   ///< int u^2 dt of the channel's input
  double itae_ratio{0};               ///< itae / ITAE(base)
  double effort_ratio{0};             ///< effort / E(base)
  double flight_cost{0};              ///< itae_ratio + w effort_ratio (inf when not flown)
  double max_abs_error{0};            ///< the channel's max |e1| [m or rad]
  double max_barrier_ratio{0};        ///< the channel's max |e1| / kb
  double worst_barrier_ratio{0};      ///< the largest max |e1| / kb of any channel
  std::string worst_barrier_channel;
  std::optional<double> first_violation_s;  ///< the first |e1| >= kb of any channel [s]
  double saturated_s{0};              ///< max(thrust, moment, allocation shortfall) saturated time [s]
  bool integration_ok{true};
  std::string integration_message;
  double t_end{0};
  std::optional<double> attain_time_outside_s;  ///< full vehicle, attainability on
  std::optional<double> attain_worst_margin_Nm;
  double v0{0};                       ///< V(0) of the channel's tangent BLF on the flight
  std::optional<CertificateCheck> certificate;  ///< [tune] certificate on, rho > 0
  /// The penalties that fired, by name ("gains", "integration", "barrier", "saturation",
  /// "attainability", "certificate"), with their value P (1 + severity).
  std::vector<std::pair<std::string, double>> penalties;
  /// What the optimiser minimises: min(flight cost, P) + the penalties when any fired,
  /// else the flight cost. A candidate refused before flying (rho <= 0) scores
  /// P + its gains penalty also when flown for a report (fly_always); the penalties its
  /// flight would add are then listed but not counted, so the score is the search's.
  double objective{0};
};

/// The objective of one channel (the file comment). Immutable once built: Evaluate may be
/// called from any number of threads at once.
class ChannelObjective {
 public:
  /// Flies the base flight (the channel at base.channel[channel]) for the normalisation.
  /// Throws ConfigError when the scenario has no [tune] table or the channel does not fly,
  /// SimulationError when the base flight gives no finite, positive ITAE or effort.
  ChannelObjective(const sim::Scenario& scenario, int channel, const sim::GainSet& base,
                   const std::atomic<bool>* cancel = nullptr);

  /// The candidate's score. `fly_always`: fly it even when rho <= 0 (the before gains'
  /// report), keeping the penalty.
  TuneEvaluation Evaluate(const controller::ChannelGains& g, bool fly_always = false) const;
  double operator()(std::span<const double> x) const { return Evaluate(FromVector(x)).objective; }

  int channel() const { return channel_; }
  double itae_base() const { return itae_base_; }
  double effort_base() const { return effort_base_; }
  const sim::Scenario& scenario() const { return scenario_; }

 private:
  sim::Scenario scenario_;  ///< the scenario without [tune], one gain set: the candidate's
  sim::TuneConfig tune_;
  int channel_;
  sim::GainSet base_;
  const std::atomic<bool>* cancel_;
  double itae_base_{1}, effort_base_{1};
};

/// The certificate of the tuned gains with `tricert prove`'s box budget (verify/prove.h
/// defaults: the box, and M = xi^2/2 + r_d^2/4 from [tune]'s certificate_xi, r_d).
struct TunedCertificate {
  verify::DecayProblem problem;
  verify::ProofResult proof;             ///< its leaves not kept
  verify::InvariantCertificate certificate;
};

struct TuneOptions {
  std::optional<std::int64_t> budget;   ///< evaluations per channel (default [tune] budget)
  std::optional<std::uint64_t> seed;    ///< default [tune] seed; every channel uses it
  int threads{1};                       ///< evaluation threads (0 = the machine's)
  Initialisation init{Initialisation::kChaoticEliteOpposition};  ///< IAO, or kRandom: AO
  const std::atomic<bool>* cancel{nullptr};  ///< SIGINT/SIGTERM: the search stops
};
/// Budget, threads (the optimiser's rules). Throws ConfigError naming the flag.
void ValidateOrThrow(const TuneOptions& o);

struct ChannelTuning {
  int channel{0};
  std::string channel_name;
  sim::GainBox box;
  controller::ChannelGains before;   ///< the channel's gains in the before set (its base)
  TuneEvaluation before_eval;        ///< flown even when rho <= 0
  TuneEvaluation after_eval;         ///< the tuned gains
  /// The paper's Table 3 "after" gains in the same objective (roll only, when inside the box).
  std::optional<TuneEvaluation> paper_eval;
  double itae_base{0}, effort_base{0};  ///< the normalisation (the base flight)
  OptimizeResult search;             ///< best_x, history (best per evaluation), stop, wall
  /// The tuned gains' certificate (rho > 0 only), whether [tune] scored it or not.
  std::optional<TunedCertificate> certificate;
  /// How the tuned gains were chosen, in words (the search's best; the before gains when
  /// the search found nothing better).
  std::string chosen;
  std::int64_t budget{0};
  std::uint64_t seed{0};
  int population{0};
  double wall_s{0};                  ///< base flight, search and the final proof
};

struct TuneResult {
  std::string scenario;
  std::string algorithm;             ///< "IAO" or "AO"
  sim::GainSet before;               ///< the [tune] before set
  sim::GainSet tuned;                ///< before with the tuned channels replaced
  std::vector<ChannelTuning> channels;  ///< in the order tuned
  double wall_s{0};
};

/// The channels of TuneAll in order: roll, pitch, yaw, altitude, x, y (altitude, x, y on
/// the position-only plant).
std::vector<int> TuneOrder(const sim::Scenario& scenario);

/// Tunes one channel against `base`. Throws ConfigError (no [tune], a channel that does not
/// fly, bad options), InterruptedError when cancelled.
ChannelTuning TuneChannel(const sim::Scenario& scenario, int channel, const sim::GainSet& base,
                          const TuneOptions& options);

/// Tunes `channels` in the order given, each against the before set with the channels
/// tuned so far; the result's `tuned` set is named `name`.
TuneResult Tune(const sim::Scenario& scenario, const std::vector<int>& channels, const TuneOptions& options,
                const std::string& name);
/// Tune(scenario, TuneOrder(scenario), ...).
TuneResult TuneAll(const sim::Scenario& scenario, const TuneOptions& options, const std::string& name);

}  // namespace tricert::optimize
