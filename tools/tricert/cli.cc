// tricert's command line (tools/tricert/cli.h). Thin: every subcommand parses its
// arguments, calls the libraries and prints what reports/ renders (doc 00).
//
// Exit codes (verify::ExitCode): 0 every required requirement passed, 1 one failed,
// 2 bad input (usage, scenario file, a flag's value), 3 inconclusive (or a required check
// did not run, or the integration failed), 128 + signal when interrupted; firmware-check
// exits 4 when no firmware build could run (cross tools, QEMU or the ELFs missing).

#include "tools/tricert/cli.h"

#include <CLI/CLI.hpp>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include "common/atomic_file.h"
#include "common/config_reader.h"
#include "common/errors.h"
#include "common/interrupt.h"
#include "common/output_folder.h"
#include "common/parallel.h"
#include "common/validate.h"
#include "controller/gains.h"
#include "firmware/firmware_check.h"
#include "model/trim.h"
#include "montecarlo/campaign.h"
#include "montecarlo/distributed.h"
#include "montecarlo/falsify.h"
#include "montecarlo/recheck.h"
#include "montecarlo/runner.h"
#include "montecarlo/statistics.h"
#include "reports/campaign_writer.h"
#include "reports/compare_writer.h"
#include "reports/console.h"
#include "reports/numerics_writer.h"
#include "reports/html_report.h"
#include "reports/junit_writer.h"
#include "reports/plots.h"
#include "reports/report_config.h"
#include "reports/report_document.h"
#include "reports/proof_writer.h"
#include "reports/run_writer.h"
#include "reports/version.h"
#include "sim/scenario.h"
#include "tools/tricert/report_job.h"
#include "tools/tricert/tune_job.h"
#include "verify/check_flight.h"
#include "verify/compare.h"
#include "verify/prove.h"
#include "verify/cascade_certificate.h"
#include "reports/certificate_writer.h"

namespace tricert::cli {

namespace {

/// The subcommands, as the usage errors list them.
constexpr const char* kCommands =
    "simulate, check-gains, compare, trim, prove, run, montecarlo, replay, falsify, numerics, firmware-check, report, optbench, tune, certify";


/// The main job's shipped configuration (README's first command).
constexpr const char* kDefaultReport = "scenarios/default_report.toml";

constexpr int kExitPass = 0, kExitFail = 1, kExitBadInput = 2, kExitInconclusive = 3;

std::optional<sim::Mode> ParseMode(const std::string& s) {
  if (s.empty()) return std::nullopt;
  return s == "continuous" ? sim::Mode::kContinuous : sim::Mode::kSampled;
}

/// The one flight pipeline of `simulate` and `run`: take the folder (one writer), check,
/// write the set; `text` is what to print. SIGINT/SIGTERM stop the flight; nothing is
/// written then.
struct WrittenFlight {
  verify::CheckedFlight flight;
  std::string text;
};
WrittenFlight FlyAndWrite(const sim::Scenario& s, sim::RunOptions opt, const verify::CheckOptions& check,
                          const std::filesystem::path& dir) {
  OutputFolder folder(dir);
  for (const auto& p : folder.cleaned()) std::fprintf(stderr, "tricert: removed the stale '%s'\n", p.string().c_str());
  opt.cancel = &InterruptFlag();
  WrittenFlight w{verify::CheckFlight(s, opt, check), {}};
  reports::WriteRunOutputs(folder, s, w.flight);
  w.text = reports::FlightText(s, w.flight) + "  wrote " + dir.string() + "/trajectory.csv, result.json and verdict.json\n";
  return w;
}

int Simulate(const std::string& file, const std::string& gains, const std::string& mode,
             std::optional<std::uint64_t> seed, const verify::CheckOptions& check, const std::string& out,
             std::size_t max_memory) {
  if (out.empty()) throw ConfigError("--out = \"\": expected a folder");
  const auto s = sim::LoadScenario(file);
  sim::RunOptions opt;
  opt.gains = gains;
  opt.mode = ParseMode(mode);
  opt.seed = seed;
  opt.max_memory_bytes = max_memory;
  const WrittenFlight w = FlyAndWrite(s, opt, check, out);
  std::fputs(w.text.c_str(), stdout);
  return verify::ExitCode(w.flight.verdict);
}

int CheckGains(const std::string& file, const std::string& gains) {
  const auto s = sim::LoadScenario(file);
  const auto& g = s.Gains(gains);
  std::fputs(reports::GainsText(s, g).c_str(), stdout);
  for (int i = 0; i < s.NumChannels(); ++i) {
    if (!controller::AnalyzeGains(g.channel[i]).Guaranteed()) return kExitFail;
  }
  return kExitPass;
}

int Compare(const std::string& file, const std::string& mode, std::optional<std::uint64_t> seed,
            const verify::CheckOptions& check, const std::string& out, double window_start_s, std::size_t max_memory) {
  const auto s = sim::LoadScenario(file);
  sim::RunOptions opt;
  opt.mode = ParseMode(mode);
  opt.seed = seed;
  opt.cancel = &InterruptFlag();
  opt.max_memory_bytes = max_memory;
  verify::ValidateCompareWindow(s, window_start_s);  // bad input before any folder is made
  const std::filesystem::path dir(out);
  std::vector<std::unique_ptr<OutputFolder>> folders;  // every controller's folder taken before flying
  for (const auto& name : s.ControllerNames()) folders.push_back(std::make_unique<OutputFolder>(PathUnder(dir, name)));
  const auto c = verify::CompareControllers(s, opt, {}, window_start_s, check);
  for (std::size_t i = 0; i < c.flights.size(); ++i) reports::WriteRunOutputs(*folders[i], s, c.flights[i]);
  WriteFileAtomically(dir / "compare.csv", reports::ComparisonCsv(c.metrics));
  WriteFileAtomically(dir / "compare.json", reports::CompareJson(s, c, window_start_s).dump(2) + "\n");
  std::fputs(reports::CompareText(s, c).c_str(), stdout);
  std::printf("  wrote %s/compare.csv, %s/compare.json and one folder per controller\n", out.c_str(), out.c_str());
  return kExitPass;
}

int Trim(const std::string& file, const std::vector<double>& airspeeds) {
  const auto s = sim::LoadScenario(file);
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

/// `tricert prove --arithmetic float32|q15_16`: the proof with real arithmetic and with the
/// firmware's (firmware/arithmetic_certificate.h), both proofs and the comparison written.
int ProveArithmetic(const sim::Scenario& s, const verify::ProveRequest& request, sim::ControllerArithmetic a,
                    const std::string& out) {
  const firmware::ArithmeticCertificate c = firmware::CertifyArithmetic(s, request, a);
  const std::filesystem::path dir(out);
  WriteFileAtomically(dir / "proof.json", reports::ProofJson(c.exact).dump(2) + "\n");
  WriteFileAtomically(dir / (std::string("proof_") + sim::ArithmeticName(a) + ".json"),
                      reports::ProofJson(c.firmware).dump(2) + "\n");
  WriteFileAtomically(dir / "arithmetic_certificate.json", reports::ArithmeticCertificateJson(c).dump(2) + "\n");
  std::fputs(reports::ProofText(c.exact).c_str(), stdout);
  std::fputs(reports::ProofText(c.firmware).c_str(), stdout);
  std::fputs(reports::ArithmeticCertificateText(c).c_str(), stdout);
  std::printf("  wrote %s/proof.json, proof_%s.json, arithmetic_certificate.json\n", out.c_str(), sim::ArithmeticName(a));
  // Pass when the firmware's certificate holds; fail when its proof is refuted.
  if (c.firmware_bound) return verify::ExitCode(verify::Verdict::kPass);
  return verify::ExitCode(c.firmware.verdict == verify::Verdict::kFail ? verify::Verdict::kFail : verify::Verdict::kInconclusive);
}

int Prove(const std::string& file, const verify::ProveRequest& request, const std::string& out,
          const std::string& arithmetic) {
  const auto s = sim::LoadScenario(file);
  if (!arithmetic.empty()) {
    if (arithmetic == "float32") return ProveArithmetic(s, request, sim::ControllerArithmetic::kFloat32, out);
    if (arithmetic == "q15_16") return ProveArithmetic(s, request, sim::ControllerArithmetic::kQ15_16, out);
    throw ConfigError("--arithmetic " + arithmetic + ": expected float32 or q15_16");
  }
  const verify::ChannelProof proof = verify::ProveChannel(s, request);
  WriteFileAtomically(std::filesystem::path(out) / "proof.json", reports::ProofJson(proof).dump(2) + "\n");
  std::fputs(reports::ProofText(proof).c_str(), stdout);
  std::printf("  wrote %s/proof.json\n", out.c_str());
  return verify::ExitCode(proof.verdict);
}

/// `tricert certify`: the small-gain certificate of the composite loop (issue 16 part 2).
int Certify(const std::string& file, const verify::CertifyRequest& request, const std::string& out) {
  const auto s = sim::LoadScenario(file);
  const verify::CascadeCertificate c = verify::CertifyCascade(s, request);
  WriteFileAtomically(std::filesystem::path(out) / "certificate.json", reports::CertificateJson(s, c).dump(2) + "\n");
  std::fputs(reports::CertificateText(c).c_str(), stdout);
  std::printf("  wrote %s/certificate.json\n", out.c_str());
  return verify::ExitCode(verify::Decide(c.requirements));
}

int Run(const std::vector<std::string>& files, const verify::CheckOptions& check, const std::string& out, bool strict,
        std::size_t max_memory, unsigned jobs) {
  // Every file is read and checked, and every output folder named, before any flight; two
  // flights never share a folder.
  std::vector<sim::Scenario> scenarios;
  std::map<std::string, std::string> seen;  // scenario name -> its file
  for (const auto& f : files) {
    scenarios.push_back(sim::LoadScenario(f));
    const std::string& name = scenarios.back().name;
    if (const auto [it, fresh] = seen.emplace(name, f); !fresh) {
      throw ConfigError(f + ": scenario.name = \"" + name + "\" is also the name of " + it->second +
                        ": expected distinct names (each names its output folder under --out)");
    }
  }
  std::vector<std::pair<const sim::Scenario*, sim::RunOptions>> flights;
  std::vector<std::filesystem::path> dirs;
  for (const auto& s : scenarios) {
    for (const auto& [name, why] : s.SkippedControllers()) {
      std::printf("%s: %s skipped (%s)\n", s.name.c_str(), name.c_str(), why.c_str());
    }
    for (const auto& name : s.ControllerNames()) {
      for (auto mode : {sim::Mode::kContinuous, sim::Mode::kSampled}) {
        sim::RunOptions opt;
        opt.gains = name;
        opt.mode = mode;
        opt.max_memory_bytes = max_memory;
        flights.emplace_back(&s, opt);
        dirs.push_back(PathUnder(out, std::filesystem::path(s.name) / (name + "-" + sim::ModeName(mode))));
      }
    }
  }
  // The flights are independent (each its own scenario copy, options and folder; the
  // results do not depend on the order or the thread), so `jobs` of them fly at once, each
  // worker taking the next in order. What they print comes out in flight order, each as soon
  // as the ones before it are done. The first failure (an exception) stops new flights; the
  // ones running finish, everything flown is summarised, and the failure of the earliest
  // flight is raised.
  const std::size_t n = flights.size();
  std::vector<std::optional<reports::RunEntry>> entries(n);
  std::vector<std::string> texts(n);
  std::vector<std::exception_ptr> errors(n);
  std::vector<bool> done(n, false);
  std::mutex m;
  std::size_t next = 0, printed = 0;
  bool stop = false;
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const unsigned workers = static_cast<unsigned>(std::min<std::size_t>(jobs == 0 ? cores : jobs, n));
  // (the cores shared out: a flight's own checks run at once on what its worker leaves)
  verify::CheckOptions per_flight = check;
  if (workers > 1 && per_flight.threads == 0) per_flight.threads = static_cast<int>(std::max(1u, cores / workers));
  const auto worker = [&] {
    for (;;) {
      std::size_t k = 0;
      {
        const std::lock_guard<std::mutex> lock(m);
        if (stop || next == n) return;
        k = next++;
      }
      std::optional<reports::RunEntry> entry;
      std::string text;
      std::exception_ptr error;
      try {
        const sim::Scenario& s = *flights[k].first;
        WrittenFlight w = FlyAndWrite(s, flights[k].second, per_flight, dirs[k]);
        entry = reports::MakeRunEntry(s, w.flight, dirs[k]);
        text = std::move(w.text);
      } catch (...) {
        error = std::current_exception();
      }
      const std::lock_guard<std::mutex> lock(m);
      entries[k] = std::move(entry);
      texts[k] = std::move(text);
      errors[k] = error;
      done[k] = true;
      if (error) stop = true;
      for (; printed < n && done[printed]; ++printed) {
        std::fputs(texts[printed].c_str(), stdout);
        std::fflush(stdout);
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned i = 1; i < workers; ++i) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  std::vector<reports::RunEntry> runs;
  for (auto& e : entries) {
    if (e) runs.push_back(std::move(*e));
  }
  WriteFileAtomically(std::filesystem::path(out) / "summary.json", reports::RunSummaryJson(runs).dump(2) + "\n");
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);  // what was flown is summarised, whatever stopped the rest
  }
  std::fputs(reports::RunTableText(runs).c_str(), stdout);
  std::printf("wrote %s/summary.json\n", out.c_str());
  bool all_pass = true;
  for (const auto& e : runs) all_pass = all_pass && e.verdict == verify::Verdict::kPass;
  return (strict && !all_pass) ? kExitFail : kExitPass;
}

/// `tricert montecarlo`: the campaign (montecarlo/runner.h), its summary from the merged
/// rows. Exit 0 once every run is recorded (the statistics are the answer, not a verdict).
/// Under mpirun every rank flies its share; rank 0 prints and writes the summary.
int MonteCarlo(const std::string& file, const std::string& out, unsigned threads, bool resume) {
  const montecarlo::Campaign c = montecarlo::LoadCampaign(file);
  const montecarlo::ProcessGroup g = montecarlo::JoinProcessGroup();
  try {
    if (g.rank == 0) {
      std::fputs(montecarlo::PlanText(c).c_str(), stdout);
      if (g.size > 1) std::printf("  on %d MPI ranks\n", g.size);
      std::fflush(stdout);
    }
    montecarlo::RunnerOptions o;
    o.out = out;
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    o.threads = static_cast<int>(threads != 0 ? threads : std::max(1u, cores / static_cast<unsigned>(g.local_size)));
    o.resume = resume;
    o.progress = g.rank == 0 && ::isatty(STDERR_FILENO) != 0;
    o.cancel = &InterruptFlag();
    o.rank = g.rank;
    o.size = g.size;
    o.barrier = g.barrier;
    const montecarlo::CampaignRun run = montecarlo::RunCampaign(c, o);
    if (g.rank == 0) {
      montecarlo::CampaignSummary s = montecarlo::Summarise(c, run.records);
      // the recheck of the merged rows (rank 0's threads): the same whatever flew the rows
      const auto t0 = std::chrono::steady_clock::now();
      s.recheck = montecarlo::Recheck(c, run.records, o.threads, o.cancel);
      const double recheck_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      WriteFileAtomically(PathUnder(out, "summary.json"), reports::CampaignSummaryJson(s).dump(2) + "\n");
      std::fputs(montecarlo::SummaryText(s).c_str(), stdout);
      std::printf("  flew %llu runs in %.1f s (%.1f runs/s on %d thread%s%s)%s\n  wrote %s/runs.csv and summary.json\n",
                  static_cast<unsigned long long>(run.flown_here), run.wall_s,
                  run.wall_s > 0 ? static_cast<double>(run.flown_here) / run.wall_s : 0.0, o.threads,
                  o.threads == 1 ? "" : "s",
                  g.size > 1 ? (", rank 0 of " + std::to_string(g.size)).c_str() : "",
                  run.resumed ? (", " + std::to_string(run.resumed) + " found done").c_str() : "", out.c_str());
      if (!s.recheck->runs.empty()) {
        std::printf("  re-checked %zu runs with every check in %.1f s\n", s.recheck->runs.size(), recheck_s);
      }
    }
    if (g.barrier) g.barrier();
    return kExitPass;
  } catch (const std::exception& e) {
    if (g.size <= 1) throw;
    std::fprintf(stderr, "tricert: rank %d: error: %s\n", g.rank, e.what());
    montecarlo::AbortProcessGroup(kExitBadInput);
  }
}

/// `tricert replay`: run I of the campaign re-flown exactly (its draws, its noise seed), with
/// its full trajectory and verdict, written as `simulate` writes a flight.
int Replay(const std::string& file, std::uint64_t index, const std::string& out, std::size_t max_memory) {
  const montecarlo::Campaign c = montecarlo::LoadCampaign(file);
  if (index >= c.runs) {
    throw ConfigError("--run = " + std::to_string(index) + ": expected a run index in [0, " + std::to_string(c.runs - 1) + "]");
  }
  const montecarlo::RunSetup setup = montecarlo::SetupRun(c, index);
  std::string drawn;
  for (std::size_t d = 0; d < c.dispersions.size(); ++d) {
    drawn += (d ? ", " : "") + c.dispersions[d].field + " = " + montecarlo::FormatValue(setup.values[d]);
  }
  if (setup.status == montecarlo::SetupStatus::kRejected) {
    throw ConfigError("run " + std::to_string(index) + ": every one of its " + std::to_string(setup.attempts) +
                      " draws put the initial state outside the barrier (rejected, not flown); last draw: " + drawn);
  }
  if (setup.status == montecarlo::SetupStatus::kInvalid) throw ConfigError(setup.error);
  sim::RunOptions opt = setup.options;
  opt.record = true;
  opt.max_memory_bytes = max_memory;
  verify::CheckOptions check = montecarlo::RunCheckOptions(c);
  check.threads = 0;
  const WrittenFlight w = FlyAndWrite(*setup.scenario, opt, check, out);
  std::printf("%s run %llu (draw %d, noise seed %llu): %s\n", c.name.c_str(), static_cast<unsigned long long>(index),
              setup.attempts, static_cast<unsigned long long>(setup.scenario->seed), drawn.c_str());
  std::fputs(w.text.c_str(), stdout);
  return verify::ExitCode(w.flight.verdict);
}

/// `tricert falsify`: CMA-ES over the dispersion box for the smallest barrier margin.
int Falsify(const std::string& file, std::uint64_t budget, std::optional<std::uint64_t> seed, const std::string& out) {
  const montecarlo::Campaign c = montecarlo::LoadCampaign(file);
  montecarlo::FalsifyOptions o;
  o.budget = budget;
  o.seed = seed.value_or(c.seed);
  o.cancel = &InterruptFlag();
  const montecarlo::FalsifyResult r = montecarlo::Falsify(c, o);
  WriteFileAtomically(PathUnder(out, "falsify.json"), reports::FalsifyJson(c, r).dump(2) + "\n");
  WriteFileAtomically(PathUnder(out, "worst_point.toml"), montecarlo::PointCampaignText(c, r.worst_values));
  std::string vals;
  for (std::size_t d = 0; d < c.dispersions.size(); ++d) {
    vals += (d ? ", " : "") + c.dispersions[d].field + " = " + montecarlo::FormatValue(r.worst_values[d]);
  }
  std::printf("%s: CMA-ES (population %d, %d generations), %llu flights: worst margin %s (%s)%s\n  at %s\n"
              "  checked: %s (barrier %s)\n  wrote %s/falsify.json and worst_point.toml (tricert replay %s/worst_point.toml --run 0 --out DIR)\n",
              c.name.c_str(), r.population, r.generations, static_cast<unsigned long long>(r.flights),
              FormatMeasured(r.worst_margin, 4).c_str(), r.crossed ? "a barrier crossed" : "no barrier crossed",
              r.crossed ? (", first at evaluation " + std::to_string(r.first_violation_at)).c_str() : "", vals.c_str(),
              verify::VerdictName(r.worst.verdict), verify::VerdictName(verify::BarrierVerdict(r.worst)), out.c_str(), out.c_str());
  return kExitPass;
}

/// `tricert firmware-check`: the Cortex-M7 build run in QEMU against the host float32
/// emulation (firmware/firmware_check.h); the report printed and written into --out.
int FirmwareCheck(const std::string& file, const firmware::FirmwareCheckOptions& options, const std::string& out) {
  const auto s = sim::LoadScenario(file);
  const firmware::FirmwareCheckResult r = firmware::RunFirmwareCheck(s, options, out);
  std::fputs(firmware::FirmwareCheckMarkdown(r).c_str(), stdout);
  std::printf("  wrote %s/firmware_check.json and firmware_check.md\n", out.c_str());
  return firmware::FirmwareCheckExitCode(r.verdict);
}

/// `tricert numerics`: the firmware numerics analysis (firmware/numerics.h), its six files
/// committed as one set; numerics.md is also printed. Exit 0 once written (the numbers are
/// the answer, not a verdict).
int Numerics(const std::string& file, const std::string& out, std::uint64_t samples, std::optional<std::uint64_t> seed) {
  const auto s = sim::LoadScenario(file);
  OutputFolder folder(out);
  for (const auto& p : folder.cleaned()) std::fprintf(stderr, "tricert: removed the stale '%s'\n", p.string().c_str());
  firmware::NumericsOptions o;
  o.samples = samples;
  o.seed = seed.value_or(s.seed);
  const auto t0 = std::chrono::steady_clock::now();
  const firmware::NumericsReport r = firmware::AnalyzeNumerics(s, o);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string md = reports::NumericsMarkdown(r);
  folder.Commit({{"numerics.json", reports::NumericsJson(r).dump(2) + "\n"},
                 {"numerics.md", md},
                 {"histograms.csv", reports::NumericsHistogramsCsv(r)},
                 {"worst_inputs.csv", reports::NumericsWorstInputsCsv(r)},
                 {"hazards.csv", reports::NumericsHazardsCsv(r)},
                 {"closed_loop.csv", reports::NumericsClosedLoopCsv(r)}});
  std::fputs(md.c_str(), stdout);
  std::printf("\n  analysed in %.1f s; wrote %s/numerics.json, numerics.md, histograms.csv, worst_inputs.csv, hazards.csv "
              "and closed_loop.csv\n", wall_s, out.c_str());
  return kExitPass;
}

/// The report's files rendered from its document as written (never from the analysis):
/// the plots (from the files under `data_root` the document names), index.html, junit.xml,
/// and the console summary. Every plot is attempted; a failed one is an error naming it,
/// after the HTML and the JUnit file are written.
void RenderReport(const nlohmann::ordered_json& doc, const std::filesystem::path& data_root, const std::filesystem::path& out,
                  unsigned jobs) {
  reports::CheckReportDocument(doc);
  const auto t0 = std::chrono::steady_clock::now();
  std::string plot_error;
  try {
    reports::RenderPlots(doc, data_root, out, ThreadCount(static_cast<int>(jobs)));
  } catch (const IoError& e) {
    plot_error = e.what();
  }
  const double plots_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  WriteFileAtomically(PathUnder(out, "index.html"), reports::HtmlReport(doc));
  WriteFileAtomically(PathUnder(out, "junit.xml"), reports::JunitXml(doc));
  std::fputs(reports::ReportSummaryText(doc).c_str(), stdout);
  std::printf("  %zu plots in %.1f s; wrote %s/index.html, junit.xml, result.json, plots/\n", doc["plots"].size(), plots_s,
              out.string().c_str());
  if (!plot_error.empty()) throw IoError(plot_error);
}

/// `tricert report`: the main job (tools/tricert/report_job.h), or with --from the files
/// rendered again from a result.json without running anything.
int Report(const std::string& file, const std::string& from, const std::string& out, unsigned jobs, std::size_t max_memory) {
  const std::filesystem::path dir(out);
  if (!from.empty()) {
    std::ifstream in(from, std::ios::binary);
    if (!in) throw ConfigError("--from = \"" + from + "\": expected a readable result.json of tricert report");
    std::ostringstream ss;
    ss << in.rdbuf();
    nlohmann::ordered_json doc;
    try {
      doc = nlohmann::ordered_json::parse(ss.str());
    } catch (const nlohmann::json::exception& e) {
      throw ConfigError("--from = \"" + from + "\": not JSON (" + e.what() + ")");
    }
    try {
      reports::CheckReportDocument(doc);
    } catch (const IoError& e) {
      throw ConfigError("--from = \"" + from + "\": " + e.what());
    }
    WriteFileAtomically(PathUnder(dir, "result.json"), ss.str());
    RenderReport(doc, std::filesystem::path(from).parent_path(), dir, jobs);
    return verify::ExitCode(reports::VerdictField(doc, "verdict"));
  }
  const reports::ReportConfig config = reports::LoadReportConfig(file);
  ReportJobOptions o;
  o.out = dir;
  o.jobs = jobs;
  o.max_memory_bytes = max_memory;
  const auto t0 = std::chrono::steady_clock::now();
  const nlohmann::ordered_json job = RunReportJob(config, o);
  const std::string text = job.dump(2) + "\n";
  WriteFileAtomically(PathUnder(dir, "result.json"), text);
  // The renderers read the document as written, never the job's objects.
  const nlohmann::ordered_json doc = nlohmann::ordered_json::parse(text);
  RenderReport(doc, dir, dir, jobs);
  std::printf("  wall time %.1f s\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return verify::ExitCode(reports::VerdictField(doc, "verdict"));
}

/// An unsigned integer flag: digits only (no sign, no wrap), at most `max`.
std::uint64_t ParseUnsigned(const std::string& flag, const std::string& text, std::uint64_t max) {
  const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
  errno = 0;
  const unsigned long long v = digits ? std::strtoull(text.c_str(), nullptr, 10) : 0;
  if (!digits || errno == ERANGE || v > max) {
    throw ConfigError(flag + " = " + text + ": expected an integer in [0, " + std::to_string(max) + "]");
  }
  return v;
}

/// A byte count: digits with an optional K, M or G (powers of 1024), at least 1 MiB.
std::size_t ParseBytes(const std::string& flag, const std::string& text) {
  std::string digits = text;
  std::uint64_t scale = 1;
  if (!digits.empty()) {
    const char unit = digits.back();
    if (unit == 'K' || unit == 'k') scale = 1ULL << 10;
    if (unit == 'M' || unit == 'm') scale = 1ULL << 20;
    if (unit == 'G' || unit == 'g') scale = 1ULL << 30;
    if (scale != 1) digits.pop_back();
  }
  const std::uint64_t max = (1ULL << 50) / scale;  // 1 PiB: no wrap
  const std::string expected = "a size in bytes, or with K, M or G, from 1M to 1048576G";
  std::uint64_t n = 0;
  try {
    n = ParseUnsigned(flag, digits, max);
  } catch (const ConfigError&) {
    throw ConfigError(flag + " = " + text + ": expected " + expected);
  }
  if (n * scale < (1ULL << 20)) throw ConfigError(flag + " = " + text + ": expected " + expected);
  return static_cast<std::size_t>(n * scale);
}

/// A number flag through the one validator of the scenario fields (common/validate.h).
void CheckFinite(const std::string& flag, double v, bool positive) {
  Check("", flag, v, positive ? Range::Positive() : Range::Any());
}

}  // namespace

Invocation Parse(const std::vector<std::string>& args) {
  CLI::App app{"tricert: certifies the state-constrained flight controller of a tilt-rotor tricopter.\n"
               "Exit codes: 0 every required requirement passed, 1 one failed, 2 bad input, 3 inconclusive\n"
               "(or a required check not run), 4 firmware-check could not run, 128 + signal when interrupted."};
  app.set_version_flag("--version", std::string("tricert ") + reports::kVersion + " (" + reports::kGitRevision + ")");
  app.require_subcommand(1);

  Invocation v;
  std::string require = "all", seed_text, memory_text;
  const std::string memory_help =
      "Memory a flight with its checks may use, bytes or with K, M, G (default 4G); larger is refused before it flies";
  const std::string compare_help =
      "Also fly each flight in the other mode (continuous vs sampled) and report the difference in result.json "
      "(integration_budget.other_mode); a model difference, not in the verdict (default off)";
  const std::string require_help =
      "Requirements that decide the verdict and the exit code, comma-separated: BLF, LYAP, GAIN (or BLF-roll, ...), "
      "INT-BUDGET, ALLOC, ATTAIN, TRANS, or all (default all)";

  auto* sim_cmd = app.add_subcommand("simulate", "Fly one scenario closed-loop and check its requirements");
  sim_cmd->add_option("scenario", v.file, "Scenario TOML file")->required();
  sim_cmd->add_option("--gains", v.gains, "Gain set name, or PID for the [pid] baseline (default: the scenario's default_gains)");
  sim_cmd->add_option("--mode", v.mode, "continuous | sampled (default: the scenario's)")
      ->check(CLI::IsMember({"continuous", "sampled"}));
  sim_cmd->add_option("--seed", seed_text, "Noise seed, an integer in [0, 2^63 - 1] (default: the scenario's)");
  sim_cmd->add_option("--require", require, require_help);
  sim_cmd->add_option("--max-memory", memory_text, memory_help);
  sim_cmd->add_flag("--compare-modes", v.check.compare_modes, compare_help);
  sim_cmd->add_option("--out", v.out, "Output folder for trajectory.csv, result.json and verdict.json")->required();

  auto* chk = app.add_subcommand("check-gains", "Check the paper's decay-rate conditions per channel");
  chk->add_option("scenario", v.file, "Scenario TOML file")->required();
  chk->add_option("--gains", v.gains, "Gain set name (default: the scenario's default_gains)");

  auto* cmp = app.add_subcommand("compare", "Fly every controller of a scenario (BLF gain sets and PID) and tabulate IAE, ITAE, RMS, max error, overshoot, settling time, peak actuator use");
  cmp->add_option("scenario", v.file, "Scenario TOML file")->required();
  cmp->add_option("--mode", v.mode, "continuous | sampled (default: the scenario's)")
      ->check(CLI::IsMember({"continuous", "sampled"}));
  cmp->add_option("--seed", seed_text, "Noise seed, an integer in [0, 2^63 - 1] (default: the scenario's)");
  auto* from = cmp->add_option("--from", v.window_start_s, "Metrics from this time [s], before the flight's end (default: the whole flight)");
  cmp->add_option("--require", require, require_help);
  cmp->add_option("--max-memory", memory_text, memory_help);
  cmp->add_flag("--compare-modes", v.check.compare_modes, compare_help);
  cmp->add_option("--out", v.out, "Output folder: compare.csv, compare.json, one folder per controller")->required();

  auto* trim = app.add_subcommand("trim", "Hover trim and level-flight trims of the scenario's full vehicle, or which limit binds");
  trim->add_option("scenario", v.file, "Scenario TOML file (its [vehicle])")->required();
  trim->add_option("--airspeed", v.airspeeds, "Level-flight airspeeds [m/s], each finite and > 0 (default 15 18 22 25)");

  double rho_value = 0.0, m_value = 0.0;
  auto* prv = app.add_subcommand("prove", "Interval proof of the decay inequality V' + rho V - M <= 0 for one channel (rigorous: directed rounding, cos/sin with a proven error bound)");
  prv->add_option("scenario", v.file, "Scenario TOML file")->required();
  prv->add_option("--channel", v.prove.channel, "altitude | x | y | roll | pitch | yaw (default roll)");
  prv->add_option("--gains", v.prove.gains, "Gain set name (default: the scenario's default_gains)");
  prv->add_option("--eps", v.prove.eps, "Box: |e1| <= kb (1 - eps), eps in (0, 1) (default 0.05)");
  prv->add_option("--e2-max", v.prove.e2_max, "Box: |e2| bound, > 0 (default 1)");
  prv->add_option("--dtilde-max", v.prove.dtilde_max, "Box: |dtilde| bound, > 0 (default 1)");
  prv->add_option("--ef-max", v.prove.ef_max, "Box: |ef| bound, > 0 (default 1)");
  prv->add_option("--xi", v.prove.xi, "Bound on |d'|, >= 0 (default 0.5)");
  prv->add_option("--r-d", v.prove.r_d, "Bound on |alpha''|, >= 0 (default 0.5)");
  prv->add_option("--input-error", v.prove.input_error,
                  "Bound on |v_applied - v|, the input term's error (the firmware's rounding: tricert numerics), >= 0 (default 0)");
  prv->add_option("--arithmetic", v.arithmetic,
                  "float32 | q15_16: also prove with the firmware's rounding of the step as bounded disturbances "
                  "(attitude channels; float32 rigorous, q15_16 sampled) and compare the certified bounds");
  auto* rho_opt = prv->add_option("--rho", rho_value, "Decay rate to prove, >= 0 (default: the paper's rho of the gains)");
  auto* m_opt = prv->add_option("--m", m_value, "M, >= 0 (default: the paper's xi^2/2 + r_d^2/4)");
  std::string depth_text, boxes_text, iterations_text;
  prv->add_option("--max-depth", depth_text, "Branch-and-bound depth limit, in [1, 200] (default 60)");
  prv->add_option("--max-boxes", boxes_text, "Enclosure limit, in [1, 10^9] (default 200000)");
  prv->add_option("--search-iterations", iterations_text,
                  "Bisection steps of the largest-rho and smallest-M searches, in [0, 60] (default 12)");
  // The attack of the tight peak-gain bound (verify/attack.h, issue 16).
  std::string attack_seed_text;
  prv->add_flag("--attack", v.prove.attack, "Also fly adversarial inputs (bang-bang, random telegraph, square waves) on the "
                                            "exact error dynamics; report the largest |e1| against the tight bound");
  prv->add_option("--attack-seed", attack_seed_text, "Seed of --attack's random telegraph inputs, an integer in [0, 2^63 - 1] (default 1)");
  prv->add_option("--out", v.out, "Output folder for proof.json")->required();

  auto* cert = app.add_subcommand("certify", "Small-gain certificate of the whole cascade: every channel's bound for the "
                                             "composite loop with the scenario's disturbances (certificate.json: CERT-<ch>, CERT-CASCADE)");
  cert->add_option("scenario", v.file, "Scenario TOML file")->required();
  cert->add_option("--gains", v.certify.gains, "Gain set name (default: the scenario's default_gains)");
  cert->add_option("--noise-sigmas", v.certify.noise_sigmas,
                   "Bound of the Gaussian noise in standard deviations (plus the bias), in [1, 20] (default 6)");
  std::string cert_iterations_text;
  cert->add_option("--max-iterations", cert_iterations_text, "Iterations of the small-gain loop, in [1, 10^6] (default 20000)");
  cert->add_option("--out", v.out, "Output folder for certificate.json")->required();

  auto* run = app.add_subcommand("run", "Fly every gain set of each scenario in both modes; print the verdicts");
  run->add_option("scenarios", v.files, "Scenario TOML files")->required();
  run->add_option("--require", require, require_help);
  run->add_option("--max-memory", memory_text, memory_help);
  run->add_flag("--compare-modes", v.check.compare_modes, compare_help);
  run->add_option("--out", v.out, "Output folder (one subfolder per run, plus summary.json)")->required();
  run->add_flag("--strict", v.strict, "Exit 1 unless every run passes");
  std::string jobs_text;
  run->add_option("--jobs", jobs_text,
                  "Flights at once, in [1, 64] (default: the machine's hardware threads); results do not depend on it. "
                  "--max-memory applies to each flight");

  auto* mc = app.add_subcommand("montecarlo", "Fly a Monte-Carlo campaign (scenarios/README.md, Campaign files): one CSV row per run, "
                                "summary.json with exact confidence intervals; resumable, threads, MPI ranks under mpirun");
  mc->add_option("campaign", v.file, "Campaign TOML file")->required();
  mc->add_option("--out", v.out, "Output folder: campaign.json, runs.csv, summary.json (parts/ while it runs)")->required();
  std::string threads_text, run_text, budget_text;
  mc->add_option("--threads", threads_text, "Runs at once, in [1, 64] (default: the machine's hardware threads, shared by the "
                                            "MPI ranks on it); the results do not depend on it");
  mc->add_flag("--resume", v.resume, "Complete the campaign already in --out (skips the runs recorded)");

  auto* rp = app.add_subcommand("replay", "Re-fly one run of a campaign exactly, with its full trajectory and verdict (as simulate writes them)");
  rp->add_option("campaign", v.file, "Campaign TOML file")->required();
  rp->add_option("--run", run_text, "Run index, in [0, runs - 1]")->required();
  rp->add_option("--max-memory", memory_text, memory_help);
  rp->add_option("--out", v.out, "Output folder for trajectory.csv, result.json and verdict.json")->required();

  auto* fz = app.add_subcommand("falsify", "Search the campaign's dispersion box with CMA-ES (pagmo2) for the run closest to a barrier");
  fz->add_option("campaign", v.file, "Campaign TOML file")->required();
  fz->add_option("--budget", budget_text, "Flights of the search, in [10, 10^7]")->required();
  fz->add_option("--seed", seed_text, "CMA-ES seed, an integer in [0, 2^63 - 1] (default: the campaign's)");
  fz->add_option("--out", v.out, "Output folder: falsify.json, worst_point.toml")->required();

  auto* fw = app.add_subcommand("firmware-check", "Run the Cortex-M7 firmware build (four variants: -O2/-Os x -ffp-contract "
                                "off/fast) in qemu-system-arm on the scenario's recorded and envelope inputs; compare bit "
                                "for bit with the host float32 emulation; instructions per step, flash, RAM, stack. "
                                "Exit 4 when it could not run");
  fw->add_option("scenario", v.file, "Scenario TOML file")->required();
  fw->add_option("--out", v.out, "Output folder: firmware_check.json, firmware_check.md, one folder per controller")->required();
  std::string fw_envelope_text, fw_repeat_text, fw_dir_text, fw_qemu_text;
  double fw_timeout_s = 0.0, fw_rate_hz = 0.0;
  auto* fw_timeout = fw->add_option("--timeout", fw_timeout_s, "Wall time one emulator run may take before it is killed [s], > 0 (default 120)");
  fw->add_option("--envelope", fw_envelope_text, "Envelope inputs per controller, in [0, 100000] (default 300)");
  fw->add_option("--repeat", fw_repeat_text, "Calls of the step per timed record, in [1, 4096] (default 8; resolution 40/N instructions)");
  auto* fw_rate = fw->add_option("--rate", fw_rate_hz, "Controller rate for the CPU share [Hz], > 0 (default 1 / the scenario's sample period)");
  fw->add_option("--firmware-dir", fw_dir_text, "Folder of the harness ELFs (default: the build's firmware/target)");
  fw->add_option("--qemu", fw_qemu_text, "qemu-system-arm to run (default: the one found at configure time)");

  auto* nu = app.add_subcommand("numerics", "Firmware numerics: the controller step on float32 against MPFR and double "
                                "(errors in ulps, worst inputs, hazards) and the closed loop flown in float32");
  nu->add_option("scenario", v.file, "Scenario TOML file")->required();
  std::string samples_text;
  nu->add_option("--samples", samples_text, "Envelope samples, an integer in [0, 10^7] (default " +
                                                std::to_string(firmware::NumericsOptions{}.samples) + ")");
  nu->add_option("--seed", seed_text, "Sampling seed, an integer in [0, 2^63 - 1] (default: the scenario's)");
  nu->add_option("--out", v.out, "Output folder: numerics.json, numerics.md, histograms.csv, worst_inputs.csv, "
                                 "hazards.csv, closed_loop.csv")->required();

  auto* rep = app.add_subcommand("report", "The main job: fly the paper's cases, the transitions, the static certificates, the "
                                  "interval proof and a Monte-Carlo campaign; write result.json, index.html, junit.xml and the plots");
  v.file = "";
  rep->add_option("config", v.file, "Report TOML file (default scenarios/default_report.toml)");
  rep->add_option("--from", v.from, "Render index.html, junit.xml and the plots again from this result.json, without running");
  rep->add_option("--out", v.out, "Output folder")->required();
  rep->add_option("--jobs", jobs_text, "Stages and plots at once, in [1, 64] (default: the machine's hardware threads)");
  rep->add_option("--max-memory", memory_text, memory_help);

  // optbench (issue 15, tools/tricert/optbench_job.h): every value checked by OptbenchOptionsFrom.
  auto* ob = app.add_subcommand("optbench", "Benchmark IAO against AO, random search and pagmo2's DE, SADE, PSO, CMA-ES, ABC, GWO "
                                "at equal evaluations on shifted rotated functions and CEC 2014; write optbench.json, "
                                "summary.csv, ranks.md, convergence.csv and the convergence plots");
  ob->add_option("--out", v.optbench.out, "Output folder")->required();
  ob->add_flag("--quick", v.optbench.quick, "A few seconds: sphere, rastrigin, cec14_f1 at D = 10, 5 seeds, budget 100 D");
  ob->add_option("--seeds", v.optbench.seeds, "Runs per function, dimension and algorithm, in [1, 1000] (default 30)");
  ob->add_option("--budget-per-dim", v.optbench.budget_per_dim,
                 "Evaluations per run / D, in [1, 10^6] (default " + std::to_string(optimize::kDefaultBudgetPerDim) + ")");
  ob->add_option("--dims", v.optbench.dims, "Dimensions, comma-separated, each of 2, 10, 20, 30, 50, 100 (default 10,30)");
  ob->add_option("--functions", v.optbench.functions,
                 "Functions, comma-separated: sphere, elliptic, rosenbrock, rastrigin, ackley, griewank, levy, cec14_f1 ... "
                 "cec14_f30, or the groups classic, cec2014, default, all (default: default)");
  ob->add_option("--algorithms", v.optbench.algorithms, "Algorithms, comma-separated: IAO, AO, random, DE, SADE, PSO, CMA-ES, ABC, GWO (default all)");
  ob->add_option("--threads", v.optbench.threads, "Runs at once, in [1, 64] (default: the machine's hardware threads); the results do not depend on it");
  AddTuneCommand(app, &v.tune);  // tools/tricert/tune_job.h

  const auto known = [&app](const std::string& name) {
    for (const CLI::App* sub : app.get_subcommands({})) {
      if (sub->get_name() == name) return true;
    }
    return false;
  };
  if (!args.empty() && !args[0].empty() && args[0][0] != '-' && !known(args[0])) {
    throw UsageExit(2, "tricert: unknown subcommand '" + args[0] +
                           "': expected one of " + std::string(kCommands) + " (see --help)\n", true);
  }
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them reversed
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    std::ostringstream out, err;
    const int rc = app.exit(e, out, err);
    throw UsageExit(rc == 0 ? 0 : 2, rc == 0 ? out.str() : err.str(), rc != 0);
  }
  for (CLI::App* sub : app.get_subcommands()) v.command = sub->get_name();
  if (!v.out.empty() || v.command == "simulate" || v.command == "compare" || v.command == "run" || v.command == "prove" ||
      v.command == "montecarlo" || v.command == "replay" || v.command == "falsify" || v.command == "numerics" ||
      v.command == "firmware-check" || v.command == "report" || v.command == "certify") {
    if (v.out.empty()) throw ConfigError("--out = \"\": expected a folder");
  }
  if (!memory_text.empty()) v.max_memory_bytes = ParseBytes("--max-memory", memory_text);
  if (!jobs_text.empty()) {
    const std::uint64_t jobs = ParseUnsigned("--jobs", jobs_text, static_cast<std::uint64_t>(INT64_MAX));
    if (jobs < 1 || jobs > 64) throw ConfigError("--jobs = " + jobs_text + ": expected an integer in [1, 64]");
    v.jobs = static_cast<unsigned>(jobs);
  }
  if (!threads_text.empty()) {
    const std::uint64_t t = ParseUnsigned("--threads", threads_text, static_cast<std::uint64_t>(INT64_MAX));
    if (t < 1 || t > 64) throw ConfigError("--threads = " + threads_text + ": expected an integer in [1, 64]");
    v.threads = static_cast<unsigned>(t);
  }
  if (!run_text.empty()) v.run_index = ParseUnsigned("--run", run_text, 999999999);
  if (!budget_text.empty()) {
    v.budget = ParseUnsigned("--budget", budget_text, 10000000);
    if (v.budget < 10) throw ConfigError("--budget = " + budget_text + ": expected an integer in [10, 10^7]");
  }
  if (!samples_text.empty()) v.samples = ParseUnsigned("--samples", samples_text, 10000000);
  if (!seed_text.empty()) v.seed = ParseUnsigned("--seed", seed_text, static_cast<std::uint64_t>(INT64_MAX));
  if (from->count() > 0) CheckFinite("--from", v.window_start_s, false);
  for (double a : v.airspeeds) CheckFinite("--airspeed", a, true);
  if (rho_opt->count() > 0) v.prove.rho = rho_value;
  if (m_opt->count() > 0) v.prove.m = m_value;
  if (!depth_text.empty()) v.prove.max_depth = static_cast<int>(ParseUnsigned("--max-depth", depth_text, 200));
  if (!boxes_text.empty()) v.prove.max_boxes = ParseUnsigned("--max-boxes", boxes_text, 1000000000ULL);
  if (!attack_seed_text.empty()) v.prove.attack_options.seed = ParseUnsigned("--attack-seed", attack_seed_text, static_cast<std::uint64_t>(INT64_MAX));
  if (!iterations_text.empty()) v.prove.search_iterations = static_cast<int>(ParseUnsigned("--search-iterations", iterations_text, 60));
  if (fw_timeout->count() > 0) {
    CheckFinite("--timeout", fw_timeout_s, true);
    v.firmware.timeout_s = fw_timeout_s;
  }
  if (fw_rate->count() > 0) {
    CheckFinite("--rate", fw_rate_hz, true);
    v.firmware.rate_hz = fw_rate_hz;
  }
  if (!fw_envelope_text.empty()) v.firmware.envelope_inputs = static_cast<int>(ParseUnsigned("--envelope", fw_envelope_text, 100000));
  if (!fw_repeat_text.empty()) {
    const std::uint64_t r = ParseUnsigned("--repeat", fw_repeat_text, 4096);
    if (r < 1) throw ConfigError("--repeat = " + fw_repeat_text + ": expected an integer in [1, 4096]");
    v.firmware.repeat = static_cast<std::uint32_t>(r);
  }
  if (!fw_dir_text.empty()) {
    for (auto& b : v.firmware.builds) b.elf = std::filesystem::path(fw_dir_text) / ("harness_" + b.name + ".elf");
  }
  if (!fw_qemu_text.empty()) v.firmware.qemu = fw_qemu_text;
  if (v.command == "optbench") OptbenchOptionsFrom(v.optbench);  // a bad flag is refused before any run
  v.check.require = verify::RequirementFilter::Parse(require);
  if (v.command == "tune") CheckTuneArgs(&v.tune);
  if (!cert_iterations_text.empty()) {
    v.certify.max_iterations = static_cast<int>(ParseUnsigned("--max-iterations", cert_iterations_text, 1000000));
  }
  if (v.command == "certify") CheckFinite("--noise-sigmas", v.certify.noise_sigmas, true);
  return v;
}

int Execute(const Invocation& v) {
  if (v.command == "simulate") return Simulate(v.file, v.gains, v.mode, v.seed, v.check, v.out, v.max_memory_bytes);
  if (v.command == "check-gains") return CheckGains(v.file, v.gains);
  if (v.command == "trim") return Trim(v.file, v.airspeeds);
  if (v.command == "prove") return Prove(v.file, v.prove, v.out, v.arithmetic);
  if (v.command == "certify") return Certify(v.file, v.certify, v.out);
  if (v.command == "compare") return Compare(v.file, v.mode, v.seed, v.check, v.out, v.window_start_s, v.max_memory_bytes);
  if (v.command == "run") return Run(v.files, v.check, v.out, v.strict, v.max_memory_bytes, v.jobs);
  if (v.command == "montecarlo") return MonteCarlo(v.file, v.out, v.threads, v.resume);
  if (v.command == "replay") return Replay(v.file, v.run_index, v.out, v.max_memory_bytes);
  if (v.command == "falsify") return Falsify(v.file, v.budget, v.seed, v.out);
  if (v.command == "numerics") return Numerics(v.file, v.out, v.samples, v.seed);
  if (v.command == "firmware-check") return FirmwareCheck(v.file, v.firmware, v.out);
  if (v.command == "optbench") return RunOptbench(v.optbench);
  if (v.command == "report") {
    if (!v.from.empty() && !v.file.empty()) {
      throw ConfigError("report " + v.file + " --from " + v.from + ": expected a report file or --from, not both");
    }
    return Report(v.file.empty() ? std::string(kDefaultReport) : v.file, v.from, v.out, v.jobs, v.max_memory_bytes);
  }
  if (v.command == "tune") return RunTune(v.tune);
  throw ConfigError(std::string("no subcommand: expected one of ") + kCommands);
}

int Main(int argc, char** argv) {
  InstallInterruptHandlers();
  try {
    const Invocation v = Parse(std::vector<std::string>(argv + 1, argv + argc));
    return Execute(v);
  } catch (const UsageExit& e) {
    std::fputs(e.what(), e.to_stderr() ? stderr : stdout);
    return e.code();
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "tricert: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const IoError& e) {
    std::fprintf(stderr, "tricert: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const InterruptedError& e) {
    std::fprintf(stderr, "tricert: %s (signal %d); temporaries removed\n", e.what(), InterruptSignal());
    return 128 + (InterruptSignal() != 0 ? InterruptSignal() : 2);
  } catch (const SimulationError& e) {
    std::fprintf(stderr, "tricert: error: %s\n", e.what());
    return kExitInconclusive;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tricert: internal error: %s\n", e.what());
    return kExitInconclusive;
  }
}

}  // namespace tricert::cli
