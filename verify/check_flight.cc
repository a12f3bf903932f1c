#include "verify/check_flight.h"

#include <algorithm>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/config_reader.h"
#include "common/errors.h"
#include "common/parallel.h"
#include "controller/gains.h"
#include "controller/status.h"
#include "model/control_plant.h"
#include "verify/flight_attainability.h"

namespace tricert::verify {

std::vector<EnvelopeReport> MonitorFlightEnvelopes(const sim::Scenario& sc, const sim::SimulationResult& r) {
  std::vector<EnvelopeReport> out;
  if (sc.IsPid(r.gains) || r.samples.size() < 3) return out;
  const sim::GainSet& g = sc.Gains(r.gains);
  for (int i = 0; i < sc.NumChannels(); ++i) {
    ChannelSeries cs;
    cs.gains = g.channel[i];
    cs.kb = sc.kb[i];
    for (const sim::Sample& smp : r.samples) {
      // A channel released by the transition manager (x, to the airspeed loop) is no
      // longer in charge of its error: its envelope covers the flight until then.
      if (smp.released_mask & (1u << i)) break;
      cs.t.push_back(smp.t);
      cs.e1.push_back(smp.e1_true[i]);
      cs.x2.push_back(smp.x2_true[i]);
      cs.r_dot.push_back(smp.ref_dot[i]);
      cs.d.push_back(smp.d_effective[i]);
      cs.d_hat.push_back(smp.d_hat[i]);
      cs.xc_dot.push_back(smp.xc_dot[i]);
      cs.input_mismatch.push_back(smp.input_mismatch[i]);
    }
    // Fewer than 3 instants: no envelope (an empty report, v.empty(): LYAP not run).
    out.push_back(cs.t.size() >= 3 ? MonitorEnvelope(cs) : EnvelopeReport{});
  }
  return out;
}

int ExitCode(Verdict v) noexcept {
  switch (v) {
    case Verdict::kPass: return 0;
    case Verdict::kFail: return 1;
    case Verdict::kInconclusive:
    case Verdict::kNotRun: return 3;
  }
  return 3;
}

namespace {

Requirement Make(std::string id, RequirementKind kind, int channel, std::string requires_, std::string source) {
  Requirement q;
  q.id = std::move(id);
  q.kind = kind;
  q.channel = channel;
  q.requires_ = std::move(requires_);
  q.source = std::move(source);
  return q;
}

void AddLyapunovAndGains(const sim::Scenario& s, const CheckedFlight& f, std::vector<Requirement>* out) {
  const sim::GainSet& g = s.Gains(f.result.gains);
  for (int i = 0; i < f.result.num_channels; ++i) {
    const std::string ch = model::ChannelName(i);
    Requirement ly = Make("LYAP-" + ch, RequirementKind::kLyapunov, i,
                          "V(t) <= B(t) = (V0 - M/rho) e^(-rho t) + M/rho along the flight",
                          "doc 02 s1; paper Theorem 1 (V' <= -rho V + M)");
    const EnvelopeReport* e = static_cast<std::size_t>(i) < f.envelopes.size() ? &f.envelopes[i] : nullptr;
    if (e == nullptr || e->v.empty()) {
      ly.verdict = Verdict::kNotRun;
      ly.summary = "fewer than 3 recorded samples while the channel was in charge: no envelope";
    } else if (e->held) {
      ly.verdict = Verdict::kPass;
      ly.summary = "V <= B at every sample (max V/B " + FormatMeasured(e->max_v_over_b, 3) + ")";
    } else {
      ly.verdict = Verdict::kFail;
      ly.summary = "V exceeded its envelope B from t = " + FormatMeasured(e->first_failure_s.value_or(0.0), 4) +
                   " s (max V/B " + FormatMeasured(e->max_v_over_b, 3) + ")";
    }
    out->push_back(std::move(ly));
    const auto a = controller::AnalyzeGains(g.channel[i]);
    Requirement gq = Make("GAIN-" + ch, RequirementKind::kGain, i, "rho = min(c_a, c_b - 1/2, l - 1, 1/(2 tau) - 1/4) > 0",
                          "doc 01 s5, doc 02 s2; paper Theorem 1's gain conditions");
    gq.verdict = a.Guaranteed() ? Verdict::kPass : Verdict::kFail;
    gq.summary = "rho = " + FormatMeasured(a.rho, 4) + " (binding " + a.binding + ")" +
                 (a.Guaranteed() ? "" : ": no exponential decay is guaranteed");
    out->push_back(std::move(gq));
  }
}

Requirement Actuators(const sim::Scenario& s, const sim::SimulationResult& r) {
  Requirement q = Make("ALLOC", RequirementKind::kActuators, -1,
                       s.full_vehicle ? "every commanded thrust and moment is produced by the allocation within the actuator limits"
                                      : "no commanded thrust or moment reaches its limit",
                       "doc 02 s1 (Actuators); the theory assumes unlimited inputs");
  const bool sat = r.thrust_saturated_s > 0 || r.moment_saturated_s > 0;
  const bool shortfall = r.allocation_short_s > 0;
  q.verdict = (sat || shortfall) ? Verdict::kFail : Verdict::kPass;
  if (shortfall) {
    const auto& m = r.max_abs_allocation_shortfall;
    q.summary = "the allocation could not produce the commands for " + FormatMeasured(r.allocation_short_s, 3) +
                " s (largest shortfall: thrust " + FormatMeasured(m[0], 3) + " N, moments " + FormatMeasured(m[1], 3) +
                ", " + FormatMeasured(m[2], 3) + ", " + FormatMeasured(m[3], 3) + " N m)";
  }
  if (sat) {
    q.summary += std::string(q.summary.empty() ? "" : "; ") + "actuator limits were reached (thrust " +
                 FormatMeasured(r.thrust_saturated_s, 3) + " s, moments " + FormatMeasured(r.moment_saturated_s, 3) + " s)";
  }
  if (q.summary.empty()) q.summary = "every commanded input produced";
  return q;
}

Requirement Attainability(const std::optional<TrajectoryAttainability>& a) {
  Requirement q = Make("ATTAIN", RequirementKind::kAttainability, -1,
                       "every commanded moment lies inside the attainable moment set of the vehicle's actuators at its "
                       "time's commanded tilt, thrust and airspeed",
                       "doc 02 s4 (Durham 1993); from a moment outside it the barrier theory no longer applies");
  if (!a) {
    q.verdict = Verdict::kNotRun;
    q.summary = "the attainability check was switched off";
  } else if (a->samples_outside == 0) {
    q.verdict = Verdict::kPass;
    q.summary = "every commanded moment inside the actuators' set (worst margin " + FormatMeasured(a->worst_margin_Nm, 3) +
                " N m at t = " + FormatMeasured(a->worst_margin_t_s, 3) + " s)";
  } else {
    q.verdict = Verdict::kFail;
    q.summary = "outside the actuators' set for " + FormatMeasured(a->time_outside_s, 3) + " s from t = " +
                FormatMeasured(a->first_outside_s.value_or(0.0), 3) + " s (worst margin " +
                FormatMeasured(a->worst_margin_Nm, 3) + " N m at t = " + FormatMeasured(a->worst_margin_t_s, 3) + " s" +
                (a->time_empty_s > 0 ? "; the thrust itself unattainable part of that time" : "") + ")";
  }
  return q;
}

Requirement Budget(const std::optional<IntegrationBudget>& b) {
  Requirement q = Make("INT-BUDGET", RequirementKind::kIntegrationBudget, -1,
                       b ? "every barrier margin exceeds " + FormatNumber(b->factor) + " x the e1 difference of reruns " +
                               FormatNumber(b->tighten) + "x tighter and with a second method"
                         : std::string("the integration error budget"),
                       "doc 02 s3");
  if (!b) {
    q.verdict = Verdict::kNotRun;
    q.summary = "the integration error budget was switched off";
  } else {
    q.verdict = b->decisive ? Verdict::kPass : Verdict::kInconclusive;
    q.summary = b->summary;
  }
  return q;
}

Requirement Transition(const sim::SimulationResult& r) {
  const sim::TransitionSummary& t = *r.transition;
  Requirement q =
      t.back ? Make("TRANS", RequirementKind::kTransition, -1,
                    "the transition and the back-transition complete: full tilt reached, the cruise airspeed in its "
                    "band at the back-transition's start, x handed back to the position loop within the stated time, "
                    "the tilt back at 0 and the airspeed below the blend airspeed at the end, altitude loss within "
                    "the stated bound, the whole flight flown",
                    "scenario [transition] (PX4's front and back transitions; issue 3, issue 11)")
             : Make("TRANS", RequirementKind::kTransition, -1,
                    "the transition completes: full tilt reached, final airspeed in the cruise band, altitude loss "
                    "within the stated bound, the whole flight flown",
                    "scenario [transition] (PX4's front transition; issue 3)");
  if (t.completed) {
    q.verdict = Verdict::kPass;
    q.summary = "completed: full tilt at t = " + FormatMeasured(t.full_tilt_s.value_or(0.0), 4) + " s, final airspeed " +
                FormatMeasured(t.final_airspeed_m_s, 4) + " m/s, altitude loss " + FormatMeasured(t.max_drop_below_start_m, 3) +
                " m";
    if (t.back) {
      q.summary += "; back to hover in " + FormatMeasured(t.back->duration_s.value_or(0.0), 4) + " s (x handed back at t = " +
                   FormatMeasured(t.back->handed_back_s.value_or(0.0), 4) + " s)";
    }
  } else {
    q.verdict = r.integration_ok ? Verdict::kFail : Verdict::kInconclusive;
    q.summary = "not completed: " + (t.not_completed.empty() ? std::string("?") : t.not_completed.front());
    for (std::size_t k = 1; k < t.not_completed.size(); ++k) q.summary += "; " + t.not_completed[k];
  }
  return q;
}

std::vector<std::string> Reasons(const sim::Scenario& s, const CheckedFlight& f) {
  std::vector<std::string> out;
  const sim::SimulationResult& r = f.result;
  for (const Verdict v : {Verdict::kFail, Verdict::kInconclusive, Verdict::kNotRun}) {
    for (const Requirement& q : f.requirements) {
      if (q.verdict == v) {
        out.push_back(q.id + " " + VerdictName(v) + (q.required ? "" : " (not required)") + ": " + q.summary);
      }
    }
  }
  if (WorstOfKind(f.requirements, RequirementKind::kBarrier) == Verdict::kPass) {
    std::string util;
    for (int i = 0; i < r.num_channels; ++i) {
      util += std::string(i ? ", " : "") + model::ChannelName(i) + " " + FormatMeasured(r.channels[i].max_barrier_ratio, 3);
    }
    out.push_back("every channel stayed inside its barrier; max |e1|/kb: " + util);
  }
  for (int i = 0; i < r.num_channels; ++i) {
    const auto& c = r.channels[i];
    if (c.first_measured_crossing_s) {
      out.push_back(std::string(model::ChannelName(i)) + ": the measured |e1| crossed kb at t = " +
                    FormatMeasured(*c.first_measured_crossing_s, 4) + " s (measured max " +
                    FormatMeasured(c.max_measured_barrier_ratio, 3) + " kb; barrier term clamped in " +
                    std::to_string(c.barrier_clamp_count) + " samples)");
    }
  }
  if (r.diverged_at_s) {
    out.push_back("the flight was stopped at t = " + FormatMeasured(*r.diverged_at_s, 4) + " s: an error passed " +
                  FormatNumber(s.divergence_stop_ratio) + " kb (scenario.divergence_stop_ratio); it had failed already");
  }
  if (!r.integration_ok) {
    out.push_back("integration failed at t = " + FormatNumber(r.t_end) + " s: " + r.integration_message);
  }
  return out;
}

}  // namespace

CheckedFlight CheckFlight(const sim::Scenario& scenario, const sim::RunOptions& options, const CheckOptions& check) {
  CheckedFlight f;
  sim::RunOptions o = options;
  o.record = true;  // the envelopes, the budget and the attainability check read the record
  // Bounded work: the records held at once (the nominal and the budget's reruns), the
  // envelopes, the attainability samples and the CSV text, before anything flies.
  const sim::FlightWork work = sim::EstimateWork(scenario);
  const double records = 1.0 + (check.integration_budget ? 2.0 + (check.compare_modes ? 1.0 : 0.0) : 0.0);
  const double per_sample_outputs = 6 * 7 * sizeof(double) + 48 + 1200;  // envelopes, margins, a CSV row
  const double total = records * static_cast<double>(work.record_bytes) +
                       per_sample_outputs * static_cast<double>(work.samples);
  sim::CheckMemory(scenario, total < 1.8e19 ? static_cast<std::size_t>(total) : SIZE_MAX, o.max_memory_bytes,
                   "the flight, its checks and its outputs need about");
  f.result = sim::Simulate(scenario, o);
  const sim::SimulationResult& r = f.result;
  const auto interrupted = [&o] {
    if (o.cancel != nullptr && o.cancel->load(std::memory_order_relaxed)) {
      throw InterruptedError("interrupted: the flight was stopped before its checks completed");
    }
  };
  interrupted();
  // The checks read only the nominal record and each writes only its own result, so they
  // run at once when cores are free (common/parallel.h), the longest first: the
  // attainability check, the budget's reruns (tightened, second method, other mode), the
  // envelopes. Whatever the thread count, the results are the same bit for bit.
  // (The reruns poll the cancel flag at every sample; a check not yet started when it is
  // set is skipped, and the interruption is reported below.)
  const auto cancelled = [&o] { return o.cancel != nullptr && o.cancel->load(std::memory_order_relaxed); };
  std::optional<BudgetReruns> reruns;
  std::vector<std::function<void()>> tasks;
  if (check.attainability && !r.samples.empty()) {
    tasks.push_back([&] {
      if (!cancelled()) f.attainability = CheckFlightAttainability(scenario, r);
    });
  }
  if (check.integration_budget) {
    reruns.emplace(scenario, o, r, check.compare_modes);
    for (auto& t : reruns->Tasks()) tasks.push_back(std::move(t));
  }
  tasks.push_back([&] {
    if (!cancelled()) f.envelopes = MonitorFlightEnvelopes(scenario, r);
  });
  RunAll(tasks, ThreadCount(check.threads));
  interrupted();
  if (reruns) f.budget = reruns->Finish();

  f.requirements = BarrierRequirements(scenario, r, f.budget ? &*f.budget : nullptr);
  if (!scenario.IsPid(r.gains)) AddLyapunovAndGains(scenario, f, &f.requirements);
  f.requirements.push_back(Budget(f.budget));
  f.requirements.push_back(Actuators(scenario, r));
  f.requirements.push_back(Attainability(f.attainability));
  if (r.transition) f.requirements.push_back(Transition(r));
  ApplyFilter(check.require, &f.requirements);
  f.verdict = Decide(f.requirements);
  f.reasons = Reasons(scenario, f);
  return f;
}

}  // namespace tricert::verify
