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
#include "reports/version.h"
#include "verify/compare.h"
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
  for (const auto& why : r.reasons) std::printf("  - %s\n", why.c_str());
  std::printf("  verdict: %s\n", r.verdict.c_str());
}

int Simulate(const std::string& file, const std::string& gains, const std::string& mode,
             std::optional<std::uint64_t> seed, const std::string& out) {
  const auto s = verify::LoadScenario(file);
  verify::RunOptions opt;
  opt.gains = gains;
  opt.mode = ParseMode(mode);
  opt.seed = seed;
  const auto r = verify::Simulate(s, opt);
  reports::WriteRunOutputs(out, s, r);
  PrintSummary(s, r);
  std::printf("  wrote %s/trajectory.csv and %s/result.json\n", out.c_str(), out.c_str());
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
        const auto r = verify::Simulate(s, opt);
        const auto dir = std::filesystem::path(out) / s.name / (name + "-" + verify::ModeName(mode));
        reports::WriteRunOutputs(dir, s, r);
        PrintSummary(s, r);
        summary.push_back({{"scenario", s.name}, {"gains", name}, {"mode", verify::ModeName(mode)},
                           {"verdict", r.verdict}, {"result", (dir / "result.json").string()}});
        all_pass = all_pass && r.verdict == "pass";
      }
    }
  }
  WriteFileAtomically(std::filesystem::path(out) / "summary.json",
                      nlohmann::ordered_json{{"schema", "tricert.run/1"}, {"runs", summary},
                                     {"provenance", reports::Provenance()}}.dump(2) + "\n");
  std::printf("\n%-24s %-8s %-11s %s\n", "scenario", "gains", "mode", "verdict");
  for (const auto& e : summary) {
    std::printf("%-24s %-8s %-11s %s\n", e["scenario"].get<std::string>().c_str(),
                e["gains"].get<std::string>().c_str(), e["mode"].get<std::string>().c_str(),
                e["verdict"].get<std::string>().c_str());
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
