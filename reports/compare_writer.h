#pragma once
/// @file
/// The controller comparison table (`tricert compare`, verify/compare.h) as CSV and JSON.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "verify/compare.h"
#include "verify/metrics.h"

namespace tricert::reports {

/// The comparison table, one row per controller and channel (controller order, then
/// channel order), columns
///   controller, channel, unit, e0, iae, itae, rms, max_abs, overshoot, settling_band,
///   settling_time_s, settled, peak_input, peak_input_unit, peak_input_fraction
/// where peak_input is the channel's actuator: peak u1 [N] for altitude, peak |M| [N m] for
/// roll, pitch, yaw, none for x and y (they act through the thrust's direction).
/// CSV (RFC 4180; a header line; numbers in the shortest round-trip form; an absent value is
/// an empty field; "inf"/"nan" as such).
std::string ComparisonCsv(const std::vector<verify::FlightMetrics>& flights);
/// The same table as a JSON array of row objects with the same keys in the same order; an
/// absent or non-finite value is null.
nlohmann::ordered_json ComparisonJson(const std::vector<verify::FlightMetrics>& flights);

/// compare.json: the scenario, the mode, the window, the table, each controller's verdict
/// and provenance.
nlohmann::ordered_json CompareJson(const sim::Scenario& scenario, const verify::Comparison& c, double window_start_s);

}  // namespace tricert::reports
