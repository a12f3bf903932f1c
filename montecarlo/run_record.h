#pragma once
/// @file
/// One campaign run as a record and as a CSV row (doc 04 "What each run records"). The row
/// is the campaign's persistence: the runner appends it when the run ends, --resume and the
/// summary read it back (numbers in shortest round-trip form, so a value read is the value
/// written, bit for bit).
///
/// Columns (channels: those the base scenario flies, model::ChannelName):
///   run, status (flown | rejected | invalid), attempts (draws tried; attempts - 1 were
///   rejected), verdict, barrier_verdict (worst BLF-*), then per channel CH:
///   max_ratio_CH (max |e1_true|/kb), first_violation_s_CH (empty when none),
///   max_measured_ratio_CH, first_measured_crossing_s_CH (the measured error the controller
///   saw; empty when none), itae_CH [m s^2 or rad s^2], rms_CH [m or rad], blf_CH (BLF-CH
///   verdict), lyap_CH (LYAP-CH verdict; empty for PID);
///   then peak_thrust_N, peak_moment_Nm (max over the axes), thrust_saturated_s,
///   moment_saturated_s, integration (ok | failed | diverged), int_budget (INT-BUDGET
///   verdict), with a [transition]: trans (TRANS verdict), altitude_loss_m; then one column
///   per dispersion (its field), and error (the invalid run's message).
/// Verdicts are written by verify::VerdictName and read back to the typed Verdict.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "montecarlo/campaign.h"
#include "verify/check_flight.h"
#include "verify/verdict.h"

namespace tricert::montecarlo {

enum class RunStatus { kFlown, kRejected, kInvalid };
const char* RunStatusName(RunStatus s) noexcept;
enum class IntegrationOutcome { kOk, kFailed, kDiverged };
const char* IntegrationOutcomeName(IntegrationOutcome s) noexcept;

struct ChannelRecord {
  double max_ratio{0};
  std::optional<double> first_violation_s;
  double max_measured_ratio{0};
  std::optional<double> first_measured_crossing_s;
  double itae{0};
  double rms{0};
  verify::Verdict blf{verify::Verdict::kNotRun};
  std::optional<verify::Verdict> lyap;
};

struct RunRecord {
  std::uint64_t index{0};
  RunStatus status{RunStatus::kFlown};
  int attempts{1};
  verify::Verdict verdict{verify::Verdict::kNotRun};
  verify::Verdict barrier{verify::Verdict::kNotRun};
  std::vector<ChannelRecord> channels;  ///< the scenario's channels (empty unless flown)
  double peak_thrust_N{0}, peak_moment_Nm{0}, thrust_saturated_s{0}, moment_saturated_s{0};
  IntegrationOutcome integration{IntegrationOutcome::kOk};
  verify::Verdict budget{verify::Verdict::kNotRun};
  std::optional<verify::Verdict> transition;
  std::optional<double> altitude_loss_m;
  std::vector<std::string> values;  ///< the drawn values as written (FormatValue)
  std::string error;

  /// min over channels of (1 - max_ratio): the robustness margin (< 0: a barrier crossed);
  /// NaN when a channel's ratio is NaN.
  double Margin() const;
  /// Some channel's true error crossed its barrier (a BLF-* fail).
  bool Violated() const;
};

/// The order of worst runs (summary.json's worst runs, the recheck): a NaN margin (a diverged
/// flight, never ranked as safe) first, then the smaller margin, ties by the smaller index.
bool WorseRun(double margin_a, std::uint64_t index_a, double margin_b, std::uint64_t index_b) noexcept;

/// Flies run i (SetupRun, then verify::CheckFlight with RunCheckOptions) and keeps only what
/// the row needs: the samples are dropped once the metrics are computed. `cancel`: the
/// interrupt flag (a run interrupted throws InterruptedError and writes nothing).
RunRecord FlyRun(const Campaign& c, std::uint64_t index, const std::atomic<bool>* cancel = nullptr);

/// The record of a checked flight of the campaign (replay, falsify).
RunRecord MakeRecord(const Campaign& c, const RunSetup& setup, const verify::CheckedFlight& f);

/// The CSV header line (without the newline).
std::string CsvHeader(const Campaign& c);
/// The row (without the newline).
std::string CsvRow(const Campaign& c, const RunRecord& r);
/// Parses a row written by CsvRow for this campaign. Throws IoError naming `where` (file:line)
/// for a malformed row.
RunRecord ParseCsvRow(const Campaign& c, const std::string& line, const std::string& where);

/// The typed verdict of its name (VerdictName); nullopt for anything else.
std::optional<verify::Verdict> ParseVerdict(const std::string& name);

}  // namespace tricert::montecarlo
