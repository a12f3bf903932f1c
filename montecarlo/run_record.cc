#include "montecarlo/run_record.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "common/validate.h"
#include "model/control_plant.h"
#include "verify/metrics.h"

namespace tricert::montecarlo {

namespace {

std::string Num(double v) { return FormatNumber(v); }
std::string Opt(const std::optional<double>& v) { return v ? FormatNumber(*v) : std::string(); }

/// A CSV field: quoted (with "" for ") when it holds a comma, a quote or a line break.
std::string Field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) {
    if (ch == '"') q += "\"\"";
    else q += (ch == '\n' || ch == '\r') ? ' ' : ch;
  }
  return q + "\"";
}

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (quoted) {
      if (ch == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (ch == '"') {
        quoted = false;
      } else {
        cur += ch;
      }
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      out.push_back(std::move(cur));
      cur.clear();
    } else {
      cur += ch;
    }
  }
  out.push_back(std::move(cur));
  return out;
}

const verify::Requirement* Find(const verify::CheckedFlight& f, verify::RequirementKind kind, int channel) {
  for (const auto& q : f.requirements) {
    if (q.kind == kind && q.channel == channel) return &q;
  }
  return nullptr;
}

}  // namespace

const char* RunStatusName(RunStatus s) noexcept {
  switch (s) {
    case RunStatus::kFlown: return "flown";
    case RunStatus::kRejected: return "rejected";
    case RunStatus::kInvalid: return "invalid";
  }
  return "?";
}

const char* IntegrationOutcomeName(IntegrationOutcome s) noexcept {
  switch (s) {
    case IntegrationOutcome::kOk: return "ok";
    case IntegrationOutcome::kFailed: return "failed";
    case IntegrationOutcome::kDiverged: return "diverged";
  }
  return "?";
}

std::optional<verify::Verdict> ParseVerdict(const std::string& name) {
  for (auto v : {verify::Verdict::kPass, verify::Verdict::kNotRun, verify::Verdict::kInconclusive, verify::Verdict::kFail}) {
    if (name == verify::VerdictName(v)) return v;
  }
  return std::nullopt;
}

double RunRecord::Margin() const {
  double m = std::numeric_limits<double>::infinity();
  for (const auto& ch : channels) {
    if (std::isnan(ch.max_ratio)) return std::numeric_limits<double>::quiet_NaN();  // never ranked as safe
    m = std::min(m, 1.0 - ch.max_ratio);
  }
  return m;
}

bool RunRecord::Violated() const {
  return std::any_of(channels.begin(), channels.end(), [](const ChannelRecord& ch) { return ch.blf == verify::Verdict::kFail; });
}

bool WorseRun(double ma, std::uint64_t ia, double mb, std::uint64_t ib) noexcept {
  const bool an = std::isnan(ma), bn = std::isnan(mb);
  if (an != bn) return an;
  if (!an && ma != mb) return ma < mb;
  return ia < ib;
}

RunRecord MakeRecord(const Campaign& c, const RunSetup& setup, const verify::CheckedFlight& f) {
  RunRecord r;
  r.index = setup.index;
  r.attempts = setup.attempts;
  for (const auto& v : setup.values) r.values.push_back(FormatValue(v));
  r.status = RunStatus::kFlown;
  r.verdict = f.verdict;
  r.barrier = verify::BarrierVerdict(f);
  const sim::SimulationResult& s = f.result;
  std::vector<double> t;
  t.reserve(s.samples.size());
  for (const auto& smp : s.samples) t.push_back(smp.t);
  for (int i = 0; i < c.nominal.NumChannels(); ++i) {
    ChannelRecord ch;
    const sim::ChannelSummary& cs = s.channels[i];
    ch.max_ratio = cs.max_barrier_ratio;
    ch.first_violation_s = cs.first_violation_s;
    ch.max_measured_ratio = cs.max_measured_barrier_ratio;
    ch.first_measured_crossing_s = cs.first_measured_crossing_s;
    ch.rms = cs.rms_error;
    if (t.empty()) {
      ch.itae = std::numeric_limits<double>::infinity();
    } else {
      std::vector<double> e;
      e.reserve(t.size());
      for (const auto& smp : s.samples) e.push_back(smp.e1_true[i]);
      ch.itae = verify::ComputeChannelMetrics(t, e, 0.0, 0.02).itae;
    }
    if (const auto* q = Find(f, verify::RequirementKind::kBarrier, i)) ch.blf = q->verdict;
    if (const auto* q = Find(f, verify::RequirementKind::kLyapunov, i)) ch.lyap = q->verdict;
    r.channels.push_back(ch);
  }
  r.peak_thrust_N = s.peak_thrust_N;
  r.peak_moment_Nm = *std::max_element(s.peak_moment_Nm.begin(), s.peak_moment_Nm.end());
  r.thrust_saturated_s = s.thrust_saturated_s;
  r.moment_saturated_s = s.moment_saturated_s;
  r.integration = !s.integration_ok ? IntegrationOutcome::kFailed
                  : s.diverged_at_s ? IntegrationOutcome::kDiverged : IntegrationOutcome::kOk;
  if (const auto* q = Find(f, verify::RequirementKind::kIntegrationBudget, -1)) r.budget = q->verdict;
  if (c.nominal.transition) {
    if (const auto* q = Find(f, verify::RequirementKind::kTransition, -1)) r.transition = q->verdict;
    if (s.transition) r.altitude_loss_m = s.transition->max_drop_below_start_m;
  }
  return r;
}

RunRecord FlyRun(const Campaign& c, std::uint64_t index, const std::atomic<bool>* cancel) {
  const RunSetup setup = SetupRun(c, index);
  if (setup.status != SetupStatus::kReady) {
    RunRecord r;
    r.index = index;
    r.attempts = setup.attempts;
    r.status = setup.status == SetupStatus::kRejected ? RunStatus::kRejected : RunStatus::kInvalid;
    for (const auto& v : setup.values) r.values.push_back(FormatValue(v));
    r.error = setup.error;
    return r;
  }
  sim::RunOptions o = setup.options;
  o.cancel = cancel;
  verify::CheckedFlight f = verify::CheckFlight(*setup.scenario, o, RunCheckOptions(c));
  if (f.result.interrupted) throw InterruptedError("interrupted: run " + std::to_string(index) + " was stopped");
  RunRecord r = MakeRecord(c, setup, f);
  return r;  // f (and its record) ends here: one flight's samples per thread at a time
}

std::string CsvHeader(const Campaign& c) {
  std::string h = "run,status,attempts,verdict,barrier_verdict";
  for (int i = 0; i < c.nominal.NumChannels(); ++i) {
    const std::string ch = model::ChannelName(i);
    for (const char* col : {"max_ratio_", "first_violation_s_", "max_measured_ratio_", "first_measured_crossing_s_", "itae_",
                            "rms_", "blf_", "lyap_"}) {
      h += "," + std::string(col) + ch;
    }
  }
  h += ",peak_thrust_N,peak_moment_Nm,thrust_saturated_s,moment_saturated_s,integration,int_budget";
  if (c.nominal.transition) h += ",trans,altitude_loss_m";
  for (const auto& d : c.dispersions) h += "," + Field(d.field);
  return h + ",error";
}

std::string CsvRow(const Campaign& c, const RunRecord& r) {
  const bool flown = r.status == RunStatus::kFlown;
  std::string row = std::to_string(r.index) + "," + RunStatusName(r.status) + "," + std::to_string(r.attempts) + ",";
  row += flown ? std::string(verify::VerdictName(r.verdict)) + "," + verify::VerdictName(r.barrier) : std::string(",");
  for (int i = 0; i < c.nominal.NumChannels(); ++i) {
    if (!flown) {
      row += ",,,,,,,,";
      continue;
    }
    const ChannelRecord& ch = r.channels[i];
    row += "," + Num(ch.max_ratio) + "," + Opt(ch.first_violation_s) + "," + Num(ch.max_measured_ratio) + "," +
           Opt(ch.first_measured_crossing_s) + "," + Num(ch.itae) + "," + Num(ch.rms) + "," + verify::VerdictName(ch.blf) + "," +
           (ch.lyap ? verify::VerdictName(*ch.lyap) : "");
  }
  if (flown) {
    row += "," + Num(r.peak_thrust_N) + "," + Num(r.peak_moment_Nm) + "," + Num(r.thrust_saturated_s) + "," +
           Num(r.moment_saturated_s) + "," + IntegrationOutcomeName(r.integration) + "," + verify::VerdictName(r.budget);
    if (c.nominal.transition) {
      row += "," + std::string(r.transition ? verify::VerdictName(*r.transition) : "") + "," + Opt(r.altitude_loss_m);
    }
  } else {
    row += ",,,,,,";
    if (c.nominal.transition) row += ",,";
  }
  for (std::size_t d = 0; d < c.dispersions.size(); ++d) row += "," + (d < r.values.size() ? Field(r.values[d]) : "");
  return row + "," + Field(r.error);
}

RunRecord ParseCsvRow(const Campaign& c, const std::string& line, const std::string& where) {
  const std::vector<std::string> f = SplitCsv(line);
  const int nch = c.nominal.NumChannels();
  const std::size_t expected = 5 + 8 * static_cast<std::size_t>(nch) + 6 + (c.nominal.transition ? 2 : 0) + c.dispersions.size() + 1;
  const auto bad = [&where, &line](const std::string& why) -> IoError {
    return IoError(where + ": a campaign row that " + why + ": " + line.substr(0, 120));
  };
  if (f.size() != expected) throw bad("has " + std::to_string(f.size()) + " fields, expected " + std::to_string(expected));
  std::size_t k = 0;
  const auto number = [&](const std::string& s) {
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size()) throw bad("holds \"" + s + "\" where a number belongs");
    return v;
  };
  const auto opt = [&](const std::string& s) -> std::optional<double> {
    if (s.empty()) return std::nullopt;
    return number(s);
  };
  const auto verdict = [&](const std::string& s) {
    const auto v = ParseVerdict(s);
    if (!v) throw bad("holds \"" + s + "\" where a verdict belongs");
    return *v;
  };
  RunRecord r;
  const std::string& idx = f[k++];
  if (idx.empty() || idx.find_first_not_of("0123456789") != std::string::npos || idx.size() > 18) throw bad("has no run index");
  r.index = std::stoull(idx);
  const std::string& st = f[k++];
  if (st == "flown") r.status = RunStatus::kFlown;
  else if (st == "rejected") r.status = RunStatus::kRejected;
  else if (st == "invalid") r.status = RunStatus::kInvalid;
  else throw bad("has the status \"" + st + "\"");
  r.attempts = static_cast<int>(number(f[k++]));
  const bool flown = r.status == RunStatus::kFlown;
  if (flown) {
    r.verdict = verdict(f[k++]);
    r.barrier = verdict(f[k++]);
  } else {
    k += 2;
  }
  for (int i = 0; i < nch; ++i) {
    if (!flown) {
      k += 8;
      continue;
    }
    ChannelRecord ch;
    ch.max_ratio = number(f[k++]);
    ch.first_violation_s = opt(f[k++]);
    ch.max_measured_ratio = number(f[k++]);
    ch.first_measured_crossing_s = opt(f[k++]);
    ch.itae = number(f[k++]);
    ch.rms = number(f[k++]);
    ch.blf = verdict(f[k++]);
    if (!f[k].empty()) ch.lyap = verdict(f[k]);
    ++k;
    r.channels.push_back(ch);
  }
  if (flown) {
    r.peak_thrust_N = number(f[k++]);
    r.peak_moment_Nm = number(f[k++]);
    r.thrust_saturated_s = number(f[k++]);
    r.moment_saturated_s = number(f[k++]);
    const std::string& in = f[k++];
    if (in == "ok") r.integration = IntegrationOutcome::kOk;
    else if (in == "failed") r.integration = IntegrationOutcome::kFailed;
    else if (in == "diverged") r.integration = IntegrationOutcome::kDiverged;
    else throw bad("has the integration status \"" + in + "\"");
    r.budget = verdict(f[k++]);
    if (c.nominal.transition) {
      if (!f[k].empty()) r.transition = verdict(f[k]);
      ++k;
      r.altitude_loss_m = opt(f[k++]);
    }
  } else {
    k += 6 + (c.nominal.transition ? 2 : 0);
  }
  for (std::size_t d = 0; d < c.dispersions.size(); ++d) r.values.push_back(f[k++]);
  r.error = f[k++];
  return r;
}

}  // namespace tricert::montecarlo
