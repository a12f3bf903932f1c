#pragma once
/// @file
/// The outputs of `tricert simulate`: DIR/trajectory.csv (every recorded sample) and
/// DIR/result.json (schema-versioned summary, verdict and provenance). Both are written
/// atomically.

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "verify/scenario.h"
#include "verify/attainability.h"
#include "verify/budget.h"
#include "verify/simulate.h"

namespace tricert::reports {

inline constexpr const char* kResultSchema = "tricert.simulate/1";

/// The checks run beside a flight (either may be absent).
struct FlightEvidence {
  const verify::IntegrationBudget* budget{nullptr};
  /// The commanded moments against the attainable set, one sample per recorded sample.
  const verify::TrajectoryAttainability* attainability{nullptr};
};

/// The CSV text: a header line, then one row per sample (SI units; names carry units).
std::string TrajectoryCsv(const verify::Scenario& scenario, const verify::SimulationResult& r,
                          const FlightEvidence& evidence = {});
/// The result document; the evidence becomes its "integration_budget" and "attainability".
nlohmann::ordered_json ResultJson(const verify::Scenario& scenario, const verify::SimulationResult& r,
                                  const FlightEvidence& evidence = {});
/// Writes both, and DIR/verdict.json (reports/verdict.h), into `dir` (created if needed).
void WriteRunOutputs(const std::filesystem::path& dir, const verify::Scenario& scenario,
                     const verify::SimulationResult& r, const FlightEvidence& evidence = {});

/// The "attainability" object.
nlohmann::ordered_json AttainabilityJson(const verify::TrajectoryAttainability& a);

/// The "integration_budget" object.
nlohmann::ordered_json BudgetJson(const verify::IntegrationBudget& b, int num_channels);

/// One channel's Lyapunov envelope summary (the "lyapunov" object of result.json).
nlohmann::ordered_json EnvelopeJson(const verify::EnvelopeReport& e);

/// A stable hash of the scenario file's bytes (FNV-1a 64, "fnv1a64:<16 hex digits>"): it
/// identifies the configuration in provenance; it is not a cryptographic digest.
std::string ScenarioHash(const verify::Scenario& s);

/// Tool version, git revision, dependency versions and the machine.
nlohmann::ordered_json Provenance();

}  // namespace tricert::reports
