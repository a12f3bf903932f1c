#pragma once
/// @file
/// The controller comparison of one scenario (issue 3: IAOBS vs BS vs PID): every
/// controller the scenario defines flies the same scenario, mode and seed through the one
/// checked-flight pipeline (verify/check_flight.h), and the same metrics (verify/metrics.h)
/// are computed on each flight.

#include <string>
#include <vector>

#include "verify/check_flight.h"
#include "verify/metrics.h"
#include "sim/scenario.h"
#include "sim/simulate.h"

namespace tricert::verify {

struct Comparison {
  std::vector<CheckedFlight> flights;  ///< one per controller, in ControllerNames() order
  std::vector<FlightMetrics> metrics;     ///< the same order
  /// Controllers the scenario defines but cannot fly (Scenario::SkippedControllers), with
  /// the reason; only when `controllers` was empty (a named one is flown or refused).
  std::vector<std::pair<std::string, std::string>> skipped;
};

/// Flies each of `controllers` (empty: Scenario::ControllerNames(), the others listed as
/// skipped with their reason) with `base` (mode,
/// seed; its gains field is ignored), each checked with `check`. Metrics use the scenario's
/// actuator limits and start at `window_start_s` (default: the whole flight). Throws
/// ConfigError for a window that starts after the flight's end (checked before flying).
/// Throws ConfigError unless the metrics window starts before the flight's end (finite).
void ValidateCompareWindow(const sim::Scenario& scenario, double window_start_s);

Comparison CompareControllers(const sim::Scenario& scenario, const sim::RunOptions& base,
                              std::vector<std::string> controllers = {},
                              double window_start_s = -1e308, const CheckOptions& check = {});

}  // namespace tricert::verify
