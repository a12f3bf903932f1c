#include "reports/certificate_writer.h"

#include <cmath>
#include <cstdio>

#include "common/validate.h"
#include "model/control_plant.h"
#include "reports/run_writer.h"
#include "reports/verdict.h"

namespace tricert::reports {

using json = nlohmann::ordered_json;

namespace {

json Num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json ChannelEvidence(const verify::ChannelCertificate& c, bool position_only) {
  json gains = json::array();
  for (const verify::LinearGain& g : c.linear_gains) {
    gains.push_back({{"output", g.output}, {"input", g.input}, {"gain_upper", Num(g.upper)},
                     {"gain_estimate", Num(g.estimate)}});
  }
  json ev = {{"channel", model::ChannelName(c.channel)},
             {"unit", model::ChannelUnit(c.channel)},
             {"kb", c.kb},
             {"gains", {{"c_a", c.gains.c_a}, {"c_b", c.gains.c_b}, {"l", c.gains.l}, {"tau_s", c.gains.tau_s}}},
             {"model_damping", c.a},
             {"e1_bound", Num(c.e1_bound)},
             {"e1_bound_over_kb", Num(c.e1_bound / c.kb)},
             {"sector_delta", Num(c.delta)},
             {"v_bound", Num(c.v_bound)},
             {"exogenous",
              {{"d_dot_bound", c.xi}, {"d_bound", c.d_max}, {"ref_rate_bound", c.ref_rate},
               {"ref_accel_bound", c.ref_accel}, {"measurement_noise_bound", c.measurement_noise}}},
             {"input_error_bound", Num(c.input_error)},
             {"input_noise_bound", Num(c.input_noise)},
             {"initial_state", c.x0},
             {"contraction_rate_per_s", c.mu},
             {"bounded_in", c.part},
             {"linear_gains", gains}};
  if (c.part != "channel") {
    ev["rho1_bound"] = Num(c.rho1);
    ev["rho2_bound"] = Num(c.rho2);
  }
  if (c.channel < 3 && !position_only) ev["v_rate_bound"] = Num(c.v_rate_bound);
  if (c.channel >= 3) {
    ev["attitude_error_bound"] = Num(c.attitude_error_bound);
    ev["rate_bound"] = Num(c.rate_bound);
  }
  return ev;
}

json CascadeEvidence(const verify::CascadeCertificate& c) {
  json hyp = json::array();
  for (const verify::Hypothesis& h : c.hypotheses) {
    hyp.push_back({{"name", h.name}, {"assumed", Num(h.assumed)}, {"bound", Num(h.bound)}});
  }
  json loops = json::array();
  for (const verify::LoopGain& l : c.loops) loops.push_back({{"loop", l.loop}, {"gain", Num(l.gain)}});
  json methods = json::array();
  for (const verify::CertifyMethod& m : c.methods) {
    json ml = json::array();
    for (const verify::LoopGain& l : m.loops) ml.push_back({{"loop", l.loop}, {"gain", Num(l.gain)}});
    methods.push_back({{"name", m.name}, {"closed", m.closed}, {"iterations", m.iterations}, {"why", m.why},
                       {"spectral_radius", Num(m.spectral_radius)}, {"loop_gains", ml}});
  }
  json ev = {{"closed", c.closed},
             {"method", c.method},
             {"methods", methods},
             {"iterations", c.iterations},
             {"why", c.why},
             {"plant", c.position_only ? "position_only" : "cascade"},
             {"spectral_radius", Num(c.spectral_radius)},
             {"loop_gains", loops},
             {"hypotheses", hyp},
             {"assumptions", c.assumptions},
             {"not_covered", c.not_covered},
             {"noise_sigmas", c.noise_sigmas},
             {"seconds", c.seconds}};
  if (!c.position_only) {
    ev["coupling"] = {{"phi_d_bound_rad", Num(c.phi_d_bound)},       {"theta_d_bound_rad", Num(c.theta_d_bound)},
                      {"phi_d_rate_bound_rad_s", Num(c.phi_d_rate_bound)}, {"theta_d_rate_bound_rad_s", Num(c.theta_d_rate_bound)},
                      {"u1_min_N", Num(c.u1_min_N)},                 {"u1_max_N", Num(c.u1_max_N)},
                      {"tilt_cos_min", Num(c.tilt_cos_min)}};
  } else {
    ev["coupling"] = {{"u1_min_N", Num(c.u1_min_N)}, {"u1_max_N", Num(c.u1_max_N)},
                      {"phi_d_bound_rad", Num(c.phi_d_bound)}, {"theta_d_bound_rad", Num(c.theta_d_bound)}};
  }
  return ev;
}

}  // namespace

json CertificateJson(const sim::Scenario& s, const verify::CascadeCertificate& c) {
  json req = json::array();
  for (const verify::Requirement& q : c.requirements) {
    json ev;
    if (q.channel >= 0) {
      for (const verify::ChannelCertificate& ch : c.channels) {
        if (ch.channel == q.channel) ev = ChannelEvidence(ch, c.position_only);
      }
    } else {
      ev = CascadeEvidence(c);
    }
    req.push_back(RequirementEntryJson(q, std::move(ev)));
  }
  json j;
  j["schema"] = kVerdictSchema;
  j["verdict"] = verify::VerdictName(verify::Decide(c.requirements));
  j["run"] = {{"command", "certify"}, {"scenario", s.name}, {"file", s.file.string()}, {"hash", ScenarioHash(s)},
              {"gains", c.gains}, {"mode", "continuous"}, {"seed", s.seed}, {"wall_time_s", c.seconds},
              {"evidence_files", {"certificate.json"}}};
  j["requirements"] = req;
  j["provenance"] = Provenance();
  return j;
}

std::string CertificateText(const verify::CascadeCertificate& c) {
  std::string out = "certify " + c.scenario + " (gains " + c.gains + ")\n";
  for (const verify::Requirement& q : c.requirements) {
    char line[64];
    std::snprintf(line, sizeof line, "  %-16s %-12s ", q.id.c_str(), verify::VerdictName(q.verdict));
    out += line + q.summary + "\n";
  }
  return out;
}

}  // namespace tricert::reports
