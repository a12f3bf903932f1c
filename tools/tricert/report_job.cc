// `tricert report`: the stages, the report's requirements and claims, the plot plan
// (tools/tricert/report_job.h). Every number here comes from a pipeline's typed result;
// this file only calls the pipelines, names the evidence and states what the paper claims.

#include "tools/tricert/report_job.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "common/interrupt.h"
#include "common/output_folder.h"
#include "common/parallel.h"
#include "common/validate.h"
#include "controller/gains.h"
#include "firmware/arithmetic_certificate.h"
#include "firmware/firmware_check.h"
#include "firmware/numerics.h"
#include "model/control_plant.h"
#include "montecarlo/campaign.h"
#include "montecarlo/recheck.h"
#include "montecarlo/runner.h"
#include "montecarlo/statistics.h"
#include "reports/campaign_writer.h"
#include "reports/certificate_writer.h"
#include "reports/numerics_writer.h"
#include "reports/compare_writer.h"
#include "reports/proof_writer.h"
#include "reports/run_writer.h"
#include "sim/scenario.h"
#include "verify/cascade_certificate.h"
#include "verify/check_flight.h"
#include "verify/compare.h"
#include "verify/prove.h"

namespace tricert::cli {

namespace {

using json = nlohmann::ordered_json;
namespace fs = std::filesystem;
using reports::StageConfig;
using reports::StageKind;
using verify::Verdict;

/// Moment limits at or above this are the control-oriented model's "unlimited" (1e6 N m).
constexpr double kUnlimitedMomentNm = 1e5;

/// Claim: Case 2's observers track the disturbance when RMS(dhat - d) after the scenario's
/// observer_after_s stays below this fraction of the RMS of d itself (the paper shows the
/// estimate on top of the disturbance; doc 01 s7 measured 0.06-0.08 m/s^2 against a
/// disturbance of ~0.5 m/s^2 RMS).
constexpr double kObserverRmsFraction = 0.25;

/// One requirement of the report: a flight's requirement, or a stage's own.
struct ReportRequirement {
  std::string id;        ///< "<stage>.<controller>-<mode>.<flight requirement id>" or "<stage>.<ID>"
  std::string stage;
  std::string check;     ///< the check that decided it, in words with its source file
  std::string requires_;
  std::string source;
  Verdict verdict{Verdict::kNotRun};
  bool required{true};
  std::string summary;
  std::string evidence_file;   ///< relative to --out
  std::string evidence_field;  ///< the JSON path in that file
};

enum class ClaimStatus { kSupported, kContradicted, kNotChecked };
const char* ClaimStatusName(ClaimStatus s) {
  switch (s) {
    case ClaimStatus::kSupported: return "supported";
    case ClaimStatus::kContradicted: return "contradicted";
    case ClaimStatus::kNotChecked: return "not_checked";
  }
  return "not_checked";
}

struct Claim {
  std::string id, paper, rule, found;
  ClaimStatus status{ClaimStatus::kNotChecked};
  std::vector<std::string> evidence;  ///< requirement ids or files
};

struct FlightRecord {
  const sim::Scenario* scenario{nullptr};
  verify::CheckedFlight flight;
  std::string controller;
  bool candidate{true};
  std::string dir;  ///< relative to --out
};

/// A stage ready to run: its inputs loaded and checked.
struct PreparedStage {
  const StageConfig* cfg{nullptr};
  std::optional<sim::Scenario> scenario;
  std::optional<montecarlo::Campaign> campaign;
  verify::RequirementFilter filter;
  std::string gains;  ///< resolved gain set (flight, gains, prove) or candidate (compare)
};

struct StageOutcome {
  bool run{false};
  std::string reason;  ///< why it did not run
  double wall_s{0};
  json result = json::object();
  std::vector<std::string> files;
  std::vector<ReportRequirement> requirements;
  std::vector<FlightRecord> flights;
  std::vector<verify::FlightMetrics> metrics;
  std::vector<controller::GainAnalysis> gains;
  std::optional<verify::ChannelProof> proof;
  std::optional<verify::CascadeCertificate> certificate;
  std::optional<montecarlo::CampaignSummary> campaign;
  std::optional<firmware::NumericsReport> numerics;
};

std::optional<sim::Mode> ModeOf(const std::string& s) {
  if (s.empty()) return std::nullopt;
  return s == "continuous" ? sim::Mode::kContinuous : sim::Mode::kSampled;
}

const char* CheckOf(verify::RequirementKind k) {
  switch (k) {
    case verify::RequirementKind::kBarrier: return "barrier monitor of the true error (verify/barrier.h)";
    case verify::RequirementKind::kLyapunov: return "Lyapunov envelope V <= B (verify/envelope.h)";
    case verify::RequirementKind::kGain: return "gain conditions, rho > 0 (controller/gains.h)";
    case verify::RequirementKind::kIntegrationBudget: return "integration error budget (verify/budget.h)";
    case verify::RequirementKind::kActuators: return "actuator limits and allocation shortfall (sim/simulate.h)";
    case verify::RequirementKind::kAttainability: return "attainable moment set, CGAL hulls (verify/attainability.h)";
    case verify::RequirementKind::kTransition: return "transition statistics (sim/transition_stats.h)";
    case verify::RequirementKind::kCertificate: return "small-gain certificate of the cascade (verify/cascade_certificate.h)";
  }
  return "verify::CheckFlight";
}

std::string Rel(const fs::path& p) { return p.generic_string(); }

/// Loads and checks one stage's inputs; a ConfigError names the stage and keeps the file's
/// own position.
PreparedStage Prepare(const StageConfig& cfg) {
  PreparedStage p;
  p.cfg = &cfg;
  const std::string where = cfg.where + "stage '" + cfg.id + "': ";
  try {
    if (cfg.kind == StageKind::kCompare || cfg.kind == StageKind::kFlight || cfg.kind == StageKind::kGains ||
        cfg.kind == StageKind::kProve || cfg.kind == StageKind::kCertify) {
      p.scenario = sim::LoadScenario(cfg.scenario);
      const sim::Scenario& s = *p.scenario;
      const std::string& name = cfg.kind == StageKind::kCompare ? cfg.candidate : cfg.gains;
      if (s.IsPid(name) && cfg.kind != StageKind::kFlight && cfg.kind != StageKind::kCompare) {
        throw ConfigError("gains = \"PID\": expected a BLF gain set (the PID baseline has no gain conditions)");
      }
      if (cfg.kind == StageKind::kCertify) {
        verify::CertifyRequest r;
        r.gains = name;
        verify::Validate(r, s);
      }
      p.gains = s.IsPid(name) ? name : s.Gains(name).name;
      if (const auto why = s.SkipReason(p.gains)) throw ConfigError("\"" + p.gains + "\" cannot fly " + s.name + ": " + *why);
      if (cfg.kind == StageKind::kProve) {
        verify::ProveRequest r;
        r.channel = cfg.channel;
        r.gains = p.gains;
        verify::Validate(r, s);
      }
    }
    if (cfg.kind == StageKind::kMonteCarlo) p.campaign = montecarlo::LoadCampaign(cfg.campaign);
    if (cfg.kind == StageKind::kNumerics || cfg.kind == StageKind::kFirmwareCheck) {
      p.scenario = sim::LoadScenario(cfg.scenario);
      if (p.scenario->transition) {
        throw ConfigError("scenario = \"" + cfg.scenario.string() +
                          "\": expected a scenario without [transition] (the firmware step flies the BLF or the PID law)");
      }
    }
    if (cfg.kind == StageKind::kProve && !cfg.arithmetic.empty() && cfg.channel != "roll" && cfg.channel != "pitch" &&
        cfg.channel != "yaw") {
      throw ConfigError("arithmetic = \"" + cfg.arithmetic + "\": expected an attitude channel (roll, pitch, yaw), not " +
                        cfg.channel);
    }
    p.filter = verify::RequirementFilter::Parse(cfg.require, "stage." + cfg.id + ".require");
  } catch (const ConfigError& e) {
    throw ConfigError(where + e.what());
  }
  return p;
}

ReportRequirement FromFlight(const std::string& stage, const FlightRecord& r, const verify::Requirement& q) {
  const std::string flight = r.controller + "-" + sim::ModeName(r.flight.result.mode);
  ReportRequirement x;
  x.id = stage + "." + flight + "." + q.id;
  x.stage = stage;
  x.check = CheckOf(q.kind);
  x.requires_ = q.requires_;
  x.source = q.source;
  x.verdict = q.verdict;
  x.required = q.required && r.candidate;
  x.summary = r.candidate ? q.summary : q.summary + " (baseline: reported, not deciding)";
  x.evidence_file = r.dir + "/verdict.json";
  x.evidence_field = "requirements[id=" + q.id + "].evidence";
  return x;
}

/// The flight's folder under --out, taken before it flies (one writer).
struct FlightSlot {
  std::string rel;
  std::unique_ptr<OutputFolder> folder;
};
FlightSlot TakeFlightFolder(const fs::path& out, const std::string& stage, const std::string& controller, sim::Mode mode) {
  FlightSlot f;
  f.rel = Rel(fs::path("flights") / stage / (controller + "-" + sim::ModeName(mode)));
  f.folder = std::make_unique<OutputFolder>(PathUnder(out, f.rel));
  return f;
}

sim::Mode ModeFlown(const sim::Scenario& s, const std::string& mode) {
  return ModeOf(mode).value_or(s.integration.mode);
}

StageOutcome RunCompare(const PreparedStage& p, const ReportJobOptions& o, int threads) {
  const StageConfig& cfg = *p.cfg;
  const sim::Scenario& s = *p.scenario;
  StageOutcome st;
  sim::RunOptions opt;
  opt.mode = ModeOf(cfg.mode);
  opt.cancel = &InterruptFlag();
  opt.max_memory_bytes = o.max_memory_bytes;
  verify::CheckOptions check;
  check.require = p.filter;
  check.threads = threads;
  const sim::Mode mode = ModeFlown(s, cfg.mode);
  std::vector<FlightSlot> slots;
  for (const auto& name : s.ControllerNames()) slots.push_back(TakeFlightFolder(o.out, cfg.id, name, mode));
  verify::Comparison c = verify::CompareControllers(s, opt, {}, -1e308, check);
  const auto names = s.ControllerNames();
  for (std::size_t i = 0; i < c.flights.size(); ++i) {
    reports::WriteRunOutputs(*slots[i].folder, s, c.flights[i]);
    FlightRecord r{&s, std::move(c.flights[i]), names[i], names[i] == p.gains, slots[i].rel};
    for (const auto& q : r.flight.requirements) st.requirements.push_back(FromFlight(cfg.id, r, q));
    st.files.push_back(r.dir + "/trajectory.csv");
    st.files.push_back(r.dir + "/result.json");
    st.files.push_back(r.dir + "/verdict.json");
    st.flights.push_back(std::move(r));
  }
  c.flights.clear();
  const fs::path dir = fs::path("stages") / cfg.id;
  WriteFileAtomically(PathUnder(o.out, dir / "compare.csv"), reports::ComparisonCsv(c.metrics));
  WriteFileAtomically(PathUnder(o.out, dir / "compare.json"), reports::CompareJson(s, c, -1e308).dump(2) + "\n");
  st.files.push_back(Rel(dir / "compare.csv"));
  st.files.push_back(Rel(dir / "compare.json"));
  json skipped = json::array();
  for (const auto& [name, why] : c.skipped) skipped.push_back({{"controller", name}, {"reason", why}});
  st.result = {{"scenario", s.name}, {"mode", sim::ModeName(mode)}, {"candidate", p.gains},
               {"controllers", names}, {"skipped", skipped}, {"table", reports::ComparisonJson(c.metrics)}};
  st.metrics = std::move(c.metrics);
  return st;
}

StageOutcome RunFlight(const PreparedStage& p, const ReportJobOptions& o, int threads) {
  const StageConfig& cfg = *p.cfg;
  const sim::Scenario& s = *p.scenario;
  StageOutcome st;
  sim::RunOptions opt;
  opt.gains = p.gains;
  opt.mode = ModeOf(cfg.mode);
  opt.seed = cfg.seed;
  opt.cancel = &InterruptFlag();
  opt.max_memory_bytes = o.max_memory_bytes;
  verify::CheckOptions check;
  check.require = p.filter;
  check.threads = threads;
  FlightSlot slot = TakeFlightFolder(o.out, cfg.id, p.gains, ModeFlown(s, cfg.mode));
  // required = false: a baseline flight (say the paper's gain set beside the candidate's),
  // its requirements reported, not deciding.
  FlightRecord r{&s, verify::CheckFlight(s, opt, check), p.gains, cfg.required, slot.rel};
  reports::WriteRunOutputs(*slot.folder, s, r.flight);
  for (const auto& q : r.flight.requirements) st.requirements.push_back(FromFlight(cfg.id, r, q));
  st.files = {r.dir + "/trajectory.csv", r.dir + "/result.json", r.dir + "/verdict.json"};
  st.result = {{"scenario", s.name}, {"controller", p.gains}, {"mode", sim::ModeName(r.flight.result.mode)},
               {"seed", r.flight.result.seed}, {"verdict", verify::VerdictName(r.flight.verdict)},
               {"reasons", r.flight.reasons}, {"flight", r.dir}};
  st.flights.push_back(std::move(r));
  return st;
}

StageOutcome RunGains(const PreparedStage& p) {
  const StageConfig& cfg = *p.cfg;
  const sim::Scenario& s = *p.scenario;
  StageOutcome st;
  const sim::GainSet& g = s.Gains(p.gains);
  json channels = json::array();
  bool all = true;
  std::string found;
  for (int i = 0; i < s.NumChannels(); ++i) {
    const controller::GainAnalysis a = controller::AnalyzeGains(g.channel[i]);
    st.gains.push_back(a);
    all = all && a.Guaranteed();
    channels.push_back({{"channel", model::ChannelName(i)}, {"rho", a.rho}, {"binding", a.binding},
                        {"c_a", a.term_c_a}, {"c_b_minus_half", a.term_c_b}, {"l_minus_1", a.term_l},
                        {"inv_2tau_minus_quarter", a.term_tau}, {"guaranteed", a.Guaranteed()}});
    found += std::string(found.empty() ? "" : ", ") + model::ChannelName(i) + " rho = " + FormatMeasured(a.rho) +
             " (" + a.binding + ")";
  }
  st.result = {{"scenario", s.name}, {"gains", g.name}, {"channels", channels}};
  ReportRequirement x;
  x.id = cfg.id + ".GAINS";
  x.stage = cfg.id;
  x.check = "check-gains: the paper's decay-rate conditions (controller/gains.h)";
  x.requires_ = "rho = min(c_a, c_b - 1/2, l - 1, 1/(2 tau) - 1/4) > 0 in every channel of gain set " + g.name;
  x.source = "paper Theorem 1, doc 01 s5";
  x.verdict = all ? Verdict::kPass : Verdict::kFail;
  x.required = cfg.required;
  x.summary = found + (cfg.required ? "" : " (baseline: reported, not deciding)");
  x.evidence_file = "result.json";
  x.evidence_field = "stages[id=" + cfg.id + "].result.channels";
  st.requirements.push_back(x);
  return st;
}

/// The cascade certificate (issue 16 part 2): certificate.json, and one requirement per
/// CERT-<ch> and CERT-CASCADE, the stage's id in front.
StageOutcome RunCertify(const PreparedStage& p, const ReportJobOptions& o) {
  const StageConfig& cfg = *p.cfg;
  StageOutcome st;
  verify::CertifyRequest r;
  r.gains = p.gains;
  verify::CascadeCertificate c = verify::CertifyCascade(*p.scenario, r);
  const fs::path file = fs::path("stages") / cfg.id / "certificate.json";
  WriteFileAtomically(PathUnder(o.out, file), reports::CertificateJson(*p.scenario, c).dump(2) + "\n");
  st.files.push_back(Rel(file));
  for (const verify::Requirement& q : c.requirements) {
    ReportRequirement x;
    x.id = cfg.id + "." + q.id;
    x.stage = cfg.id;
    x.check = CheckOf(q.kind);
    x.requires_ = q.requires_;
    x.source = q.source;
    x.verdict = q.verdict;
    x.required = cfg.required;
    x.summary = q.summary;
    x.evidence_file = Rel(file);
    x.evidence_field = "requirements[id=" + q.id + "].evidence";
    st.requirements.push_back(x);
  }
  json channels = json::object();
  for (const verify::ChannelCertificate& ch : c.channels) {
    channels[model::ChannelName(ch.channel)] = {{"verdict", verify::VerdictName(ch.verdict)},
                                                {"e1_bound", ch.e1_bound}, {"kb", ch.kb}};
  }
  st.result = {{"scenario", c.scenario}, {"gains", c.gains}, {"verdict", verify::VerdictName(c.verdict)},
               {"method", c.method}, {"closed", c.closed}, {"why", c.why}, {"channels", channels},
               {"certificate", Rel(file)}};
  st.certificate = std::move(c);
  return st;
}

StageOutcome RunProve(const PreparedStage& p, const ReportJobOptions& o) {
  const StageConfig& cfg = *p.cfg;
  StageOutcome st;
  verify::ProveRequest r;
  r.channel = cfg.channel;
  r.gains = p.gains;
  verify::ChannelProof proof = verify::ProveChannel(*p.scenario, r);
  const fs::path file = fs::path("stages") / cfg.id / "proof.json";
  const json j = reports::ProofJson(proof);
  WriteFileAtomically(PathUnder(o.out, file), j.dump(2) + "\n");
  st.files.push_back(Rel(file));
  ReportRequirement x;
  x.id = cfg.id + ".PROOF-" + proof.channel;
  x.stage = cfg.id;
  x.check = "prove: interval branch and bound of V' + rho V - M <= 0 (verify/prove.h)";
  x.requires_ = "the decay inequality holds on the whole box, and {V <= c} is a certified invariant set";
  x.source = "paper Theorem 1 (one channel), doc 02 s2";
  x.verdict = proof.verdict;
  x.required = cfg.required;
  const auto& cert = proof.at_rho_m;
  x.summary = std::string(proof.verdict == Verdict::kPass ? "proved" : proof.verdict == Verdict::kFail ? "refuted" : "not closed") +
              " at rho = " + FormatMeasured(proof.problem.rho) + ", M = " + FormatMeasured(proof.problem.m) + " (" +
              std::to_string(proof.proof.proved) + " boxes proved, " + std::to_string(proof.proof.refuted) + " refuted, " +
              std::to_string(proof.proof.inconclusive) + " open); " +
              (cert.certified ? "certified |e1| <= " + FormatMeasured(cert.e1_bound) + " < kb = " + FormatMeasured(proof.problem.kb)
                              : "not certified: " + cert.why);
  x.evidence_file = Rel(file);
  x.evidence_field = "verdict, proof, certificates";
  st.requirements.push_back(x);
  st.result = {{"scenario", proof.scenario}, {"channel", proof.channel}, {"gains", proof.gains},
               {"verdict", verify::VerdictName(proof.verdict)}, {"rho", proof.problem.rho}, {"m", proof.problem.m},
               {"kb", proof.problem.kb}, {"largest_rho", proof.rho_search.value}, {"smallest_m", proof.m_search.value},
               {"certified", cert.certified}, {"certified_e1_bound", cert.certified ? json(cert.e1_bound) : json(nullptr)},
               {"proof", Rel(file)}};
  if (!cfg.arithmetic.empty()) {
    const sim::ControllerArithmetic a =
        cfg.arithmetic == "q15_16" ? sim::ControllerArithmetic::kQ15_16 : sim::ControllerArithmetic::kFloat32;
    const firmware::ArithmeticCertificate c = firmware::CertifyArithmetic(*p.scenario, r, a);
    const fs::path afile = fs::path("stages") / cfg.id / "arithmetic_certificate.json";
    const fs::path pfile = fs::path("stages") / cfg.id / (std::string("proof_") + sim::ArithmeticName(a) + ".json");
    WriteFileAtomically(PathUnder(o.out, afile), reports::ArithmeticCertificateJson(c).dump(2) + "\n");
    WriteFileAtomically(PathUnder(o.out, pfile), reports::ProofJson(c.firmware).dump(2) + "\n");
    st.files.push_back(Rel(afile));
    st.files.push_back(Rel(pfile));
    ReportRequirement y;
    y.id = cfg.id + ".PROOF-" + proof.channel + "-" + sim::ArithmeticName(a);
    y.stage = cfg.id;
    y.check = std::string("prove --arithmetic ") + sim::ArithmeticName(a) +
              ": the proof with the firmware's rounding as bounded disturbances (firmware/arithmetic_certificate.h)";
    y.requires_ = "the certified |e1| bound holds for the firmware's arithmetic";
    y.source = "issue 13, doc 02 s2, doc 05";
    // Q15.16's errors are sampled, not bounded: an estimate decides nothing.
    y.verdict = !c.errors.rigorous ? Verdict::kInconclusive
                : c.firmware_bound ? Verdict::kPass
                : c.firmware.verdict == Verdict::kFail ? Verdict::kFail : Verdict::kInconclusive;
    y.required = cfg.required && c.errors.rigorous;
    const double kb = proof.problem.kb;
    const auto b = [kb](const std::optional<double>& v) {
      return v ? FormatMeasured(*v, 4) + " rad (" + FormatMeasured(*v / kb, 4) + " kb)" : std::string("not certified");
    };
    y.summary = std::string(c.errors.rigorous ? "rigorous" : "sampled estimate") + ": input error " +
                FormatMeasured(c.errors.input_error, 3) + " rad/s^2, xi + " + FormatMeasured(c.errors.xi_extra, 3) +
                ", r_d + " + FormatMeasured(c.errors.r_d_extra, 3) + "; certified bound " + b(c.exact_bound) +
                " in real arithmetic, " + b(c.firmware_bound) + " in " + sim::ArithmeticName(a);
    y.evidence_file = Rel(afile);
    y.evidence_field = "errors, exact, firmware, bound_moved";
    st.requirements.push_back(y);
    st.result["arithmetic"] = {{"arithmetic", sim::ArithmeticName(a)}, {"rigorous", c.errors.rigorous},
                               {"input_error", c.errors.input_error},
                               {"exact_bound", c.exact_bound ? json(*c.exact_bound) : json(nullptr)},
                               {"firmware_bound", c.firmware_bound ? json(*c.firmware_bound) : json(nullptr)},
                               {"certificate", Rel(afile)}};
  }
  st.proof = std::move(proof);
  return st;
}

/// The firmware numerics analysis (firmware/numerics.h): its files under the stage's folder;
/// the closed loop in float32 keeping every barrier verdict decides, Q15.16's and the NaN
/// hazard are reported beside it.
StageOutcome RunNumerics(const PreparedStage& p, const ReportJobOptions& o) {
  const StageConfig& cfg = *p.cfg;
  StageOutcome st;
  firmware::NumericsOptions no;
  no.samples = cfg.samples;
  no.seed = p.scenario->seed;
  const firmware::NumericsReport r = firmware::AnalyzeNumerics(*p.scenario, no);
  const fs::path dir = fs::path("stages") / cfg.id;
  const std::vector<std::pair<std::string, std::string>> files = {
      {"numerics.json", reports::NumericsJson(r).dump(2) + "\n"},
      {"numerics.md", reports::NumericsMarkdown(r)},
      {"histograms.csv", reports::NumericsHistogramsCsv(r)},
      {"worst_inputs.csv", reports::NumericsWorstInputsCsv(r)},
      {"hazards.csv", reports::NumericsHazardsCsv(r)},
      {"closed_loop.csv", reports::NumericsClosedLoopCsv(r)}};
  for (const auto& [name, text] : files) {
    WriteFileAtomically(PathUnder(o.out, dir / name), text);
    st.files.push_back(Rel(dir / name));
  }
  json types = json::array();
  for (const firmware::TypeReport& t : r.types) {
    ReportRequirement x;
    x.id = cfg.id + ".NUMERICS-" + t.type;
    x.stage = cfg.id;
    x.check = "tricert numerics: the controller flown closed loop in " + t.type + " against double (firmware/numerics.h)";
    x.requires_ = "every barrier verdict of the " + t.type + " flights equal to double's, none crossed";
    x.source = "issue 13, doc 05";
    bool kept = !t.closed_loop.empty();
    double lost = 0.0;
    for (const auto& f : t.closed_loop) {
      kept = kept && f.barrier_t == f.barrier_double && f.barrier_t == Verdict::kPass;
      lost = std::max(lost, f.max_margin_lost);
    }
    const bool is_float = t.type == std::string("float32");
    x.verdict = t.closed_loop.empty() ? Verdict::kNotRun : kept ? Verdict::kPass : Verdict::kFail;
    x.required = cfg.required && is_float;  // the chip computes float32; Q15.16 is for boards without an FPU
    x.summary = std::to_string(t.closed_loop.size()) + " flights; barrier margin lost at most " + FormatMeasured(lost, 3) +
                "; open loop: max ulps of the moments " + FormatMeasured(t.recorded.group_max_ulps[1], 3) +
                " (recorded), " + std::to_string(t.events.overflow) + " saturations";
    x.evidence_file = Rel(dir / "numerics.json");
    x.evidence_field = "types[" + t.type + "].closed_loop";
    st.requirements.push_back(x);
    types.push_back({{"type", t.type}, {"max_margin_lost", lost}, {"barrier_kept", kept},
                     {"moments_max_ulps_recorded", t.recorded.group_max_ulps[1]}});
  }
  st.result = {{"scenario", r.scenario}, {"samples", cfg.samples}, {"types", types}, {"numerics", Rel(dir / "numerics.json")}};
  st.numerics = r;
  return st;
}

/// The Cortex-M7 build run in QEMU against the host float32 emulation
/// (firmware/firmware_check.h): "not run" with the reason when the cross tools are absent.
StageOutcome RunFirmwareCheck(const PreparedStage& p, const ReportJobOptions& o) {
  const StageConfig& cfg = *p.cfg;
  StageOutcome st;
  const fs::path dir = fs::path("stages") / cfg.id;
  const firmware::FirmwareCheckResult r = firmware::RunFirmwareCheck(*p.scenario, firmware::FirmwareCheckOptions{},
                                                                      PathUnder(o.out, dir));
  st.files = {Rel(dir / "firmware_check.json"), Rel(dir / "firmware_check.md")};
  ReportRequirement x;
  x.id = cfg.id + ".FIRMWARE";
  x.stage = cfg.id;
  x.check = "tricert firmware-check: the Cortex-M7 ELFs in qemu-system-arm against the host float32 emulation";
  x.requires_ = "the -ffp-contract=off builds compute what the host emulation computes (the listed libm ulps aside)";
  x.source = "issue 13, doc 05";
  x.verdict = r.verdict;
  x.required = cfg.required;
  std::string per;
  for (const auto& b : r.builds) {
    per += (per.empty() ? "" : "; ") + b.build.name + ": " + verify::VerdictName(b.verdict);
    if (!b.reason.empty()) per += " (" + b.reason + ")";
  }
  x.summary = per.empty() ? std::string("no build") : per;
  x.evidence_file = Rel(dir / "firmware_check.json");
  x.evidence_field = "verdict, builds";
  st.requirements.push_back(x);
  st.result = {{"scenario", r.scenario}, {"verdict", verify::VerdictName(r.verdict)}, {"wall_s", r.wall_s},
               {"firmware_check", Rel(dir / "firmware_check.json")}};
  if (r.verdict == Verdict::kNotRun) st.reason = per;
  return st;
}

StageOutcome RunMonteCarlo(const PreparedStage& p, const ReportJobOptions& o, int threads) {
  const StageConfig& cfg = *p.cfg;
  const montecarlo::Campaign& c = *p.campaign;
  StageOutcome st;
  const fs::path dir = fs::path("montecarlo") / cfg.id;
  montecarlo::RunnerOptions ro;
  ro.out = PathUnder(o.out, dir);
  ro.threads = cfg.threads != 0 ? cfg.threads : threads;
  // The rows are a pure function of the campaign (its hash is checked): a completed
  // campaign of an earlier report is read, not re-flown, and the stage says so.
  ro.resume = true;
  ro.cancel = &InterruptFlag();
  const montecarlo::CampaignRun run = montecarlo::RunCampaign(c, ro);
  montecarlo::CampaignSummary s = montecarlo::Summarise(c, run.records);
  s.recheck = montecarlo::Recheck(c, run.records, ro.threads, ro.cancel);
  WriteFileAtomically(PathUnder(o.out, dir / "summary.json"), reports::CampaignSummaryJson(s).dump(2) + "\n");
  st.files = {Rel(dir / "runs.csv"), Rel(dir / "summary.json")};
  const auto& v = s.any_violation;
  const double target = c.target_p.value_or(s.smallest_boundable_p);
  const bool budgeted = s.recheck->status == montecarlo::RecheckStatus::kBudgeted ||
                        s.recheck->status == montecarlo::RecheckStatus::kNotNeeded;
  ReportRequirement x;
  x.id = cfg.id + ".MC-BLF";
  x.stage = cfg.id;
  x.check = "Monte-Carlo campaign with the Clopper-Pearson interval (montecarlo/statistics.h) and the recheck (montecarlo/recheck.h)";
  x.requires_ = "P(some barrier crossed) <= " + FormatNumber(target) + " at 95 % confidence (one-sided Clopper-Pearson), "
                "the campaign's barrier verdicts budgeted";
  x.source = "doc 04";
  x.verdict = v.x > 0 && v.estimate > target ? Verdict::kFail
              : (v.upper_one_sided <= target && budgeted) ? Verdict::kPass : Verdict::kInconclusive;
  x.required = cfg.required;
  x.summary = std::to_string(v.x) + " of " + std::to_string(v.n) + " flown runs crossed a barrier; 95 % upper bound " +
              FormatMeasured(v.upper_one_sided, 3) + " against " + FormatNumber(target) + "; recheck: " +
              montecarlo::RecheckStatusName(s.recheck->status) +
              (run.resumed > 0 ? "; " + std::to_string(run.resumed) + " runs read from an earlier report's campaign" : "");
  x.evidence_file = Rel(dir / "summary.json");
  x.evidence_field = "any_violation, recheck";
  st.requirements.push_back(x);
  st.result = {{"campaign", c.name}, {"campaign_hash", c.hash}, {"runs", c.runs}, {"seed", c.seed},
               {"flown_now", run.flown_here}, {"resumed", run.resumed}, {"campaign_wall_s", run.wall_s},
               {"summary", Rel(dir / "summary.json")}};
  st.campaign = std::move(s);
  return st;
}

/// One stage (the stage interface): runs and gives typed results, or does not run and says why.
StageOutcome RunStage(const PreparedStage& p, const ReportJobOptions& o, int threads) {
  const auto t0 = std::chrono::steady_clock::now();
  StageOutcome st;
  switch (p.cfg->kind) {
    case StageKind::kCompare: st = RunCompare(p, o, threads); break;
    case StageKind::kFlight: st = RunFlight(p, o, threads); break;
    case StageKind::kGains: st = RunGains(p); break;
    case StageKind::kProve: st = RunProve(p, o); break;
    case StageKind::kMonteCarlo: st = RunMonteCarlo(p, o, threads); break;
    case StageKind::kNumerics: st = RunNumerics(p, o); break;
    case StageKind::kFirmwareCheck: st = RunFirmwareCheck(p, o); break;
    case StageKind::kCertify: st = RunCertify(p, o); break;
  }
  st.run = true;
  st.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return st;
}

json RequirementJson(const ReportRequirement& x) {
  return {{"id", x.id}, {"stage", x.stage}, {"check", x.check}, {"requires", x.requires_}, {"source", x.source},
          {"verdict", verify::VerdictName(x.verdict)}, {"required", x.required}, {"summary", x.summary},
          {"evidence", {{"file", x.evidence_file}, {"field", x.evidence_field}}}};
}

json Opt(const std::optional<double>& v) { return v && std::isfinite(*v) ? json(*v) : json(nullptr); }

json FlightJson(const std::string& stage, const FlightRecord& r) {
  const sim::Scenario& s = *r.scenario;
  const sim::SimulationResult& res = r.flight.result;
  json ch = json::array();
  for (int i = 0; i < res.num_channels; ++i) {
    const auto& c = res.channels[i];
    ch.push_back({{"name", model::ChannelName(i)}, {"unit", model::ChannelUnit(i)}, {"kb", s.kb[i]},
                  {"max_barrier_ratio", c.max_barrier_ratio}, {"rms_error_steady", Opt(c.rms_error_steady)},
                  {"observer_rms_error", Opt(c.observer_rms_vs_injected)}});
  }
  json limits = json::array();
  for (double m : s.controller.moment_limit_Nm) limits.push_back(m >= kUnlimitedMomentNm ? json(nullptr) : json(m));
  return {{"stage", stage}, {"controller", r.controller}, {"mode", sim::ModeName(res.mode)}, {"candidate", r.candidate},
          {"scenario", s.name}, {"plant", s.full_vehicle ? "full" : s.NumChannels() == 6 ? "cascade" : "position_only"},
          {"seed", res.seed}, {"duration_s", s.duration_s}, {"verdict", verify::VerdictName(r.flight.verdict)},
          {"barrier_verdict", verify::VerdictName(verify::BarrierVerdict(r.flight))}, {"dir", r.dir},
          {"trajectory_csv", r.dir + "/trajectory.csv"}, {"envelopes", !r.flight.envelopes.empty()},
          {"thrust_limit_N", s.controller.thrust_max_N}, {"moment_limit_Nm", limits},
          {"transition", res.transition.has_value()}, {"channels", ch}};
}

/// The RMS of the disturbance itself after t0 (the scale of the observer claim).
std::optional<double> DisturbanceRms(const sim::SimulationResult& r, int ch, double t0) {
  double sum = 0;
  std::size_t n = 0;
  for (const auto& smp : r.samples) {
    if (smp.t < t0) continue;
    sum += smp.d_injected[ch] * smp.d_injected[ch];
    ++n;
  }
  if (n == 0) return std::nullopt;
  return std::sqrt(sum / static_cast<double>(n));
}

std::vector<Claim> Claims(const std::vector<const StageConfig*>& cfgs, const std::vector<StageOutcome>& st) {
  std::vector<Claim> claims;
  // Case 1: the candidate (IAOBS) vs IAOBS_PAPER, BS and PID, the steady position error of each controller.
  for (std::size_t k = 0; k < st.size(); ++k) {
    if (cfgs[k]->kind != StageKind::kCompare || !st[k].run) continue;
    Claim c;
    c.id = "CASE1-" + cfgs[k]->id;
    c.paper = "Case 1 (section 6.1): the improved controller (IAO-tuned gains) tracks with a smaller error than the "
              "original backstepping gains (BS) and the PID baseline; here the candidate, the tool's own tuning, is also "
              "compared with the paper's tuned set (IAOBS_PAPER)";
    c.rule = "the candidate's steady RMS error (after steady_state_after_s) is the smallest in x and in y";
    std::string cand;
    bool smallest = true, any = false;
    for (const auto& f : st[k].flights) {
      if (f.candidate) cand = f.controller;
    }
    for (int ch : {1, 2}) {
      std::optional<double> mine;
      std::string row = std::string(model::ChannelName(ch)) + ":";
      for (const auto& f : st[k].flights) {
        const auto& v = f.flight.result.channels[ch].rms_error_steady;
        row += " " + f.controller + " " + (v ? FormatMeasured(*v, 3) : std::string("n/a")) + " m";
        if (f.candidate) mine = v;
      }
      for (const auto& f : st[k].flights) {
        const auto& v = f.flight.result.channels[ch].rms_error_steady;
        if (!f.candidate && v && mine) {
          any = true;
          smallest = smallest && *mine < *v;
        }
      }
      c.found += (c.found.empty() ? "" : "; ") + row;
    }
    c.found = st[k].flights.empty() ? "" : st[k].flights.front().scenario->name + ", steady RMS " + c.found;
    c.status = !any ? ClaimStatus::kNotChecked : smallest ? ClaimStatus::kSupported : ClaimStatus::kContradicted;
    c.evidence.push_back("stages/" + cfgs[k]->id + "/compare.json");
    claims.push_back(c);
  }
  // Case 2: the observers track the disturbance.
  for (std::size_t k = 0; k < st.size(); ++k) {
    if (cfgs[k]->kind != StageKind::kFlight || cfgs[k]->paper_figures != reports::PaperFigures::kCase2 || !st[k].run) continue;
    const FlightRecord& f = st[k].flights.front();
    Claim c;
    c.id = "CASE2-OBSERVERS";
    c.paper = "Case 2 (section 6.2): the disturbance observers' estimates track the injected disturbances";
    c.rule = "RMS(dhat - d) after observer_after_s below " + FormatNumber(kObserverRmsFraction) + " of RMS(d) in every channel with a disturbance";
    bool ok = true, any = false;
    for (int i = 0; i < f.flight.result.num_channels; ++i) {
      const auto e = f.flight.result.channels[i].observer_rms_vs_injected;
      const auto d = DisturbanceRms(f.flight.result, i, f.scenario->observer_after_s);
      if (!e || !d || *d <= 0) continue;
      any = true;
      ok = ok && *e < kObserverRmsFraction * *d;
      c.found += std::string(c.found.empty() ? "" : "; ") + model::ChannelName(i) + ": RMS error " + FormatMeasured(*e, 3) +
                 " of RMS(d) " + FormatMeasured(*d, 3) + " (" + FormatMeasured(100.0 * *e / *d, 3) + " %)";
    }
    c.status = !any ? ClaimStatus::kNotChecked : ok ? ClaimStatus::kSupported : ClaimStatus::kContradicted;
    c.evidence.push_back(f.dir + "/result.json");
    claims.push_back(c);
  }
  // Theorem 1 along the flights: the candidates' barriers and envelopes.
  {
    Claim c;
    c.id = "THEOREM1-FLIGHTS";
    c.paper = "Theorem 1 (1)-(2): every tracking error stays inside its barrier |e1| < kb, and V decays into "
              "the envelope B(t) = V(0) e^(-rho t) + M/rho";
    c.rule = "every BLF-* and LYAP-* requirement of every candidate flight passes";
    int blf_fail = 0, lyap_fail = 0, n = 0;
    double worst = 0;
    std::string worst_at;
    for (std::size_t k = 0; k < st.size(); ++k) {
      for (const auto& f : st[k].flights) {
        if (!f.candidate) continue;
        ++n;
        for (const auto& q : f.flight.requirements) {
          if (q.kind == verify::RequirementKind::kBarrier && q.verdict != Verdict::kPass) ++blf_fail;
          if (q.kind == verify::RequirementKind::kLyapunov && q.verdict != Verdict::kPass) ++lyap_fail;
        }
        for (int i = 0; i < f.flight.result.num_channels; ++i) {
          if (f.flight.result.channels[i].max_barrier_ratio > worst) {
            worst = f.flight.result.channels[i].max_barrier_ratio;
            worst_at = cfgs[k]->id + " " + f.controller + " " + model::ChannelName(i);
          }
        }
      }
    }
    c.found = std::to_string(n) + " candidate flights: " + std::to_string(blf_fail) + " barrier and " +
              std::to_string(lyap_fail) + " envelope requirements not passed; the largest |e1|/kb is " +
              FormatMeasured(worst, 3) + " (" + worst_at + ")";
    c.status = n == 0 ? ClaimStatus::kNotChecked : (blf_fail + lyap_fail == 0) ? ClaimStatus::kSupported : ClaimStatus::kContradicted;
    claims.push_back(c);
  }
  // Theorem 1's decay inequality, proved.
  for (std::size_t k = 0; k < st.size(); ++k) {
    if (cfgs[k]->kind != StageKind::kProve || !st[k].proof) continue;
    const verify::ChannelProof& p = *st[k].proof;
    Claim c;
    // One claim per prove stage: a baseline's (required = false) carries its stage id.
    c.id = "THEOREM1-PROOF-" + p.channel + (cfgs[k]->required ? "" : "-" + cfgs[k]->id);
    c.paper = "Theorem 1's decay inequality V' + rho V - M <= 0 (the " + p.channel + " channel, " + p.scenario + ")";
    c.rule = "the interval proof closes on the box at the paper's rho and M (whether {V <= c} is a certified invariant set "
             "inside the box is reported beside it)";
    c.found = std::string(p.verdict == Verdict::kPass ? "proved" : "not proved") + " at rho = " + FormatMeasured(p.problem.rho) +
              ", M = " + FormatMeasured(p.problem.m) + "; largest closing rho " + FormatMeasured(p.rho_search.value) +
              ", smallest M " + FormatMeasured(p.m_search.value) +
              (p.at_rho_m.certified ? "; certified |e1| <= " + FormatMeasured(p.at_rho_m.e1_bound) + " (kb " + FormatMeasured(p.problem.kb) + ")"
                                    : "; " + p.at_rho_m.why);
    c.status = p.verdict == Verdict::kPass ? ClaimStatus::kSupported
               : p.verdict == Verdict::kFail ? ClaimStatus::kContradicted : ClaimStatus::kNotChecked;
    c.evidence.push_back("stages/" + cfgs[k]->id + "/proof.json");
    claims.push_back(c);
  }
  // Theorem 1 (1) for the composite loop: the cascade certificates.
  for (std::size_t k = 0; k < st.size(); ++k) {
    if (cfgs[k]->kind != StageKind::kCertify || !st[k].certificate) continue;
    const verify::CascadeCertificate& cc = *st[k].certificate;
    Claim c;
    c.id = "THEOREM1-COMPOSITE-" + cfgs[k]->id;
    c.paper = "Theorem 1 (1): every tracking error of the closed loop (all channels together, " + cc.scenario + ", " +
              cc.gains + ") stays inside its barrier";
    c.rule = "tricert certify closes the composite loop (CERT-CASCADE passes) and every CERT-<ch> bound is below kb";
    std::string bounds;
    for (const verify::ChannelCertificate& ch : cc.channels) {
      bounds += std::string(bounds.empty() ? "" : ", ") + model::ChannelName(ch.channel) + " " +
                (ch.e1_bound < 1e-12 * ch.kb ? std::string("< 1e-12") : FormatMeasured(ch.e1_bound / ch.kb, 3)) + " kb";
    }
    c.found = std::string(cc.closed ? "certified by the " + cc.method + ": " + bounds : cc.why);
    // A certificate that does not close does not contradict the claim (it may be the method's
    // conservatism): the claim is then not checked.
    c.status = cc.verdict == Verdict::kPass ? ClaimStatus::kSupported : ClaimStatus::kNotChecked;
    c.evidence.push_back("stages/" + cfgs[k]->id + "/certificate.json");
    claims.push_back(c);
  }
  // Table 3: the gains.
  for (std::size_t k = 0; k < st.size(); ++k) {
    if (cfgs[k]->kind != StageKind::kGains || !st[k].run) continue;
    Claim c;
    const bool expect = cfgs[k]->required;  // the candidate's gains must satisfy them; the baseline's are shown
    c.id = "TABLE3-" + cfgs[k]->id;
    c.paper = expect ? "Table 3: the optimised gains satisfy Theorem 1's conditions (rho > 0 in every channel)"
                     : "Table 3, for contrast: a baseline gain set (the paper lists its gains before and after its "
                       "optimisation; the report's candidate is the tool's own tuning)";
    c.rule = expect ? "rho > 0 in every channel" : "reported: rho per channel (rho = 0 means no guaranteed decay)";
    bool all = true;
    for (std::size_t i = 0; i < st[k].gains.size(); ++i) {
      all = all && st[k].gains[i].Guaranteed();
      c.found += std::string(i ? ", " : "") + model::ChannelName(static_cast<int>(i)) + " " + FormatMeasured(st[k].gains[i].rho);
    }
    c.found = st[k].result.value("gains", std::string()) + ": rho = " + c.found;
    c.status = all ? ClaimStatus::kSupported : expect ? ClaimStatus::kContradicted : ClaimStatus::kNotChecked;
    if (!expect) c.found += all ? " (every channel guaranteed)" : " (not guaranteed: the paper's motivation for the optimisation)";
    c.evidence.push_back("result.json stages[id=" + cfgs[k]->id + "].result.channels");
    claims.push_back(c);
  }
  return claims;
}

/// The plot plan: which plots exist and the data each reads (files under --out and the
/// numbers in result.json); the renderer draws them from this list (reports/plots.h).
json PlotPlan(const std::vector<const StageConfig*>& cfgs, const std::vector<StageOutcome>& st, const json& flights) {
  json plots = json::array();
  const auto add = [&](const std::string& id, const std::string& section, const std::string& kind, const std::string& title,
                       json flights_idx, json extra = json::object()) {
    json p = {{"id", id}, {"section", section}, {"kind", kind}, {"title", title}, {"file", "plots/" + id + ".svg"},
              {"flights", std::move(flights_idx)}};
    for (auto& [k, v] : extra.items()) p[k] = v;
    plots.push_back(std::move(p));
  };
  std::size_t fi = 0;
  for (std::size_t k = 0; k < st.size(); ++k) {
    const StageConfig& c = *cfgs[k];
    json idx = json::array();
    for (std::size_t j = 0; j < st[k].flights.size(); ++j) idx.push_back(fi + j);
    if (!st[k].flights.empty()) {
      const std::string name = c.title.empty() ? c.id : c.title;
      if (c.paper_figures != reports::PaperFigures::kNone) {
        const std::string fig = c.paper_figures == reports::PaperFigures::kCase1 ? "Case 1" : "Case 2";
        add(c.id + "-paper-trajectory", "paper", "trajectory_3view", fig + " (paper's figure): trajectories against the reference", idx);
        add(c.id + "-paper-errors", "paper", "tracking_errors", fig + " (paper's figure): tracking errors e1(t)", idx);
        if (c.paper_figures == reports::PaperFigures::kCase2) {
          add(c.id + "-paper-disturbance", "paper", "observer", fig + " (paper's figure): disturbance estimates against the true disturbance", idx);
        }
      }
      for (std::size_t j = 0; j < st[k].flights.size(); ++j) {
        const json& f = flights[fi + j];
        if (!f["candidate"].get<bool>()) continue;
        const std::string fid = c.id + "-" + f["controller"].get<std::string>() + "-" + f["mode"].get<std::string>();
        const std::string label = name + ", " + f["controller"].get<std::string>() + " " + f["mode"].get<std::string>();
        json one = json::array({fi + j});
        add(fid + "-trajectory", "flights", "trajectory", label + ": trajectory against the reference (top view and altitude)", one);
        add(fid + "-barrier", "flights", "barrier", label + ": |e1(t)| against kb and the Lyapunov-implied bound", one);
        if (f["envelopes"].get<bool>()) add(fid + "-lyapunov", "flights", "lyapunov", label + ": V(t) against its envelope B(t)", one);
        add(fid + "-observer", "flights", "observer", label + ": observer estimate against the true disturbance", one);
        add(fid + "-actuators", "flights", "actuators", label + ": actuator commands against their limits", one);
      }
    }
    fi += st[k].flights.size();
    if (st[k].campaign) {
      const montecarlo::CampaignSummary& s = *st[k].campaign;
      json hist = json::array();
      for (const auto& m : s.metrics) {
        if (m.name.rfind("max_ratio_", 0) != 0 || m.count == 0) continue;
        const std::string ch = m.name.substr(10);
        json ci = nullptr;
        for (const auto& cs : s.channels) {
          if (cs.channel == ch) ci = {{"x", cs.violation.x}, {"n", cs.violation.n}, {"lower", cs.violation.lower},
                                      {"upper", cs.violation.upper}, {"upper_one_sided", cs.violation.upper_one_sided}};
        }
        hist.push_back({{"channel", ch}, {"bin_lo", m.bin_lo}, {"bin_hi", m.bin_hi}, {"bins", m.bins}, {"violation", ci}});
      }
      add(c.id + "-barrier-histogram", "montecarlo", "mc_histogram",
          (c.title.empty() ? c.id : c.title) + ": barrier utilisation max |e1|/kb per run, with the Clopper-Pearson interval",
          json::array(), {{"histograms", hist}, {"runs", s.flown}});
    }
  }
  // The error histograms of the firmware numerics: per analysed type, the moments' and the
  // thrust's errors against MPFR (recorded and sampled inputs together), in log2 bins of ulps.
  for (std::size_t k = 0; k < st.size(); ++k) {
    if (!st[k].numerics) continue;
    const StageConfig& c = *cfgs[k];
    json hist = json::array();
    for (const firmware::TypeReport& t : st[k].numerics->types) {
      for (const char* out : {"u1", "Mx", "My", "Mz"}) {
        std::vector<std::uint64_t> bins(firmware::kHistogramBins, 0);
        for (const firmware::SetErrors* set : {&t.recorded, &t.sampled}) {
          for (const auto& o : set->outputs) {
            if (o.output != out) continue;
            for (int b = 0; b < firmware::kHistogramBins; ++b) bins[static_cast<std::size_t>(b)] += o.histogram[static_cast<std::size_t>(b)];
          }
        }
        hist.push_back({{"type", t.type}, {"output", out}, {"bins", bins}});
      }
    }
    add(c.id + "-error-histogram", "numerics", "ulps_histogram",
        (c.title.empty() ? c.id : c.title) + ": error against MPFR in ulps (Q15.16: LSB), recorded and sampled inputs",
        json::array(), {{"histograms", hist}});
  }
  return plots;
}

}  // namespace

json RunReportJob(const reports::ReportConfig& config, const ReportJobOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  // Every input is read and checked before anything flies.
  std::vector<PreparedStage> prepared;
  std::vector<const StageConfig*> cfgs;
  for (const auto& s : config.stages) {
    prepared.push_back(Prepare(s));
    cfgs.push_back(&s);
  }
  const int cores = ThreadCount(static_cast<int>(o.jobs));
  // The stages are independent (each writes only its own folders): they run `cores` at a
  // time, the longest (the campaign, then the comparisons) first; a stage's own work uses
  // what the others leave (the campaign takes every core when it runs alone).
  std::vector<StageOutcome> outcomes(prepared.size());
  std::vector<std::size_t> order(prepared.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  const auto weight = [&](std::size_t i) {
    switch (prepared[i].cfg->kind) {
      case StageKind::kMonteCarlo: return 0;
      case StageKind::kCompare: return 1;
      case StageKind::kFlight: return 2;
      default: return 3;
    }
  };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return weight(a) < weight(b); });
  std::vector<std::function<void()>> tasks;
  for (std::size_t i : order) {
    tasks.emplace_back([&, i] {
      const int inner = prepared[i].cfg->kind == StageKind::kMonteCarlo ? cores : 1;
      outcomes[i] = RunStage(prepared[i], o, inner);
    });
  }
  RunAll(tasks, cores);

  json requirements = json::array(), stages = json::array(), flights = json::array(), seeds = json::array(),
       inputs = json::array();
  Verdict verdict = Verdict::kPass;
  std::array<int, 4> tally{};
  for (std::size_t k = 0; k < outcomes.size(); ++k) {
    const StageOutcome& st = outcomes[k];
    const StageConfig& c = *cfgs[k];
    Verdict sv = Verdict::kPass, all = Verdict::kPass;
    bool deciding = false;
    for (const auto& x : st.requirements) {
      all = verify::Worst(all, x.verdict);
      deciding = deciding || x.required;
      requirements.push_back(RequirementJson(x));
      if (x.required) {
        sv = verify::Worst(sv, x.verdict);
        ++tally[static_cast<int>(x.verdict)];
      }
    }
    verdict = verify::Worst(verdict, sv);
    if (!deciding) sv = all;  // a stage that decides nothing shows what it found
    for (const auto& f : st.flights) {
      flights.push_back(FlightJson(c.id, f));
      seeds.push_back({{"stage", c.id}, {"flight", f.dir}, {"seed", f.flight.result.seed}});
    }
    if (st.campaign) seeds.push_back({{"stage", c.id}, {"campaign_seed", st.campaign->seed}});
    if (prepared[k].scenario) {
      inputs.push_back({{"stage", c.id}, {"file", prepared[k].scenario->file.string()}, {"hash", reports::ScenarioHash(*prepared[k].scenario)}});
    }
    if (prepared[k].campaign) {
      inputs.push_back({{"stage", c.id}, {"file", prepared[k].campaign->file.string()}, {"hash", prepared[k].campaign->hash}});
    }
    stages.push_back({{"id", c.id}, {"kind", reports::StageKindName(c.kind)}, {"title", c.title.empty() ? c.id : c.title},
                      {"status", st.run ? "run" : "not_run"}, {"reason", st.run ? json(nullptr) : json(st.reason)},
                      {"verdict", verify::VerdictName(sv)}, {"deciding", deciding}, {"wall_s", st.wall_s},
                      {"paper_figures", reports::PaperFiguresName(c.paper_figures)}, {"files", st.files}, {"result", st.result}});
  }
  json claims = json::array();
  for (const Claim& c : Claims(cfgs, outcomes)) {
    claims.push_back({{"id", c.id}, {"paper", c.paper}, {"rule", c.rule}, {"found", c.found},
                      {"status", ClaimStatusName(c.status)}, {"evidence", c.evidence}});
  }
  json j;
  j["schema"] = "tricert.report/1";
  j["report"] = {{"name", config.name}, {"description", config.description}, {"file", config.file.string()},
                 {"hash", config.hash}};
  j["verdict"] = verify::VerdictName(verdict);
  j["exit_code"] = verify::ExitCode(verdict);
  json t = json::object();
  for (Verdict v : verify::kAllVerdicts) t[verify::VerdictName(v)] = tally[static_cast<int>(v)];
  j["tally"] = t;
  j["requirements"] = requirements;
  j["stages"] = stages;
  j["flights"] = flights;
  j["claims"] = claims;
  j["plots"] = PlotPlan(cfgs, outcomes, flights);
  json prov = reports::Provenance();
  prov["config_hash"] = config.hash;
  prov["inputs"] = inputs;
  prov["seeds"] = seeds;
  prov["threads"] = cores;
  json fw = json::array();
  for (const firmware::FirmwareBuild& b : firmware::DefaultBuilds()) {
    fw.push_back({{"build", b.name},
                  {"flags", std::string(firmware::kFirmwareTargetFlags) + " " + b.optimisation + " -ffp-contract=" + b.contraction}});
  }
  prov["firmware_builds"] = fw;
  prov["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  j["provenance"] = prov;
  return j;
}

}  // namespace tricert::cli
