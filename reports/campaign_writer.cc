#include "reports/campaign_writer.h"

#include <cmath>

#include "model/control_plant.h"
#include "verify/verdict.h"

namespace tricert::reports {

using json = nlohmann::ordered_json;

namespace {

json Finite(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json Interval(const montecarlo::BinomialInterval& b) {
  return {{"failures", b.x}, {"runs", b.n}, {"estimate", b.estimate},
          {"ci95", {b.lower, b.upper}}, {"upper95_one_sided", b.upper_one_sided}};
}

}  // namespace

json CampaignSummaryJson(const montecarlo::CampaignSummary& s) {
  json j;
  j["schema"] = "tricert.campaign_summary/1";
  j["campaign"] = {{"name", s.name}, {"hash", s.hash}, {"base_scenario", s.base}, {"controller", s.controller},
                   {"runs", s.runs}, {"seed", s.seed}, {"dispersions", s.dispersion_fields}};
  j["counts"] = {{"flown", s.flown}, {"rejected_runs", s.rejected_runs}, {"rejected_draws", s.rejected_draws},
                 {"invalid_runs", s.invalid_runs}, {"integration_failed", s.integration_failed}, {"diverged", s.diverged}};
  json verdicts;
  for (auto v : {verify::Verdict::kPass, verify::Verdict::kNotRun, verify::Verdict::kInconclusive, verify::Verdict::kFail}) {
    verdicts[verify::VerdictName(v)] = s.verdicts[static_cast<std::size_t>(v)];
  }
  j["verdicts"] = verdicts;
  json ch = json::object();
  for (const auto& c : s.channels) {
    ch[c.channel] = {{"violation", Interval(c.violation)}, {"inconclusive", c.inconclusive},
                     {"measured_crossing", Interval(c.measured_crossing)}};
  }
  j["barrier"] = {{"definition", "violation: BLF-<channel> failed (the true |e1| reached kb); measured crossing: the "
                                 "measured |e1| the controller saw reached kb. Clopper-Pearson exact intervals over the flown runs"},
                  {"any_channel", Interval(s.any_violation)},
                  {"any_channel_measured", Interval(s.any_measured_crossing)},
                  {"channels", ch}};
  if (s.transition_failure) j["transition_failure"] = Interval(*s.transition_failure);
  json can = {{"smallest_p_bounded_at_95_if_no_failure", s.smallest_boundable_p}};
  if (s.target_p) {
    can["target_p"] = *s.target_p;
    can["runs_needed"] = *s.runs_needed;
  }
  j["what_it_can_show"] = can;
  json m = json::object();
  for (const auto& d : s.metrics) {
    json q = json::object();
    for (std::size_t k = 0; k < d.quantiles.size(); ++k) q["p" + std::to_string(static_cast<int>(std::lround(montecarlo::kQuantiles[k] * 100)))] = Finite(d.quantiles[k]);
    m[d.name] = {{"count", d.count}, {"non_finite", d.non_finite}, {"mean", Finite(d.mean)}, {"quantiles", q},
                 {"histogram", {{"lo", Finite(d.bin_lo)}, {"hi", Finite(d.bin_hi)}, {"counts", d.bins}}}};
  }
  j["metrics"] = m;
  json w = json::array();
  for (const auto& r : s.worst) {
    json vals = json::object();
    for (std::size_t k = 0; k < r.values.size() && k < s.dispersion_fields.size(); ++k) vals[s.dispersion_fields[k]] = r.values[k];
    w.push_back({{"run", r.index}, {"margin", Finite(r.margin)}, {"channel", r.channel}, {"verdict", verify::VerdictName(r.verdict)},
                 {"values", vals}});
  }
  j["worst_runs"] = w;
  if (s.recheck) j["recheck"] = RecheckJson(*s.recheck);
  if (!s.invalid_examples.empty()) j["invalid_examples"] = s.invalid_examples;
  return j;
}

json RecheckJson(const montecarlo::RecheckReport& r) {
  json j;
  j["status"] = montecarlo::RecheckStatusName(r.status);
  j["statement"] = r.statement;
  j["rule"] = r.rule;
  j["recheck_worst"] = r.requested;
  j["cap"] = r.cap;
  j["barrier_failures_in_rows"] = r.barrier_failures;
  j["barrier_failures_not_rechecked"] = r.failures_left_out;
  j["rechecked"] = r.runs.size();
  j["smallest_margin_not_rechecked"] = r.smallest_margin_not_rechecked ? Finite(*r.smallest_margin_not_rechecked) : json(nullptr);
  j["largest_budget_ratio"] = Finite(r.largest_budget_ratio);
  j["largest_budget_ratio_definition"] =
      "max over the re-checked runs and channels of budget_factor x (largest e1 difference of the reruns) / kb: the "
      "integration error in the units of the margin";
  j["disagreeing_runs"] = r.disagreeing;
  json runs = json::array();
  for (const auto& x : r.runs) {
    json why = json::array();
    if (x.pick.smallest) why.push_back("smallest margin #" + std::to_string(x.pick.rank + 1));
    if (x.pick.barrier_failed) why.push_back("barrier fail");
    json blf = json::object();
    for (std::size_t i = 0; i < x.blf.size() && i < x.row_blf.size(); ++i) {
      blf[model::ChannelName(static_cast<int>(i))] = {{"row", verify::VerdictName(x.row_blf[i])}, {"recheck", verify::VerdictName(x.blf[i])}};
    }
    json e = {{"run", x.pick.index},
              {"margin", Finite(x.pick.margin)},
              {"why", why},
              {"int_budget", {{"verdict", verify::VerdictName(x.budget)}, {"summary", x.budget_summary}, {"budget_ratio", Finite(x.budget_ratio)}}},
              {"attain", {{"verdict", verify::VerdictName(x.attain)}, {"summary", x.attain_summary}}},
              {"verdict", verify::VerdictName(x.verdict)},
              {"barrier_verdict", {{"row", verify::VerdictName(x.row_barrier)}, {"recheck", verify::VerdictName(x.barrier)}}},
              {"blf", blf},
              {"same_flight", x.same_flight},
              {"agrees", x.agrees}};
    if (!x.agrees) e["disagreement"] = x.disagreement;
    runs.push_back(std::move(e));
  }
  j["runs"] = runs;
  return j;
}

json FalsifyJson(const montecarlo::Campaign& c, const montecarlo::FalsifyResult& r) {
  json j;
  j["schema"] = "tricert.falsify/1";
  j["campaign"] = {{"name", c.name}, {"hash", c.hash}, {"base_scenario", c.nominal.name}};
  j["search"] = {{"algorithm", "pagmo2 CMA-ES"}, {"population", r.population}, {"generations", r.generations},
                 {"evaluations", r.history.size()}, {"flights", r.flights + 1}};
  json vals = json::object();
  for (std::size_t d = 0; d < c.dispersions.size(); ++d) vals[c.dispersions[d].field] = montecarlo::FormatValue(r.worst_values[d]);
  j["worst"] = {{"margin", Finite(r.worst_margin)}, {"crossed", r.crossed}, {"verdict", verify::VerdictName(r.worst.verdict)},
                {"barrier_verdict", verify::VerdictName(verify::BarrierVerdict(r.worst))}, {"values", vals},
                {"replay", "tricert replay worst_point.toml --run 0 --out DIR"}};
  if (r.crossed) j["worst"]["first_crossing_at_evaluation"] = r.first_violation_at;
  json h = json::array();
  for (const auto& e : r.history) h.push_back({Finite(e.margin), Finite(e.best), e.refused});
  j["history_columns"] = {"margin", "best_so_far", "refused"};
  j["history"] = h;
  return j;
}

}  // namespace tricert::reports
