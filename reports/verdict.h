#pragma once
/// @file
/// The verdict document of one flight (doc 02 s5): DIR/verdict.json, schema
/// "tricert.verdict/2". One entry per requirement of verify::CheckedFlight (ids and rules:
/// verify/check_flight.h) with what it requires, where the requirement comes from, its
/// verdict (pass | not_run | inconclusive | fail), whether it decides the flight
/// (`required`, from --require), a one-line summary and its evidence; the flight's verdict
/// (verify::Decide, computed once by CheckFlight, never re-derived here); the run's
/// identity (scenario, its hash, gains, mode, seed) and provenance. Serialisation only.

#include <nlohmann/json.hpp>

#include "sim/scenario.h"
#include "verify/check_flight.h"

namespace tricert::reports {

inline constexpr const char* kVerdictSchema = "tricert.verdict/2";

nlohmann::ordered_json VerdictJson(const sim::Scenario& scenario, const verify::CheckedFlight& f);

/// One entry of a verdict document's `requirements` (id, requires, source, verdict,
/// required, summary, evidence): verdict.json's and certificate.json's.
nlohmann::ordered_json RequirementEntryJson(const verify::Requirement& q, nlohmann::ordered_json evidence);

/// The evidence object of one requirement, from the flight's typed results.
nlohmann::ordered_json EvidenceJson(const sim::Scenario& scenario, const verify::CheckedFlight& f,
                                    const verify::Requirement& q);

}  // namespace tricert::reports
