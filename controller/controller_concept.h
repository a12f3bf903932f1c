#pragma once
/// @file
/// What a flight controller is, as the simulator flies it (sim/host_controller.h's
/// ControllerAdapter; doc 01 s5-6): a scalar type and a state type, an initial state from
/// the first measurement, the continuous form (CalcOutput, CalcStateDerivative) and the
/// sampled form (Step = CalcOutput then Advance by dt), every one of them noexcept.
/// BlfController, PidController and TransitionController satisfy it on every scalar of
/// common/scalars.h (checked below for the flight list and in the tests for the rest).
/// A controller with observers also has SetAppliedInput (ObservingFlightController).

#include <array>
#include <concepts>

#include "controller/blf_controller.h"
#include "controller/pid_controller.h"
#include "controller/transition_controller.h"

namespace tricert::controller {

template <class C>
concept FlightController =
    requires { typename C::Scalar; typename C::State; } &&
    std::copy_constructible<typename C::State> &&
    requires(const C& c, const typename C::Scalar& dt, const Measurement<typename C::Scalar>& y,
             const Reference<typename C::Scalar>& ref, const typename C::State& s,
             typename C::State* sp, const ControllerOutput<typename C::Scalar>& out) {
      { c.InitialState(y, ref) } noexcept -> std::same_as<typename C::State>;
      { c.CalcOutput(y, ref, s) } noexcept -> std::same_as<ControllerOutput<typename C::Scalar>>;
      { c.CalcStateDerivative(out, s) } noexcept -> std::same_as<typename C::State>;
      { c.Step(dt, y, ref, sp) } noexcept -> std::same_as<ControllerOutput<typename C::Scalar>>;
      { c.Advance(dt, out, sp) } noexcept -> std::same_as<void>;
    };

/// A flight controller whose observers take the input as applied (doc 01 s6): the rotors'
/// body force and the achieved moments replace the commanded input term.
template <class C>
concept ObservingFlightController =
    FlightController<C> &&
    requires(const C& c, const Measurement<typename C::Scalar>& y,
             const std::array<typename C::Scalar, 3>& v3, ControllerOutput<typename C::Scalar>* out) {
      { c.SetAppliedInput(y, v3, v3, out) } noexcept -> std::same_as<void>;
    };

static_assert(ObservingFlightController<BlfController<double>>);
static_assert(ObservingFlightController<BlfController<float>>);
static_assert(FlightController<PidController<double>>);
static_assert(FlightController<PidController<float>>);
static_assert(ObservingFlightController<TransitionController<double>>);
static_assert(ObservingFlightController<TransitionController<float>>);

}  // namespace tricert::controller
