#pragma once
/// @file
/// The verdict document of one flight (doc 02 s5, issue 4): DIR/verdict.json, schema
/// "tricert.verdict/1", one entry per requirement with its id, what it requires, where the
/// requirement comes from, the verdict (pass | fail | inconclusive) and the evidence, plus
/// the run's identity (scenario, its hash, gains, mode, seed) and provenance. Reports and
/// JUnit XML are rendered from this document, never from separate code paths.
///
/// Requirement ids (CH = altitude, x, y, roll, pitch, yaw):
///   BLF-CH      the true |e1| stayed below kb (doc 02 s1; the paper's Theorem 1 claim that
///               the errors never leave the barrier), with the integration budget applied
///   LYAP-CH     V(t) <= B(t) with rho from the gains and M from the observed bounds
///               (doc 02 s1; Theorem 1's decay claim); BLF gain sets only
///   GAIN-CH     rho > 0: c_a > 0, c_b > 1/2, l > 1, tau < 2 (doc 02 s2; Theorem 1's
///               conditions); BLF gain sets only
///   INT-BUDGET  the integration error cannot have decided the barrier verdicts (doc 02 s3)
///   ALLOC       every commanded input was produced: no thrust/moment saturation and, on
///               the full vehicle, no allocation shortfall (doc 02 s1 "Actuators": the theory
///               assumes unlimited inputs)
///   ATTAIN      every commanded moment lay inside the vehicle's attainable moment set at
///               its time's tilt, thrust and airspeed (doc 02 s4; CGAL hull)
/// The document's verdict: fail if any requirement failed, else inconclusive if any was,
/// else pass.

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "reports/run_writer.h"
#include "verify/budget.h"
#include "verify/scenario.h"
#include "verify/simulate.h"

namespace tricert::reports {

inline constexpr const char* kVerdictSchema = "tricert.verdict/1";

/// A check absent from `evidence` (a command that does not run it) makes its requirement
/// inconclusive, "not checked".
nlohmann::ordered_json VerdictJson(const verify::Scenario& scenario, const verify::SimulationResult& r,
                                   const FlightEvidence& evidence);

/// The worst of a list of verdicts: fail > inconclusive > pass.
std::string CombineVerdicts(const nlohmann::ordered_json& requirements);

}  // namespace tricert::reports
