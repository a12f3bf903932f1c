#include "reports/tune_writer.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "common/validate.h"
#include "model/control_plant.h"
#include "reports/gnuplot.h"
#include "reports/plots.h"
#include "reports/version.h"

namespace tricert::reports {

namespace {

using json = nlohmann::ordered_json;

std::string Fmt(const char* format, ...) {
  char buf[1024];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buf, sizeof buf, format, args);
  va_end(args);
  return buf;
}

/// JSON has no infinity: a non-finite number is null.
json Num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json GainsJson(const controller::ChannelGains& g) {
  return {{"c_a", g.c_a}, {"c_b", g.c_b}, {"l", g.l}, {"tau_s", g.tau_s}};
}

/// One inline TOML table of the four gains, each in its shortest round-trip form.
std::string GainsInline(const controller::ChannelGains& g) {
  return "{ c_a = " + FormatNumber(g.c_a) + ", c_b = " + FormatNumber(g.c_b) + ", l = " + FormatNumber(g.l) +
         ", tau_s = " + FormatNumber(g.tau_s) + " }";
}

bool Same(const controller::ChannelGains& a, const controller::ChannelGains& b) {
  return a.c_a == b.c_a && a.c_b == b.c_b && a.l == b.l && a.tau_s == b.tau_s;
}

json EvaluationJson(const optimize::TuneEvaluation& e) {
  json pen = json::object();
  for (const auto& [name, v] : e.penalties) pen[name] = Num(v);
  json att = nullptr;
  if (e.attain_time_outside_s) {
    att = {{"time_outside_s", *e.attain_time_outside_s}, {"worst_margin_Nm", Num(e.attain_worst_margin_Nm.value_or(0.0))}};
  }
  json cert = nullptr;
  if (e.certificate) {
    const auto& c = *e.certificate;
    cert = {{"v0", Num(c.v0)},           {"m", c.m},
            {"level", Num(c.level)},     {"e1_extent", Num(c.e1_extent)},
            {"other_extent", Num(c.other_extent)}, {"contained", c.contained},
            {"proof_run", c.proof_run},  {"proved", c.proved},
            {"boxes", c.boxes},          {"certified", c.certified()}};
  }
  return {{"gains", GainsJson(e.gains)},
          {"objective", Num(e.objective)},
          {"flight_cost", Num(e.flight_cost)},
          {"penalties", pen},
          {"flown", e.flown},
          {"itae", Num(e.itae)},
          {"effort", Num(e.effort)},
          {"itae_ratio", Num(e.itae_ratio)},
          {"effort_ratio", Num(e.effort_ratio)},
          {"max_abs_error", Num(e.max_abs_error)},
          {"max_barrier_ratio", Num(e.max_barrier_ratio)},
          {"worst_barrier_ratio", Num(e.worst_barrier_ratio)},
          {"worst_barrier_channel", e.worst_barrier_channel},
          {"first_violation_s", e.first_violation_s ? json(*e.first_violation_s) : json(nullptr)},
          {"saturated_s", e.saturated_s},
          {"integration_ok", e.integration_ok},
          {"t_end_s", e.t_end},
          {"rho", e.analysis.rho},
          {"rho_binding", e.analysis.binding},
          {"v0", Num(e.v0)},
          {"attainability", att},
          {"certificate", cert}};
}

std::string Unit(int ch) { return ch < model::kRoll ? "m" : "rad"; }
std::string EffortUnit(int ch) { return ch < model::kRoll ? "m^2/s^3" : "N^2 m^2 s"; }

/// A number for the tables: 5 significant digits ("-" when not finite).
std::string Cell(double v) { return std::isfinite(v) ? FormatMeasured(v, 5) : std::string("-"); }

std::string PenaltyNames(const optimize::TuneEvaluation& e) {
  std::string s;
  for (const auto& p : e.penalties) s += (s.empty() ? "" : ", ") + p.first;
  return s;
}

}  // namespace

std::string TunedGainsToml(const sim::Scenario& s, const optimize::TuneResult& r, const TuneProvenance& p) {
  std::string o;
  o += "# Gains tuned by `tricert tune` (issue 15; optimize/tuning.h, the objective of doc 03).\n";
  o += "# Load them with [scenario] gain_files = [\"gains.toml\"] (a path relative to the scenario\n";
  o += "# file; scenarios/README.md). Every number is in its shortest round-trip form.\n";
  o += "#\n# Reproduce: " + p.command + "\n";
  o += Fmt("# tricert %s (%s); scenario %s (%s), before = %s\n", kVersion, kGitRevision, s.name.c_str(),
           p.scenario_file.c_str(), r.before.name.c_str());
  if (!r.channels.empty()) {
    const auto& c0 = r.channels.front();
    o += Fmt("# %s, population %d, seed %llu, budget %lld evaluations per channel\n", r.algorithm.c_str(), c0.population,
             static_cast<unsigned long long>(c0.seed), static_cast<long long>(c0.budget));
  }
  o += Fmt("# objective J = ITAE/ITAE(base) + %s E/E(base) + penalties (P = %s)\n",
           FormatNumber(s.tune->effort_weight).c_str(), FormatNumber(s.tune->penalty).c_str());
  for (const auto& c : r.channels) {
    o += Fmt("# %-8s J %s -> %s (flight cost %s -> %s, ITAE %s -> %s %s s^2, rho %s -> %s) in %lld evaluations, %s\n",
             c.channel_name.c_str(), Cell(c.before_eval.objective).c_str(), Cell(c.after_eval.objective).c_str(),
             Cell(c.before_eval.flight_cost).c_str(), Cell(c.after_eval.flight_cost).c_str(),
             Cell(c.before_eval.itae).c_str(), Cell(c.after_eval.itae).c_str(), Unit(c.channel).c_str(),
             Cell(c.before_eval.analysis.rho).c_str(), Cell(c.after_eval.analysis.rho).c_str(),
             static_cast<long long>(c.search.evaluations), c.search.wall_s > 0 ? Fmt("%.1f s", c.search.wall_s).c_str() : "");
  }
  const auto& g = r.tuned;
  o += "\n[gains." + g.name + "]\n";
  // The group tables take the first channel of each group; a channel that differs from
  // its group gets a table of its own (complete, so nothing is left to the group).
  const int n = s.NumChannels();
  o += "position = " + GainsInline(g.channel[model::kAltitude]) + "\n";
  if (n > model::kRoll) o += "attitude = " + GainsInline(g.channel[model::kRoll]) + "\n";
  for (int i = 0; i < n; ++i) {
    const auto& group = g.channel[i < model::kRoll ? model::kAltitude : model::kRoll];
    if (!Same(g.channel[i], group)) o += std::string(model::ChannelName(i)) + " = " + GainsInline(g.channel[i]) + "\n";
  }
  return o;
}

json TuneJson(const sim::Scenario& s, const optimize::TuneResult& r, const TuneProvenance& p) {
  const sim::TuneConfig& tc = *s.tune;
  json channels = json::array();
  for (const auto& c : r.channels) {
    json box = json::object();
    box["c_a"] = {c.box.lo.c_a, c.box.hi.c_a};
    box["c_b"] = {c.box.lo.c_b, c.box.hi.c_b};
    box["l"] = {c.box.lo.l, c.box.hi.l};
    box["tau_s"] = {c.box.lo.tau_s, c.box.hi.tau_s};
    json history = json::array();
    for (double v : c.search.history) history.push_back(Num(v));
    json cert = nullptr;
    if (c.certificate) {
      const auto& k = *c.certificate;
      cert = {{"rho", k.problem.rho},
              {"m", k.problem.m},
              {"xi", k.problem.xi},
              {"r_d", k.problem.r_d},
              {"kb", k.problem.kb},
              {"proved", k.proof.Proved()},
              {"boxes", k.proof.evaluated},
              {"proof_s", k.proof.seconds},
              {"contained", k.certificate.contained},
              {"certified", k.certificate.certified},
              {"e1_bound", Num(k.certificate.certified ? k.certificate.e1_bound : k.certificate.e1_extent)},
              {"level", Num(k.certificate.level)},
              {"why", k.certificate.why}};
    }
    channels.push_back({{"channel", c.channel_name},
                        {"unit", Unit(c.channel)},
                        {"kb", s.kb[c.channel]},
                        {"box", box},
                        {"before", GainsJson(c.before)},
                        {"paper_table3", c.paper_eval ? GainsJson(c.paper_eval->gains) : json(nullptr)},
                        {"tuned", GainsJson(c.after_eval.gains)},
                        {"chosen", c.chosen},
                        {"normalisation", {{"itae_base", c.itae_base}, {"effort_base", c.effort_base},
                                           {"effort_unit", EffortUnit(c.channel)}}},
                        {"evaluation", {{"before", EvaluationJson(c.before_eval)},
                                        {"paper_table3", c.paper_eval ? EvaluationJson(*c.paper_eval) : json(nullptr)},
                                        {"tuned", EvaluationJson(c.after_eval)}}},
                        {"certificate", cert},
                        {"budget", c.budget},
                        {"evaluations", c.search.evaluations},
                        {"stop", std::string(optimize::StopReasonName(c.search.stop))},
                        {"search_wall_s", c.search.wall_s},
                        {"wall_s", c.wall_s},
                        {"history", history}});
  }
  json tuned = json::object();
  for (int i = 0; i < s.NumChannels(); ++i) tuned[model::ChannelName(i)] = GainsJson(r.tuned.channel[i]);
  json order = json::array();
  for (const auto& c : r.channels) order.push_back(c.channel_name);
  return {{"schema", "tricert.tune/1"},
          {"tool", {{"version", kVersion}, {"git_revision", kGitRevision}}},
          {"command", p.command},
          {"scenario", {{"name", s.name}, {"file", p.scenario_file}, {"plant", s.full_vehicle ? "full"
                                                                             : s.NumChannels() == 3 ? "position_only"
                                                                                                    : "cascade"}}},
          {"algorithm", r.algorithm},
          {"population", tc.population},
          {"seed", r.channels.empty() ? tc.seed : r.channels.front().seed},
          {"budget_per_channel", r.channels.empty() ? tc.budget : r.channels.front().budget},
          {"threads", p.threads},
          {"objective",
           {{"definition", "J = ITAE/ITAE(base) + w E/E(base); penalised: min(that, P) + sum of P (1 + severity) "
                           "(optimize/tuning.h)"},
            {"effort_weight", tc.effort_weight},
            {"penalty", tc.penalty},
            {"allowed_saturation_s", tc.allowed_saturation_s},
            {"attainability", tc.attainability},
            {"certificate", tc.certificate},
            {"certificate_xi", tc.certificate_xi},
            {"certificate_r_d", tc.certificate_r_d},
            {"certificate_max_boxes", tc.certificate_max_boxes}}},
          {"before", r.before.name},
          {"name", r.tuned.name},
          {"order", order},
          {"channels", channels},
          {"tuned_gains", tuned},
          {"files", {"gains.toml", "tune.json", "convergence.csv", "convergence.svg", "table3.md"}},
          {"wall_s", r.wall_s}};
}

std::string ConvergenceCsv(const optimize::TuneResult& r) {
  std::string o = "evaluation";
  std::size_t rows = 0;
  for (const auto& c : r.channels) {
    o += "," + c.channel_name;
    rows = std::max(rows, c.search.history.size());
  }
  o += "\n";
  for (std::size_t k = 0; k < rows; ++k) {
    o += std::to_string(k + 1);
    for (const auto& c : r.channels) {
      o += ",";
      if (k < c.search.history.size()) o += FormatNumber(c.search.history[k]);
    }
    o += "\n";
  }
  return o;
}

json ConvergencePlot(const optimize::TuneResult& r) {
  json series = json::array();
  for (const auto& c : r.channels) {
    json values = json::array();
    for (double v : c.search.history) values.push_back(Num(v));
    series.push_back({{"title", c.channel_name}, {"values", values}});
  }
  return {{"id", "convergence"},
          {"title", r.algorithm + " convergence: best objective per evaluation (penalised candidates score above the penalty)"},
          {"kind", "convergence"},
          {"file", "convergence.svg"},
          {"flights", json::array()},
          {"series", series}};
}

std::string Table3Markdown(const sim::Scenario& s, const optimize::TuneResult& r) {
  std::string o = "# " + s.name + ": gains before and after " + r.algorithm + " (the layout of the paper's Table 3)\n\n";
  o += "Objective J = ITAE/ITAE(base) + " + FormatNumber(s.tune->effort_weight) +
       " E/E(base) + penalties (optimize/tuning.h): the base flight scores " +
       FormatNumber(1.0 + s.tune->effort_weight) + "; a penalised candidate scores above the penalty P = " +
       FormatNumber(s.tune->penalty) + ". The flight cost is J without the penalties. Before = the set `" +
       r.before.name + "`; the paper's column is its Table 3 (roll only), flown in the same objective.\n";
  for (const auto& c : r.channels) {
    const bool roll = c.channel == model::kRoll;
    const std::string paper_head = roll ? "Paper after IAO (Table 3)" : "Paper after IAO";
    o += "\n## " + c.channel_name + "\n\n";
    o += "| parameter | Before (" + r.before.name + ") | " + paper_head + " | tricert after " + r.algorithm + " |\n";
    o += "|---|---|---|---|\n";
    const auto row = [&](const std::string& name, const std::function<std::string(const optimize::TuneEvaluation&)>& f) {
      o += "| " + name + " | " + f(c.before_eval) + " | " + (c.paper_eval ? f(*c.paper_eval) : std::string("-")) + " | " +
           f(c.after_eval) + " |\n";
    };
    const auto exact = [](double v) { return FormatNumber(v); };
    row(roll ? "c_a (c1)" : "c_a", [&](const auto& e) { return exact(e.gains.c_a); });
    row(roll ? "c_b (c2)" : "c_b", [&](const auto& e) { return exact(e.gains.c_b); });
    row(roll ? "l (l1)" : "l", [&](const auto& e) { return exact(e.gains.l); });
    row(roll ? "tau_s (tau1)" : "tau_s", [&](const auto& e) { return exact(e.gains.tau_s); });
    row("objective J", [&](const auto& e) {
      const std::string pen = PenaltyNames(e);
      return Cell(e.objective) + (pen.empty() ? "" : " (penalised: " + pen + ")");
    });
    row("flight cost", [&](const auto& e) { return Cell(e.flight_cost); });
    row("ITAE [" + Unit(c.channel) + " s^2]", [&](const auto& e) { return Cell(e.itae); });
    row("effort E / E(base)", [&](const auto& e) { return Cell(e.effort_ratio); });
    row("max \\|e1\\|/kb", [&](const auto& e) { return Cell(e.max_barrier_ratio); });
    row("rho [1/s]", [&](const auto& e) {
      return Cell(e.analysis.rho) + (e.analysis.Guaranteed() ? "" : " (not > 0: " + std::string(e.analysis.binding) + " binds)");
    });
    // (appended piecewise: GCC 12's -Wrestrict misfires on "\n" + std::string)
    o.append(1, '\n').append(std::to_string(c.search.evaluations)).append(" evaluations (");
    o.append(optimize::StopReasonName(c.search.stop)).append("), ").append(Fmt("%.1f", c.search.wall_s));
    o.append(" s; tuned gains: ").append(c.chosen).append(".");
    if (c.certificate) {
      const auto& k = c.certificate->certificate;
      o += " Certificate of the tuned gains (xi = " + FormatNumber(c.certificate->problem.xi) +
           ", r_d = " + FormatNumber(c.certificate->problem.r_d) + "): " + (k.certified ? "certified, " : "not certified, ") +
           k.why + ".";
    }
    o += "\n";
  }
  return o;
}

std::string TuneText(const sim::Scenario& s, const optimize::TuneResult& r, const std::filesystem::path& dir) {
  std::string o = Fmt("%s  tune %s -> %s (%s, %zu channel%s, %.1f s)\n", s.name.c_str(), r.before.name.c_str(),
                      r.tuned.name.c_str(), r.algorithm.c_str(), r.channels.size(), r.channels.size() == 1 ? "" : "s",
                      r.wall_s);
  o += Fmt("  %-9s %-34s %-34s %10s %10s %8s\n", "channel", "before (c_a, c_b, l, tau_s)", "tuned", "J before", "J tuned",
           "rho");
  for (const auto& c : r.channels) {
    const auto g4 = [](const controller::ChannelGains& g) {
      return Fmt("%.4g, %.4g, %.4g, %.4g", g.c_a, g.c_b, g.l, g.tau_s);
    };
    o += Fmt("  %-9s %-34s %-34s %10s %10s %8s\n", c.channel_name.c_str(), g4(c.before).c_str(),
             g4(c.after_eval.gains).c_str(), Cell(c.before_eval.objective).c_str(), Cell(c.after_eval.objective).c_str(),
             Cell(c.after_eval.analysis.rho).c_str());
    o += Fmt("  %-9s ITAE %s -> %s, max |e1|/kb %s -> %s, %lld evaluations in %.1f s%s%s\n", "",
             Cell(c.before_eval.itae).c_str(), Cell(c.after_eval.itae).c_str(), Cell(c.before_eval.max_barrier_ratio).c_str(),
             Cell(c.after_eval.max_barrier_ratio).c_str(), static_cast<long long>(c.search.evaluations), c.search.wall_s,
             c.after_eval.penalties.empty() ? "" : ", still penalised: ", PenaltyNames(c.after_eval).c_str());
  }
  o += "  wrote " + dir.string() + "/gains.toml, tune.json, convergence.csv, convergence.svg, table3.md\n";
  return o;
}

std::vector<std::pair<std::string, std::string>> TuneOutputFiles(const sim::Scenario& s, const optimize::TuneResult& r,
                                                                 const TuneProvenance& p) {
  const json plot = ConvergencePlot(r);
  const json doc = {{"flights", json::array()}, {"plots", json::array({plot})}};
  const std::string svg = RunGnuplot(PlotScript(doc, plot, "."), "convergence");
  return {{"gains.toml", TunedGainsToml(s, r, p)},
          {"tune.json", TuneJson(s, r, p).dump(2) + "\n"},
          {"convergence.csv", ConvergenceCsv(r)},
          {"convergence.svg", svg},
          {"table3.md", Table3Markdown(s, r)}};
}

}  // namespace tricert::reports
