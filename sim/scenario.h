#pragma once
/// @file
/// A scenario: the vehicle, the reference, the initial state, the controller settings and
/// gain sets, disturbances, noise and integration settings of one run, loaded from TOML
/// (the format is documented in scenarios/README.md; every field is range-checked and an
/// error names the file, line, column, field and the accepted range).

#include <array>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "controller/allocation.h"
#include "controller/blf_controller.h"
#include "controller/pid_controller.h"
#include "controller/transition_manager.h"
#include "model/control_plant.h"
#include "model/full_plant.h"
#include "sim/tune_config.h"
#include "sim/turbulence.h"

namespace tricert::sim {

enum class Mode { kContinuous, kSampled };
const char* ModeName(Mode m);

/// ARKODE's explicit Runge-Kutta tables by name (sim/integrators.h MakeArkodeErk).
inline const std::initializer_list<std::string_view> kErkTables = {
    "dormand_prince", "bogacki_shampine", "cash_karp", "fehlberg", "verner"};
/// The accepted values of IntegrationConfig::continuous_method.
inline const std::initializer_list<std::string_view> kContinuousMethods = {
    "auto", "bdf", "adams", "dormand_prince", "bogacki_shampine", "cash_karp", "fehlberg", "verner"};
/// True for a CVODE method name ("bdf", "adams"), false for an ERK table.
inline bool IsCvodeMethod(std::string_view m) { return m == "bdf" || m == "adams"; }

struct IntegrationConfig {
  Mode mode{Mode::kSampled};
  /// Continuous mode: "auto" (default: the stiffness test of sim/stiffness.h chooses "bdf"
  /// for a stiff loop, else "adams", or "dormand_prince" when the loop restarts at every
  /// sample), CVODE "bdf" | "adams", or an ARKODE ERK table (kErkTables). A named method is
  /// flown as named.
  std::string continuous_method{"auto"};
  std::string sampled_method{"dormand_prince"};  ///< ARKODE ERK table (kErkTables, integrators.h)
  double rtol{1e-8};                             ///< (0, 1)
  double atol{1e-10};                            ///< > 0
  double sample_period_s{0.01};  ///< control period = recording period [s], > 0
  std::int64_t max_steps{100000};///< per sample interval (per run without restarts)
  /// Wall-clock limit of one flight [s] (each rerun of the budget has its own): the
  /// integration stops there, the flight is inconclusive and says why. In (0, 86400].
  double max_wall_s{600.0};
  /// The integration error budget (verify/budget.h): the reruns use rtol and atol divided
  /// by budget_tighten (> 1), and a barrier verdict stands only when its margin exceeds
  /// budget_factor (>= 1) times the largest e1 difference the reruns show.
  double budget_tighten{100.0};
  double budget_factor{10.0};
};

/// x_d = R sin(w t), y_d = R (1 - cos(w t)), h_d = altitude, w = 2 pi / period (doc 01 s7);
/// "hover" holds (x0_ref, y0_ref, altitude); "transition" holds them too and from start_s on
/// commands the cruise airspeed (the transition manager converts to fixed-wing flight;
/// position x is then released to the airspeed loop, y and the altitude stay held), and
/// from back_start_s on, if given, 0 again (the back-transition: the manager brings the
/// vehicle back to hover and hands x back to the position loop, which holds where the
/// vehicle stops).
struct ReferenceConfig {
  std::string type{"circle"};  ///< "circle" | "hover" | "transition"
  double radius_m{5.0};
  double period_s{12.0};
  double altitude_m{10.0};
  double x_m{0.0};             ///< hover only
  double y_m{0.0};             ///< hover only
  double yaw_rad{0.0};
  double start_s{0.0};         ///< transition only: when the cruise airspeed is commanded [s]
  double airspeed_m_s{0.0};    ///< transition only: the commanded cruise airspeed [m/s]
  /// transition only, optional: from then on the commanded airspeed is 0 again and the
  /// vehicle comes back to hover (the back-transition, controller/transition_manager.h) [s],
  /// after start_s, inside the flight and a multiple of the sample period.
  std::optional<double> back_start_s;
  /// transition only, optional: the coordinated-turn leg of the path (controller/path.h). The
  /// path starts at (x_m, y_m) on the course yaw_rad; the arc starts turn_at_m along it, has
  /// the radius turn_radius_m and turns by turn_angle_rad (> 0 right, |.| <= pi); then the
  /// final leg. turn_angle_rad = 0: the path is the straight line. All four turn fields are
  /// given together.
  double turn_at_m{0.0};
  double turn_radius_m{0.0};
  double turn_angle_rad{0.0};
  /// The length over which the law's centripetal feed-forward ramps across each tangent
  /// point (controller/path.h entry_length_m) [m], in [0, the arc's length).
  double turn_entry_m{0.0};

  /// The path of a "transition" reference (inactive for the others): the position channels
  /// of the transition controller are along-track and cross-track on it.
  controller::PathLeg<double> Path() const;
  /// Position reference and its derivative at t (h_d, x_d, y_d).
  void At(double t, std::array<double, 3>* pos, std::array<double, 3>* pos_dot) const;
  /// The commanded airspeed at t: airspeed_m_s from start_s on, until back_start_s if
  /// given ("transition"), else 0.
  double AirspeedAt(double t) const {
    if (type != "transition" || t < start_s - 1e-12) return 0.0;
    return back_start_s && t >= *back_start_s - 1e-12 ? 0.0 : airspeed_m_s;
  }
};

/// [transition] (full vehicle, reference type "transition"): the transition manager's
/// configuration (controller/transition_manager.h) and the stated bounds its result is
/// judged against (sim/transition_stats.h).
struct TransitionSettings {
  controller::TransitionConfig config;  ///< wing terms filled from [vehicle]
  /// true: the air-data system knows the steady [wind] (a converged wind estimator, as
  /// PX4's); false: the manager's air data are the ground velocity.
  bool wind_known{true};
  double max_altitude_loss_m{5.0};      ///< stated bound on the drop below the start altitude [m]
  /// With a back-transition: stated bound on its time from back_start_s to the hand-back
  /// [s], > 0 (default 15).
  double max_back_transition_s{15.0};
  double cruise_airspeed_min_m_s{15.0}; ///< the final airspeed must be in this band [m/s]
  double cruise_airspeed_max_m_s{25.0};
};

/// One term a cos(w t) + b sin(w t) of an injected disturbance.
struct SinusoidTerm {
  double cos_amp{0.0};
  double sin_amp{0.0};
  double w_rad_s{0.0};
};
struct DisturbanceConfig {
  std::array<std::vector<SinusoidTerm>, 6> terms;  ///< per channel (d4, d5, d6 = 0, 1, 2)
  std::array<double, 6> At(double t) const;
  std::array<double, 6> DerivativeAt(double t) const;
};

/// The sensors and actuators ([noise]): zero-mean Gaussian noise held over each sample
/// period, constant biases, quantisation and a delay of whole samples on the measurement.
///
/// The reading the sensors take at sample k from the true state x_k, per component i:
///   reading_i = Q_i(x_k,i + bias_i + std_i n_k,i),  Q_i(v) = q_i round(v / q_i)  (q_i > 0;
///   round to nearest, halves away from zero as std::round; q_i = 0: no quantisation),
/// and the controller's measurement at sample k is the reading of sample max(k - d, 0),
/// d = measurement_delay_samples (the first d samples see the reading of sample 0). With a
/// quantum or a delay the sensor is sampled: the reading is taken at the sample instants and
/// held over the interval in continuous mode too (SampledSensor()). The applied input over
/// sample k is the command plus its bias and its noise of sample k.
struct NoiseConfig {
  /// Input noise std: u1 [N], then ux, uy (position-only plant) or Mx, My, Mz [N m].
  double u1_std_N{0.0};
  double ux_std{0.0};
  double uy_std{0.0};
  std::array<double, 3> moment_std_Nm{};
  /// Input biases, added to the command like the noise: u1 [N], in [-100, 100]; ux, uy
  /// (position-only plant), in [-1, 1]; Mx, My, Mz [N m] (cascade, full), in [-10, 10].
  double u1_bias_N{0.0};
  double ux_bias{0.0};
  double uy_bias{0.0};
  std::array<double, 3> moment_bias_Nm{};
  double position_std_m{0.0};     ///< on measured h, x, y
  double position_bias_m{0.0};    ///< added to measured h, x, y [m], finite
  double velocity_std_m_s{0.0};   ///< on measured h', x', y'
  double velocity_bias_m_s{0.0};  ///< added to measured h', x', y' [m/s], in [-10, 10]
  double attitude_std_rad{0.0};   ///< on measured phi, theta, psi
  double attitude_bias_rad{0.0};  ///< added to measured phi, theta, psi [rad], in [-pi/8, pi/8]
  double rate_std_rad_s{0.0};     ///< on measured Euler rates
  double rate_bias_rad_s{0.0};    ///< added to measured Euler rates [rad/s], in [-1, 1]
  /// Quantisation steps of the measured values (0 = none): h, x, y [m] in [0, 1]; h', x', y'
  /// [m/s] in [0, 1]; phi, theta, psi [rad] in [0, 0.1]; Euler rates [rad/s] in [0, 1].
  double position_quantum_m{0.0};
  double velocity_quantum_m_s{0.0};
  double attitude_quantum_rad{0.0};
  double rate_quantum_rad_s{0.0};
  /// The measurement's delay in whole samples, in [0, 100].
  std::int64_t measurement_delay_samples{0};
  /// Random noise on any measurement or input (it jumps at every sample).
  bool Any() const;
  /// A quantised or delayed sensor: the reading is taken at sample instants and held.
  bool SampledSensor() const {
    return position_quantum_m > 0 || velocity_quantum_m_s > 0 || attitude_quantum_rad > 0 ||
           rate_quantum_rad_s > 0 || measurement_delay_samples > 0;
  }
};

/// Full vehicle: the force the observers are told the actuators applied (their known input,
/// doc 01 s6 "the input as applied, not as commanded").
enum class ObserverForce {
  /// doc 01 s6 (default): the controller's own inputs as the allocation achieved them, the
  /// thrust u1 along -z_b (and, when the transition manager commands the tilt, the front
  /// rotors' force along +x_b), rotated to NED with the measured attitude: (u1/m) ux,
  /// (u1/m) uy. What no controller input commands (the rear cant's side force, the front
  /// pair's forward and side components while it trades thrust for yaw) is left to the
  /// observers to estimate and so to the law to cancel.
  kThrustAxis,
  /// The rotors' whole force in the body frame, cant and tilt components included: those
  /// are then a known input the observers never estimate and the law never cancels.
  kRotorForce,
};
/// Full vehicle: which actuator positions that force and the moments are computed from.
enum class ObserverActuators {
  kCommanded,  ///< default: the allocation's commands of this sample (the firmware's view)
  kMeasured,   ///< the actuators' present (lagged) rotor speeds, tilts and elevons
};
struct ObserverFeed {
  ObserverForce force{ObserverForce::kThrustAxis};
  ObserverActuators actuators{ObserverActuators::kCommanded};
  bool operator==(const ObserverFeed&) const = default;
};

struct GainSet {
  std::string name;
  std::string where;  ///< "file:line:col: " of its table, for messages
  std::array<controller::ChannelGains, 6> channel;
};

struct Scenario {
  std::string name;
  std::string description;
  std::filesystem::path file;
  model::PlantKind plant{model::PlantKind::kCascade};
  /// plant = "full": the full vehicle of doc 01 s3 through the allocation (cascade control).
  bool full_vehicle{false};
  std::array<double, 3> wind_ned_m_s{};  ///< steady wind (full vehicle) [m/s]
  /// [turbulence] (full vehicle): Dryden gusts added to the steady wind (sim/turbulence.h).
  std::optional<TurbulenceConfig> turbulence;
  /// Full vehicle: switch parts of the physics off to isolate a mechanism ([plant_options]).
  model::FullPlantOptions full_options;
  /// Full vehicle: the observers' known input ([controller] observer_force, observer_actuators).
  ObserverFeed observer_feed;
  /// Full vehicle: the allocation's use of the front pair's redundant degree of freedom
  /// ([controller] front_pair = "along_collective" | "equal_tilts"; controller/allocation.h).
  controller::FrontPairRule front_pair{controller::FrontPairRule::kAlongCollective};
  /// Full vehicle: may the allocation raise the thrust to keep the moments ([controller]
  /// airmode = "disabled" | "roll_pitch", PX4's MC_AIRMODE 0 | 1; controller/allocation.h).
  controller::Airmode airmode{controller::Airmode::kDisabled};
  double duration_s{12.0};
  std::uint64_t seed{1};
  IntegrationConfig integration;
  model::VehicleParams vehicle;  ///< the vehicle flown (the plant)
  /// The vehicle the controller is designed for, when it is not `vehicle`: the controller's
  /// mass, inertia and default thrust limit, the allocation's geometry and coefficients, the
  /// transition manager's wing terms and the observers' model of the actuators come from it.
  /// A Monte-Carlo campaign sets it to its base scenario's vehicle, so that a dispersed
  /// [vehicle] changes the plant and not what the controller knows (doc 04).
  std::optional<model::VehicleParams> design_vehicle;
  const model::VehicleParams& DesignVehicle() const { return design_vehicle ? *design_vehicle : vehicle; }
  model::TiltSchedule tilt;
  ReferenceConfig reference;
  model::PlantState initial{};               ///< plant state at t = 0
  controller::ControllerConfig controller;   ///< gains filled in by ControllerFor()
  std::array<double, 6> kb{0.5, 1.0, 1.0, 0.35, 0.35, 0.5};
  std::vector<GainSet> gain_sets;
  std::string default_gains;
  /// [scenario] gain_files: files of [gains.NAME] tables loaded after the inline sets, as
  /// the file gave them (relative to the scenario's folder); their sets are in gain_sets,
  /// each with its file's position in GainSet::where.
  std::vector<std::string> gain_files;
  /// [tune]: the gain tuner's search boxes and objective (sim/tune_config.h,
  /// optimize/tuning.h); absent when the scenario has no [tune] table.
  std::optional<TuneConfig> tune;
  /// [transition]: fly the transition manager (controller/transition_controller.h).
  std::optional<TransitionSettings> transition;
  /// The cascaded PID baseline's gains ([pid]); flown as the controller named "PID".
  std::optional<controller::PidGains> pid;
  DisturbanceConfig disturbance;
  NoiseConfig noise;
  double steady_state_after_s{4.0};  ///< RMS errors are also reported after this time
  double observer_after_s{2.0};      ///< observer errors are reported after this time
  /// The flight stops once a true |e1| exceeds this many kb (it has failed already; a
  /// diverging flight would otherwise take the integrator minutes). > 1.
  double divergence_stop_ratio{10.0};

  /// The gain set by name ("" = the default); throws ConfigError listing the known names.
  const GainSet& Gains(const std::string& name) const;
  /// The name of the PID baseline among the controllers of a scenario.
  static constexpr const char* kPidName = "PID";
  /// True if `name` selects the PID baseline (and the scenario has a [pid] table).
  bool IsPid(const std::string& name) const { return pid.has_value() && name == kPidName; }
  /// Every controller the scenario flies: its BLF gain sets in file order, then "PID"
  /// unless SkipReason() refuses it.
  std::vector<std::string> ControllerNames() const;
  /// Why a controller the scenario defines cannot fly it (PID on a transition scenario: the
  /// transition manager flies the BLF channels; the PID baseline has none), else nullopt.
  std::optional<std::string> SkipReason(const std::string& name) const;
  /// The controllers the scenario defines but does not fly, each with its SkipReason().
  std::vector<std::pair<std::string, std::string>> SkippedControllers() const;
  /// The model damping a of each channel, x2' = a x2 + v + d (doc 01 s4).
  std::array<double, 6> ModelDamping() const;
  /// The controller configuration with the gain set's gains, kb and damping filled in.
  controller::ControllerConfig ControllerFor(const GainSet& gains) const;
  /// True when [turbulence] adds a gust: enabled with W20 > 0.
  bool TurbulenceActive() const {
    return turbulence && turbulence->enabled && turbulence->wind_speed_20ft_m_s > 0;
  }
  /// The Dryden model's parameters of this flight (TurbulenceConfig's rules: the reference's
  /// altitude, V = the transition's cruise airspeed or the steady wind's speed, the gust axes
  /// along the steady wind's horizontal direction or north). @pre turbulence is set.
  DrydenParameters Dryden() const;
  /// The held inputs jump at every sample (random noise, a sampled sensor's reading, a
  /// gust): the continuous-mode integration restarts there (sim/stiffness.h).
  bool RestartsEverySample() const { return noise.Any() || noise.SampledSensor() || TurbulenceActive(); }
  /// Number of channels the plant flies (3 position-only, 6 cascade).
  int NumChannels() const { return plant == model::PlantKind::kCascade ? 6 : 3; }
};

/// The one validation of each part (doc 00 "One Validate() per config struct"): throws
/// tricert::ConfigError naming the field under `where`, its value, the accepted range and
/// the unit (common/validate.h). Cross-field conditions live with the struct that owns
/// both fields.
void ValidateOrThrow(const IntegrationConfig& integration, std::string_view where);
void ValidateOrThrow(const ReferenceConfig& reference, std::string_view where);
/// The manager's config (controller::ValidateOrThrow) and cruise_airspeed_min < max.
void ValidateOrThrow(const TransitionSettings& transition, std::string_view where);
void ValidateOrThrow(const DisturbanceConfig& disturbance, std::string_view where);
void ValidateOrThrow(const NoiseConfig& noise, std::string_view where);
/// Every channel's gains, named "<where>.<channel>.<field>".
void ValidateOrThrow(const GainSet& gains, std::string_view where);
/// The whole scenario: every part above, the vehicle, the tilt schedule, the barrier, the
/// initial state, the [pid] gains, the controller of each gain set, and the conditions
/// across them: |e1(0)| < kb, default_gains naming a set, the reference type, the plant and
/// the [transition] table together, the transition's limits against the vehicle's
/// (tilt rate, stall, forward thrust) and the sample period (k_a dt < 1), the cruise
/// airspeed in its band, and the forward-Euler and restart conditions on sample_period_s.
/// Field paths are those of the scenario file ("gains.IAOBS.roll.tau_s",
/// "transition.alpha_min_rad"), so that LoadScenario only adds the file:line:column.
/// A scenario built in C++ (a Monte-Carlo dispersion) is checked the same way: ClosedLoop
/// (and so Simulate) calls this before it flies.
void ValidateOrThrow(const Scenario& scenario);

/// The [tune] table (sim/tune_config.h) against the scenario: its own fields, the before
/// set named and inside every box, and each box inside the sampled controller's
/// forward-Euler conditions (tau_s > sample_period_s, l sample_period_s < 1), so that every
/// candidate the tuner flies is a valid scenario. @pre scenario.tune is set. Called by the
/// loader and by the tuner (optimize/tuning.h), not by ValidateOrThrow(Scenario): a
/// scenario whose gains were changed in C++ (a test, a campaign) still flies.
void ValidateTune(const Scenario& scenario);

/// Loads and validates a scenario file. Throws tricert::ConfigError.
Scenario LoadScenario(const std::filesystem::path& path);
/// Same from text (tests); `name` stands for the file in messages.
Scenario LoadScenarioFromString(const std::string& text, const std::string& name);
/// Same, with the controller designed for `design_vehicle` (Scenario::design_vehicle).
Scenario LoadScenarioFromString(const std::string& text, const std::string& name,
                                const model::VehicleParams& design_vehicle);

}  // namespace tricert::sim
