#pragma once
/// @file
/// What the CLI prints: every text is rendered from the typed results (verify/), never
/// computed here, so the console says what result.json says.

#include <string>
#include <vector>

#include "reports/run_writer.h"
#include "sim/scenario.h"
#include "sim/transition_stats.h"
#include "verify/check_flight.h"
#include "verify/compare.h"
#include "verify/prove.h"

namespace tricert::reports {

/// A checked flight: identity, per-channel table, actuator peaks, the transition's lines,
/// each requirement's verdict, the reasons and the flight's verdict.
std::string FlightText(const sim::Scenario& scenario, const verify::CheckedFlight& f);

/// The transition's lines (what it achieved, phase by phase).
std::vector<std::string> TransitionLines(const sim::TransitionSummary& t);

/// `tricert check-gains`: rho per channel and its binding term.
std::string GainsText(const sim::Scenario& scenario, const sim::GainSet& gains);

/// `tricert compare`: the metrics table and each controller's verdict.
std::string CompareText(const sim::Scenario& scenario, const verify::Comparison& c);

/// `tricert prove`: the proof, the searches, the certificates and the flight's assumptions.
std::string ProofText(const verify::ChannelProof& proof);

/// `tricert run`: the closing table, one row per flight.
std::string RunTableText(const std::vector<RunEntry>& runs);

}  // namespace tricert::reports
