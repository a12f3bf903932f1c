#pragma once
/// @file
/// The one recorder of the firmware step's inputs (issue 13): flies a scenario in sampled
/// mode with one of its controllers (double, as the simulator flies it) and captures, at
/// every controller sample, what firmware::FlightStep needs to recompute that sample on
/// its own: the measurement, the reference, the control period, the collective tilt and the
/// airspeed the allocation was given, and the controller state before the step
/// (flattened as flight_step.h lays it out). Both the numerics analysis
/// (firmware/numerics.h) and the QEMU comparison feed these vectors to the step.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "firmware/flight_step.h"
#include "sim/host_controller.h"
#include "sim/scenario.h"

namespace tricert::firmware {

/// The step's parameters for a controller of the scenario: a BLF gain set ("" = the
/// default) or "PID", with its ControllerConfig (Scenario::ControllerFor), the allocation of
/// the scenario's vehicle (sim::AllocationFor), and allocate = the full vehicle. Throws
/// ConfigError for an unknown controller, for PID where the scenario refuses it, and for
/// a scenario with [transition] (the step flies the BLF or the PID law, not the manager).
FlightParams ParamsFor(const sim::Scenario& scenario, const std::string& controller);

/// The inputs of every controller sample of one sampled-mode flight (the scenario's seed
/// unless `seed` is given; the scenario's mode is overridden). A flight that stops early
/// (diverged) gives the samples flown. Throws what ParamsFor throws.
std::vector<StepInput<double>> RecordInputs(const sim::Scenario& scenario, const std::string& controller,
                                            std::optional<std::uint64_t> seed = std::nullopt);

/// An input converted field by field to another scalar type through double: rounded to
/// nearest for float (what the chip reads from the wire) and Q15.16, exact for the
/// analysis types that hold every float (double, MPFR, the enclosures).
template <class To, class From>
StepInput<To> ConvertInput(const StepInput<From>& in) {
  const std::array<From, kInputFields> a = ToArray(in);
  std::array<To, kInputFields> r{};
  for (std::size_t k = 0; k < a.size(); ++k) r[k] = sim::ConvertScalar<To>(sim::ConvertScalar<double>(a[k]));
  return FromArray(r);
}

}  // namespace tricert::firmware
