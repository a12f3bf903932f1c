#include "sim/simulate.h"

#include <chrono>
#include <cmath>

#include "common/config_reader.h"
#include "common/errors.h"
#include "controller/allocation.h"
#include "controller/transition_controller.h"

namespace tricert::sim {

IntegratorFactory SundialsFactory() {
  return [](OdeRhs& rhs, int n, double t0, const double* y0, const IntegrationConfig& cfg) {
    IntegratorOptions opt;
    opt.rtol = cfg.rtol;
    opt.atol = cfg.atol;
    opt.max_steps = static_cast<long>(cfg.max_steps);
    opt.deadline = std::chrono::steady_clock::now() +
                   std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                       std::chrono::duration<double>(cfg.max_wall_s));
    if (cfg.mode == Mode::kSampled) {
      opt.dense_output = false;  // stops at every sample, never interpolates between
      return MakeArkodeErk(rhs, n, t0, y0, cfg.sampled_method, opt);
    }
    // Continuous: Simulate resolved "auto" before (sim/stiffness.h); an ERK table is flown by
    // ARKODE with dense output at the samples it steps past.
    if (IsCvodeMethod(cfg.continuous_method)) return MakeCvode(rhs, n, t0, y0, cfg.continuous_method, opt);
    return MakeArkodeErk(rhs, n, t0, y0, cfg.continuous_method, opt);
  };
}

namespace {

/// Streaming barrier and observer monitor over the recorded samples.
class Monitor {
 public:
  Monitor(const Scenario& s, SimulationResult* r) : s_(s), r_(r), n_(s.NumChannels()) {
    if (s.transition) transition_.emplace(s);
  }

  void Add(const Sample& smp, double dt) {
    if (keep_) r_->samples.push_back(smp);
    if (transition_) transition_->Add(smp, dt);
    for (int i = 0; i < n_; ++i) {
      if (smp.released_mask & (1u << i)) continue;  // not in charge: unchecked
      auto& c = r_->channels[i];
      const double kb = s_.kb[i];
      // A non-finite error (a diverged state) counts as a violation, never as a pass.
      const double et = std::isfinite(smp.e1_true[i]) ? std::abs(smp.e1_true[i]) : HUGE_VAL;
      const double em = std::isfinite(smp.e1_meas[i]) ? std::abs(smp.e1_meas[i]) : HUGE_VAL;
      c.max_barrier_ratio = std::max(c.max_barrier_ratio, et / kb);
      c.max_measured_barrier_ratio = std::max(c.max_measured_barrier_ratio, em / kb);
      if (et >= kb && !c.first_violation_s) c.first_violation_s = smp.t;
      if (em >= kb && !c.first_measured_crossing_s) c.first_measured_crossing_s = smp.t;
      c.max_abs_error = std::max(c.max_abs_error, et);
      c.final_abs_error = et;
      if (em > s_.controller.channels[0].barrier_clamp_fraction * kb) c.barrier_clamp_count += 1;
      sum_e2_[i] += et * et;
      if (smp.t >= s_.steady_state_after_s - 1e-12) sum_e2_steady_[i] += et * et;
      if (smp.t >= s_.observer_after_s - 1e-12) {
        const double di = smp.d_hat[i] - smp.d_injected[i];
        const double de = smp.d_hat[i] - smp.d_effective[i];
        sum_di_[i] += di * di;
        sum_de_[i] += de * de;
      }
    }
    if (smp.t >= s_.steady_state_after_s - 1e-12) ++count_steady_;
    if (smp.t >= s_.observer_after_s - 1e-12) ++count_obs_;
    ++count_;
    r_->peak_thrust_N = std::max(r_->peak_thrust_N, smp.u1_N);
    for (int i = 0; i < 3; ++i) r_->peak_moment_Nm[i] = std::max(r_->peak_moment_Nm[i], std::abs(smp.moment_Nm[i]));
    if (smp.status & controller::kThrustSaturated) r_->thrust_saturated_s += dt;
    if (smp.status & controller::kMomentSaturated) r_->moment_saturated_s += dt;
    if (smp.status & controller::kAttitudeRefSaturated) r_->attitude_ref_saturated_s += dt;
    if (smp.allocation_status & controller::kAllocationShortfall) r_->allocation_short_s += dt;
    r_->allocation_status_or |= smp.allocation_status;
    for (int i = 0; i < 4; ++i) {
      r_->max_abs_allocation_shortfall[i] = std::max(r_->max_abs_allocation_shortfall[i], std::abs(smp.allocation_shortfall[i]));
    }
  }

  /// True once a true error passed the scenario's divergence_stop_ratio kb.
  bool Diverged() const {
    for (int i = 0; i < n_; ++i) {
      if (r_->channels[i].max_barrier_ratio > s_.divergence_stop_ratio) return true;
    }
    return false;
  }

  void Finish() {
    if (transition_) r_->transition = transition_->Finish(r_->t_end, s_.duration_s);
    for (int i = 0; i < n_; ++i) {
      auto& c = r_->channels[i];
      c.rms_error = count_ ? std::sqrt(sum_e2_[i] / count_) : 0.0;
      if (count_steady_ > 0) c.rms_error_steady = std::sqrt(sum_e2_steady_[i] / count_steady_);
      if (count_obs_ > 0) {
        c.observer_rms_vs_injected = std::sqrt(sum_di_[i] / count_obs_);
        c.observer_rms_vs_effective = std::sqrt(sum_de_[i] / count_obs_);
      }
    }
  }
  bool keep_{true};

 private:
  const Scenario& s_;
  SimulationResult* r_;
  int n_;
  std::optional<TransitionMonitor> transition_;
  std::array<double, 6> sum_e2_{}, sum_e2_steady_{}, sum_di_{}, sum_de_{};
  long count_{0}, count_steady_{0}, count_obs_{0};
};

/// Builds the recorded sample at (t, x) from the controller's output there and the input
/// held from there.
/// `xdot` is the caller's scratch for the plant's derivative (no allocation per sample).
Sample MakeSample(const ClosedLoop& loop, const std::array<double, 6>& a, double t,
                  const double* x, const controller::ControllerOutput<double>& out,
                  const HeldInput& u, std::vector<double>& xdot) {
  Sample s;
  s.t = t;
  const auto& plant = loop.plant();
  s.x = plant.ControlView(x);
  const auto& sc = loop.scenario();
  const int n = sc.NumChannels();
  s.d_injected = sc.disturbance.At(t);
  xdot.resize(static_cast<std::size_t>(plant.size()));
  plant.Derivative(t, x, u, s.d_injected, loop.segment_t(), xdot.data());
  const model::PlantState rate = plant.ControlViewRate(x, xdot.data());
  // The channels' true x1 and x2' (NED; along and across the path on a transition flight).
  std::array<double, 6> x1{}, x2{}, x2_dot{};
  for (int i = 0; i < 3; ++i) {
    x1[i] = s.x[2 * i];
    x2[i] = s.x[2 * i + 1];
    x2_dot[i] = rate[2 * i + 1];
  }
  if (sc.reference.type == "transition") {
    const auto pc = controller::PathCoordinatesOf(s.x, loop.ReferenceAt(t));
    const auto acc = controller::ToPathFrame(pc.course, rate[3], rate[5]);
    for (int j = 0; j < 2; ++j) {
      x1[1 + j] = pc.x[2 * j];
      x2[1 + j] = pc.x[2 * j + 1];
      x2_dot[1 + j] = acc[j] + pc.accel[j];
    }
  }
  for (int i = 3; i < n; ++i) {
    x1[i] = s.x[2 * i];
    x2[i] = s.x[2 * i + 1];
    x2_dot[i] = rate[2 * i + 1];
  }
  for (int i = 0; i < n; ++i) {
    s.ref[i] = out.input[i].r;
    s.e1_true[i] = x1[i] - out.input[i].r;
    s.x2_true[i] = x2[i];
    s.e1_meas[i] = out.channel[i].e1;
    s.ref_dot[i] = out.input[i].r_dot;
    s.xc_dot[i] = out.channel[i].xc_dot;
    s.v[i] = out.channel[i].v;
    s.input_mismatch[i] = out.v_applied[i] - out.channel[i].v;
    s.d_hat[i] = out.channel[i].dhat;
    s.d_effective[i] = x2_dot[i] - a[i] * x2[i] - out.v_applied[i];
  }
  s.attitude_cmd = out.attitude_cmd;
  s.u1_N = out.u1_N;
  s.ux = out.ux;
  s.uy = out.uy;
  s.moment_Nm = out.moment_Nm;
  s.status = out.status;
  s.released_mask = out.released_mask;
  s.allocation_status = u.allocation_status;
  s.allocation_shortfall = u.allocation_shortfall;
  s.collective_tilt_rad = u.collective_tilt_rad;
  s.airspeed_m_s = plant.Airspeed(x, u.wind_ned_m_s);
  return s;
}

bool Cancelled(const RunOptions& o) { return o.cancel != nullptr && o.cancel->load(std::memory_order_relaxed); }

}  // namespace

FlightWork EstimateWork(const Scenario& s) {
  FlightWork w;
  const double n = s.duration_s / s.integration.sample_period_s;
  w.samples = std::isfinite(n) && n < 9e15 ? static_cast<std::int64_t>(std::llround(n)) + 1 : INT64_MAX;
  const double bytes = static_cast<double>(w.samples) * static_cast<double>(sizeof(Sample));
  w.record_bytes = bytes < 1.8e19 ? static_cast<std::size_t>(bytes) : SIZE_MAX;
  return w;
}

void CheckMemory(const Scenario& s, std::size_t bytes, std::size_t limit, const char* what) {
  if (bytes <= limit) return;
  const FlightWork w = EstimateWork(s);
  throw ConfigError("integration.sample_period_s = " + FormatNumber(s.integration.sample_period_s) +
                    " s over scenario.duration_s = " + FormatNumber(s.duration_s) + " s: " + std::to_string(w.samples) +
                    " samples, " + what + " " + FormatMeasured(static_cast<double>(bytes) / (1 << 20), 4) +
                    " MiB, above the memory limit of " + FormatMeasured(static_cast<double>(limit) / (1 << 20), 4) +
                    " MiB (--max-memory): expected a longer sample period, a shorter flight or a larger limit");
}

SimulationResult Simulate(const Scenario& scenario, const RunOptions& options,
                          const IntegratorFactory& factory) {
  if (options.record) CheckMemory(scenario, EstimateWork(scenario).record_bytes, options.max_memory_bytes, "a record of");
  const auto wall0 = std::chrono::steady_clock::now();
  SimulationResult r;
  r.scenario = scenario.name;
  r.gains = scenario.IsPid(options.gains) ? options.gains : scenario.Gains(options.gains).name;
  r.mode = options.mode.value_or(scenario.integration.mode);
  r.seed = options.seed.value_or(scenario.seed);
  r.num_channels = scenario.NumChannels();
  IntegrationConfig cfg = scenario.integration;
  cfg.mode = r.mode;

  r.arithmetic = options.arithmetic;
  ClosedLoop loop(scenario, r.gains, r.seed, options.arithmetic);
  const std::array<double, 6> a = scenario.ModelDamping();
  const auto& ctrl = loop.controller();
  const double dt = cfg.sample_period_s;
  const auto n_samples = static_cast<std::int64_t>(std::llround(scenario.duration_s / dt));
  auto time_of = [&](std::int64_t k) { return static_cast<double>(k) * dt; };

  Monitor mon(scenario, &r);
  mon.keep_ = options.record;
  // The flight stops once it has diverged (it has failed already), when cancelled, or when
  // its caller stops it.
  const auto stop_at = [&](double tk) {
    if (mon.Diverged()) {
      r.diverged_at_s = tk;
      return true;
    }
    if (Cancelled(options)) {
      r.interrupted = true;
      return true;
    }
    if (options.stop != nullptr && options.stop->load(std::memory_order_relaxed)) {
      r.stopped = true;
      return true;
    }
    return false;
  };
  if (options.record) r.samples.reserve(static_cast<std::size_t>(n_samples + 1));
  double t_reached = 0.0;
  // Declared before the integrator, which refers to them, and outside the try so that the
  // statistics of a failed run are still reported.
  ClosedLoop::SampledPlant sampled_sys(loop);
  ClosedLoop::ContinuousSystem continuous_sys(loop);
  std::unique_ptr<Integrator> integ;
  std::vector<double> xdot_scratch;  // MakeSample's, kept across the samples

  try {
    const HostPlant& plant = loop.plant();
    const int np = plant.size();
    if (r.mode == Mode::kSampled) {
      std::vector<double> x = plant.InitialState();
      std::vector<double> cstate(static_cast<std::size_t>(ctrl.num_states()));
      ctrl.InitialState(loop.Measure(0, plant.ControlView(x.data())), loop.ReferenceAt(0.0), cstate.data());
      auto& sys = sampled_sys;
      r.method = cfg.sampled_method;
      integ = factory(sys, np, 0.0, x.data(), cfg);
      r.integrator = integ->name();
      for (std::int64_t k = 0; k < n_samples; ++k) {
        const double tk = time_of(k);
        const auto y = loop.Measure(k, plant.ControlView(x.data()));
        const auto ref = loop.ReferenceAt(tk);
        auto out = ctrl.CalcOutput(y, ref, cstate.data());
        sys.held_input = loop.Hold(k, tk, x.data(), y, &out);
        if (options.on_controller_sample) {
          ControllerSampleView view;
          view.k = k;
          view.t = tk;
          view.dt = dt;
          view.y = &y;
          view.ref = &ref;
          view.state = cstate.data();
          view.num_states = ctrl.num_states();
          view.collective_tilt_rad = sys.held_input.collective_tilt_rad;
          view.airspeed_m_s = plant.Airspeed(x.data(), sys.held_input.wind_ned_m_s);
          options.on_controller_sample(view);
        }
        ctrl.Advance(dt, out, cstate.data());
        loop.set_segment(k);
        mon.Add(MakeSample(loop, a, tk, x.data(), out, sys.held_input, xdot_scratch), dt);
        if (stop_at(tk)) break;
        if (k > 0) integ->Restart(tk, x.data());
        integ->AdvanceTo(time_of(k + 1), x.data(), time_of(k + 1));
        t_reached = time_of(k + 1);
      }
      if (!r.diverged_at_s && !r.interrupted && !r.stopped) {
        const auto y = loop.Measure(n_samples, plant.ControlView(x.data()));
        auto out = ctrl.CalcOutput(y, loop.ReferenceAt(t_reached), cstate.data());
        const HeldInput last = loop.Hold(n_samples, t_reached, x.data(), y, &out);
        mon.Add(MakeSample(loop, a, t_reached, x.data(), out, last, xdot_scratch), 0.0);
      }
    } else {
      std::vector<double> z(static_cast<std::size_t>(loop.continuous_size()));
      const std::vector<double> x0 = plant.InitialState();
      std::copy(x0.begin(), x0.end(), z.begin());
      ctrl.InitialState(loop.Measure(0, plant.ControlView(x0.data())), loop.ReferenceAt(0.0), z.data() + np);
      loop.set_segment(0);
      if (cfg.continuous_method == "auto") {
        // The measured stiffness test (sim/stiffness.h) on the loop as it starts; the
        // choice is the flight's method, and the budget's tightened rerun flies it too.
        const StiffnessEstimate est = EstimateStiffness(continuous_sys, loop.continuous_size(), 0.0, z.data());
        r.method_choice = ChooseContinuousMethod(est, dt, /*restarts_every_sample=*/scenario.RestartsEverySample());
        cfg.continuous_method = r.method_choice->method;
      }
      r.method = cfg.continuous_method;
      integ = factory(continuous_sys, loop.continuous_size(), 0.0, z.data(), cfg);
      r.integrator = integ->name();
      // Held noise, a sampled sensor's reading and the turbulence's gust jump at every sample,
      // the tilt rate at the schedule's ends: restart there
      // (never integrate across a jump); elsewhere the closed loop is smooth and one
      // integration runs through, with dense output at the samples.
      auto jumps_at = [&](std::int64_t k) {
        return scenario.RestartsEverySample() || scenario.tilt.IsBreakpoint(time_of(k));
      };
      std::int64_t next_jump = 0;  // index of the next jump after the current sample
      auto next_jump_after = [&](std::int64_t k) {
        if (next_jump <= k) {
          next_jump = k + 1;
          while (next_jump < n_samples && !jumps_at(next_jump)) ++next_jump;
        }
        return next_jump < n_samples ? time_of(next_jump) : HUGE_VAL;
      };
      auto record = [&](std::int64_t k, double tk, double weight) {
        loop.set_segment(k);
        const auto y = loop.Measure(k, plant.ControlView(z.data()));
        auto out = ctrl.CalcOutput(y, loop.ReferenceAt(tk), z.data() + np);
        const HeldInput u = loop.Hold(k, tk, z.data(), y, &out);
        mon.Add(MakeSample(loop, a, tk, z.data(), out, u, xdot_scratch), weight);
      };
      for (std::int64_t k = 0; k < n_samples; ++k) {
        const double tk = time_of(k);
        record(k, tk, dt);
        if (stop_at(tk)) break;
        if (k > 0 && jumps_at(k)) integ->Restart(tk, z.data());
        integ->AdvanceTo(time_of(k + 1), z.data(), next_jump_after(k));
        t_reached = time_of(k + 1);
      }
      if (!r.diverged_at_s && !r.interrupted && !r.stopped) record(n_samples, t_reached, 0.0);
    }
  } catch (const SimulationError& e) {
    r.integration_ok = false;
    r.integration_message = e.what();
  }
  if (integ) r.stats = integ->stats();
  r.t_end = t_reached;
  mon.Finish();
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return r;
}

}  // namespace tricert::sim
