// tricert: the command-line program. Thin: every subcommand parses its arguments and calls
// the libraries (doc 00).
//
// Exit codes: 0 pass, 1 fail (a barrier was violated, or check-gains found rho <= 0),
// 2 bad input (usage, scenario file), 3 inconclusive (e.g. the integration failed).

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "common/atomic_file.h"
#include "common/config_reader.h"
#include "common/errors.h"
#include "controller/gains.h"
#include "model/control_plant.h"
#include "model/trim.h"
#include "reports/run_writer.h"
#include "reports/verdict.h"
#include "reports/version.h"
#include "verify/budget.h"
#include "verify/certificate.h"
#include "verify/compare.h"
#include "verify/flight_attainability.h"
#include "verify/interval_proof.h"
#include "verify/metrics.h"
#include "verify/scenario.h"
#include "verify/simulate.h"

namespace {

using namespace tricert;

constexpr int kExitPass = 0, kExitFail = 1, kExitBadInput = 2, kExitInconclusive = 3;

int ExitFor(const std::string& verdict) {
  return verdict == "pass" ? kExitPass : verdict == "fail" ? kExitFail : kExitInconclusive;
}

std::optional<verify::Mode> ParseMode(const std::string& s) {
  if (s.empty()) return std::nullopt;
  return s == "continuous" ? verify::Mode::kContinuous : verify::Mode::kSampled;
}

void PrintSummary(const verify::Scenario& s, const verify::SimulationResult& r) {
  std::printf("%s  gains %s  mode %s  seed %llu  (%s, %ld steps, %ld rhs, %.3f s wall)\n",
              s.name.c_str(), r.gains.c_str(), verify::ModeName(r.mode),
              static_cast<unsigned long long>(r.seed), r.integrator.c_str(), r.stats.steps,
              r.stats.rhs_evals, r.wall_time_s);
  std::printf("  %-9s %10s %12s %10s %12s %12s\n", "channel", "max|e|/kb", "meas max/kb", "rms",
              "rms steady", "obs rms");
  for (int i = 0; i < r.num_channels; ++i) {
    const auto& c = r.channels[i];
    std::printf("  %-9s %10.4f %12.4f %10.4g %12.4g %12.4g%s\n", model::ChannelName(i),
                c.max_barrier_ratio, c.max_measured_barrier_ratio, c.rms_error, c.rms_error_steady,
                c.observer_rms_vs_injected, c.first_violation_s ? "  VIOLATED" : "");
  }
  std::printf("  peak thrust %.1f N, peak |M| %.1f %.1f %.1f N m\n", r.peak_thrust_N,
              r.peak_moment_Nm[0], r.peak_moment_Nm[1], r.peak_moment_Nm[2]);
  if (r.transition) std::printf("  (transition: see the lines starting \"transition\" below; result.json \"transition\")\n");
  for (const auto& why : r.reasons) std::printf("  - %s\n", why.c_str());
  std::printf("  verdict: %s\n", r.verdict.c_str());
}

void PrintAttainability(const verify::TrajectoryAttainability& a) {
  if (a.samples_outside == 0) {
    std::printf("  attainable moments: every commanded moment inside the actuators' set (worst margin %.3g N m at t = %.2f s)\n",
                a.worst_margin_Nm, a.worst_margin_t_s);
  } else {
    std::printf("  attainable moments: OUTSIDE the actuators' set for %.2f s from t = %.2f s (worst margin %.3g N m at t = %.2f s%s)\n",
                a.time_outside_s, a.first_outside_s.value_or(0.0), a.worst_margin_Nm, a.worst_margin_t_s,
                a.time_empty_s > 0 ? "; the thrust itself unattainable part of that time" : "");
  }
}

int Simulate(const std::string& file, const std::string& gains, const std::string& mode,
             std::optional<std::uint64_t> seed, const std::string& out) {
  const auto s = verify::LoadScenario(file);
  verify::RunOptions opt;
  opt.gains = gains;
  opt.mode = ParseMode(mode);
  opt.seed = seed;
  const auto f = verify::SimulateChecked(s, opt);
  const auto& r = f.result;
  const auto att = verify::CheckFlightAttainability(s, r);
  const reports::FlightEvidence ev{&f.budget, &att};
  reports::WriteRunOutputs(out, s, r, ev);
  PrintSummary(s, r);
  PrintAttainability(att);
  const auto vj = reports::VerdictJson(s, r, ev);
  std::printf("  requirements: %s (%s/verdict.json)\n", vj["verdict"].get<std::string>().c_str(), out.c_str());
  std::printf("  wrote %s/trajectory.csv, %s/result.json and %s/verdict.json\n", out.c_str(), out.c_str(), out.c_str());
  return ExitFor(r.verdict);
}

int CheckGains(const std::string& file, const std::string& gains) {
  const auto s = verify::LoadScenario(file);
  const auto& g = s.Gains(gains);
  std::printf("%s  gains %s: rho = min(c_a, c_b - 1/2, l - 1, 1/(2 tau) - 1/4) (doc 01 s5)\n",
              s.name.c_str(), g.name.c_str());
  std::printf("  %-9s %8s %8s %8s %8s   %10s  %s\n", "channel", "c_a", "c_b", "l", "tau_s", "rho",
              "binding");
  bool ok = true;
  for (int i = 0; i < s.NumChannels(); ++i) {
    const auto& c = g.channel[i];
    const auto a = controller::AnalyzeGains(c);
    ok = ok && a.Guaranteed();
    std::printf("  %-9s %8.4g %8.4g %8.4g %8.4g   %10.4g  %s%s\n", model::ChannelName(i), c.c_a,
                c.c_b, c.l, c.tau_s, a.rho, a.binding,
                a.Guaranteed() ? "" : "   FAIL: rho <= 0, no exponential decay is guaranteed");
  }
  std::printf("  verdict: %s\n", ok ? "pass" : "fail");
  return ok ? kExitPass : kExitFail;
}

int Compare(const std::string& file, const std::string& mode, std::optional<std::uint64_t> seed,
            const std::string& out, double window_start_s) {
  const auto s = verify::LoadScenario(file);
  verify::RunOptions opt;
  opt.mode = ParseMode(mode);
  opt.seed = seed;
  const auto c = verify::CompareControllers(s, opt, {}, window_start_s);
  const std::filesystem::path dir(out);
  for (const auto& r : c.flights) reports::WriteRunOutputs(dir / r.gains, s, r);
  WriteFileAtomically(dir / "compare.csv", verify::ComparisonCsv(c.metrics));
  WriteFileAtomically(dir / "compare.json",
                      nlohmann::ordered_json{{"schema", "tricert.compare/1"},
                                             {"scenario", s.name},
                                             {"mode", verify::ModeName(c.flights.front().mode)},
                                             {"window_start_s", window_start_s < -1e300 ? 0.0 : window_start_s},
                                             {"rows", verify::ComparisonJson(c.metrics)},
                                             {"provenance", reports::Provenance()}}.dump(2) + "\n");
  std::printf("%s  mode %s: %zu controllers\n", s.name.c_str(), verify::ModeName(c.flights.front().mode),
              c.flights.size());
  std::printf("  %-7s %-9s %10s %10s %10s %10s %10s %10s %11s\n", "ctrl", "channel", "IAE", "ITAE", "RMS",
              "max|e|", "overshoot", "settle[s]", "peak input");
  for (const auto& m : c.metrics) {
    for (int i = 0; i < m.num_channels; ++i) {
      const auto& ch = m.channels[i];
      const double peak = i == 0 ? m.peak_thrust_N : i >= 3 ? m.peak_moment_Nm[i - 3] : 0.0;
      std::printf("  %-7s %-9s %10.4g %10.4g %10.4g %10.4g %10s %10s %11s\n", m.controller.c_str(),
                  model::ChannelName(i), ch.iae, ch.itae, ch.rms, ch.max_abs,
                  ch.overshoot ? FormatNumber(std::round(*ch.overshoot * 1000) / 1000).c_str() : "-",
                  ch.settling_time_s ? FormatNumber(std::round(*ch.settling_time_s * 100) / 100).c_str() : "no",
                  (i == 1 || i == 2) ? "-" : (FormatNumber(std::round(peak * 10) / 10) + (i == 0 ? " N" : " Nm")).c_str());
    }
  }
  for (const auto& r : c.flights) std::printf("  %s: verdict %s\n", r.gains.c_str(), r.verdict.c_str());
  std::printf("  wrote %s/compare.csv, %s/compare.json and one folder per controller\n", out.c_str(), out.c_str());
  return kExitPass;
}

int Trim(const std::string& file, const std::vector<double>& airspeeds) {
  const auto s = verify::LoadScenario(file);
  const auto hover = model::SolveHoverTrim(s.vehicle);
  std::printf("%s: hover trim (collective tilt 0, doc 01 s8)\n%s\n", s.name.c_str(), model::Describe(hover).c_str());
  bool all = hover.converged;
  for (double v : airspeeds) {
    model::LevelTrimRequest req;
    req.airspeed_m_s = v;
    const auto level = model::SolveLevelTrim(s.vehicle, req);
    std::printf("level flight in fixed-wing mode at %s m/s\n%s\n", FormatNumber(v).c_str(), model::Describe(level).c_str());
    all = all && level.converged;
  }
  return all ? kExitPass : kExitFail;
}

struct ProveOptions {
  std::string channel{"roll"};
  double eps{0.05}, e2_max{1.0}, dtilde_max{1.0}, ef_max{1.0}, xi{0.5}, r_d{0.5};
  std::optional<double> rho, m;
  int max_depth{60};
  std::size_t max_boxes{200000};
  int search_iterations{12};
};

const char* StatusName(verify::BoxStatus b) {
  return b == verify::BoxStatus::kProved ? "proved" : b == verify::BoxStatus::kRefuted ? "refuted" : "inconclusive";
}

int Prove(const std::string& file, const std::string& gains, const std::string& out, const ProveOptions& o) {
  const auto s = verify::LoadScenario(file);
  int ch = -1;
  for (int i = 0; i < s.NumChannels(); ++i) {
    if (o.channel == model::ChannelName(i)) ch = i;
  }
  if (ch < 0) throw ConfigError("--channel " + o.channel + ": expected one of the scenario's channels (altitude, x, y, roll, pitch, yaw)");
  const auto& g = s.Gains(gains);
  verify::DecayProblem p;
  p.gains = g.channel[ch];
  p.kb = s.kb[ch];
  p.eps = o.eps;
  p.e2_max = o.e2_max;
  p.dtilde_max = o.dtilde_max;
  p.ef_max = o.ef_max;
  p.xi = o.xi;
  p.r_d = o.r_d;
  const auto analysis = controller::AnalyzeGains(p.gains);
  p.rho = o.rho.value_or(analysis.rho);
  p.m = o.m.value_or(verify::PaperM(o.xi, o.r_d));
  verify::ProofLimits lim;
  lim.max_depth = o.max_depth;
  lim.max_boxes = o.max_boxes;
  const auto r = verify::ProveDecay(p, lim);
  const auto search = verify::LargestClosingRho(p, 0.0, 2.0 * p.gains.c_a, o.search_iterations, lim);
  const auto m_search = verify::SmallestClosingM(p, 0.0, p.m, o.search_iterations, lim);
  // The certificate needs V(0) of the scenario's initial state and, to be applicable, the
  // flight's d' and alpha'' within the assumed bounds: fly it once (continuous mode, the
  // theorem's setting) and take both from the envelope monitor.
  verify::RunOptions fo;
  fo.gains = g.name;
  fo.mode = verify::Mode::kContinuous;
  const auto flight = verify::Simulate(s, fo);
  const auto& env = flight.envelopes.at(static_cast<std::size_t>(ch));
  const auto cert = verify::CertifyInvariantSet(p, r, env.v0);
  verify::DecayProblem pm = p;
  pm.m = m_search.value;
  const auto cert_m = verify::CertifyInvariantSet(pm, m_search.at_value, env.v0);
  verify::DecayProblem pr = p;
  pr.rho = search.value;
  const auto cert_rho = search.any_proved ? verify::CertifyInvariantSet(pr, search.at_value, env.v0)
                                          : verify::InvariantCertificate{};
  const auto assumptions = verify::CheckAssumptions(p, env);
  auto cert_json = [](const verify::InvariantCertificate& c) {
    return nlohmann::ordered_json{{"certified", c.certified}, {"proved", c.proved}, {"contained", c.contained},
                                  {"v0", c.v0}, {"level", c.level}, {"e1_extent", c.e1_extent},
                                  {"other_extent", c.other_extent},
                                  {"e1_bound", c.certified ? nlohmann::ordered_json(c.e1_bound) : nlohmann::ordered_json(nullptr)},
                                  {"e1_bound_log_paper", c.e1_bound_log_paper}, {"why", c.why}};
  };
  const std::string verdict = r.Proved() ? "proved" : r.counterexample ? "refuted" : "inconclusive";
  nlohmann::ordered_json boxes = nlohmann::ordered_json::array();
  for (const auto& b : r.boxes) {
    boxes.push_back({{"lo", b.box.lo}, {"hi", b.box.hi}, {"depth", b.box.depth}, {"status", StatusName(b.status)},
                     {"upper", std::isfinite(b.upper) ? nlohmann::ordered_json(b.upper) : nlohmann::ordered_json(nullptr)}});
  }
  nlohmann::ordered_json j{
      {"schema", "tricert.prove/1"},
      {"scenario", s.name},
      {"channel", o.channel},
      {"gains", g.name},
      {"verdict", verdict},
      {"inequality", "V' + rho V - M <= 0 with the exact closed-loop V' (doc 01 s5), |d'| <= xi, |alpha''| <= r_d"},
      {"problem", {{"c_a", p.gains.c_a}, {"c_b", p.gains.c_b}, {"l", p.gains.l}, {"tau_s", p.gains.tau_s},
                   {"kb", p.kb}, {"e1_max", p.kb * (1 - p.eps)}, {"e2_max", p.e2_max}, {"dtilde_max", p.dtilde_max},
                   {"ef_max", p.ef_max}, {"xi", p.xi}, {"r_d", p.r_d}, {"rho", p.rho}, {"m", p.m},
                   {"paper_rho", analysis.rho}, {"paper_rho_binding", analysis.binding}}},
      {"result", {{"proved_boxes", r.proved}, {"refuted_boxes", r.refuted}, {"inconclusive_boxes", r.inconclusive},
                  {"enclosures", r.evaluated}, {"seconds", r.seconds}, {"boxes_per_second", r.boxes_per_second}}},
      {"counterexample", r.counterexample ? nlohmann::ordered_json{{"e1", r.counterexample->point[0]},
                                                                   {"e2", r.counterexample->point[1]},
                                                                   {"dtilde", r.counterexample->point[2]},
                                                                   {"ef", r.counterexample->point[3]},
                                                                   {"value", r.counterexample->value},
                                                                   {"rigorous_lower", r.counterexample->interval_lower}}
                                          : nlohmann::ordered_json(nullptr)},
      {"largest_closing_rho", search.any_proved ? nlohmann::ordered_json(search.value) : nlohmann::ordered_json(nullptr)},
      {"smallest_closing_m", m_search.any_proved ? nlohmann::ordered_json(m_search.value) : nlohmann::ordered_json(nullptr)},
      {"certificate", {{"at_rho_m", cert_json(cert)}, {"at_smallest_m", cert_json(cert_m)},
                       {"at_largest_rho", search.any_proved ? cert_json(cert_rho) : nlohmann::ordered_json(nullptr)},
                       {"assumptions", "the control-oriented closed loop of doc 01 s5, continuous-time law, the law's input applied as "
                                       "commanded (no saturation; in the cascade, the attitude at its reference), "
                                       "|d'(t)| <= xi and |alpha''(t)| <= r_d for all t, V(0) of the scenario's initial state"},
                       {"flight", {{"gains", g.name}, {"mode", "continuous"}, {"v0", std::isfinite(env.v0) ? nlohmann::ordered_json(env.v0) : nlohmann::ordered_json(nullptr)},
                                   {"xi_observed", assumptions.xi_observed}, {"r_d_observed", assumptions.r_d_observed},
                                   {"input_mismatch_observed", assumptions.input_mismatch_observed},
                                   {"assumptions_held", assumptions.held}}}}},
      {"boxes", boxes},
      {"provenance", reports::Provenance()}};
  WriteFileAtomically(std::filesystem::path(out) / "proof.json", j.dump(2) + "\n");
  std::printf("%s  %s  gains %s: V' + rho V - M <= 0 over |e1| <= %g, |e2| <= %g, |dtilde| <= %g, |ef| <= %g "
              "(xi %g, r_d %g), rho %g (paper %g, %s), M %g\n",
              s.name.c_str(), o.channel.c_str(), g.name.c_str(), p.kb * (1 - p.eps), p.e2_max, p.dtilde_max,
              p.ef_max, p.xi, p.r_d, p.rho, analysis.rho, analysis.binding, p.m);
  std::printf("  %zu boxes proved, %zu refuted, %zu inconclusive (%zu enclosures, %.3f s, %.0f boxes/s)\n",
              r.proved, r.refuted, r.inconclusive, r.evaluated, r.seconds, r.boxes_per_second);
  if (r.counterexample) {
    const auto& c = *r.counterexample;
    std::printf("  counterexample: e1 %g, e2 %g, dtilde %g, ef %g: F = %g (rigorous lower end %g)\n", c.point[0],
                c.point[1], c.point[2], c.point[3], c.value, c.interval_lower);
  }
  if (search.any_proved) {
    std::printf("  largest rho the proof closes for at this M: %g\n", search.value);
  } else {
    std::printf("  no rho in [0, %g] closes at this M\n", 2.0 * p.gains.c_a);
  }
  if (m_search.any_proved) std::printf("  smallest M the proof closes for at this rho: %g (paper M %g)\n", m_search.value, p.m);
  std::printf("  invariant set at rho, M:        %s\n", cert.why.c_str());
  std::printf("  invariant set at smallest M:    %s\n", cert_m.why.c_str());
  if (search.any_proved) std::printf("  invariant set at largest rho:   %s\n", cert_rho.why.c_str());
  std::printf("  the flight (continuous): V(0) %g, sup|d'| %g (assumed %g), sup|alpha''| %g (assumed %g), "
              "sup|v_applied - v| %g (assumed 0): %s\n", env.v0,
              assumptions.xi_observed, p.xi, assumptions.r_d_observed, p.r_d, assumptions.input_mismatch_observed,
              assumptions.held ? "assumptions held" : "assumptions NOT held along this flight: the certificate does not cover it");
  std::printf("  verdict: %s\n  wrote %s/proof.json\n", verdict.c_str(), out.c_str());
  return r.Proved() ? kExitPass : r.counterexample ? kExitFail : kExitInconclusive;
}

int Run(const std::vector<std::string>& files, const std::string& out, bool strict) {
  nlohmann::ordered_json summary = nlohmann::ordered_json::array();
  bool all_pass = true;
  for (const auto& f : files) {
    const auto s = verify::LoadScenario(f);
    for (const auto& name : s.ControllerNames()) {
      for (auto mode : {verify::Mode::kContinuous, verify::Mode::kSampled}) {
        verify::RunOptions opt;
        opt.gains = name;
        opt.mode = mode;
        const auto f = verify::SimulateChecked(s, opt);
        const auto& r = f.result;
        const auto att = verify::CheckFlightAttainability(s, r);
        const reports::FlightEvidence ev{&f.budget, &att};
        const auto dir = std::filesystem::path(out) / s.name / (name + "-" + verify::ModeName(mode));
        reports::WriteRunOutputs(dir, s, r, ev);
        PrintSummary(s, r);
        PrintAttainability(att);
        const auto vj = reports::VerdictJson(s, r, ev);
        summary.push_back({{"scenario", s.name}, {"gains", name}, {"mode", verify::ModeName(mode)},
                           {"verdict", r.verdict}, {"requirements", vj["verdict"]},
                           {"result", (dir / "result.json").string()}, {"verdict_file", (dir / "verdict.json").string()}});
        all_pass = all_pass && r.verdict == "pass";
      }
    }
  }
  WriteFileAtomically(std::filesystem::path(out) / "summary.json",
                      nlohmann::ordered_json{{"schema", "tricert.run/1"}, {"runs", summary},
                                     {"provenance", reports::Provenance()}}.dump(2) + "\n");
  std::printf("\n%-24s %-8s %-11s %-13s %s\n", "scenario", "gains", "mode", "barriers", "requirements");
  for (const auto& e : summary) {
    std::printf("%-24s %-8s %-11s %-13s %s\n", e["scenario"].get<std::string>().c_str(),
                e["gains"].get<std::string>().c_str(), e["mode"].get<std::string>().c_str(),
                e["verdict"].get<std::string>().c_str(), e["requirements"].get<std::string>().c_str());
  }
  std::printf("wrote %s/summary.json\n", out.c_str());
  return (strict && !all_pass) ? kExitFail : kExitPass;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tricert: certifies the state-constrained flight controller of a tilt-rotor tricopter.\n"
               "Exit codes: 0 pass, 1 fail, 2 bad input, 3 inconclusive."};
  app.set_version_flag("--version", std::string("tricert ") + reports::kVersion + " (" +
                                        reports::kGitRevision + ")");
  app.require_subcommand(1);

  std::string file, gains, mode, out;
  std::uint64_t seed_value = 0;

  auto* sim = app.add_subcommand("simulate", "Fly one scenario closed-loop and check the barriers");
  sim->add_option("scenario", file, "Scenario TOML file")->required();
  sim->add_option("--gains", gains, "Gain set name, or PID for the [pid] baseline (default: the scenario's default_gains)");
  sim->add_option("--mode", mode, "continuous | sampled (default: the scenario's)")
      ->check(CLI::IsMember({"continuous", "sampled"}));
  auto* seed_opt = sim->add_option("--seed", seed_value, "Noise seed (default: the scenario's)");
  sim->add_option("--out", out, "Output folder for trajectory.csv and result.json")->required();

  auto* chk = app.add_subcommand("check-gains", "Check the paper's decay-rate conditions per channel");
  chk->add_option("scenario", file, "Scenario TOML file")->required();
  chk->add_option("--gains", gains, "Gain set name (default: the scenario's default_gains)");

  double window_start_s = -1e308;
  auto* cmp = app.add_subcommand("compare", "Fly every controller of a scenario (BLF gain sets and PID) and tabulate IAE, ITAE, RMS, max error, overshoot, settling time, peak actuator use");
  cmp->add_option("scenario", file, "Scenario TOML file")->required();
  cmp->add_option("--mode", mode, "continuous | sampled (default: the scenario's)")
      ->check(CLI::IsMember({"continuous", "sampled"}));
  auto* cmp_seed = cmp->add_option("--seed", seed_value, "Noise seed (default: the scenario's)");
  cmp->add_option("--from", window_start_s, "Metrics from this time [s] (default: the whole flight)");
  cmp->add_option("--out", out, "Output folder: compare.csv, compare.json, one folder per controller")->required();

  std::vector<double> airspeeds{15.0, 18.0, 22.0, 25.0};
  auto* trim = app.add_subcommand("trim", "Hover trim and level-flight trims of the scenario's full vehicle, or which limit binds");
  trim->add_option("scenario", file, "Scenario TOML file (its [vehicle])")->required();
  trim->add_option("--airspeed", airspeeds, "Level-flight airspeeds [m/s] (default 15 18 22 25)");

  ProveOptions prove_opt;
  double rho_value = 0.0, m_value = 0.0;
  auto* prv = app.add_subcommand("prove", "Interval proof of the decay inequality V' + rho V - M <= 0 for one channel (rigorous, MPFR-rounded)");
  prv->add_option("scenario", file, "Scenario TOML file")->required();
  prv->add_option("--channel", prove_opt.channel, "altitude | x | y | roll | pitch | yaw (default roll)");
  prv->add_option("--gains", gains, "Gain set name (default: the scenario's default_gains)");
  prv->add_option("--eps", prove_opt.eps, "Box: |e1| <= kb (1 - eps) (default 0.05)")->check(CLI::Range(1e-6, 0.999));
  prv->add_option("--e2-max", prove_opt.e2_max, "Box: |e2| bound (default 1)")->check(CLI::PositiveNumber);
  prv->add_option("--dtilde-max", prove_opt.dtilde_max, "Box: |dtilde| bound (default 1)")->check(CLI::PositiveNumber);
  prv->add_option("--ef-max", prove_opt.ef_max, "Box: |ef| bound (default 1)")->check(CLI::PositiveNumber);
  prv->add_option("--xi", prove_opt.xi, "Bound on |d'| (default 0.5)")->check(CLI::NonNegativeNumber);
  prv->add_option("--r-d", prove_opt.r_d, "Bound on |alpha''| (default 0.5)")->check(CLI::NonNegativeNumber);
  auto* rho_opt = prv->add_option("--rho", rho_value, "Decay rate to prove (default: the paper's rho of the gains)");
  auto* m_opt = prv->add_option("--m", m_value, "M (default: the paper's xi^2/2 + r_d^2/4)");
  prv->add_option("--max-depth", prove_opt.max_depth, "Branch-and-bound depth limit (default 60)");
  prv->add_option("--max-boxes", prove_opt.max_boxes, "Enclosure limit (default 200000)");
  prv->add_option("--search-iterations", prove_opt.search_iterations,
                  "Bisection steps of the largest-rho and smallest-M searches (default 12)")->check(CLI::Range(0, 60));
  prv->add_option("--out", out, "Output folder for proof.json")->required();

  std::vector<std::string> files;
  bool strict = false;
  auto* run = app.add_subcommand("run", "Fly every gain set of each scenario in both modes; print the verdicts");
  run->add_option("scenarios", files, "Scenario TOML files")->required();
  run->add_option("--out", out, "Output folder (one subfolder per run, plus summary.json)")->required();
  run->add_flag("--strict", strict, "Exit 1 unless every run passes");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : kExitBadInput;
  }
  try {
    if (*sim) {
      std::optional<std::uint64_t> seed;
      if (seed_opt->count() > 0) seed = seed_value;
      return Simulate(file, gains, mode, seed, out);
    }
    if (*chk) return CheckGains(file, gains);
    if (*trim) return Trim(file, airspeeds);
    if (*prv) {
      if (rho_opt->count() > 0) prove_opt.rho = rho_value;
      if (m_opt->count() > 0) prove_opt.m = m_value;
      return Prove(file, gains, out, prove_opt);
    }
    if (*cmp) {
      std::optional<std::uint64_t> seed;
      if (cmp_seed->count() > 0) seed = seed_value;
      return Compare(file, mode, seed, out, window_start_s);
    }
    if (*run) return Run(files, out, strict);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "tricert: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const IoError& e) {
    std::fprintf(stderr, "tricert: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tricert: internal error: %s\n", e.what());
    return kExitInconclusive;
  }
  return kExitBadInput;
}
