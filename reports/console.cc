#include "reports/console.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "common/config_reader.h"
#include "controller/gains.h"
#include "model/control_plant.h"

namespace tricert::reports {

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

std::string Opt(const std::optional<double>& v, int digits = 4) {
  return v ? FormatMeasured(*v, digits) : std::string("never");
}

/// printf into a std::string (the console's fixed-width tables).
template <typename... A>
std::string Fmt(const char* f, A... a) {
  const int n = std::snprintf(nullptr, 0, f, a...);
  std::string s(static_cast<std::size_t>(n > 0 ? n : 0), '\0');
  std::snprintf(s.data(), s.size() + 1, f, a...);
  return s;
}

}  // namespace

std::vector<std::string> TransitionLines(const sim::TransitionSummary& t) {
  std::vector<std::string> out;
  out.push_back("transition " + std::string(t.completed ? "completed" : "NOT completed") + ": started at t = " +
                Opt(t.start_s) + " s, transition airspeed at t = " + Opt(t.p2_s) + " s, full tilt at t = " +
                Opt(t.full_tilt_s) + " s; final airspeed " + FormatMeasured(t.final_airspeed_m_s, 4) +
                " m/s at pitch " + FormatMeasured(t.final_pitch_rad * kRadToDeg, 3) + " deg (band " + FormatNumber(t.cruise_airspeed_min_m_s) + "-" + FormatNumber(t.cruise_airspeed_max_m_s) +
                "), min after full tilt " +
                (t.min_airspeed_after_full_tilt_m_s ? FormatMeasured(*t.min_airspeed_after_full_tilt_m_s, 4) : "-") +
                " m/s");
  out.push_back("altitude loss " + FormatMeasured(t.max_drop_below_start_m, 3) + " m below the start altitude (bound " +
                FormatNumber(t.altitude_loss_bound_m) + " m), " + FormatMeasured(t.max_drop_below_command_m, 3) +
                " m below the command, " + FormatMeasured(t.max_rise_above_command_m, 3) + " m above it");
  std::string bar = "max |e1|/kb by phase:";
  for (int p = 0; p < sim::kNumTransitionPhases; ++p) {
    if (t.phase_duration_s[p] <= 0) continue;
    bar += std::string(" ") + sim::TransitionPhaseName(p) + " (" + FormatMeasured(t.phase_duration_s[p], 3) + " s)";
    for (int i = 0; i < 6; ++i) {
      if (t.max_barrier_ratio[p][i]) {
        bar += std::string(" ") + model::ChannelName(i) + " " + FormatMeasured(*t.max_barrier_ratio[p][i], 3);
      }
    }
    bar += ";";
  }
  out.push_back(bar);
  out.push_back("from the transition start: allocation short " + FormatMeasured(t.allocation_short_s, 3) +
                " s, elevon at its limit " + FormatMeasured(t.elevon_at_limit_s, 3) + " s, rotor at max " +
                FormatMeasured(t.rotor_at_max_s, 3) + " s, differential tilt at its limit " +
                FormatMeasured(t.tilt_diff_at_limit_s, 3) + " s, moment clamp " +
                FormatMeasured(t.moment_saturated_s, 3) + " s");
  if (t.x_released_s) {
    out.push_back("x released to the airspeed loop at t = " + FormatMeasured(*t.x_released_s, 4) +
                  " s: its barrier is checked until then");
  }
  if (t.back) {
    const sim::TransitionSummary::Back& b = *t.back;
    out.push_back("back-transition commanded at t = " + FormatNumber(b.commanded_s) + " s from " +
                  FormatMeasured(b.airspeed_at_start_m_s, 4) + " m/s: started at t = " + Opt(b.start_s) +
                  " s, tilt back at t = " + Opt(b.tilt_back_s) + " s, x handed back at t = " + Opt(b.handed_back_s) +
                  " s (" + (b.duration_s ? FormatMeasured(*b.duration_s, 4) : std::string("-")) + " s, bound " +
                  FormatNumber(b.duration_bound_s) + " s); altitude loss from its start " +
                  FormatMeasured(b.max_drop_below_start_m, 3) + " m; at the end ground speed " +
                  FormatMeasured(b.final_ground_speed_m_s, 3) + " m/s, x - hold " +
                  FormatMeasured(b.final_x_hold_error_m, 3) + " m");
  }
  if (t.turn) {
    const sim::TurnSummary& u = *t.turn;
    const auto deg = [](const std::optional<double>& v) { return v ? FormatMeasured(*v * kRadToDeg, 3) : std::string("-"); };
    out.push_back("turn of " + FormatMeasured(u.angle_rad * kRadToDeg, 4) + " deg on R = " + FormatNumber(u.radius_m) +
                  " m: on the arc from t = " + Opt(u.arc_start_s) + " s, final leg from t = " + Opt(u.arc_end_s) +
                  " s; mid-arc bank " + deg(u.mean_bank_rad) + " deg (coordinated " +
                  FormatMeasured(u.coordinated_bank_rad * kRadToDeg, 3) + " deg, range " + deg(u.min_bank_rad) + " to " +
                  deg(u.max_bank_rad) + "); max cross-track " + FormatMeasured(u.max_cross_track_m, 3) +
                  " m; heading at the end " + FormatMeasured(u.final_yaw_error_rad * kRadToDeg, 3) +
                  " deg off the final course");
  }
  for (const auto& w : t.not_completed) out.push_back("transition not completed: " + w);
  return out;
}

std::string FlightText(const sim::Scenario& s, const verify::CheckedFlight& f) {
  const sim::SimulationResult& r = f.result;
  std::string o = Fmt("%s  gains %s  mode %s  seed %llu  (%s, %ld steps, %ld rhs, %.3f s wall)\n", s.name.c_str(),
                      r.gains.c_str(), sim::ModeName(r.mode), static_cast<unsigned long long>(r.seed),
                      r.integrator.c_str(), r.stats.steps, r.stats.rhs_evals, r.wall_time_s);
  if (r.method_choice) o += "  integrator chosen (continuous_method = \"auto\"): " + r.method_choice->reason + "\n";
  o += Fmt("  %-9s %10s %12s %10s %12s %12s\n", "channel", "max|e|/kb", "meas max/kb", "rms", "rms steady", "obs rms");
  const auto cell = [](const std::optional<double>& v) { return v ? Fmt("%12.4g", *v) : Fmt("%12s", "no samples"); };
  for (int i = 0; i < r.num_channels; ++i) {
    const auto& c = r.channels[i];
    o += Fmt("  %-9s %10.4f %12.4f %10.4g %s %s%s\n", model::ChannelName(i), c.max_barrier_ratio,
             c.max_measured_barrier_ratio, c.rms_error, cell(c.rms_error_steady).c_str(),
             cell(c.observer_rms_vs_injected).c_str(), c.first_violation_s ? "  VIOLATED" : "");
  }
  o += Fmt("  peak thrust %.1f N, peak |M| %.1f %.1f %.1f N m\n", r.peak_thrust_N, r.peak_moment_Nm[0],
           r.peak_moment_Nm[1], r.peak_moment_Nm[2]);
  if (r.transition) {
    for (const std::string& line : TransitionLines(*r.transition)) o += "  " + line + "\n";
  }
  o += "  requirements:\n";
  for (const verify::Requirement& q : f.requirements) {
    o += Fmt("    %-12s %-12s %s%s\n", q.id.c_str(), verify::VerdictName(q.verdict), q.required ? "" : "(not required) ",
             q.summary.c_str());
  }
  for (const std::string& why : f.reasons) o += "  - " + why + "\n";
  o += Fmt("  verdict: %s (barriers: %s)\n", verify::VerdictName(f.verdict),
           verify::VerdictName(verify::BarrierVerdict(f)));
  return o;
}

std::string GainsText(const sim::Scenario& s, const sim::GainSet& g) {
  std::string o = Fmt("%s  gains %s: rho = min(c_a, c_b - 1/2, l - 1, 1/(2 tau) - 1/4) (doc 01 s5)\n", s.name.c_str(),
                      g.name.c_str());
  o += Fmt("  %-9s %8s %8s %8s %8s   %10s  %s\n", "channel", "c_a", "c_b", "l", "tau_s", "rho", "binding");
  bool ok = true;
  for (int i = 0; i < s.NumChannels(); ++i) {
    const auto& c = g.channel[i];
    const auto a = controller::AnalyzeGains(c);
    ok = ok && a.Guaranteed();
    o += Fmt("  %-9s %8.4g %8.4g %8.4g %8.4g   %10.4g  %s%s\n", model::ChannelName(i), c.c_a, c.c_b, c.l, c.tau_s,
             a.rho, a.binding, a.Guaranteed() ? "" : "   FAIL: rho <= 0, no exponential decay is guaranteed");
  }
  o += Fmt("  verdict: %s\n", ok ? "pass" : "fail");
  return o;
}

std::string CompareText(const sim::Scenario& s, const verify::Comparison& c) {
  std::string o = Fmt("%s  mode %s: %zu controllers\n", s.name.c_str(),
                      c.flights.empty() ? "-" : sim::ModeName(c.flights.front().result.mode), c.flights.size());
  o += Fmt("  %-7s %-9s %10s %10s %10s %10s %10s %10s %11s\n", "ctrl", "channel", "IAE", "ITAE", "RMS", "max|e|",
           "overshoot", "settle[s]", "peak input");
  for (const auto& m : c.metrics) {
    for (int i = 0; i < m.num_channels; ++i) {
      const auto& ch = m.channels[i];
      const double peak = i == 0 ? m.peak_thrust_N : i >= 3 ? m.peak_moment_Nm[i - 3] : 0.0;
      const std::string over = ch.overshoot ? FormatNumber(std::round(*ch.overshoot * 1000) / 1000) : "-";
      const std::string settle = ch.settling_time_s ? FormatNumber(std::round(*ch.settling_time_s * 100) / 100) : "no";
      const std::string pk = (i == 1 || i == 2) ? "-" : FormatNumber(std::round(peak * 10) / 10) + (i == 0 ? " N" : " Nm");
      o += Fmt("  %-7s %-9s %10.4g %10.4g %10.4g %10.4g %10s %10s %11s\n", m.controller.c_str(), model::ChannelName(i),
               ch.iae, ch.itae, ch.rms, ch.max_abs, over.c_str(), settle.c_str(), pk.c_str());
    }
  }
  for (const auto& f : c.flights) {
    o += Fmt("  %s: verdict %s (barriers %s)\n", f.result.gains.c_str(), verify::VerdictName(f.verdict),
             verify::VerdictName(verify::BarrierVerdict(f)));
  }
  for (const auto& [name, why] : c.skipped) o += Fmt("  %s: skipped (%s)\n", name.c_str(), why.c_str());
  return o;
}

std::string ProofText(const verify::ChannelProof& c) {
  const verify::DecayProblem& p = c.problem;
  const verify::ProofResult& r = c.proof;
  std::string o = Fmt("%s  %s  gains %s: V' + rho V - M <= 0 over |e1| <= %g, |e2| <= %g, |dtilde| <= %g, |ef| <= %g "
                      "(xi %g, r_d %g, input error %g), rho %g (paper %g, %s), M %g\n",
                      c.scenario.c_str(), c.channel.c_str(), c.gains.c_str(), p.kb * (1 - p.eps), p.e2_max, p.dtilde_max,
                      p.ef_max, p.xi, p.r_d, p.input_error, p.rho, c.analysis.rho, c.analysis.binding, p.m);
  o += Fmt("  %zu boxes proved, %zu refuted, %zu inconclusive (%zu enclosures, %.3f s, %.0f boxes/s)\n", r.proved,
           r.refuted, r.inconclusive, r.evaluated, r.seconds, r.boxes_per_second);
  if (r.counterexample) {
    const auto& x = *r.counterexample;
    o += Fmt("  counterexample: e1 %g, e2 %g, dtilde %g, ef %g: F = %g (rigorous lower end %g)\n", x.point[0],
             x.point[1], x.point[2], x.point[3], x.value, x.interval_lower);
  }
  // The bracket each search leaves open and the nearest value a counterexample refuted.
  auto open = [](const verify::ProofSearch& s) {
    std::string t = Fmt("still open [%g, %g]", s.open_lo, s.open_hi);
    if (s.refuted) t += Fmt(", refuted at %g", *s.refuted);
    std::size_t boxes = 0;
    double seconds = 0.0;
    for (const auto& st : s.steps) {
      boxes += st.evaluated;
      seconds += st.seconds;
    }
    return t + Fmt("; %zu steps, %zu enclosures, %.3f s", s.steps.size(), boxes, seconds);
  };
  if (c.rho_search.any_proved) {
    o += Fmt("  largest rho the proof closes for at this M: %g (%s)\n", c.rho_search.value, open(c.rho_search).c_str());
  } else {
    o += Fmt("  no rho in [0, %g] closes at this M\n", 2.0 * p.gains.c_a);
  }
  if (c.m_search.any_proved) {
    o += Fmt("  smallest M the proof closes for at this rho: %g (paper M %g; %s)\n", c.m_search.value, p.m,
             open(c.m_search).c_str());
  }
  o += "  invariant set at rho, M:        " + c.at_rho_m.why + "\n";
  o += "  invariant set at smallest M:    " + c.at_smallest_m.why + "\n";
  if (c.rho_search.any_proved) o += "  invariant set at largest rho:   " + c.at_largest_rho.why + "\n";
  const auto& a = c.assumptions;
  o += Fmt("  the flight (continuous): V(0) %g, sup|d'| %g (assumed %g), sup|alpha''| %g (assumed %g), "
           "sup|v_applied - v| %g (assumed %g): %s\n",
           c.flight.v0, a.xi_observed, p.xi, a.r_d_observed, p.r_d, a.input_mismatch_observed, p.input_error,
           a.held ? "assumptions held" : "assumptions NOT held along this flight: the certificate does not cover it");
  // The tight peak-gain bound (verify/peak_gain.h) beside the invariant sets, and the attack.
  const verify::PeakGainBound& t = c.tight;
  if (t.certified) {
    o += Fmt("  tight bound (peak gain):        |e1(t)| < E = %.6g (%.4g kb), E* = %.6g, |e2(t)| <= %.4g; sup|z0| %.3g, "
             "g_d %.6g, g_r %.6g, g_e2 %.6g (double estimates %.6g, %.6g, %.6g), delta(E) %.3g; mu %.4g /s, T %.3g s, "
             "dt %.3g s, %.3f s\n",
             t.e1_bound, t.e1_bound / t.kb, t.e1_fixed_point, t.e2_bound, t.e1.initial.sup_upper, t.e1.inputs[0].l1_upper,
             t.e1.inputs[1].l1_upper, t.e1.inputs[2].l1_upper, t.e1.inputs[0].l1_estimate, t.e1.inputs[1].l1_estimate,
             t.e1.inputs[2].l1_estimate, t.delta, t.contraction.mu, t.t_final, t.dt, t.seconds);
    double inv = HUGE_VAL;
    for (const verify::InvariantCertificate* k : {&c.at_rho_m, &c.at_smallest_m, &c.at_largest_rho}) {
      if (k->certified) inv = std::min(inv, k->e1_bound);
    }
    if (std::isfinite(inv)) o += Fmt("    (the best invariant-set bound %.4g is %.3g x the tight bound)\n", inv, inv / t.e1_bound);
    else o += "    (no invariant-set certificate holds here: the tight bound needs only A Hurwitz, not rho > 0)\n";
  } else {
    o += "  tight bound (peak gain):        not certified: " + t.why + "\n";
  }
  if (c.attack) {
    const verify::ChannelAttack& a = *c.attack;
    o += Fmt("  attack (exact nonlinear error dynamics, RK4 step %.3g s, horizon %.4g s, %.3f s):\n", a.step_s, a.horizon_s,
             a.seconds);
    for (const auto& f : a.families) {
      o += Fmt("    %-17s max |e1| %.9g at t = %.4g s (%d runs%s): %s\n", f.family.c_str(), f.max_abs_e1, f.t_at_max, f.runs,
               f.crossed_barrier ? ", CROSSED THE BARRIER" : "", f.input.c_str());
    }
    if (t.certified && a.max_abs_e1 > 0.0) {
      o += Fmt("    certified %.9g vs attacked %.9g (%s): ratio %.6f%s\n", t.e1_bound, a.max_abs_e1,
               a.families[a.worst].family.c_str(), t.e1_bound / a.max_abs_e1,
               t.e1_bound >= a.max_abs_e1 ? "" : "  CERTIFIED BELOW ATTACKED: the certificate is wrong");
    }
  }
  const char* v = c.verdict == verify::Verdict::kPass ? "proved" : c.verdict == verify::Verdict::kFail ? "refuted" : "inconclusive";
  o += Fmt("  verdict: %s\n", v);
  return o;
}

namespace {

/// The ids, with a per-channel family whose every channel is listed shortened to "FAM (all)".
std::string CompactIds(const std::vector<std::string>& ids, int num_channels) {
  std::string out;
  std::vector<bool> used(ids.size(), false);
  for (std::size_t k = 0; k < ids.size(); ++k) {
    if (used[k]) continue;
    const std::string& id = ids[k];
    const auto dash = id.find('-');
    const std::string fam = dash == std::string::npos ? id : id.substr(0, dash);
    bool all = (fam == "BLF" || fam == "LYAP" || fam == "GAIN");
    std::vector<std::size_t> members;
    for (int i = 0; all && i < num_channels; ++i) {
      const std::string want = fam + "-" + model::ChannelName(i);
      bool found = false;
      for (std::size_t j = 0; j < ids.size(); ++j) {
        if (ids[j] == want) {
          members.push_back(j);
          found = true;
        }
      }
      all = found;
    }
    out += out.empty() ? "" : ", ";
    if (all) {
      for (std::size_t j : members) used[j] = true;
      out += fam + " (all)";
    } else {
      out += id;
    }
  }
  return out;
}

}  // namespace

std::string RunTableText(const std::vector<RunEntry>& runs) {
  std::string o = Fmt("\n%-24s %-8s %-11s %-13s %-13s %s\n", "scenario", "gains", "mode", "barriers", "verdict", "not passed");
  for (const RunEntry& e : runs) {
    const std::string np = CompactIds(e.not_passed, e.num_channels);
    o += Fmt("%-24s %-8s %-11s %-13s %-13s %s\n", e.scenario.c_str(), e.gains.c_str(), sim::ModeName(e.mode),
             verify::VerdictName(e.barrier), verify::VerdictName(e.verdict), np.empty() ? "-" : np.c_str());
  }
  return o;
}

}  // namespace tricert::reports
