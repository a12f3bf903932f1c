#include "optimize/tuning.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "common/errors.h"
#include "common/output_folder.h"
#include "common/validate.h"
#include "model/control_plant.h"
#include "sim/simulate.h"
#include "verify/check_flight.h"
#include "verify/flight_attainability.h"
#include "verify/lyapunov.h"
#include "verify/metrics.h"

namespace tricert::optimize {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// A barrier ratio counts at most this much in the barrier penalty (a diverged flight's is
/// inf; the flight stops at divergence_stop_ratio anyway).
constexpr double kRatioCap = 100.0;
/// The most a flown candidate can score, in units of P: its flight cost capped at 1, and
/// every penalty at its largest severity (integration 1, barrier 6 (kRatioCap - 1) + 1,
/// saturation 1, attainability 1, certificate kRatioCap), each 1 + severity.
constexpr double kMaxFlownScore = 1.0 + 2.0 + (2.0 + 6.0 * (kRatioCap - 1.0)) + 2.0 + 2.0 + (1.0 + kRatioCap);

bool Flies(const sim::Scenario& s, int channel) { return channel >= 0 && channel < s.NumChannels(); }

/// The decay problem of the certificate: `tricert prove`'s box (verify::DecayProblem's
/// defaults), the channel's kb, [tune]'s xi and r_d, the candidate's rho and M.
verify::DecayProblem MakeCertificateProblem(const sim::Scenario& s, const sim::TuneConfig& tc, int ch,
                                            const controller::ChannelGains& g, double rho) {
  verify::DecayProblem p;
  p.gains = g;
  p.kb = s.kb[ch];
  p.xi = tc.certificate_xi;
  p.r_d = tc.certificate_r_d;
  p.rho = rho;
  p.m = verify::PaperM(tc.certificate_xi, tc.certificate_r_d);
  return p;
}

}  // namespace

std::array<double, 4> ToVector(const controller::ChannelGains& g) { return {g.c_a, g.c_b, g.l, g.tau_s}; }

controller::ChannelGains FromVector(std::span<const double> x) {
  controller::ChannelGains g;
  g.c_a = x[0];
  g.c_b = x[1];
  g.l = x[2];
  g.tau_s = x[3];
  return g;
}

Box ToBox(const sim::GainBox& b) {
  Box box;
  const auto lo = ToVector(b.lo), hi = ToVector(b.hi);
  box.lower.assign(lo.begin(), lo.end());
  box.upper.assign(hi.begin(), hi.end());
  return box;
}

ChannelObjective::ChannelObjective(const sim::Scenario& scenario, int channel, const sim::GainSet& base,
                                   const std::atomic<bool>* cancel)
    : scenario_(scenario), channel_(channel), base_(base), cancel_(cancel) {
  if (!scenario.tune) {
    throw ConfigError(scenario.file.string() + ": no [tune] table: expected one with the search boxes "
                      "(scenarios/README.md, [tune])");
  }
  if (!Flies(scenario, channel)) {
    throw ConfigError("channel " + std::to_string(channel) + ": expected a channel the scenario flies (0 to " +
                      std::to_string(scenario.NumChannels() - 1) + ")");
  }
  sim::ValidateTune(scenario);  // the loader did; a scenario changed in C++ is checked here
  tune_ = *scenario.tune;
  // The candidate's scenario: no [tune] (its before set is not flown), one gain set.
  scenario_.tune.reset();
  scenario_.gain_sets = {base_};
  scenario_.default_gains = base_.name;
  const TuneEvaluation b = Evaluate(base_.channel[channel_], true);
  if (!(std::isfinite(b.itae) && b.itae > 0 && std::isfinite(b.effort) && b.effort > 0)) {
    throw SimulationError("tune " + std::string(model::ChannelName(channel_)) + ": the base flight (gains " + base_.name +
                          ") gives ITAE = " + FormatNumber(b.itae) + " and effort = " + FormatNumber(b.effort) +
                          ": expected both finite and > 0 to normalise the objective");
  }
  itae_base_ = b.itae;
  effort_base_ = b.effort;
}

TuneEvaluation ChannelObjective::Evaluate(const controller::ChannelGains& g, bool fly_always) const {
  TuneEvaluation ev;
  ev.gains = g;
  ev.analysis = controller::AnalyzeGains(g);
  const double p = tune_.penalty;
  const double duration = scenario_.duration_s;
  const auto add = [&](const char* name, double severity) { ev.penalties.emplace_back(name, p * (1.0 + severity)); };
  const auto total = [&](double flight) {
    double j = ev.penalties.empty() ? flight : (std::isnan(flight) ? p : std::min(flight, p));
    for (const auto& q : ev.penalties) j += q.second;
    return j;
  };
  ev.flight_cost = kInf;
  ev.itae = ev.effort = ev.itae_ratio = ev.effort_ratio = kInf;
  if (!ev.analysis.Guaranteed()) {
    // Refused without flying: above every flown candidate (a refused one must never win
    // by escaping the penalties a flight would have), and more the farther rho is from 0.
    ev.penalties.emplace_back("gains", p * (1.0 + kMaxFlownScore + std::max(0.0, -ev.analysis.rho)));
    ev.objective = total(p);  // the flight cost counts as P (fly_always only reports it)
    if (!fly_always) return ev;
  }

  sim::Scenario s = scenario_;
  s.gain_sets[0].channel[channel_] = g;
  sim::RunOptions o;
  o.gains = base_.name;
  o.mode = sim::Mode::kSampled;
  o.record = true;
  o.cancel = cancel_;
  const sim::SimulationResult r = sim::Simulate(s, o);
  ev.flown = true;
  ev.integration_ok = r.integration_ok;
  ev.integration_message = r.integration_message;
  ev.t_end = r.t_end;
  const int ch = channel_;
  const auto& smp = r.samples;
  if (smp.size() >= 2) {
    std::vector<double> t, e;
    t.reserve(smp.size());
    e.reserve(smp.size());
    for (const auto& x : smp) {
      t.push_back(x.t);
      e.push_back(x.e1_true[ch]);
    }
    ev.itae = verify::ComputeChannelMetrics(t, e, 0.0, 0.0).itae;
    // The input is held over each sample: the sum of u_k^2 (t_k+1 - t_k) is its exact integral.
    double effort = 0.0;
    for (std::size_t k = 0; k + 1 < smp.size(); ++k) {
      const double u = ch >= model::kRoll ? smp[k].moment_Nm[ch - model::kRoll] : smp[k].v[ch];
      effort += u * u * (smp[k + 1].t - smp[k].t);
    }
    ev.effort = std::isfinite(effort) ? effort : kInf;
  }
  ev.itae_ratio = ev.itae / itae_base_;
  ev.effort_ratio = ev.effort / effort_base_;
  ev.flight_cost = ev.itae_ratio + tune_.effort_weight * ev.effort_ratio;
  if (!std::isfinite(ev.flight_cost)) ev.flight_cost = kInf;
  ev.max_abs_error = r.channels[ch].max_abs_error;
  ev.max_barrier_ratio = r.channels[ch].max_barrier_ratio;
  ev.saturated_s = std::max({r.thrust_saturated_s, r.moment_saturated_s, r.allocation_short_s});

  // Penalties (the file comment of tuning.h).
  if (!r.integration_ok) add("integration", 1.0 - r.t_end / duration);
  double barrier = 0.0;
  std::optional<double> first;
  for (int i = 0; i < s.NumChannels(); ++i) {
    const auto& c = r.channels[i];
    if (i == 0 || c.max_barrier_ratio > ev.worst_barrier_ratio) {
      ev.worst_barrier_ratio = c.max_barrier_ratio;
      ev.worst_barrier_channel = model::ChannelName(i);
    }
    if (c.first_violation_s) {
      barrier += std::min(c.max_barrier_ratio, kRatioCap) - 1.0;
      first = first ? std::min(*first, *c.first_violation_s) : *c.first_violation_s;
    }
  }
  ev.first_violation_s = first;
  if (first) add("barrier", barrier + (1.0 - *first / duration));
  if (ev.saturated_s > tune_.allowed_saturation_s) {
    add("saturation", (ev.saturated_s - tune_.allowed_saturation_s) / duration);
  }
  if (s.full_vehicle && tune_.attainability && !smp.empty()) {
    try {
      // Only the time outside scores: every sample's inside/outside is that of its own set
      // whatever the reuse (verify/attainability.h), so sets are reused while they bound
      // the margin to 90% and the worst margin is reported to 1 N m. Measured on
      // paper_case1_full_hover: 14 ms a flight instead of the defaults' 48 ms (the flight
      // itself takes 25 ms), the same 0.54 s outside and worst margin.
      verify::TrajectoryCheckOptions options;
      options.reuse_fraction = 0.9;
      options.worst_margin_resolution_Nm = 1.0;
      const verify::TrajectoryAttainability a = verify::CheckFlightAttainability(s, r, options);
      ev.attain_time_outside_s = a.time_outside_s;
      ev.attain_worst_margin_Nm = a.worst_margin_Nm;
      if (a.time_outside_s > 0) add("attainability", a.time_outside_s / duration);
    } catch (const std::invalid_argument&) {
      // A sample the attainable set refuses (a non-finite operating point of a diverged
      // flight): counted as outside for the whole flight.
      ev.attain_time_outside_s = duration;
      add("attainability", 1.0);
    }
  }
  {
    const std::vector<verify::EnvelopeReport> env = verify::MonitorFlightEnvelopes(s, r);
    ev.v0 = static_cast<std::size_t>(ch) < env.size() && !env[ch].v.empty() ? env[ch].v0 : kInf;
  }
  if (tune_.certificate && ev.analysis.Guaranteed()) {
    CertificateCheck c;
    c.v0 = ev.v0;
    c.m = verify::PaperM(tune_.certificate_xi, tune_.certificate_r_d);
    const verify::DecayProblem box;  // the proof's box: `tricert prove`'s defaults
    const double kb = s.kb[ch];
    double severity = kRatioCap;
    if (std::isfinite(c.v0)) {
      c.level = std::max(c.v0, c.m / ev.analysis.rho);
      c.e1_extent = verify::TangentBlfErrorBound(c.level, kb);
      c.other_extent = std::sqrt(2.0 * c.level);
      const double e1_box = kb * (1.0 - box.eps);
      const double other_box = std::min({box.e2_max, box.dtilde_max, box.ef_max});
      c.contained = c.e1_extent <= e1_box && c.other_extent <= other_box;
      severity = std::max({c.e1_extent / e1_box - 1.0, c.other_extent / other_box - 1.0, 0.0});
    }
    if (c.contained) {
      verify::DecayProblem p = MakeCertificateProblem(s, tune_, ch, g, ev.analysis.rho);
      verify::ProofLimits limits;
      limits.max_boxes = static_cast<std::size_t>(tune_.certificate_max_boxes);
      limits.keep_leaves = false;
      const verify::ProofResult proof = verify::ProveDecay(p, limits);
      c.proof_run = true;
      c.proved = proof.Proved();
      c.boxes = proof.evaluated;
      if (!c.proved) add("certificate", 1.0);
    } else {
      add("certificate", std::min(severity, kRatioCap));
    }
    ev.certificate = c;
  }
  // A refused candidate (rho <= 0) keeps the score the search gave it.
  if (ev.analysis.Guaranteed()) ev.objective = total(ev.flight_cost);
  return ev;
}

void ValidateOrThrow(const TuneOptions& o) {
  if (o.budget) CheckInteger("", "--budget", *o.budget, 1, 10000000);
  CheckInteger("", "--threads", o.threads, 0, 64);
}

std::vector<int> TuneOrder(const sim::Scenario& s) {
  if (s.NumChannels() == 3) return {model::kAltitude, model::kX, model::kY};
  return {model::kRoll, model::kPitch, model::kYaw, model::kAltitude, model::kX, model::kY};
}

ChannelTuning TuneChannel(const sim::Scenario& scenario, int channel, const sim::GainSet& base,
                          const TuneOptions& options) {
  ValidateOrThrow(options);
  const double t0 = NowS();
  auto objective = std::make_shared<const ChannelObjective>(scenario, channel, base, options.cancel);
  const sim::TuneConfig& tc = *scenario.tune;
  ChannelTuning out;
  out.channel = channel;
  out.channel_name = model::ChannelName(channel);
  out.box = tc.box[channel];
  out.before = base.channel[channel];
  out.itae_base = objective->itae_base();
  out.effort_base = objective->effort_base();
  out.before_eval = objective->Evaluate(out.before, true);
  if (channel == model::kRoll && out.box.Contains(kPaperTable3RollAfter)) {
    out.paper_eval = objective->Evaluate(kPaperTable3RollAfter, true);
  }
  out.budget = options.budget.value_or(tc.budget);
  out.seed = options.seed.value_or(tc.seed);
  out.population = static_cast<int>(tc.population);

  StopRule stop;
  stop.budget = out.budget;
  stop.cancel = options.cancel;
  AquilaOptions ao;
  ao.population = out.population;
  ao.init = options.init;
  ao.seed = out.seed;
  ao.threads = options.threads;
  // Every evaluation is one flight; the pool's threads share the one immutable objective.
  const Objective f = [objective](std::span<const double> x) { return (*objective)(x); };
  out.search = Aquila(f, ToBox(out.box), stop, ao);
  if (out.search.stop == StopReason::kCancelled || (options.cancel != nullptr && options.cancel->load())) {
    throw InterruptedError("tune: interrupted");
  }
  out.after_eval = objective->Evaluate(FromVector(out.search.best_x));
  out.chosen = "the search's best";
  if (!(out.after_eval.objective < out.before_eval.objective)) {
    out.after_eval = out.before_eval;
    out.chosen = "the before gains: the search found nothing better in " + std::to_string(out.search.evaluations) +
                 " evaluations";
  }
  if (out.after_eval.analysis.Guaranteed()) {
    // The tuned gains' certificate with the full box budget of `tricert prove`.
    TunedCertificate c;
    c.problem = MakeCertificateProblem(objective->scenario(), tc, channel, out.after_eval.gains, out.after_eval.analysis.rho);
    verify::ProofLimits limits;
    limits.keep_leaves = false;
    c.proof = verify::ProveDecay(c.problem, limits);
    c.certificate = verify::CertifyInvariantSet(c.problem, c.proof, out.after_eval.v0);
    out.certificate = std::move(c);
  }
  out.wall_s = NowS() - t0;
  return out;
}

TuneResult Tune(const sim::Scenario& scenario, const std::vector<int>& channels, const TuneOptions& options,
                const std::string& name) {
  if (!scenario.tune) {
    throw ConfigError(scenario.file.string() + ": no [tune] table: expected one with the search boxes "
                      "(scenarios/README.md, [tune])");
  }
  if (!IsValidName(name)) {
    FailField("", "--name", "\"" + name + "\"",
              "a gain set name of 1 to 64 characters from A-Z a-z 0-9 _ . - not starting with '.'");
  }
  ValidateOrThrow(options);
  const double t0 = NowS();
  TuneResult res;
  res.scenario = scenario.name;
  res.algorithm = options.init == Initialisation::kRandom ? "AO" : "IAO";
  res.before = scenario.Gains(scenario.tune->before);
  res.tuned = res.before;
  res.tuned.name = name;
  res.tuned.where.clear();
  for (const int ch : channels) {
    if (!Flies(scenario, ch)) {
      throw ConfigError("--channel " + std::to_string(ch) + ": expected a channel the scenario flies");
    }
    ChannelTuning t = TuneChannel(scenario, ch, res.tuned, options);
    res.tuned.channel[ch] = t.after_eval.gains;
    res.channels.push_back(std::move(t));
  }
  res.wall_s = NowS() - t0;
  return res;
}

TuneResult TuneAll(const sim::Scenario& scenario, const TuneOptions& options, const std::string& name) {
  return Tune(scenario, TuneOrder(scenario), options, name);
}

}  // namespace tricert::optimize
