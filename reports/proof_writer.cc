#include "reports/proof_writer.h"

#include <algorithm>
#include <cmath>

#include "reports/run_writer.h"

namespace tricert::reports {

using json = nlohmann::ordered_json;

namespace {

const char* StatusName(verify::BoxStatus b) {
  return b == verify::BoxStatus::kProved ? "proved" : b == verify::BoxStatus::kRefuted ? "refuted" : "inconclusive";
}

json Finite(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json CertificateJson(const verify::InvariantCertificate& c) {
  return {{"certified", c.certified}, {"proved", c.proved}, {"contained", c.contained},
          {"v0", Finite(c.v0)}, {"level", Finite(c.level)}, {"e1_extent", Finite(c.e1_extent)},
          {"other_extent", Finite(c.other_extent)}, {"e1_bound", c.certified ? Finite(c.e1_bound) : json(nullptr)},
          {"e1_bound_log_paper", Finite(c.e1_bound_log_paper)}, {"why", c.why}};
}

const char* OutcomeName(verify::StepOutcome o) {
  switch (o) {
    case verify::StepOutcome::kProved: return "proved";
    case verify::StepOutcome::kRefuted: return "refuted";
    case verify::StepOutcome::kStoppedAtBudget: return "stopped_at_budget";
    default: return "inconclusive";
  }
}

/// A search: its closing value, the bracket still open, the nearest refuted value and every
/// step with its box budget (the early-stop rule of verify/interval_proof.h).
json SearchJson(const verify::ProofSearch& s) {
  json steps = json::array();
  for (const auto& st : s.steps) {
    steps.push_back({{"value", st.value}, {"budget", st.budget}, {"enclosures", st.evaluated},
                     {"outcome", OutcomeName(st.outcome)}, {"seconds", st.seconds}});
  }
  return {{"closing", s.any_proved ? json(s.value) : json(nullptr)},
          {"open", s.any_proved ? json::array({s.open_lo, s.open_hi}) : json(nullptr)},
          {"refuted_at", s.refuted ? json(*s.refuted) : json(nullptr)},
          {"steps", steps}};
}

/// One response bound of verify/peak_gain.h.
json ResponseJson(const verify::ResponseBound& r) {
  return {{"certified", r.certified}, {"l1_upper", Finite(r.l1_upper)}, {"l1_estimate", Finite(r.l1_estimate)},
          {"sup_upper", Finite(r.sup_upper)}, {"sup_estimate", Finite(r.sup_estimate)}, {"tail", Finite(r.tail)},
          {"final_error", Finite(r.final_error)}, {"t_final_s", r.t_final}, {"dt_s", r.dt}, {"steps", r.steps},
          {"sign_change_steps", r.sign_change_steps}, {"why", r.why}};
}

json OutputJson(const verify::OutputPeakBound& o, const verify::PeakGainBound& b) {
  json inputs = json::array();
  const double bounds[3] = {b.xi, b.r_d, b.input_error};
  for (std::size_t i = 0; i < o.inputs.size(); ++i) {
    json r = ResponseJson(o.inputs[i]);
    r["input"] = verify::kChannelInputNames[i];
    r["input_bound"] = i == 2 ? json("input_error + delta(E)") : json(bounds[i]);
    inputs.push_back(r);
  }
  return {{"output", o.output}, {"bound", b.certified ? Finite(o.bound) : json(nullptr)},
          {"sup_z0", Finite(o.initial.sup_upper)}, {"initial", ResponseJson(o.initial)}, {"inputs", inputs}};
}

/// The smallest certified invariant-set bound of the three certificates (null if none).
json BestInvariantBound(const verify::ChannelProof& c) {
  double best = HUGE_VAL;
  for (const verify::InvariantCertificate* k : {&c.at_rho_m, &c.at_smallest_m, &c.at_largest_rho}) {
    if (k->certified) best = std::min(best, k->e1_bound);
  }
  return Finite(best);
}

json TightJson(const verify::ChannelProof& c) {
  const verify::PeakGainBound& b = c.tight;
  const json invariant = BestInvariantBound(c);
  return {{"method", "peak gain (issue 16): |e1| <= sup|z0| + g_d xi + g_r r_d + g_e2 (input_error + delta(E)), g_i the "
                     "rigorous L1 norms of the linear part's impulse responses (P-norm contraction verified by interval "
                     "Cholesky), delta(E) = E tan(pi E^2 / (2 kb^2))^2 the sector bound of the barrier term; needs A "
                     "Hurwitz, not rho > 0"},
          {"certified", b.certified},
          {"why", b.why},
          {"e1_bound", b.certified ? Finite(b.e1_bound) : json(nullptr)},
          {"e1_bound_over_kb", b.certified ? Finite(b.e1_bound / b.kb) : json(nullptr)},
          {"e1_fixed_point", b.certified ? Finite(b.e1_fixed_point) : json(nullptr)},
          {"linear_bound", Finite(b.linear_bound)},
          {"delta", b.certified ? Finite(b.delta) : json(nullptr)},
          {"iterations", b.iterations},
          {"e2_bound", b.certified ? Finite(b.e2_bound) : json(nullptr)},
          {"x0", {{"e1", b.x0[0]}, {"e2", b.x0[1]}, {"dtilde", b.x0[2]}, {"ef", b.x0[3]}}},
          {"e1", OutputJson(b.e1, b)},
          {"e2", OutputJson(b.e2, b)},
          {"contraction", {{"verified", b.contraction.verified}, {"mu", b.contraction.mu},
                           {"lambda_min_lower", b.contraction.lambda_min_lower},
                           {"lambda_max_upper", b.contraction.lambda_max_upper}, {"why", b.contraction.why}}},
          {"t_final_s", b.t_final},
          {"dt_s", b.dt},
          {"seconds", b.seconds},
          {"invariant_set_e1_bound", invariant},
          {"invariant_over_tight", b.certified && invariant.is_number() ? Finite(invariant.get<double>() / b.e1_bound)
                                                                         : json(nullptr)}};
}

json AttackJson(const verify::ChannelProof& c) {
  if (!c.attack) return nullptr;
  const verify::ChannelAttack& a = *c.attack;
  json families = json::array();
  for (const auto& f : a.families) {
    families.push_back({{"family", f.family}, {"input", f.input}, {"max_abs_e1", f.max_abs_e1}, {"t_at_max_s", f.t_at_max},
                        {"max_abs_e2", f.max_abs_e2}, {"runs", f.runs}, {"crossed_barrier", f.crossed_barrier},
                        {"switch_times_s", f.switch_times}});
  }
  return {{"dynamics", "the exact nonlinear error dynamics of doc 01 s5, fixed-step RK4 stepping onto every switching time"},
          {"families", families},
          {"worst_family", a.families.empty() ? json(nullptr) : json(a.families[a.worst].family)},
          {"max_abs_e1", a.max_abs_e1},
          {"linear_peak_estimate", a.linear_peak_estimate},
          {"horizon_s", a.horizon_s},
          {"step_s", a.step_s},
          {"peak_omega_rad_s", a.peak_omega_rad_s},
          {"seconds", a.seconds},
          {"certified_over_attacked", c.tight.certified && a.max_abs_e1 > 0 ? Finite(c.tight.e1_bound / a.max_abs_e1)
                                                                             : json(nullptr)}};
}

}  // namespace

json ProofJson(const verify::ChannelProof& c) {
  const verify::DecayProblem& p = c.problem;
  const verify::ProofResult& r = c.proof;
  json boxes = json::array();
  for (const auto& b : r.boxes) {
    boxes.push_back({{"lo", b.box.lo}, {"hi", b.box.hi}, {"depth", b.box.depth}, {"status", StatusName(b.status)},
                     {"upper", Finite(b.upper)}});
  }
  const char* verdict = c.verdict == verify::Verdict::kPass   ? "proved"
                        : c.verdict == verify::Verdict::kFail ? "refuted"
                                                              : "inconclusive";
  return {
      {"schema", "tricert.prove/1"},
      {"scenario", c.scenario},
      {"channel", c.channel},
      {"gains", c.gains},
      {"verdict", verdict},
      {"inequality", "V' + rho V - M <= 0 with the exact closed-loop V' (doc 01 s5), |d'| <= xi, |alpha''| <= r_d, |v_applied - v| <= input_error"},
      {"problem", {{"c_a", p.gains.c_a}, {"c_b", p.gains.c_b}, {"l", p.gains.l}, {"tau_s", p.gains.tau_s},
                   {"kb", p.kb}, {"e1_max", p.kb * (1 - p.eps)}, {"e2_max", p.e2_max}, {"dtilde_max", p.dtilde_max},
                   {"ef_max", p.ef_max}, {"xi", p.xi}, {"r_d", p.r_d}, {"input_error", p.input_error}, {"rho", p.rho}, {"m", p.m},
                   {"paper_rho", c.analysis.rho}, {"paper_rho_binding", c.analysis.binding}}},
      {"result", {{"proved_boxes", r.proved}, {"refuted_boxes", r.refuted}, {"inconclusive_boxes", r.inconclusive},
                  {"enclosures", r.evaluated}, {"seconds", r.seconds}, {"boxes_per_second", r.boxes_per_second}}},
      {"counterexample", r.counterexample ? json{{"e1", r.counterexample->point[0]},
                                                 {"e2", r.counterexample->point[1]},
                                                 {"dtilde", r.counterexample->point[2]},
                                                 {"ef", r.counterexample->point[3]},
                                                 {"value", r.counterexample->value},
                                                 {"rigorous_lower", r.counterexample->interval_lower}}
                                          : json(nullptr)},
      {"largest_closing_rho", c.rho_search.any_proved ? json(c.rho_search.value) : json(nullptr)},
      {"smallest_closing_m", c.m_search.any_proved ? json(c.m_search.value) : json(nullptr)},
      {"rho_search", SearchJson(c.rho_search)},
      {"m_search", SearchJson(c.m_search)},
      {"certificate",
       {{"at_rho_m", CertificateJson(c.at_rho_m)},
        {"at_smallest_m", CertificateJson(c.at_smallest_m)},
        {"at_largest_rho", c.rho_search.any_proved ? CertificateJson(c.at_largest_rho) : json(nullptr)},
        {"assumptions", "the control-oriented closed loop of doc 01 s5, continuous-time law, the law's input applied within "
                        "input_error of what it commands (no saturation; in the cascade, the attitude at its reference), "
                        "|d'(t)| <= xi and |alpha''(t)| <= r_d for all t, V(0) of the scenario's initial state"},
        {"flight", {{"gains", c.gains}, {"mode", "continuous"}, {"v0", Finite(c.flight.v0)},
                    {"xi_observed", c.assumptions.xi_observed}, {"r_d_observed", c.assumptions.r_d_observed},
                    {"input_mismatch_assumed", c.assumptions.input_mismatch_assumed},
                    {"input_mismatch_observed", c.assumptions.input_mismatch_observed},
                    {"assumptions_held", c.assumptions.held}}}}},
      {"tight_bound", TightJson(c)},
      {"attack", AttackJson(c)},
      {"boxes", boxes},
      {"provenance", Provenance()}};
}

}  // namespace tricert::reports
