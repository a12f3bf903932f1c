#include "reports/numerics_writer.h"

#include <cmath>
#include <cstdio>

#include "common/validate.h"
#include "controller/status.h"

namespace tricert::reports {

namespace {

using json = nlohmann::ordered_json;
using firmware::NumericsReport;

json J(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
json J(const std::optional<double>& v) { return v ? J(*v) : json(nullptr); }

std::string C(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}
std::string C(const std::optional<double>& v) { return v ? C(*v) : ""; }
/// A CSV text field, quoted.
std::string Q(const std::string& s) {
  std::string r = "\"";
  for (char c : s) r += c == '"' ? std::string("\"\"") : std::string(1, c);
  return r + "\"";
}
std::string M(double v) { return std::isfinite(v) ? FormatMeasured(v, 4) : (std::isnan(v) ? "nan" : "inf"); }

json InputJson(firmware::StepInput<double> in) {
  json j = json::object();
  firmware::VisitInput(in, [&](const char* n, double& v) { j[n] = J(v); });
  return j;
}

json SetJson(const firmware::SetErrors& s) {
  json outs = json::array();
  for (const auto& o : s.outputs) {
    outs.push_back({{"output", o.output},
                    {"count", o.count},
                    {"nonfinite", o.nonfinite},
                    {"max_ulps", J(o.max_ulps)},
                    {"p50_ulps", J(o.p50_ulps)},
                    {"p99_ulps", J(o.p99_ulps)},
                    {"max_rel", J(o.max_rel)},
                    {"p99_rel", J(o.p99_rel)},
                    {"max_reference_ulps", J(o.max_reference_ulps)},
                    {"worst_index", o.worst}});
  }
  json groups = json::object();
  for (int g = 0; g < firmware::kNumGroups; ++g) {
    groups[firmware::GroupName(static_cast<firmware::OutputGroup>(g))] = J(s.group_max_ulps[static_cast<std::size_t>(g)]);
  }
  return {{"source", s.source},
          {"inputs", s.inputs},
          {"status_mismatch", s.status_mismatch},
          {"allocation_status_mismatch", s.allocation_status_mismatch},
          {"group_max_ulps", groups},
          {"outputs", outs}};
}

json WorstJson(const firmware::WorstInput& w) {
  return {{"group", firmware::GroupName(w.group)},
          {"source", w.source},
          {"controller", w.input.controller},
          {"regime", firmware::RegimeName(w.input.regime)},
          {"channel", w.input.channel},
          {"output", w.output},
          {"ulps", J(w.ulps)},
          {"rel", J(w.rel)},
          {"value", J(w.value)},
          {"truth", J(w.truth)},
          {"input", InputJson(w.input.input)}};
}

}  // namespace

json NumericsJson(const NumericsReport& r) {
  json types = json::array();
  for (const auto& t : r.types) {
    json worst = json::array(), search = json::array(), barrier = json::array(), hazards = json::array(),
         nan = json::array(), closed = json::array();
    for (const auto& w : t.worst) worst.push_back(WorstJson(w));
    for (const auto& s : t.search) {
      search.push_back({{"group", firmware::GroupName(s.group)},
                        {"objective", "ulps at max(|MPFR|, 1e-3 x the output's full scale)"},
                        {"best_sampled", J(s.best_sampled)},
                        {"found", J(s.found)},
                        {"evaluations", s.evaluations},
                        {"worst", WorstJson(s.worst)}});
    }
    for (const auto& b : t.barrier) {
      barrier.push_back({{"channel", b.name},
                         {"kb", b.kb},
                         {"clamp_fraction", b.clamp_fraction},
                         {"inf_ratio", J(b.inf_ratio)},
                         {"lost_ratio", J(b.lost_ratio)},
                         {"percent_ratio", J(b.percent_ratio)},
                         {"closest_ratio", J(b.closest_ratio)},
                         {"rel_at_closest", J(b.rel_at_closest)},
                         {"barrier_at_closest", J(b.barrier_at_closest)},
                         {"rel_at_clamp", J(b.rel_at_clamp)},
                         {"ulps_at_clamp", J(b.ulps_at_clamp)}});
    }
    for (const auto& h : t.hazards) {
      hazards.push_back({{"id", h.id},
                         {"region", h.region},
                         {"threshold", J(h.threshold)},
                         {"threshold_unit", h.threshold_unit},
                         {"max_ulps", J(h.max_ulps)},
                         {"nonfinite", h.nonfinite},
                         {"finding", h.finding},
                         {"action", h.action}});
    }
    for (const auto& c : t.nan_cases) {
      nan.push_back({{"field", c.field},
                     {"value", c.infinity ? "inf" : "nan"},
                     {"nonfinite_outputs", c.nonfinite_outputs},
                     {"status", c.status},
                     {"allocation_status", c.allocation_status},
                     {"flagged", c.flagged}});
    }
    for (const auto& f : t.closed_loop) {
      json md = json::array(), mt = json::array();
      for (int i = 0; i < f.num_channels; ++i) {
        md.push_back(J(f.margin_double[static_cast<std::size_t>(i)]));
        mt.push_back(J(f.margin_t[static_cast<std::size_t>(i)]));
      }
      closed.push_back({{"scenario", f.scenario},
                        {"controller", f.controller},
                        {"arithmetic", f.arithmetic},
                        {"samples_compared", f.samples_compared},
                        {"max_position_diff_m", J(f.max_position_diff_m)},
                        {"max_attitude_diff_rad", J(f.max_attitude_diff_rad)},
                        {"margin_double", md},
                        {"margin", mt},
                        {"max_margin_lost", J(f.max_margin_lost)},
                        {"verdict_double", verify::VerdictName(f.verdict_double)},
                        {"verdict", verify::VerdictName(f.verdict_t)},
                        {"barrier_verdict_double", verify::VerdictName(f.barrier_double)},
                        {"barrier_verdict", verify::VerdictName(f.barrier_t)},
                        {"verdict_changed", f.verdict_changed}});
    }
    json edges = json::array();
    for (int b = 0; b < firmware::kHistogramBins; ++b) edges.push_back(J(firmware::HistogramUpperEdge(b)));
    json hist = json::object();
    for (const auto* s : {&t.recorded, &t.sampled}) {
      json per = json::object();
      for (const auto& o : s->outputs) per[o.output] = o.histogram;
      hist[s->source.empty() ? "none" : s->source] = per;
    }
    types.push_back({{"type", t.type},
                     {"events", {{"overflow", t.events.overflow}, {"division_by_zero", t.events.division_by_zero},
                                 {"domain", t.events.domain}}},
                     {"recorded", SetJson(t.recorded)},
                     {"sampled", SetJson(t.sampled)},
                     {"histogram_upper_edges_ulps", edges},
                     {"histograms", hist},
                     {"worst_inputs", worst},
                     {"search", search},
                     {"barrier", barrier},
                     {"hazards", hazards},
                     {"nan_cases", nan},
                     {"closed_loop", closed}});
  }
  return {{"schema", "tricert.numerics/" + std::to_string(firmware::kNumericsSchemaVersion)},
          {"scenario", r.scenario},
          {"file", r.file},
          {"samples", r.options.samples},
          {"seed", r.options.seed},
          {"search_starts", r.options.search_starts},
          {"search_evaluations", r.options.search_evaluations},
          {"input_rounding", "each input rounded to the analysed type; MPFR and double get that rounded value"},
          {"controllers", r.controllers},
          {"open_loop_skipped", r.open_loop_skipped},
          {"recorded_inputs", r.recorded_inputs},
          {"types", types}};
}

std::string NumericsMarkdown(const NumericsReport& r) {
  std::string s = "# tricert numerics: " + r.scenario + " (" + r.file + ")\n\n";
  s += "Inputs: " + std::to_string(r.recorded_inputs) + " recorded (sampled-mode flights of every controller), " +
       std::to_string(r.options.samples) + " sampled over the envelope (seed " + std::to_string(r.options.seed) +
       "). Each input is rounded to the analysed type; MPFR (50 digits) and double get that rounded value, so the "
       "errors are the arithmetic's alone.\n";
  if (!r.open_loop_skipped.empty()) s += "\nOpen loop skipped: " + r.open_loop_skipped + ".\n";
  for (const auto& t : r.types) {
    s += "\n## " + t.type + "\n";
    if (r.open_loop_skipped.empty()) {
      s += "\n| group | recorded max ulps | sampled max ulps | search found (floored ulps) |\n|---|---|---|---|\n";
      for (std::size_t k = 0; k < t.search.size(); ++k) {
        const auto g = static_cast<std::size_t>(t.search[k].group);
        s += "| " + std::string(firmware::GroupName(t.search[k].group)) + " | " + M(t.recorded.group_max_ulps[g]) + " | " +
             M(t.sampled.group_max_ulps[g]) + " | " + M(t.search[k].found) + " (from " + M(t.search[k].best_sampled) + ", " +
             t.search[k].worst.output + ") |\n";
      }
      s += "\n| output | recorded p50 / p99 / max ulps | max rel | sampled p50 / p99 / max ulps | max rel | non-finite |\n"
           "|---|---|---|---|---|---|\n";
      for (std::size_t o = 0; o < t.recorded.outputs.size(); ++o) {
        const auto& a = t.recorded.outputs[o];
        const auto& b = t.sampled.outputs[o];
        if (a.max_ulps == 0 && b.max_ulps == 0 && a.nonfinite == 0 && b.nonfinite == 0) continue;
        s += "| " + a.output + " | " + M(a.p50_ulps) + " / " + M(a.p99_ulps) + " / " + M(a.max_ulps) + " | " + M(a.max_rel) +
             " | " + M(b.p50_ulps) + " / " + M(b.p99_ulps) + " / " + M(b.max_ulps) + " | " + M(b.max_rel) + " | " +
             std::to_string(a.nonfinite + b.nonfinite) + " |\n";
      }
      s += "\nStatus words differing from MPFR's: " + std::to_string(t.recorded.status_mismatch) + " recorded, " +
           std::to_string(t.sampled.status_mismatch) + " sampled (a clamp decided the other way on a rounding).\n";
      s += "\nSaturation events over the whole analysis (" + t.type + "): " + std::to_string(t.events.overflow) +
           " overflows saturated, " + std::to_string(t.events.division_by_zero) + " divisions by zero, " +
           std::to_string(t.events.domain) + " domain errors (a NaN input converted to 0 counts here)" +
           (t.events.overflow + t.events.division_by_zero + t.events.domain == 0 ? std::string(" (an IEEE type has none: it overflows to inf)") : std::string()) + ".\n";
      s += "\n### Barrier term near kb (unclamped)\n\n| channel | kb | all precision lost from |e1|/kb | 1% error from | "
           "error at the clamp (fraction, ulps, rel) |\n|---|---|---|---|---|\n";
      for (const auto& b : t.barrier) {
        s += "| " + b.name + " | " + M(b.kb) + " | " + (b.lost_ratio ? FormatMeasured(*b.lost_ratio, 9) : std::string("never")) +
             " | " + (b.percent_ratio ? FormatMeasured(*b.percent_ratio, 9) : std::string("never")) + " | " + M(b.clamp_fraction) +
             ", " + M(b.ulps_at_clamp) + ", " + M(b.rel_at_clamp) + " |\n";
      }
      s += "\n### Hazards\n\n";
      for (const auto& h : t.hazards) {
        s += "- **" + h.id + "** (" + h.region + "): " + h.finding + ". Firmware: " + h.action + ".\n";
      }
    }
    if (!t.closed_loop.empty()) {
      s += "\n### Closed loop (" + t.type + " controller against double)\n\n| controller | max position diff [m] | max "
           "attitude diff [rad] | margin lost (max over channels) | verdict double -> " + t.type + " | barrier |\n"
           "|---|---|---|---|---|---|\n";
      for (const auto& f : t.closed_loop) {
        s += "| " + f.controller + " | " + M(f.max_position_diff_m) + " | " + M(f.max_attitude_diff_rad) + " | " +
             M(f.max_margin_lost) + " | " + verify::VerdictName(f.verdict_double) + " -> " + verify::VerdictName(f.verdict_t) +
             " | " + verify::VerdictName(f.barrier_double) + " -> " + verify::VerdictName(f.barrier_t) + " |\n";
      }
    }
  }
  return s;
}

std::string NumericsHistogramsCsv(const NumericsReport& r) {
  std::string s = "type,source,output,bin,upper_edge_ulps,count\n";
  for (const auto& t : r.types) {
    for (const auto* set : {&t.recorded, &t.sampled}) {
      for (const auto& o : set->outputs) {
        for (int b = 0; b < firmware::kHistogramBins; ++b) {
          s += t.type + "," + set->source + "," + o.output + "," + std::to_string(b) + "," + C(firmware::HistogramUpperEdge(b)) +
               "," + std::to_string(o.histogram[static_cast<std::size_t>(b)]) + "\n";
        }
      }
    }
  }
  return s;
}

std::string NumericsWorstInputsCsv(const NumericsReport& r) {
  std::string s = "type,group,source,controller,regime,channel,output,ulps,rel,value,truth";
  firmware::StepInput<double> names;
  firmware::VisitInput(names, [&](const char* n, double&) { s += std::string(",") + n; });
  s += "\n";
  auto row = [&](const std::string& type, const firmware::WorstInput& w) {
    s += type + "," + firmware::GroupName(w.group) + "," + w.source + "," + w.input.controller + "," +
         firmware::RegimeName(w.input.regime) + "," + std::to_string(w.input.channel) + "," + w.output + "," + C(w.ulps) + "," +
         C(w.rel) + "," + C(w.value) + "," + C(w.truth);
    firmware::StepInput<double> in = w.input.input;
    firmware::VisitInput(in, [&](const char*, double& v) { s += "," + C(v); });
    s += "\n";
  };
  for (const auto& t : r.types) {
    for (const auto& w : t.worst) row(t.type, w);
    for (const auto& x : t.search) row(t.type, x.worst);
  }
  return s;
}

std::string NumericsHazardsCsv(const NumericsReport& r) {
  std::string s = "type,hazard,channel,region,threshold,threshold_unit,max_ulps,nonfinite,finding,action\n";
  for (const auto& t : r.types) {
    for (const auto& b : t.barrier) {
      s += t.type + ",barrier_channel," + b.name + "," + Q("|e1|/kb in [0.9, 1), unclamped") + "," + C(b.lost_ratio) +
           ",|e1|/kb," + C(b.ulps_at_clamp) + ",0," +
           Q("kb " + M(b.kb) + "; 1% error from " + C(b.percent_ratio) + "; closest " + C(b.closest_ratio) + " rel " +
             C(b.rel_at_closest) + "; at the clamp " + M(b.clamp_fraction) + " kb: rel " + C(b.rel_at_clamp)) +
           "," + Q("keep the clamp") + "\n";
    }
    for (const auto& h : t.hazards) {
      s += t.type + "," + h.id + ",," + Q(h.region) + "," + C(h.threshold) + "," + h.threshold_unit + "," + C(h.max_ulps) + "," +
           std::to_string(h.nonfinite) + "," + Q(h.finding) + "," + Q(h.action) + "\n";
    }
    for (const auto& c : t.nan_cases) {
      std::string outs;
      for (const auto& o : c.nonfinite_outputs) outs += (outs.empty() ? "" : " ") + o;
      s += t.type + ",nan_injection," + c.field + "," + Q(std::string(c.infinity ? "+inf" : "NaN") + " in " + c.field) + ",,," +
           ",," + std::to_string(c.nonfinite_outputs.size()) + "," +
           Q("status " + std::to_string(c.status) + ", allocation_status " + std::to_string(c.allocation_status) +
             (c.flagged ? ", flagged" : ", not flagged") + "; non-finite: " + outs) +
           "," + Q(c.flagged || c.nonfinite_outputs.empty() ? "" : "check the input with isfinite before the step") + "\n";
    }
  }
  return s;
}

std::string NumericsClosedLoopCsv(const NumericsReport& r) {
  std::string s = "type,scenario,controller,samples_compared,max_position_diff_m,max_attitude_diff_rad";
  for (const char* ch : {"altitude", "x", "y", "roll", "pitch", "yaw"}) s += std::string(",margin_double_") + ch + ",margin_" + ch;
  s += ",max_margin_lost,verdict_double,verdict,barrier_verdict_double,barrier_verdict,verdict_changed\n";
  for (const auto& t : r.types) {
    for (const auto& f : t.closed_loop) {
      s += t.type + "," + f.scenario + "," + f.controller + "," + std::to_string(f.samples_compared) + "," +
           C(f.max_position_diff_m) + "," + C(f.max_attitude_diff_rad);
      for (int i = 0; i < 6; ++i) {
        const bool on = i < f.num_channels;
        s += "," + (on ? C(f.margin_double[static_cast<std::size_t>(i)]) : std::string()) + "," +
             (on ? C(f.margin_t[static_cast<std::size_t>(i)]) : std::string());
      }
      s += "," + C(f.max_margin_lost) + "," + verify::VerdictName(f.verdict_double) + "," + verify::VerdictName(f.verdict_t) + "," +
           verify::VerdictName(f.barrier_double) + "," + verify::VerdictName(f.barrier_t) + "," +
           (f.verdict_changed ? "true" : "false") + "\n";
    }
  }
  return s;
}

nlohmann::ordered_json ArithmeticCertificateJson(const firmware::ArithmeticCertificate& c) {
  const auto& e = c.errors;
  const auto bound = [](const std::optional<double>& b) { return b ? nlohmann::ordered_json(*b) : nlohmann::ordered_json(nullptr); };
  nlohmann::ordered_json lo = nlohmann::ordered_json::object(), hi = nlohmann::ordered_json::object();
  firmware::StepInput<double> blo = e.box_lo, bhi = e.box_hi;
  firmware::VisitInput(blo, [&](const char* n, double& v) { lo[n] = v; });
  firmware::VisitInput(bhi, [&](const char* n, double& v) { hi[n] = v; });
  return {{"schema", "tricert.arithmetic_certificate/1"},
          {"scenario", c.scenario},
          {"channel", c.channel},
          {"gains", c.gains},
          {"arithmetic", sim::ArithmeticName(e.arithmetic)},
          {"errors", {{"rigorous", e.rigorous},
                      {"method", e.rigorous ? "float32 error enclosure over the box (firmware/float32_bound.h)"
                                            : "sampled: 20000 uniform points of the box against MPFR (an estimate, not a bound)"},
                      {"input_error", e.input_error},
                      {"xi_extra", e.xi_extra},
                      {"r_d_extra", e.r_d_extra},
                      {"undecided_fraction", e.undecided_fraction},
                      {"hazards", e.hazards},
                      {"evaluations", e.evaluations}}},
          {"box", {{"lo", lo}, {"hi", hi}}},
          {"exact", {{"xi", c.exact.problem.xi}, {"r_d", c.exact.problem.r_d}, {"input_error", c.exact.problem.input_error},
                     {"verdict", verify::VerdictName(c.exact.verdict)}, {"e1_bound", bound(c.exact_bound)}}},
          {"firmware", {{"xi", c.firmware.problem.xi}, {"r_d", c.firmware.problem.r_d},
                        {"input_error", c.firmware.problem.input_error}, {"verdict", verify::VerdictName(c.firmware.verdict)},
                        {"invariant_set_in_box", c.firmware_in_box}, {"e1_bound", bound(c.firmware_bound)}}},
          {"bound_moved", c.exact_bound && c.firmware_bound ? nlohmann::ordered_json(*c.firmware_bound - *c.exact_bound)
                                                            : nlohmann::ordered_json(nullptr)}};
}

std::string ArithmeticCertificateText(const firmware::ArithmeticCertificate& c) {
  const auto& e = c.errors;
  const double kb = c.exact.problem.kb;
  const auto b = [kb](const std::optional<double>& v) {
    return v ? FormatMeasured(*v, 4) + " rad (" + FormatMeasured(*v / kb, 4) + " kb)" : std::string("not certified");
  };
  std::string o = "\n" + c.scenario + "  " + c.channel + "  gains " + c.gains + " in " + sim::ArithmeticName(e.arithmetic) +
                  " (" + (e.rigorous ? "rigorous enclosure" : "sampled estimate, not a bound") + ", " +
                  std::to_string(e.evaluations) + " evaluations over the channel's operating box):\n";
  o += "  input error nu = " + FormatMeasured(e.input_error, 3) + " rad/s^2, xi + " + FormatMeasured(e.xi_extra, 3) +
       ", r_d + " + FormatMeasured(e.r_d_extra, 3) + " rad/s^3";
  if (e.rigorous) o += ", undecided share of the box " + FormatMeasured(e.undecided_fraction, 3) + ", hazards " + std::to_string(e.hazards);
  o += "\n  certified |e1| bound: real arithmetic " + b(c.exact_bound) + "; firmware arithmetic " + b(c.firmware_bound);
  if (c.exact_bound && c.firmware_bound) o += "; moved by " + FormatMeasured(*c.firmware_bound - *c.exact_bound, 3) + " rad";
  if (!c.firmware_in_box) o += " (the firmware's invariant set leaves the box its errors were bounded over)";
  return o + "\n";
}

}  // namespace tricert::reports
