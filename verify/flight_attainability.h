#pragma once
/// @file
/// The attainability check of one flight (doc 02 s4, issue 4): every recorded sample's
/// commanded moment against the attainable moment set (verify/attainability.h) of the
/// scenario's vehicle at that sample's commanded collective tilt, commanded thrust u1 and
/// airspeed. On the full vehicle that is what the allocation was asked for; on the
/// control-oriented model (whose moments are unlimited, as in the paper) it says whether
/// the vehicle's real rotors and servos could have produced what the loop demanded.
/// Kept apart from simulate so that only this library links CGAL.

#include "verify/attainability.h"
#include "sim/scenario.h"
#include "sim/simulate.h"

namespace tricert::verify {

/// Checks the flight's recorded samples (r.samples must not be empty). A commanded thrust
/// outside what the rotors can produce (the empty set) counts as outside.
TrajectoryAttainability CheckFlightAttainability(const sim::Scenario& scenario, const sim::SimulationResult& r,
                                                 const TrajectoryCheckOptions& options = {});

}  // namespace tricert::verify
