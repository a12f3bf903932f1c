#pragma once
/// @file
/// The controller comparison of one scenario (issue 3: IAOBS vs BS vs PID): every
/// controller the scenario defines flies the same scenario, mode and seed, and the same
/// metrics (verify/metrics.h) are computed on each flight.

#include <string>
#include <vector>

#include "verify/metrics.h"
#include "verify/scenario.h"
#include "verify/simulate.h"

namespace tricert::verify {

struct Comparison {
  std::vector<SimulationResult> flights;  ///< one per controller, in ControllerNames() order
  std::vector<FlightMetrics> metrics;     ///< the same order
};

/// Flies each of `controllers` (empty: Scenario::ControllerNames()) with `base` (mode,
/// seed; its gains field is ignored). Metrics use the scenario's actuator limits and start
/// at `window_start_s` (default: the whole flight).
Comparison CompareControllers(const Scenario& scenario, const RunOptions& base,
                              std::vector<std::string> controllers = {},
                              double window_start_s = -1e308);

}  // namespace tricert::verify
