#pragma once
/// @file
/// One closed-loop flight of a scenario, integrated with SUNDIALS, and the statistics along
/// it: per channel the true and the measured barrier utilisation max |e1|/kb, the first
/// crossing, RMS errors, the observer's estimate error; the actuator use; the integration
/// statistics. No verdicts: verify/check_flight.h decides what these mean (doc 00).

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sim/closed_loop.h"
#include "sim/integrators.h"
#include "sim/scenario.h"
#include "sim/stiffness.h"
#include "sim/transition_stats.h"

namespace tricert::sim {

/// One recorded instant (every sample period).
struct Sample {
  double t{0};
  model::PlantState x{};                ///< true state, control-oriented view (doc 01 s4)
  std::array<double, 6> ref{};          ///< h_d, x_d, y_d, then the filtered phi, theta, psi refs
  std::array<double, 3> attitude_cmd{}; ///< phi_d, theta_d, psi_d before the command filter
  std::array<double, 6> e1_true{};      ///< true x1 - r
  /// The channels' true x2: x's velocities, except on a transition flight's path, where x and
  /// y are along-track and cross-track (controller/path.h: v_t, v_n).
  std::array<double, 6> x2_true{};
  std::array<double, 6> e1_meas{};      ///< measured x1 - r (what the controller used)
  std::array<double, 6> ref_dot{};      ///< the references' derivatives r'
  std::array<double, 6> xc_dot{};       ///< each channel's filter output xc' (BLF; 0 for PID)
  /// Each channel's law output v, the input term it asks for before limits and allocation
  /// (BLF; 0 for PID): m/s^2 net of gravity for altitude, x, y; rad/s^2 for the attitude.
  std::array<double, 6> v{};
  /// v_applied - v: the channel's input term as applied (after limits, allocation, and in
  /// the position channels the measured thrust direction) minus the law's own v (BLF).
  std::array<double, 6> input_mismatch{};
  double u1_N{0}, ux{0}, uy{0};
  std::array<double, 3> moment_Nm{};
  std::array<double, 6> d_injected{};   ///< injected disturbance d
  std::array<double, 6> d_hat{};        ///< observer estimate
  std::array<double, 6> d_effective{};  ///< x2' - a x2 - v_applied, the lumped disturbance
  std::uint32_t status{0};                 ///< controller::StatusBit
  std::uint8_t released_mask{0};           ///< bit i: channel i released (not checked)
  std::uint32_t allocation_status{0};      ///< full vehicle: controller::AllocationStatusBit
  std::array<double, 4> allocation_shortfall{};  ///< thrust, Mx, My, Mz not achieved
  double collective_tilt_rad{0};           ///< commanded front tilt
  double airspeed_m_s{0};
};

struct ChannelSummary {
  double max_barrier_ratio{0};           ///< max |e1_true| / kb
  std::optional<double> first_violation_s;  ///< first t with |e1_true| >= kb
  double max_measured_barrier_ratio{0};
  std::optional<double> first_measured_crossing_s;
  double rms_error{0};                   ///< RMS of e1_true over the flight
  /// After scenario.steady_state_after_s; absent when no sample lies in that window (no
  /// samples, never 0).
  std::optional<double> rms_error_steady;
  double max_abs_error{0};
  double final_abs_error{0};
  long barrier_clamp_count{0};           ///< samples where the barrier term was clamped
  /// RMS(dhat - d) after scenario.observer_after_s, and RMS(dhat - d_effective) after the
  /// same time; absent when no sample lies in that window.
  std::optional<double> observer_rms_vs_injected;
  std::optional<double> observer_rms_vs_effective;
};

struct SimulationResult {
  std::string scenario;
  std::string gains;
  Mode mode{Mode::kSampled};
  std::uint64_t seed{0};
  ControllerArithmetic arithmetic{ControllerArithmetic::kDouble};  ///< RunOptions::arithmetic
  std::string integrator;             ///< the integrator's name ("CVODE adams")
  /// The [integration] method flown: sampled_method, or continuous_method with "auto"
  /// resolved ("bdf", "adams", "dormand_prince"): what a rerun must name to fly the same.
  std::string method;
  /// continuous_method = "auto": the stiffness test and the rule that chose `method`.
  std::optional<MethodChoice> method_choice;
  IntegratorStats stats;
  bool integration_ok{true};
  std::string integration_message;   ///< SUNDIALS' message on failure
  double t_end{0};                   ///< last time reached
  /// Set when the flight was stopped early because an error passed
  /// scenario.divergence_stop_ratio kb (the time it did).
  std::optional<double> diverged_at_s;
  /// RunOptions::cancel was set: the flight stopped at t_end (SIGINT/SIGTERM).
  bool interrupted{false};
  /// RunOptions::stop was set: the caller no longer needed the flight; it stopped at t_end.
  bool stopped{false};
  int num_channels{6};
  std::array<ChannelSummary, 6> channels{};
  double peak_thrust_N{0};
  std::array<double, 3> peak_moment_Nm{};
  double thrust_saturated_s{0}, moment_saturated_s{0}, attitude_ref_saturated_s{0};
  /// Full vehicle: time the allocation fell short of a demand (any of its status bits
  /// kThrustReduced, kThrustRaised, kYawReduced, kRollPitchReduced), the OR of its status
  /// bits, and the largest |shortfall| of thrust [N], Mx, My, Mz [N m].
  double allocation_short_s{0};
  std::uint32_t allocation_status_or{0};
  std::array<double, 4> max_abs_allocation_shortfall{};
  double wall_time_s{0};
  std::vector<Sample> samples;
  /// Scenarios with [transition]: what the transition achieved (sim/transition_stats.h).
  std::optional<TransitionSummary> transition;
};

/// Makes the integrator for a run (the default builds SUNDIALS from the scenario's
/// [integration]; the benchmark passes a Boost.Odeint one to fly the same loop).
using IntegratorFactory = std::function<std::unique_ptr<Integrator>(
    OdeRhs& rhs, int n, double t0, const double* y0, const IntegrationConfig& cfg)>;
IntegratorFactory SundialsFactory();

/// The work of one flight, known before it starts (issue 9: bounded work).
struct FlightWork {
  std::int64_t samples{0};     ///< recorded instants: duration / sample period + 1
  std::size_t record_bytes{0}; ///< the recorded samples in memory
};
FlightWork EstimateWork(const Scenario& scenario);
/// Throws ConfigError (naming the sample period, the duration and the limit) when `bytes`
/// of `what` exceed `limit`.
void CheckMemory(const Scenario& scenario, std::size_t bytes, std::size_t limit, const char* what);

/// A laptop's worth: 4 GiB (tricert ... --max-memory).
inline constexpr std::size_t kDefaultMaxMemoryBytes = std::size_t{4} << 30;

/// What the controller was given at one sample of a sampled-mode flight, for the input
/// recorders (firmware/record_inputs.h): the measurement and the reference it read, the
/// control period, its state before the step, and what the allocation was told besides
/// the controller's output (the collective tilt, the airspeed). Valid during the call.
struct ControllerSampleView {
  std::int64_t k{0};                              ///< sample index
  double t{0};                                    ///< its time [s]
  double dt{0};                                   ///< control period [s]
  const controller::Measurement<double>* y{nullptr};
  const controller::Reference<double>* ref{nullptr};
  const double* state{nullptr};                   ///< the controller state before the step
  int num_states{0};
  double collective_tilt_rad{0};                  ///< a_c the allocation was given [rad]
  double airspeed_m_s{0};                         ///< Va the allocation was given [m/s]
};

struct RunOptions {
  std::string gains;                 ///< a BLF gain set ("" = the default) or "PID"
  /// The scalar the controller computes in (sim/host_controller.h); the plant is double.
  ControllerArithmetic arithmetic{ControllerArithmetic::kDouble};
  /// Sampled mode: called at every controller sample, before the state advances (the
  /// input recorder's hook; nothing is called in continuous mode).
  std::function<void(const ControllerSampleView&)> on_controller_sample;
  std::optional<Mode> mode;          ///< overrides scenario.integration.mode
  std::optional<std::uint64_t> seed; ///< overrides scenario.seed
  bool record{true};                 ///< keep every sample (false: summaries only)
  /// Polled at every sample: once set, the flight stops and says so (result.interrupted).
  const std::atomic<bool>* cancel{nullptr};
  /// Polled likewise: once set, the flight stops (result.stopped), not as an interruption
  /// but because its caller found it moot (verify/budget.h: a tightened rerun whose
  /// second-method sibling could not cover the flight).
  const std::atomic<bool>* stop{nullptr};
  /// A recorded flight whose record would exceed this is refused before it starts
  /// (ConfigError naming the sample period and the duration).
  std::size_t max_memory_bytes{kDefaultMaxMemoryBytes};
};

/// Flies the scenario. Integration failures do not throw: the result says so
/// (integration_ok = false, SUNDIALS' message, the statistics up to the failure). Throws
/// ConfigError for an unknown gain set.
SimulationResult Simulate(const Scenario& scenario, const RunOptions& options,
                          const IntegratorFactory& factory = SundialsFactory());

}  // namespace tricert::sim
