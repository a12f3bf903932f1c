#include "montecarlo/recheck.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "common/errors.h"
#include "common/parallel.h"
#include "common/validate.h"
#include "model/control_plant.h"

namespace tricert::montecarlo {

namespace {

const verify::Requirement* Find(const verify::CheckedFlight& f, verify::RequirementKind kind) {
  for (const auto& q : f.requirements) {
    if (q.kind == kind) return &q;
  }
  return nullptr;
}

bool WorseFirst(const RunRecord* a, const RunRecord* b) { return WorseRun(a->Margin(), a->index, b->Margin(), b->index); }

bool AnyCheckOff(const Campaign& c) { return !c.integration_budget || !c.attainability; }

std::string RunList(const std::vector<std::uint64_t>& runs) {
  std::string s;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    if (k == 8 && runs.size() > 10) return s + " and " + std::to_string(runs.size() - k) + " more";
    s += (k ? ", " : "") + std::to_string(runs[k]);
  }
  return s;
}

std::string OffChecks(const Campaign& c) {
  if (!c.integration_budget && !c.attainability) return "integration_budget = false and attainability = false";
  return !c.integration_budget ? "integration_budget = false" : "attainability = false";
}

}  // namespace

const char* RecheckStatusName(RecheckStatus s) noexcept {
  switch (s) {
    case RecheckStatus::kNotNeeded: return "not needed";
    case RecheckStatus::kOff: return "off";
    case RecheckStatus::kBudgeted: return "budgeted";
    case RecheckStatus::kNotBudgeted: return "not budgeted";
  }
  return "?";
}

verify::CheckOptions FullCheckOptions(const Campaign& c) {
  verify::CheckOptions o = RunCheckOptions(c);
  o.integration_budget = true;
  o.attainability = true;
  return o;
}

std::vector<RecheckPick> SelectRecheck(const Campaign& c, const std::vector<RunRecord>& sorted) {
  std::vector<RecheckPick> picks;
  if (!AnyCheckOff(c)) return picks;
  std::vector<const RunRecord*> flown;
  for (const RunRecord& r : sorted) {
    if (r.status == RunStatus::kFlown) flown.push_back(&r);
  }
  std::sort(flown.begin(), flown.end(), WorseFirst);
  for (std::size_t k = 0; k < flown.size() && picks.size() < static_cast<std::size_t>(kRecheckMax); ++k) {
    const bool smallest = k < static_cast<std::size_t>(c.recheck_worst);
    const bool failed = flown[k]->barrier == verify::Verdict::kFail;
    if (!smallest && !failed) continue;
    RecheckPick p;
    p.index = flown[k]->index;
    p.margin = flown[k]->Margin();
    p.rank = k;
    p.smallest = smallest;
    p.barrier_failed = failed;
    picks.push_back(p);
  }
  if (c.recheck_worst == 0) picks.clear();  // off: not even the failures
  return picks;
}

RecheckedRun RecheckRun(const Campaign& c, const RunRecord& row, const RecheckPick& pick, const std::atomic<bool>* cancel) {
  RecheckedRun out;
  out.pick = pick;
  out.row_barrier = row.barrier;
  for (const auto& ch : row.channels) out.row_blf.push_back(ch.blf);
  const RunSetup setup = SetupRun(c, row.index);
  if (setup.status != SetupStatus::kReady) {  // the row was flown: its draws must set up again
    out.same_flight = out.agrees = false;
    out.budget_ratio = std::numeric_limits<double>::quiet_NaN();
    out.disagreement = "the run's draws no longer set up a flight (" +
                       std::string(setup.status == SetupStatus::kRejected ? "rejected" : setup.error) + ")";
    return out;
  }
  sim::RunOptions o = setup.options;
  o.cancel = cancel;
  const verify::CheckedFlight f = verify::CheckFlight(*setup.scenario, o, FullCheckOptions(c));
  if (f.result.interrupted) {
    throw InterruptedError("interrupted in the recheck of run " + std::to_string(row.index) +
                           " (every row is kept in runs.csv; --resume flies none again and redoes the recheck)");
  }
  const RunRecord r = MakeRecord(c, setup, f);
  out.barrier = r.barrier;
  out.verdict = r.verdict;
  out.budget = r.budget;
  for (const auto& ch : r.channels) out.blf.push_back(ch.blf);
  if (const auto* q = Find(f, verify::RequirementKind::kIntegrationBudget)) out.budget_summary = q->summary;
  if (const auto* q = Find(f, verify::RequirementKind::kAttainability)) {
    out.attain = q->verdict;
    out.attain_summary = q->summary;
  }
  if (f.budget && f.budget->checked) {
    for (int i = 0; i < c.nominal.NumChannels(); ++i) {
      out.budget_ratio = std::max(out.budget_ratio, f.budget->factor * f.budget->e1_error[i] / setup.scenario->kb[i]);
    }
  } else {
    out.budget_ratio = std::numeric_limits<double>::quiet_NaN();
  }
  for (std::size_t i = 0; i < r.channels.size() && i < row.channels.size(); ++i) {
    // bit for bit (NaN equals NaN here: a diverged row re-flown diverges the same way)
    const double a = r.channels[i].max_ratio, b = row.channels[i].max_ratio;
    if (!(a == b || (std::isnan(a) && std::isnan(b)))) out.same_flight = false;
  }
  if (r.channels.size() != row.channels.size()) out.same_flight = false;

  std::vector<std::string> why;
  if (out.budget != verify::Verdict::kPass) {
    why.push_back("INT-BUDGET " + std::string(verify::VerdictName(out.budget)) + " (" + out.budget_summary + ")");
  }
  for (std::size_t i = 0; i < out.blf.size() && i < out.row_blf.size(); ++i) {
    if (out.blf[i] != out.row_blf[i]) {
      why.push_back(std::string("BLF-") + model::ChannelName(static_cast<int>(i)) + " " + verify::VerdictName(out.row_blf[i]) + " in the row, " +
                    verify::VerdictName(out.blf[i]) + " with every check");
    }
  }
  if (!out.same_flight) why.push_back("the nominal flight does not reproduce the row's max |e1|/kb (not a pure function of (seed, index)?)");
  out.agrees = why.empty();
  for (std::size_t k = 0; k < why.size(); ++k) out.disagreement += (k ? "; " : "") + why[k];
  return out;
}

RecheckReport Recheck(const Campaign& c, const std::vector<RunRecord>& sorted, int threads, const std::atomic<bool>* cancel) {
  RecheckReport rep;
  rep.requested = c.recheck_worst;
  for (const RunRecord& r : sorted) rep.barrier_failures += r.status == RunStatus::kFlown && r.barrier == verify::Verdict::kFail ? 1 : 0;
  if (!AnyCheckOff(c)) {
    rep.status = RecheckStatus::kNotNeeded;
    rep.rule = "none: every run had every check (integration_budget and attainability true)";
    rep.statement = "not needed: every run had the integration error budget and the attainability check";
    return rep;
  }
  if (c.recheck_worst == 0) {
    rep.status = RecheckStatus::kOff;
    rep.rule = "none: recheck_worst = 0";
    rep.statement = "off (recheck_worst = 0): the runs were flown with " + OffChecks(c) +
                    ", so the campaign's barrier verdicts are not budgeted";
    return rep;
  }
  rep.rule = "the runs were flown with " + OffChecks(c) + ", and integration error can change a barrier verdict only where "
             "the barrier margin (min over channels of 1 - max|e1|/kb) is small: so the " + std::to_string(c.recheck_worst) +
             " flown runs of smallest margin (ties by run index) and every run whose barrier verdict is fail, at most " +
             std::to_string(kRecheckMax) + " together (worst first), are flown again from the same draws and noise seed with "
             "every check (the integration error budget and the attainability check)";
  const std::vector<RecheckPick> picks = SelectRecheck(c, sorted);
  std::uint64_t failures_in = 0;
  for (const auto& p : picks) failures_in += p.barrier_failed ? 1 : 0;
  rep.failures_left_out = rep.barrier_failures - failures_in;

  // sorted by index with every run present (RunCampaign's records); else look the row up
  const auto row_of = [&sorted](std::uint64_t index) -> const RunRecord& {
    if (index < sorted.size() && sorted[index].index == index) return sorted[index];
    return *std::lower_bound(sorted.begin(), sorted.end(), index, [](const RunRecord& r, std::uint64_t i) { return r.index < i; });
  };
  rep.runs.resize(picks.size());
  std::vector<std::function<void()>> tasks;
  tasks.reserve(picks.size());
  for (std::size_t k = 0; k < picks.size(); ++k) {
    tasks.emplace_back([&, k] { rep.runs[k] = RecheckRun(c, row_of(picks[k].index), picks[k], cancel); });
  }
  RunAll(tasks, ThreadCount(threads));

  std::vector<bool> picked(c.runs, false);
  for (const auto& p : picks) picked[p.index] = true;
  for (const RunRecord& r : sorted) {
    if (r.status == RunStatus::kFlown && !picked[r.index]) {
      const double m = r.Margin();
      if (!rep.smallest_margin_not_rechecked || m < *rep.smallest_margin_not_rechecked) rep.smallest_margin_not_rechecked = m;
    }
  }
  for (const auto& x : rep.runs) {
    if (std::isnan(x.budget_ratio) || std::isnan(rep.largest_budget_ratio)) {
      rep.largest_budget_ratio = std::numeric_limits<double>::quiet_NaN();
    } else {
      rep.largest_budget_ratio = std::max(rep.largest_budget_ratio, x.budget_ratio);
    }
    if (!x.agrees) rep.disagreeing.push_back(x.pick.index);
  }
  std::sort(rep.disagreeing.begin(), rep.disagreeing.end());

  std::uint64_t smallest = 0;
  for (const auto& p : picks) smallest += p.smallest ? 1 : 0;
  const std::string what = std::to_string(picks.size()) + " re-checked runs (" + std::to_string(smallest) +
                           " smallest margins, " + std::to_string(failures_in) + " barrier failures)";
  if (rep.disagreeing.empty() && rep.failures_left_out == 0) {
    rep.status = RecheckStatus::kBudgeted;
    rep.statement = "budgeted: the " + what + " each met the integration error budget and kept their barrier verdicts";
    if (rep.smallest_margin_not_rechecked) {
      rep.statement += "; every other run's margin is >= " + FormatMeasured(*rep.smallest_margin_not_rechecked, 4);
    }
  } else {
    rep.status = RecheckStatus::kNotBudgeted;
    rep.statement = "not budgeted: ";
    if (!rep.disagreeing.empty()) {
      rep.statement += "of the " + what + ", run" + (rep.disagreeing.size() > 1 ? "s " : " ") + RunList(rep.disagreeing) +
                       (rep.disagreeing.size() > 1 ? " disagree" : " disagrees") + " with the campaign's row";
    }
    if (rep.failures_left_out > 0) {
      rep.statement += std::string(rep.disagreeing.empty() ? "" : "; ") + std::to_string(rep.failures_left_out) +
                       " barrier failures beyond the cap of " + std::to_string(kRecheckMax) + " were not re-checked";
    }
  }
  return rep;
}

}  // namespace tricert::montecarlo
