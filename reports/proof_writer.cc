#include "reports/proof_writer.h"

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
      {"boxes", boxes},
      {"provenance", Provenance()}};
}

}  // namespace tricert::reports
