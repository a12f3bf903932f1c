#include "reports/verdict.h"

#include <cmath>

#include "controller/gains.h"
#include "model/control_plant.h"
#include "reports/run_writer.h"

namespace tricert::reports {

using json = nlohmann::ordered_json;
using verify::RequirementKind;

namespace {

json Num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
json Opt(const std::optional<double>& v) { return v ? Num(*v) : json(nullptr); }

json BarrierEvidence(const sim::Scenario& s, const verify::CheckedFlight& f, int i) {
  const sim::SimulationResult& r = f.result;
  const sim::ChannelSummary& c = r.channels[i];
  json ev = {{"kb", s.kb[i]},
             {"unit", model::ChannelUnit(i)},
             {"max_abs_error", Num(c.max_abs_error)},
             {"max_barrier_ratio", Num(c.max_barrier_ratio)},
             {"first_violation_s", Opt(c.first_violation_s)},
             {"margin", Num(s.kb[i] - c.max_abs_error)},
             {"max_measured_barrier_ratio", Num(c.max_measured_barrier_ratio)},
             {"barrier_clamp_count", c.barrier_clamp_count},
             {"integration_ok", r.integration_ok},
             {"flight_t_end_s", r.t_end},
             {"evidence_file", std::string("trajectory.csv columns e1_") + model::ChannelName(i) + ", e1_ratio_" +
                                   model::ChannelName(i)}};
  if (f.budget) {
    ev["integration_e1_error"] = Num(f.budget->e1_error[i]);
    ev["required_margin"] = Num(f.budget->factor * f.budget->e1_error[i]);
  }
  return ev;
}

json GainEvidence(const sim::Scenario& s, const verify::CheckedFlight& f, int i) {
  const sim::GainSet& g = s.Gains(f.result.gains);
  const auto& gc = g.channel[i];
  const auto a = controller::AnalyzeGains(gc);
  return {{"gain_set", g.name}, {"c_a", gc.c_a}, {"c_b", gc.c_b}, {"l", gc.l}, {"tau_s", gc.tau_s}, {"rho", a.rho},
          {"binding", a.binding},
          {"terms", {{"c_a", a.term_c_a}, {"c_b - 1/2", a.term_c_b}, {"l - 1", a.term_l}, {"1/(2 tau) - 1/4", a.term_tau}}}};
}

json ActuatorEvidence(const sim::Scenario& s, const sim::SimulationResult& r) {
  json ev = {{"thrust_saturated_s", r.thrust_saturated_s},
             {"moment_saturated_s", r.moment_saturated_s},
             {"peak_thrust_N", r.peak_thrust_N},
             {"thrust_limits_N", {s.controller.thrust_min_N, s.controller.thrust_max_N}},
             {"peak_moment_Nm", r.peak_moment_Nm},
             {"moment_limits_Nm", s.controller.moment_limit_Nm}};
  if (s.full_vehicle) {
    ev["allocation_short_s"] = r.allocation_short_s;
    ev["allocation_status_bits_seen"] = r.allocation_status_or;
    ev["max_abs_allocation_shortfall"] = {{"thrust_N", r.max_abs_allocation_shortfall[0]},
                                          {"mx_Nm", r.max_abs_allocation_shortfall[1]},
                                          {"my_Nm", r.max_abs_allocation_shortfall[2]},
                                          {"mz_Nm", r.max_abs_allocation_shortfall[3]}};
  }
  return ev;
}

}  // namespace

json EvidenceJson(const sim::Scenario& s, const verify::CheckedFlight& f, const verify::Requirement& q) {
  const int n = f.result.num_channels;
  switch (q.kind) {
    case RequirementKind::kBarrier: return BarrierEvidence(s, f, q.channel);
    case RequirementKind::kLyapunov: {
      if (static_cast<std::size_t>(q.channel) >= f.envelopes.size() || f.envelopes[q.channel].v.empty()) {
        return {{"summary", q.summary}};
      }
      json ev = EnvelopeJson(f.envelopes[q.channel]);
      const std::string ch = model::ChannelName(q.channel);
      ev["evidence_file"] = "trajectory.csv columns V_" + ch + ", B_" + ch + ", e1_bound_" + ch;
      return ev;
    }
    case RequirementKind::kGain: return GainEvidence(s, f, q.channel);
    case RequirementKind::kIntegrationBudget:
      return f.budget ? BudgetJson(*f.budget, n) : json{{"summary", q.summary}};
    case RequirementKind::kActuators: return ActuatorEvidence(s, f.result);
    case RequirementKind::kAttainability:
      return f.attainability ? AttainabilityJson(*f.attainability) : json{{"summary", q.summary}};
    case RequirementKind::kTransition:
      return f.result.transition ? TransitionJson(*f.result.transition) : json{{"summary", q.summary}};
    case RequirementKind::kCertificate: return {{"summary", q.summary}};  // tricert certify's own document
  }
  return json::object();
}

json RequirementEntryJson(const verify::Requirement& q, json evidence) {
  return {{"id", q.id},
          {"requires", q.requires_},
          {"source", q.source},
          {"verdict", verify::VerdictName(q.verdict)},
          {"required", q.required},
          {"summary", q.summary},
          {"evidence", std::move(evidence)}};
}

json VerdictJson(const sim::Scenario& s, const verify::CheckedFlight& f) {
  const sim::SimulationResult& r = f.result;
  json req = json::array();
  for (const verify::Requirement& q : f.requirements) {
    req.push_back(RequirementEntryJson(q, EvidenceJson(s, f, q)));
  }
  json j;
  j["schema"] = kVerdictSchema;
  j["verdict"] = verify::VerdictName(f.verdict);
  j["run"] = {{"scenario", s.name}, {"file", s.file.string()}, {"hash", ScenarioHash(s)},
              {"gains", r.gains}, {"mode", sim::ModeName(r.mode)}, {"seed", r.seed},
              {"integrator", r.integrator}, {"barrier_verdict", verify::VerdictName(verify::BarrierVerdict(f))},
              {"reasons", f.reasons}, {"wall_time_s", r.wall_time_s},
              {"evidence_files", {"result.json", "trajectory.csv"}}};
  j["requirements"] = req;
  j["provenance"] = Provenance();
  return j;
}

}  // namespace tricert::reports
