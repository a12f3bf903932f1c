#pragma once
/// @file
/// The six-channel BLF backstepping controller (doc 01 s4-6): altitude, x and y channels
/// give the thrust and the attitude references (position-to-attitude conversion with
/// saturation), a second-order command filter smooths the references, and the roll, pitch
/// and yaw channels give the body moments. Written once for every scalar T; the step is
/// noexcept and allocation-free.
///
/// Two forms: continuous (CalcOutput + CalcStateDerivative; the controller's states are ODE
/// states, the setting of the paper's theorem) and sampled-data (Step: output at the sample,
/// states advanced by one forward-Euler step of the control period, output held).

#include <array>
#include <cstdint>
#include <string_view>

#include "controller/blf_channel.h"
#include "controller/command_filter.h"
#include "controller/path.h"
#include "controller/status.h"

namespace tricert::controller {

/// Host-side configuration; validated by ValidateOrThrow before a controller is built.
struct ControllerConfig {
  /// Channels in model::Channel order: altitude, x, y, roll, pitch, yaw.
  std::array<ChannelConfig, 6> channels{};
  double mass_kg{9.0};                ///< the controller's mass [kg], > 0
  double gravity_m_s2{9.8};           ///< [m/s^2], > 0
  /// The controller's model inertia (Jx, Jy, Jz) [kg m^2], > 0; doc 01 s7: rotor mode.
  std::array<double, 3> inertia_kg_m2{2.1653, 2.5376, 0.6027};
  double attitude_limit_rad{0.4};     ///< |phi_d|, |theta_d| limit [rad], (0, pi/2); doc01 s7
  double command_filter_wn_rad_s{20.0};  ///< attitude command filter wn [rad/s], > 0; doc01 s7
  double command_filter_zeta{1.0};    ///< its damping ratio, > 0; doc01 s7
  double thrust_min_N{0.0};           ///< total thrust limits [N], 0 <= min < max
  double thrust_max_N{225.0};         ///< 3 rotors x 75 N (doc01 s8)
  std::array<double, 3> moment_limit_Nm{1e6, 1e6, 1e6};  ///< |Mx|, |My|, |Mz| [N m], > 0
  /// Floor on cos(phi) cos(theta) in u1 = m (v + g) / (cos(phi) cos(theta)), (0, 1].
  double tilt_cos_guard{0.5};
  /// Floor on the thrust used in ux = m v_x / u1, as a fraction of m g, (0, 1].
  double thrust_floor_fraction{0.1};
  /// Position-only plant (Case 2): the attitude is ideal, the thrust vector is inverted
  /// exactly (u1 = m (v_h + g) / (cos(phi_d) cos(theta_d))) and no attitude channel runs.
  bool ideal_attitude{false};
};

/// Throws tricert::ConfigError naming the field under `where`, its value and the range.
/// Host only; defined in gains.cc so that this file's .cc stays freestanding.
void ValidateOrThrow(const ControllerConfig& config, std::string_view where);

template <typename T>
struct ControllerState {
  std::array<ChannelState<T>, 6> channel{};
  std::array<CommandFilterState<T>, 3> attitude_filter{};  ///< phi_d, theta_d, psi_d
};

/// The sampled form's advance of the states: one forward Euler step s += dt d, as the
/// firmware does (every controller built on these states uses this one).
template <typename T>
void AdvanceEuler(const ControllerState<T>& d, const T& dt, ControllerState<T>* s) noexcept {
  for (int i = 0; i < 6; ++i) {
    s->channel[i].xc += dt * d.channel[i].xc;
    s->channel[i].p += dt * d.channel[i].p;
  }
  for (int i = 0; i < 3; ++i) {
    s->attitude_filter[i].q += dt * d.attitude_filter[i].q;
    s->attitude_filter[i].q_dot += dt * d.attitude_filter[i].q_dot;
  }
}

/// The measured plant state in model::PlantState order (h, h', x, x', y, y', phi, phi',
/// theta, theta', psi, psi').
template <typename T>
using Measurement = std::array<T, 12>;

/// The position and heading reference.
template <typename T>
struct Reference {
  std::array<T, 3> pos{};      ///< h_d, x_d, y_d [m]
  std::array<T, 3> pos_dot{};  ///< their derivatives [m/s]
  T yaw{0};                    ///< psi_d [rad]
  /// Commanded airspeed [m/s]: > 0 requests the transition to fixed-wing flight at this
  /// cruise airspeed (controller/transition_controller.h); 0 = multicopter. The BLF and
  /// PID controllers ignore it.
  T airspeed_m_s{0};
  /// The air-data system's wind estimate, NED [m/s]: the transition manager's air data are
  /// the measured velocity minus it. Zero: no estimate (air data = ground velocity).
  std::array<T, 3> wind_ned_m_s{};
  /// The horizontal path of a transition flight (controller/path.h): active, the transition
  /// controller's position channels are along-track and cross-track, and its heading
  /// reference is the path's course (yaw above is then unused). The BLF and PID controllers
  /// ignore it.
  PathLeg<T> path{};
};

/// What the transition manager adds to a controller's output (inactive for the BLF and PID
/// controllers, whose collective tilt comes from the scenario's [tilt] schedule).
template <typename T>
struct TransitionCommand {
  bool active{false};        ///< true: the fields below command the actuators
  T collective_tilt_rad{0};  ///< front collective tilt a_c for the allocation [rad]
  T forward_thrust_N{0};     ///< front rotors' force along +x_b in fixed-wing mode [N], >= 0
  T airspeed_m_s{0};         ///< the airspeed the manager measured [m/s]
  T blend{0};                ///< outer-loop blend factor in [0, 1] (0 multicopter, 1 fixed-wing)
  std::array<T, 3> aero_ned_N{};  ///< the wing's known force used (observers' known input) [N]
  /// Path flights (Reference::path): the course of the position channels' frame, and the
  /// kinematic acceleration of that frame along and across it (controller/path.h:
  /// kappa s' v_n, -kappa s' v_t), which the observers' known input includes.
  T path_course_rad{0};
  std::array<T, 2> path_accel{};
};

template <typename T>
struct ControllerOutput {
  T u1_N{0};                       ///< total thrust command [N] (after limits)
  T ux{0};                         ///< thrust direction command (ideal-attitude plant)
  T uy{0};
  std::array<T, 3> moment_Nm{};    ///< Mx, My, Mz commands [N m] (after limits)
  std::array<T, 3> attitude_cmd{}; ///< phi_d, theta_d, psi_d before the command filter
  std::array<ChannelInput<T>, 6> input{};
  std::array<ChannelOutput<T>, 6> channel{};
  std::array<T, 6> v_applied{};    ///< each channel's input term as applied (observers)
  std::uint32_t status{0};         ///< controller/status.h StatusBit
  /// Bit i (model::Channel order) set: channel i is not in charge at this step, it was
  /// released to another loop (the x channel to the airspeed loop once the transition
  /// starts) and its barrier is not checked.
  std::uint8_t released_mask{0};
  TransitionCommand<T> transition{};  ///< transition manager only
};

/// The vehicle-side terms every controller casts once from its ControllerConfig: mass,
/// gravity, attitude limit, thrust and moment limits, the guards, the controller's inertia.
template <typename T>
struct VehicleTerms {
  explicit VehicleTerms(const ControllerConfig& c);
  T m_, g_, sin_limit_, thrust_min_, thrust_max_, tilt_guard_, thrust_floor_;
  std::array<T, 3> j_, moment_limit_;
  bool ideal_attitude_;
};

template <typename T>
class BlfController : private VehicleTerms<T> {
  using VehicleTerms<T>::m_, VehicleTerms<T>::g_, VehicleTerms<T>::sin_limit_,
      VehicleTerms<T>::thrust_min_, VehicleTerms<T>::thrust_max_, VehicleTerms<T>::tilt_guard_,
      VehicleTerms<T>::thrust_floor_, VehicleTerms<T>::j_, VehicleTerms<T>::moment_limit_,
      VehicleTerms<T>::ideal_attitude_;

 public:
  using Scalar = T;                   ///< (controller/controller_concept.h)
  using State = ControllerState<T>;

  /// @pre ValidateOrThrow(config) passed.
  explicit BlfController(const ControllerConfig& config);

  /// Initial controller state (doc 01 s7): the attitude command filter starts at the
  /// measured attitude with zero rate; each filter at alpha(0); each observer at dhat = 0.
  ControllerState<T> InitialState(const Measurement<T>& y, const Reference<T>& ref) const noexcept;

  /// Continuous form: the output at one instant.
  ControllerOutput<T> CalcOutput(const Measurement<T>& y, const Reference<T>& ref,
                                 const ControllerState<T>& state) const noexcept;
  /// Continuous form: the states' derivative given that output.
  ControllerState<T> CalcStateDerivative(const ControllerOutput<T>& out,
                                         const ControllerState<T>& state) const noexcept;

  /// Sampled-data form: output at this sample, then the states advanced by dt (forward
  /// Euler, as the firmware does). The output is held until the next sample.
  /// Step = CalcOutput, then Advance.
  ControllerOutput<T> Step(const T& dt, const Measurement<T>& y, const Reference<T>& ref,
                           ControllerState<T>* state) const noexcept;
  /// The states advanced by dt (forward Euler of CalcStateDerivative) for an output.
  void Advance(const T& dt, const ControllerOutput<T>& out, ControllerState<T>* state) const noexcept;

  /// Replaces the observers' known input (v_applied) by the input as applied (doc 01 s6:
  /// as applied, not as commanded): a force in the body frame (FRD), rotated to NED with the
  /// measured attitude, and the body moments. The host gives the thrust the allocation
  /// achieved along -z_b, which makes this (u1/m) ux, (u1/m) uy with the measured ux, uy
  /// (sim::ObserverFeed; the rotors' whole force is its named alternative). Cascade form only.
  void SetAppliedInput(const Measurement<T>& y, const std::array<T, 3>& force_body_N,
                       const std::array<T, 3>& moment_Nm, ControllerOutput<T>* out) const noexcept;

  const BlfChannel<T>& channel(int i) const { return channels_[i]; }
  int num_active_channels() const { return ideal_attitude_ ? 3 : 6; }

 private:

  std::array<BlfChannel<T>, 6> channels_;
  CommandFilter<T> filter_;
};

}  // namespace tricert::controller
