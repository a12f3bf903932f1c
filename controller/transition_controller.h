#pragma once
/// @file
/// The BLF controller flown through a transition (issue 3, deliverable 4; doc 01 s5, s8):
/// the six BLF channels of controller/blf_controller.h, with the outer loop and the tilt of
/// the transition manager (controller/transition_manager.h, where the phases and the
/// equations are). The roll, pitch and yaw channels run unchanged through every phase and
/// track the manager's attitude references; their moments go through the allocation (rotors
/// and elevons blended with airspeed). The altitude channel runs throughout (rotor thrust
/// with the wing's lift known, then pitch in fixed-wing flight), the y channel throughout
/// (cross-track through the force direction, the coordinated turn when wing-borne); the x
/// channel is released to the airspeed loop once the transition starts (status bit
/// ControllerOutput::released_mask bit 1: its barrier is not checked from then on).
///
/// Same interface as BlfController (InitialState, CalcOutput, CalcStateDerivative, Step,
/// Advance, SetAppliedInput), so the simulator flies it the same way. Written once for every
/// scalar T; the step is noexcept and allocation-free.

#include <array>

#include "controller/blf_controller.h"
#include "controller/command_filter.h"
#include "controller/transition_manager.h"

namespace tricert::controller {

template <typename T>
struct TransitionControllerState {
  ControllerState<T> blf{};
  TransitionState<T> manager{};
};

/// The position channels' coordinates (x, then y: position, velocity) of a measurement and
/// of the reference: NED when Reference::path is inactive; on a path, along-track s with
/// v_t and cross-track e with v_n (controller/path.h), the frame's course chi at the closest
/// point, its kinematic accelerations (v_t' - a_t, v_n' - a_n) = (kappa s' v_n,
/// -kappa s' v_t) and the law's feed-forward of them. The simulator computes the true errors
/// with the same function.
template <typename T>
struct PathCoordinates {
  std::array<T, 4> x{};       ///< x1, x2 of the x channel, then of the y channel
  std::array<T, 4> r{};       ///< their references r, r'
  T course{0};                ///< the frame's course [rad] (0: NED)
  std::array<T, 2> accel{};   ///< the frame's kinematic acceleration, along and across [m/s^2]
  /// The law's feed-forward of it: with the path's curvature averaged over its
  /// entry_length_m (path.h SmoothedCurvature); = accel on a straight leg.
  std::array<T, 2> feed_forward{};
};
template <typename T>
PathCoordinates<T> PathCoordinatesOf(const Measurement<T>& y, const Reference<T>& ref) noexcept;

template <typename T>
class TransitionController : private VehicleTerms<T> {
  using VehicleTerms<T>::m_, VehicleTerms<T>::g_, VehicleTerms<T>::sin_limit_,
      VehicleTerms<T>::thrust_min_, VehicleTerms<T>::thrust_max_, VehicleTerms<T>::tilt_guard_,
      VehicleTerms<T>::thrust_floor_, VehicleTerms<T>::j_, VehicleTerms<T>::moment_limit_;

 public:
  using Scalar = T;  ///< (controller/controller_concept.h)
  using State = TransitionControllerState<T>;

  /// @pre ValidateOrThrow(config) and ValidateOrThrow(transition) passed; config is not the
  /// position-only (ideal-attitude) one.
  TransitionController(const ControllerConfig& config, const TransitionConfig& transition);

  /// The BLF controller's initial state (doc 01 s7) and the manager at tilt 0, p = 0.
  TransitionControllerState<T> InitialState(const Measurement<T>& y, const Reference<T>& ref) const noexcept;
  /// One output: the manager's tilt, thrust, forward thrust and attitude references, then
  /// the attitude channels' moments. ref.airspeed_m_s > 0 requests the transition.
  ControllerOutput<T> CalcOutput(const Measurement<T>& y, const Reference<T>& ref,
                                 const TransitionControllerState<T>& state) const noexcept;
  TransitionControllerState<T> CalcStateDerivative(const ControllerOutput<T>& out,
                                                   const TransitionControllerState<T>& state) const noexcept;
  ControllerOutput<T> Step(const T& dt, const Measurement<T>& y, const Reference<T>& ref,
                           TransitionControllerState<T>* state) const noexcept;
  void Advance(const T& dt, const ControllerOutput<T>& out, TransitionControllerState<T>* state) const noexcept;
  /// The observers' known input: the rotors' force and the achieved moments as
  /// BlfController::SetAppliedInput, PLUS the wing's known lift and drag CalcOutput computed
  /// at the measured air data (out->transition.aero_ned_N), so that the position observers
  /// estimate only the residual.
  void SetAppliedInput(const Measurement<T>& y, const std::array<T, 3>& force_body_N,
                       const std::array<T, 3>& moment_Nm, ControllerOutput<T>* out) const noexcept;

  const TransitionManager<T>& manager() const { return manager_; }
  const BlfController<T>& blf() const { return blf_; }

 private:
  BlfController<T> blf_;
  CommandFilter<T> filter_;
  TransitionManager<T> manager_;
  T pitch_limit_;
};

}  // namespace tricert::controller
