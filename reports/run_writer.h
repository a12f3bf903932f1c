#pragma once
/// @file
/// The outputs of a checked flight (`tricert simulate`, `run`, `compare`):
/// DIR/trajectory.csv (every recorded sample), DIR/result.json (schema-versioned summary,
/// the flight's verdict and provenance) and DIR/verdict.json (reports/verdict.h), each
/// written atomically. Serialisation only: every value comes from verify::CheckedFlight.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/output_folder.h"
#include "sim/scenario.h"
#include "sim/simulate.h"
#include "sim/transition_stats.h"
#include "verify/attainability.h"
#include "verify/budget.h"
#include "verify/check_flight.h"

namespace tricert::reports {

inline constexpr const char* kResultSchema = "tricert.simulate/3";

/// The CSV text: a header line, then one row per sample (SI units; names carry units).
std::string TrajectoryCsv(const sim::Scenario& scenario, const verify::CheckedFlight& f);
/// The result document: the flight's verdict and reasons, per channel statistics, the
/// envelopes, the budget and the attainability check where they ran.
nlohmann::ordered_json ResultJson(const sim::Scenario& scenario, const verify::CheckedFlight& f);
/// trajectory.csv, result.json and verdict.json: a flight's files, one set.
std::vector<std::pair<std::string, std::string>> RunOutputFiles(const sim::Scenario& scenario,
                                                                const verify::CheckedFlight& f);
/// Replaces the folder's contents with RunOutputFiles as one set (common/output_folder.h).
void WriteRunOutputs(OutputFolder& folder, const sim::Scenario& scenario, const verify::CheckedFlight& f);
/// The same into `dir`, taken for this call (throws IoError if another writer holds it).
void WriteRunOutputs(const std::filesystem::path& dir, const sim::Scenario& scenario, const verify::CheckedFlight& f);

/// One flight of `tricert run`, for summary.json and the closing table.
struct RunEntry {
  std::string scenario, gains;
  sim::Mode mode{sim::Mode::kSampled};
  int num_channels{6};
  verify::Verdict verdict{verify::Verdict::kNotRun};  ///< the flight's (CheckedFlight::verdict)
  verify::Verdict barrier{verify::Verdict::kNotRun};  ///< the worst BLF-* (BarrierVerdict)
  std::vector<std::string> not_passed;                ///< ids of required non-pass requirements
  std::filesystem::path dir;                          ///< its output folder
};
RunEntry MakeRunEntry(const sim::Scenario& scenario, const verify::CheckedFlight& f, const std::filesystem::path& dir);
/// summary.json of `tricert run` (schema "tricert.run/2").
nlohmann::ordered_json RunSummaryJson(const std::vector<RunEntry>& runs);

/// The "transition" object of result.json.
nlohmann::ordered_json TransitionJson(const sim::TransitionSummary& t);

/// The "attainability" object.
nlohmann::ordered_json AttainabilityJson(const verify::TrajectoryAttainability& a);

/// The "integration_budget" object.
nlohmann::ordered_json BudgetJson(const verify::IntegrationBudget& b, int num_channels);

/// One channel's Lyapunov envelope summary (the "lyapunov" object of result.json).
nlohmann::ordered_json EnvelopeJson(const verify::EnvelopeReport& e);

/// A stable hash of the scenario file's bytes (FNV-1a 64, "fnv1a64:<16 hex digits>"): it
/// identifies the configuration in provenance; it is not a cryptographic digest.
std::string ScenarioHash(const sim::Scenario& s);

/// Tool version, git revision, dependency versions and the machine.
nlohmann::ordered_json Provenance();

}  // namespace tricert::reports
