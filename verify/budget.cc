#include "verify/budget.h"

#include <algorithm>
#include <cmath>

#include "common/config_reader.h"
#include "common/parallel.h"
#include "model/control_plant.h"
#include "verify/barrier.h"

namespace tricert::verify {

std::string SecondMethod(sim::Mode mode, const std::string& configured, const std::string& flown) {
  if (mode == sim::Mode::kSampled || !(sim::IsCvodeMethod(flown) || flown == "auto")) {
    return flown == "dormand_prince" ? "verner" : "dormand_prince";
  }
  if (configured != "auto") return flown == "bdf" ? "adams" : "bdf";
  // "auto" chose by the loop's stiffness: keep to a method that suits it.
  if (flown == "adams") return "dormand_prince";
  return flown == "bdf" ? "adams" : "bdf";  // (flown "auto": the nominal never started)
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

/// True if `rerun` integrated without failure over the nominal's whole record: the condition
/// under which the budget is checked (Finish: ok and t_compared >= the nominal's last t).
bool Covers(const sim::SimulationResult& nominal, const sim::SimulationResult& rerun) {
  if (!rerun.integration_ok || nominal.samples.empty() || rerun.samples.empty()) return false;
  const std::size_t n = std::min(nominal.samples.size(), rerun.samples.size());
  return nominal.samples[n - 1].t >= nominal.samples.back().t;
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

BudgetReruns::BudgetReruns(const sim::Scenario& scenario, const sim::RunOptions& options,
                           const sim::SimulationResult& nominal, bool other_mode,
                           const sim::IntegratorFactory& factory)
    : scenario_(scenario),
      options_(options),
      nominal_(nominal),
      factory_(factory),
      other_mode_(other_mode),
      tight_(scenario),
      second_(scenario),
      other_options_(options) {
  const sim::IntegrationConfig& cfg = scenario.integration;
  const bool continuous = nominal.mode == sim::Mode::kContinuous;
  const std::string& configured = continuous ? cfg.continuous_method : cfg.sampled_method;
  const std::string& flown = nominal.method.empty() ? configured : nominal.method;
  // The tightened rerun flies the nominal's method ("auto" as it resolved), the second one
  // another (SecondMethod), both at the nominal's mode, seed and gains.
  tight_.integration.rtol = cfg.rtol / cfg.budget_tighten;
  tight_.integration.atol = cfg.atol / cfg.budget_tighten;
  (continuous ? tight_.integration.continuous_method : tight_.integration.sampled_method) = flown;
  (continuous ? second_.integration.continuous_method : second_.integration.sampled_method) =
      SecondMethod(nominal.mode, configured, flown);
  other_options_.mode = continuous ? sim::Mode::kSampled : sim::Mode::kContinuous;
}

std::vector<std::function<void()>> BudgetReruns::Tasks() {
  std::vector<std::function<void()>> t = {
      [this] {
        second_method_ = Rerun(second_, options_, nominal_, factory_);
        if (!Covers(nominal_, second_method_)) tightened_moot_.store(true);
      },
      [this] {
        if (tightened_moot_.load()) return;  // not needed: not started
        sim::RunOptions o = options_;
        o.stop = &tightened_moot_;
        tightened_ = Rerun(tight_, o, nominal_, factory_);
      }};
  if (other_mode_) t.push_back([this] { other_ = Rerun(scenario_, other_options_, nominal_, factory_); });
  return t;
}

IntegrationBudget CheckIntegrationBudget(const sim::Scenario& scenario, const sim::RunOptions& options,
                                         const sim::SimulationResult& nominal, const BudgetOptions& budget,
                                         const sim::IntegratorFactory& factory) {
  BudgetReruns reruns(scenario, options, nominal, budget.other_mode, factory);
  RunAll(reruns.Tasks(), ThreadCount(budget.threads));
  return reruns.Finish();
}

IntegrationBudget BudgetReruns::Finish() const {
  const sim::Scenario& scenario = scenario_;
  const sim::SimulationResult& nominal = nominal_;
  const sim::SimulationResult &rt = tightened_, &rs = second_method_;
  const sim::IntegrationConfig& cfg = scenario.integration;
  IntegrationBudget b;
  b.tighten = cfg.budget_tighten;
  b.factor = cfg.budget_factor;
  const bool moot = tightened_moot_.load();
  if (moot) {  // whatever it gave (if it ran at all), it could not make the budget checked
    b.tightened.label = "tightened";
    b.tightened.integrator = nominal.integrator;  // the same method
    b.tightened.mode = nominal.mode;
    b.tightened.rtol = tight_.integration.rtol;
    b.tightened.atol = tight_.integration.atol;
    b.tightened.flown = false;
    b.tightened.ok = false;
    b.tightened.message = "not needed: the second-method rerun did not cover the flight, so the budget is not "
                          "checked whatever this rerun gives; not flown to its end";
  } else {
    b.tightened = Compare("tightened", nominal, rt, tight_.integration.rtol, tight_.integration.atol);
  }
  b.second_method = Compare("second_method", nominal, rs, cfg.rtol, cfg.atol);
  if (other_mode_) b.other_mode = Compare("other_mode", nominal, other_, cfg.rtol, cfg.atol);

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
                std::string(b.tightened.flown && !b.tightened.ok ? "tightened: " + b.tightened.message
                            : !b.second_method.ok ? "second method: " + b.second_method.message
                                                  : "shorter record") + ") did not cover the flight" +
                (moot ? "; the tightened rerun was not needed and not flown to its end" : "");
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
