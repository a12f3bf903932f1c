#pragma once
/// @file
/// The recheck of a campaign whose runs skip a check (issue: a 10,000-run Case 2 campaign
/// in 30 s). The integration error budget (verify/budget.h) costs about 10 flights per run,
/// the attainability check about 3; yet integration error can change a barrier verdict only
/// where the barrier margin min over channels of (1 - max|e1|/kb) is small. So a campaign
/// with integration_budget = false or attainability = false re-flies, once its runs are
/// merged, the Campaign::recheck_worst runs of smallest margin and every run whose barrier
/// verdict is fail (together at most kRecheckMax, worst first) with every check on
/// (verify::CheckFlight with the budget and the attainability check), from the same draws
/// and noise seed as the row (SetupRun: the path `replay` takes).
///
/// The campaign's barrier verdicts are "budgeted" when every re-checked run's INT-BUDGET
/// passes, its BLF-* verdicts equal its row's, and its nominal flight reproduces the row
/// (each channel's max |e1|/kb bit for bit); otherwise the runs that disagree are named.
///
/// Determinism: the selection and every result depend only on the merged rows and the
/// campaign (each rechecked flight is a pure function of (seed, index), its checks on one
/// thread), and the results are kept in selection order: the report is the same byte for
/// byte for any thread count, MPI split or resume.

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "montecarlo/campaign.h"
#include "montecarlo/run_record.h"
#include "verify/verdict.h"

namespace tricert::montecarlo {

/// One run chosen for the recheck.
struct RecheckPick {
  std::uint64_t index{0};
  double margin{0};            ///< the row's min over channels of 1 - max|e1|/kb (NaN: diverged)
  std::uint64_t rank{0};       ///< its place among the flown runs by margin (0: the smallest)
  bool smallest{false};        ///< among the recheck_worst smallest margins
  bool barrier_failed{false};  ///< the row's barrier verdict is fail
};

/// A re-checked run: what the flight with every check says against the row.
struct RecheckedRun {
  RecheckPick pick;
  verify::Verdict row_barrier{verify::Verdict::kNotRun};  ///< the row's worst BLF-*
  verify::Verdict barrier{verify::Verdict::kNotRun};      ///< the recheck's worst BLF-*
  std::vector<verify::Verdict> row_blf, blf;              ///< per channel: the row's, the recheck's
  verify::Verdict budget{verify::Verdict::kNotRun};       ///< INT-BUDGET
  std::string budget_summary;                             ///< its sentence (verify/budget.h)
  /// max over channels of budget_factor x (largest e1 difference of the reruns) / kb: the
  /// integration error in the units of the margin (NaN when the reruns did not cover it).
  double budget_ratio{0};
  verify::Verdict attain{verify::Verdict::kNotRun};       ///< ATTAIN
  std::string attain_summary;
  verify::Verdict verdict{verify::Verdict::kNotRun};      ///< the flight's verdict with every check
  bool same_flight{true};  ///< the nominal flight reproduces the row's max |e1|/kb bit for bit
  bool agrees{true};       ///< budget pass, blf == row_blf, same_flight
  std::string disagreement;  ///< in words when !agrees: "INT-BUDGET inconclusive; BLF-altitude pass -> inconclusive"
};

enum class RecheckStatus {
  kNotNeeded,    ///< every row had every check (integration_budget and attainability true)
  kOff,          ///< a check is off and recheck_worst = 0: the barrier verdicts are unbudgeted
  kBudgeted,     ///< every re-checked run agrees, and no barrier failure was left out
  kNotBudgeted,  ///< some re-checked run disagrees, or failures beyond the cap were not re-checked
};
/// "not needed", "off", "budgeted", "not budgeted".
const char* RecheckStatusName(RecheckStatus s) noexcept;

struct RecheckReport {
  RecheckStatus status{RecheckStatus::kNotNeeded};
  int requested{0};                      ///< Campaign::recheck_worst
  int cap{kRecheckMax};
  std::string rule;                      ///< what was re-checked and why, in words
  std::uint64_t barrier_failures{0};     ///< rows whose barrier verdict is fail
  std::uint64_t failures_left_out{0};    ///< of those, beyond the cap (not re-checked)
  std::vector<RecheckedRun> runs;        ///< selection order (smallest margin first)
  /// The smallest margin of a flown run not re-checked (none when every flown run was).
  std::optional<double> smallest_margin_not_rechecked;
  double largest_budget_ratio{0};        ///< max of the runs' budget_ratio (NaN if one is)
  std::vector<std::uint64_t> disagreeing;  ///< the runs that disagree, ascending
  std::string statement;                 ///< one line: the verdict on the campaign's barrier verdicts
};

/// The full checks of a recheck: the campaign's (RunCheckOptions) with the integration budget
/// and the attainability check on.
verify::CheckOptions FullCheckOptions(const Campaign& c);

/// The runs to re-check, from the rows sorted by index: the flown runs ordered by margin (NaN
/// first, then ascending, ties by index); the first recheck_worst of them and every one whose
/// barrier verdict is fail, in that order, at most kRecheckMax. Empty when no check is off.
std::vector<RecheckPick> SelectRecheck(const Campaign& c, const std::vector<RunRecord>& sorted);

/// Re-flies one picked run with every check and compares it with its row. `cancel`: the
/// interrupt flag (throws InterruptedError when it stopped the flight).
RecheckedRun RecheckRun(const Campaign& c, const RunRecord& row, const RecheckPick& pick,
                        const std::atomic<bool>* cancel = nullptr);

/// The recheck of a campaign (rows sorted by index, every run present): SelectRecheck, each
/// pick re-flown (RecheckRun) on up to `threads` threads (0: every hardware thread), the
/// report. Throws InterruptedError when `cancel` stopped it.
RecheckReport Recheck(const Campaign& c, const std::vector<RunRecord>& sorted, int threads,
                      const std::atomic<bool>* cancel = nullptr);

}  // namespace tricert::montecarlo
