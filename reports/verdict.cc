#include "reports/verdict.h"

#include <cmath>

#include "common/config_reader.h"
#include "controller/gains.h"
#include "model/control_plant.h"
#include "reports/run_writer.h"

namespace tricert::reports {

using json = nlohmann::ordered_json;
using model::ChannelName;
using tricert::FormatNumber;

namespace {

json Num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
json Opt(const std::optional<double>& v) { return v ? Num(*v) : json(nullptr); }

json Requirement(const std::string& id, const std::string& requires_, const std::string& source,
                 const std::string& verdict, json evidence) {
  return {{"id", id}, {"requires", requires_}, {"source", source}, {"verdict", verdict}, {"evidence", std::move(evidence)}};
}

}  // namespace

std::string CombineVerdicts(const json& requirements) {
  bool inconclusive = false;
  for (const auto& q : requirements) {
    if (q["verdict"] == "fail") return "fail";
    inconclusive = inconclusive || q["verdict"] == "inconclusive";
  }
  return inconclusive ? "inconclusive" : "pass";
}

json VerdictJson(const verify::Scenario& s, const verify::SimulationResult& r, const FlightEvidence& evidence) {
  const verify::IntegrationBudget* budget = evidence.budget;
  json req = json::array();
  const int n = r.num_channels;
  const bool budget_ok = budget != nullptr && budget->decisive;
  // The flight's barrier verdict after the budget: "inconclusive" there is per flight, so a
  // channel inside its barrier is inconclusive too when the budget did not hold.
  for (int i = 0; i < n; ++i) {
    const auto& c = r.channels[i];
    const std::string ch = ChannelName(i);
    std::string v = c.first_violation_s ? "fail" : "pass";
    if (!r.integration_ok && v == "pass") v = "inconclusive";
    if (budget != nullptr && !budget->decisive) v = "inconclusive";
    json ev = {{"kb", s.kb[i]},
               {"unit", model::ChannelUnit(i)},
               {"max_abs_error", Num(c.max_abs_error)},
               {"max_barrier_ratio", Num(c.max_barrier_ratio)},
               {"first_violation_s", Opt(c.first_violation_s)},
               {"margin", Num(s.kb[i] - c.max_abs_error)},
               {"max_measured_barrier_ratio", Num(c.max_measured_barrier_ratio)},
               {"barrier_clamp_count", c.barrier_clamp_count},
               {"flight_t_end_s", r.t_end}};
    if (budget != nullptr) {
      ev["integration_e1_error"] = Num(budget->e1_error[i]);
      ev["required_margin"] = Num(budget->factor * budget->e1_error[i]);
    }
    req.push_back(Requirement("BLF-" + ch, "the true |e1| of " + ch + " stays below kb = " + FormatNumber(s.kb[i]) + " " +
                                                model::ChannelUnit(i) + " throughout the flight",
                              "doc 02 s1; paper Theorem 1 (errors stay inside the barrier)", v, std::move(ev)));
  }
  const bool blf = !s.IsPid(r.gains);
  if (blf) {
    const verify::GainSet& g = s.Gains(r.gains);
    for (int i = 0; i < n; ++i) {
      const std::string ch = ChannelName(i);
      if (static_cast<std::size_t>(i) < r.envelopes.size()) {
        const auto& e = r.envelopes[i];
        json ev = EnvelopeJson(e);
        ev["evidence_file"] = "trajectory.csv columns V_" + ch + ", B_" + ch + ", e1_bound_" + ch;
        req.push_back(Requirement("LYAP-" + ch, "V(t) <= B(t) = (V0 - M/rho) e^(-rho t) + M/rho along the flight",
                                  "doc 02 s1; paper Theorem 1 (V' <= -rho V + M)", e.held ? "pass" : "fail", std::move(ev)));
      }
      const auto a = controller::AnalyzeGains(g.channel[i]);
      const auto& gc = g.channel[i];
      req.push_back(Requirement(
          "GAIN-" + ch, "rho = min(c_a, c_b - 1/2, l - 1, 1/(2 tau) - 1/4) > 0",
          "doc 01 s5, doc 02 s2; paper Theorem 1's gain conditions", a.Guaranteed() ? "pass" : "fail",
          {{"gain_set", g.name}, {"c_a", gc.c_a}, {"c_b", gc.c_b}, {"l", gc.l}, {"tau_s", gc.tau_s}, {"rho", a.rho},
           {"binding", a.binding},
           {"terms", {{"c_a", a.term_c_a}, {"c_b - 1/2", a.term_c_b}, {"l - 1", a.term_l}, {"1/(2 tau) - 1/4", a.term_tau}}}}));
    }
  }
  if (budget != nullptr) {
    req.push_back(Requirement("INT-BUDGET",
                              "every barrier margin exceeds " + FormatNumber(budget->factor) +
                                  " x the e1 difference of reruns " + FormatNumber(budget->tighten) +
                                  "x tighter and with a second method",
                              "doc 02 s3", budget_ok ? "pass" : "inconclusive", BudgetJson(*budget, n)));
  } else {
    req.push_back(Requirement("INT-BUDGET", "the integration error budget", "doc 02 s3", "inconclusive",
                              {{"summary", "not checked by this command"}}));
  }
  {
    const bool sat = r.thrust_saturated_s > 0 || r.moment_saturated_s > 0;
    const bool shortfall = r.allocation_short_s > 0;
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
    req.push_back(Requirement("ALLOC",
                              s.full_vehicle ? "every commanded thrust and moment is produced by the allocation within the actuator limits"
                                             : "no commanded thrust or moment reaches its limit",
                              "doc 02 s1 (Actuators); the theory assumes unlimited inputs", (sat || shortfall) ? "fail" : "pass",
                              std::move(ev)));
  }
  if (const verify::TrajectoryAttainability* a = evidence.attainability) {
    req.push_back(Requirement("ATTAIN",
                              "every commanded moment lies inside the attainable moment set of the vehicle's actuators at its "
                              "time's commanded tilt, thrust and airspeed",
                              "doc 02 s4 (Durham 1993); from a moment outside it the barrier theory no longer applies",
                              a->samples_outside == 0 ? "pass" : "fail", AttainabilityJson(*a)));
  } else {
    req.push_back(Requirement("ATTAIN", "the attainable moment set check", "doc 02 s4", "inconclusive",
                              {{"summary", "not checked by this command"}}));
  }
  json j;
  j["schema"] = kVerdictSchema;
  j["verdict"] = CombineVerdicts(req);
  j["run"] = {{"scenario", s.name}, {"file", s.file.string()}, {"hash", ScenarioHash(s)},
              {"gains", r.gains}, {"mode", verify::ModeName(r.mode)}, {"seed", r.seed},
              {"integrator", r.integrator}, {"barrier_verdict", r.verdict}, {"reasons", r.reasons},
              {"wall_time_s", r.wall_time_s}, {"evidence_files", {"result.json", "trajectory.csv"}}};
  j["requirements"] = req;
  j["provenance"] = Provenance();
  return j;
}

}  // namespace tricert::reports
