#include "verify/budget.h"

#include <algorithm>
#include <cmath>

#include "common/config_reader.h"
#include "model/control_plant.h"
#include "verify/barrier.h"

namespace tricert::verify {

std::string SecondMethod(const sim::IntegrationConfig& cfg, sim::Mode mode) {
  if (mode == sim::Mode::kContinuous) return cfg.continuous_method == "bdf" ? "adams" : "bdf";
  return cfg.sampled_method == "dormand_prince" ? "verner" : "dormand_prince";
}

namespace {

double AbsDiff(double a, double b) {
  if (a == b) return 0.0;  // also equal infinities
  const double d = std::abs(a - b);
  return std::isnan(d) ? HUGE_VAL : d;
}

RerunComparison Compare(const std::string& label, const sim::SimulationResult& nominal,
                        const sim::SimulationResult& rerun, double rtol, double atol) {
  RerunComparison c;
  c.label = label;
  c.integrator = rerun.integrator;
  c.mode = rerun.mode;
  c.rtol = rtol;
  c.atol = atol;
  c.ok = rerun.integration_ok;
  c.message = rerun.integration_message;
  c.crossed = AnyBarrierCrossed(rerun);
  const std::size_t n = std::min(nominal.samples.size(), rerun.samples.size());
  for (std::size_t k = 0; k < n; ++k) {
    const sim::Sample& a = nominal.samples[k];
    const sim::Sample& b = rerun.samples[k];
    c.t_compared = a.t;
    for (std::size_t j = 0; j < a.x.size(); ++j) c.max_state_diff = std::max(c.max_state_diff, AbsDiff(a.x[j], b.x[j]));
    for (int i = 0; i < nominal.num_channels; ++i) {
      c.max_e1_diff[i] = std::max(c.max_e1_diff[i], AbsDiff(a.e1_true[i], b.e1_true[i]));
    }
  }
  return c;
}

sim::SimulationResult Rerun(const sim::Scenario& sc, const sim::RunOptions& o, const sim::SimulationResult& nominal,
                       const sim::IntegratorFactory& factory) {
  sim::RunOptions ro = o;
  ro.gains = nominal.gains;
  ro.seed = nominal.seed;
  ro.record = true;
  if (!ro.mode) ro.mode = nominal.mode;
  return sim::Simulate(sc, ro, factory);
}

/// True if some channel crossed its barrier by more than factor x the largest e1
/// difference of the reruns up to that instant (a crossing the integration error cannot
/// explain).
double MaxOf(const std::array<double, 6>& v, int n) {
  double m = 0.0;
  for (int i = 0; i < n; ++i) m = std::max(m, v[i]);
  return m;
}

bool RobustCrossing(const sim::Scenario& sc, const sim::SimulationResult& nominal,
                    const std::vector<const sim::SimulationResult*>& reruns, double factor) {
  std::array<double, 6> err{};
  for (std::size_t k = 0; k < nominal.samples.size(); ++k) {
    const sim::Sample& a = nominal.samples[k];
    for (int i = 0; i < nominal.num_channels; ++i) {
      for (const sim::SimulationResult* r : reruns) {
        err[i] = std::max(err[i], k < r->samples.size() ? AbsDiff(a.e1_true[i], r->samples[k].e1_true[i]) : HUGE_VAL);
      }
      const double e = std::isfinite(a.e1_true[i]) ? std::abs(a.e1_true[i]) : HUGE_VAL;
      if (e - sc.kb[i] > factor * err[i]) return true;
    }
  }
  return false;
}

}  // namespace

IntegrationBudget CheckIntegrationBudget(const sim::Scenario& scenario, const sim::RunOptions& options,
                                         const sim::SimulationResult& nominal, bool other_mode,
                                         const sim::IntegratorFactory& factory) {
  IntegrationBudget b;
  b.tighten = scenario.integration.budget_tighten;
  b.factor = scenario.integration.budget_factor;
  const sim::IntegrationConfig& cfg = scenario.integration;

  sim::Scenario tight = scenario;
  tight.integration.rtol = cfg.rtol / b.tighten;
  tight.integration.atol = cfg.atol / b.tighten;
  const sim::SimulationResult rt = Rerun(tight, options, nominal, factory);
  b.tightened = Compare("tightened", nominal, rt, tight.integration.rtol, tight.integration.atol);

  sim::Scenario second = scenario;
  (nominal.mode == sim::Mode::kContinuous ? second.integration.continuous_method : second.integration.sampled_method) =
      SecondMethod(cfg, nominal.mode);
  const sim::SimulationResult rs = Rerun(second, options, nominal, factory);
  b.second_method = Compare("second_method", nominal, rs, cfg.rtol, cfg.atol);

  if (other_mode) {
    sim::RunOptions om = options;
    om.mode = nominal.mode == sim::Mode::kContinuous ? sim::Mode::kSampled : sim::Mode::kContinuous;
    b.other_mode = Compare("other_mode", nominal, Rerun(scenario, om, nominal, factory), cfg.rtol, cfg.atol);
  }

  const int n = nominal.num_channels;
  for (int i = 0; i < n; ++i) {
    b.e1_error[i] = std::max(b.tightened.max_e1_diff[i], b.second_method.max_e1_diff[i]);
    const double e = nominal.channels[i].max_abs_error;
    b.margin[i] = std::isfinite(e) ? std::abs(scenario.kb[i] - e) : HUGE_VAL;
  }
  b.state_error = std::max(b.tightened.max_state_diff, b.second_method.max_state_diff);
  const double t_end = nominal.samples.empty() ? -1.0 : nominal.samples.back().t;
  for (const RerunComparison* c : {&b.tightened, &b.second_method}) {
    if (!c->ok || c->t_compared < t_end) b.checked = false;
  }
  if (nominal.samples.empty()) b.checked = false;

  std::string worst;
  double worst_ratio = HUGE_VAL;  // margin / (factor x error), smallest over the channels
  for (int i = 0; i < n; ++i) {
    const double need = b.factor * b.e1_error[i];
    const double ratio = need > 0 ? b.margin[i] / need : HUGE_VAL;
    if (ratio < worst_ratio) {
      worst_ratio = ratio;
      worst = model::ChannelName(i);
    }
  }
  if (!b.checked) {
    b.decisive = false;
    b.summary = "integration error budget not checked: a rerun (" +
                std::string(!b.tightened.ok ? "tightened: " + b.tightened.message
                            : !b.second_method.ok ? "second method: " + b.second_method.message
                                                  : "shorter record") + ") did not cover the flight";
  } else if (AnyBarrierCrossed(nominal)) {
    // A failure stands if it is beyond the integration error (a crossing by more than
    // factor x the e1 difference so far), or if both reruns fail too: an unstable flight
    // amplifies any difference, so a family of integrations that all fail is the evidence.
    const bool robust = RobustCrossing(scenario, nominal, {&rt, &rs}, b.factor);
    const bool confirmed = AnyBarrierCrossed(rt) && AnyBarrierCrossed(rs);
    b.decisive = robust || confirmed;
    b.summary = robust ? "integration error budget: the barrier crossing exceeds " + FormatNumber(b.factor) +
                             " x the reruns' e1 difference"
                : confirmed ? "integration error budget: the reruns differ by up to " + FormatMeasured(MaxOf(b.e1_error, n), 3) +
                                  " in e1, but the tightened and the second-method flights fail too"
                            : "integration error budget: no barrier crossing exceeds " + FormatNumber(b.factor) +
                                  " x the reruns' e1 difference and a rerun passed; the failure may be integration error";
  } else {
    b.decisive = worst_ratio > 1.0;
    b.summary = "integration error budget: margins exceed " + FormatNumber(b.factor) +
                " x the reruns' largest e1 difference by a factor " +
                (std::isfinite(worst_ratio) ? FormatMeasured(worst_ratio, 3) : std::string("inf")) +
                " at the least (" + worst + ")";
    if (!b.decisive) b.summary = "integration error budget NOT met: in " + worst + " the margin is only " +
                                 FormatMeasured(worst_ratio, 3) + " x " + FormatNumber(b.factor) +
                                 " x the reruns' e1 difference";
  }
  return b;
}

}  // namespace tricert::verify
