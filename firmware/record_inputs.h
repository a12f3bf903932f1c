#pragma once
/// @file
/// The input vectors of the flight step (firmware/flight_step.h), recorded from a scenario's
/// sampled-data flight and sampled near the envelope's edges, and the step's parameters for
/// one of the scenario's controllers: what `tricert firmware-check` feeds the Cortex-M7
/// harness and the host float32 emulation alike (doc 05).

#include <cstdint>
#include <string>
#include <vector>

#include "firmware/flight_step.h"
#include "sim/scenario.h"

namespace tricert::firmware {

/// The step's parameters for `controller` (a BLF gain set, "" = the default, or "PID"), as
/// the simulator builds its controller and allocation: the allocation runs for the full
/// vehicle only. Throws ConfigError for an unknown controller, a PID the scenario does not
/// fly, or a [transition] scenario (the flight step has no transition manager).
FlightParams ParamsFor(const sim::Scenario& scenario, const std::string& controller);

/// Flies the scenario in sampled mode with `controller` (its seed, its noise) and returns
/// the step's input at every controller sample: the measurement, the reference, the control
/// period, the allocation's collective tilt and airspeed, and the controller state before the
/// step, flattened as flight_step.h lays it out. Throws ConfigError as ParamsFor, and
/// SimulationError when the integration fails.
std::vector<StepInput<double>> RecordInputs(const sim::Scenario& scenario, const std::string& controller);

/// `count` inputs near the envelope's edges, deterministic in `seed`: each a recorded input
/// (taken in turn) with one channel's error pushed to |e1| in [0.9, 0.999] kb of its
/// barrier (both signs; the attitude channels against the command filter's state for the
/// BLF), every fourth also with roll and pitch at large angles (up to 1.2 rad) and the
/// body rates up to 3 rad/s. @pre `recorded` is not empty.
std::vector<StepInput<double>> EnvelopeInputs(const sim::Scenario& scenario, const std::string& controller,
                                              const std::vector<StepInput<double>>& recorded, int count,
                                              std::uint64_t seed);

/// Each double rounded to the nearest float (the wire's float32).
StepInput<float> ToFloat(const StepInput<double>& in);

}  // namespace tricert::firmware
