#pragma once
/// @file
/// What a transition flight achieved (issue 3, deliverable 4), from the recorded samples:
/// the time of each phase, when the commanded tilt reached fixed-wing, the altitude lost,
/// the airspeeds, each checked channel's barrier use per phase, the actuator saturation
/// after the transition started, and whether the transition completed within the bounds
/// the scenario states ([transition]). verify/ turns completion into requirement TRANS.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "controller/path.h"

namespace tricert::sim {

struct Sample;
struct Scenario;
struct SimulationResult;

/// The back-transition (reference.back_start_s given): when it started, when the
/// commanded tilt was back at 0 (within 1 mrad), when x was handed back (checked again
/// from then on), and what it took. (Outside TransitionSummary: clang 14, the fuzz build,
/// cannot default-construct a nested class with default member initializers through a
/// std::optional member of the enclosing class.)
struct BackTransitionSummary {
  double commanded_s{0};                 ///< reference.back_start_s
  std::optional<double> start_s;         ///< first sample of the back-transition
  std::optional<double> tilt_back_s;     ///< first sample in it with |tilt command| <= 1 mrad
  std::optional<double> handed_back_s;   ///< first sample of the hover after it
  std::optional<double> duration_s;      ///< handed_back_s - start_s
  double duration_bound_s{0};            ///< the scenario's max_back_transition_s
  double airspeed_at_start_m_s{0};       ///< the last sample before it (the cruise)
  double start_altitude_m{0};            ///< true h at its start [m]
  double max_drop_below_start_m{0};      ///< max(h(start) - h) from its start on, >= 0
  double blend_airspeed_m_s{0};          ///< the final airspeed must be below it
  double final_ground_speed_m_s{0};      ///< |(x', y', h')| at the end
  double final_x_hold_error_m{0};        ///< true x - the x hold at the end
};

/// The coordinated-turn leg (reference.turn_angle_rad != 0; controller/path.h), from the
/// true position's closest point on the path: when the vehicle was on the arc, how it banked
/// there against the coordinated bank atan(V^2 / (g R)) at the commanded airspeed, and its
/// heading at the end against the final course. (Namespace scope: see BackTransitionSummary.)
struct TurnSummary {
  double angle_rad{0};                  ///< reference.turn_angle_rad (> 0 right)
  double radius_m{0};                   ///< reference.turn_radius_m
  double coordinated_bank_rad{0};       ///< sign(angle) atan(V^2 / (g R)), V = reference.airspeed_m_s
  std::optional<double> arc_start_s;    ///< first sample with the closest point on the arc
  std::optional<double> arc_end_s;      ///< first sample on the final leg
  /// Mean and extremes of the true roll over the middle half of the arc's length (the entry
  /// and exit transients excluded); nullopt: no sample there.
  std::optional<double> mean_bank_rad, min_bank_rad, max_bank_rad;
  double max_cross_track_m{0};          ///< max |e| (true) from the arc's start on
  double final_course_rad{0};           ///< reference.yaw_rad + angle_rad
  double final_yaw_error_rad{0};        ///< true yaw - final course at the end
};

/// Phases in the order hover, P1, P2, fixed-wing, back-transition (controller/status.h
/// bits), hover after the back-transition's hand-back.
inline constexpr int kNumTransitionPhases = 6;
inline constexpr int kBackPhase = 4;
inline constexpr int kHoverAfterBackPhase = 5;
const char* TransitionPhaseName(int phase);

struct TransitionSummary {
  double start_altitude_m{0};          ///< true h at t = 0 [m]
  double commanded_altitude_m{0};      ///< h_d at t = 0 [m]
  double max_drop_below_start_m{0};    ///< max(h(0) - h), >= 0: the altitude loss
  double max_drop_below_command_m{0};  ///< max(h_d - h), >= 0
  double max_rise_above_command_m{0};  ///< max(h - h_d), >= 0
  double altitude_loss_bound_m{0};     ///< the scenario's stated bound
  std::optional<double> start_s;       ///< first sample of P1 (the transition commanded)
  std::optional<double> p2_s;          ///< first sample of P2 (transition airspeed reached)
  std::optional<double> full_tilt_s;   ///< first sample at the fixed-wing tilt (commanded)
  double final_airspeed_m_s{0};
  double max_airspeed_m_s{0};
  std::optional<double> min_airspeed_after_full_tilt_m_s;  ///< in fixed-wing flight
  double final_tilt_rad{0};
  double final_pitch_rad{0};          ///< true pitch at the end (compare: model::SolveLevelTrim)
  double cruise_airspeed_min_m_s{0}, cruise_airspeed_max_m_s{0};
  std::optional<double> x_released_s;  ///< the x channel's barrier is checked until then
  /// The back-transition (BackTransitionSummary), when reference.back_start_s is given.
  using Back = BackTransitionSummary;
  std::optional<Back> back;
  /// The coordinated-turn leg, when reference.turn_angle_rad != 0: TRANS then also needs
  /// the final leg reached.
  std::optional<TurnSummary> turn;
  std::array<double, kNumTransitionPhases> phase_duration_s{};
  /// Max true |e1|/kb per phase and channel; nullopt where the channel was not checked.
  std::array<std::array<std::optional<double>, 6>, kNumTransitionPhases> max_barrier_ratio{};
  /// From the start of the transition on: time any allocation shortfall bit was set, and
  /// time each actuator sat at a limit (controller/allocation.h status bits).
  double allocation_short_s{0};
  double elevon_at_limit_s{0};
  double rotor_at_max_s{0};
  double tilt_diff_at_limit_s{0};
  double moment_saturated_s{0};        ///< controller moment clamp (kMomentSaturated)
  bool completed{false};
  std::vector<std::string> not_completed;  ///< why not, one line each
};

/// Streaming accumulator over the recorded samples of a flight.
class TransitionMonitor {
 public:
  explicit TransitionMonitor(const Scenario& scenario);
  void Add(const Sample& sample, double dt);
  /// The summary at the end of a flight that reached t_end of duration_s.
  TransitionSummary Finish(double t_end, double duration_s) const;

 private:
  const Scenario& s_;
  controller::PathLeg<double> path_;
  double bank_sum_{0};
  int bank_n_{0};
  TransitionSummary sum_;
  bool first_{true};
};

}  // namespace tricert::sim
