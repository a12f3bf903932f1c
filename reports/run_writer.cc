#include "reports/run_writer.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <thread>

#include <Eigen/Core>
#include <mpfr.h>
#include <sys/utsname.h>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "controller/gains.h"
#include "model/control_plant.h"
#include "reports/verdict.h"
#include "reports/version.h"
#include "sim/integrators.h"

namespace tricert::reports {

using model::ChannelName;
using json = nlohmann::ordered_json;
using sim::GainSet;

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

void Num(std::string* out, double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  out->append(buf, res.ptr);
}

json Opt(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

}  // namespace

std::string ScenarioHash(const sim::Scenario& scenario) {
  const std::filesystem::path& p = scenario.file;
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string s = ss.str();
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ULL;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return std::string("fnv1a64:") + buf;
}

json EnvelopeJson(const verify::EnvelopeReport& e) {
  // A non-finite V (a barrier crossed) is written as null, as JSON has no infinity.
  auto finite = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  return {{"rho", e.analysis.rho},
          {"rho_binding", e.analysis.binding},
          {"xi_observed", finite(e.xi_observed)},
          {"r_d_observed", finite(e.r_d_observed)},
          {"m_observed", finite(e.m)},
          {"input_mismatch_max", finite(e.input_mismatch_max)},
          {"v0", finite(e.v0)},
          {"envelope_held", e.held},
          {"first_failure_s", Opt(e.first_failure_s)},
          {"max_v_over_b", finite(e.max_v_over_b)},
          {"min_tangent_bound_margin", finite(e.min_bound_margin)},
          {"level", Opt(e.level)},
          {"level_e1_bound_tangent", Opt(e.level_e1_bound)},
          {"level_e1_bound_log_paper", Opt(e.level_e1_bound_log)},
          {"method", "V from the true errors; alpha', alpha'' and d' by central differences of the record; "
                     "rho from the gains (paper), M = xi^2/2 + r_d^2/4 from the observed sups"}};
}

std::string TrajectoryCsv(const sim::Scenario& s, const verify::CheckedFlight& f) {
  const sim::SimulationResult& r = f.result;
  const int n = r.num_channels;
  static const char* kState[12] = {"h_m", "h_rate_m_s", "x_m", "x_rate_m_s", "y_m", "y_rate_m_s",
                                   "roll_rad", "roll_rate_rad_s", "pitch_rad", "pitch_rate_rad_s",
                                   "yaw_rad", "yaw_rate_rad_s"};
  std::string out;
  out.reserve(r.samples.size() * 600 + 1024);
  out += "t_s";
  for (const char* k : kState) out += std::string(",") + k;
  for (int i = 0; i < n; ++i) out += std::string(",ref_") + ChannelName(i);
  out += ",roll_cmd_rad,pitch_cmd_rad,yaw_cmd_rad";
  for (int i = 0; i < n; ++i) {
    const std::string c = ChannelName(i);
    out += ",e1_" + c + ",e1_ratio_" + c + ",e1_meas_" + c + ",e1_meas_ratio_" + c;
  }
  out += ",u1_N,ux,uy,mx_Nm,my_Nm,mz_Nm";
  for (int i = 0; i < n; ++i) {
    const std::string c = ChannelName(i);
    out += ",d_" + c + ",dhat_" + c + ",d_eff_" + c;
  }
  const bool env = !f.envelopes.empty();
  if (env) {
    for (int i = 0; i < n; ++i) {
      const std::string c = ChannelName(i);
      out += ",V_" + c + ",B_" + c + ",e1_bound_" + c + ",e1_bound_log_" + c;
    }
  }
  const verify::TrajectoryAttainability* att = f.attainability ? &*f.attainability : nullptr;
  if (att != nullptr) out += ",attainable_margin_Nm,attainable_margin_bound_Nm";
  out += ",status,released_mask,allocation_status,shortfall_thrust_N,shortfall_mx_Nm,shortfall_my_Nm,shortfall_mz_Nm,collective_tilt_rad,airspeed_m_s\n";
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    const auto& p = r.samples[k];
    Num(&out, p.t);
    for (double v : p.x) out += ',', Num(&out, v);
    for (int i = 0; i < n; ++i) out += ',', Num(&out, p.ref[i]);
    for (double v : p.attitude_cmd) out += ',', Num(&out, v);
    for (int i = 0; i < n; ++i) {
      out += ',', Num(&out, p.e1_true[i]);
      out += ',', Num(&out, p.e1_true[i] / s.kb[i]);
      out += ',', Num(&out, p.e1_meas[i]);
      out += ',', Num(&out, p.e1_meas[i] / s.kb[i]);
    }
    for (double v : {p.u1_N, p.ux, p.uy, p.moment_Nm[0], p.moment_Nm[1], p.moment_Nm[2]}) out += ',', Num(&out, v);
    for (int i = 0; i < n; ++i) {
      out += ',', Num(&out, p.d_injected[i]);
      out += ',', Num(&out, p.d_hat[i]);
      out += ',', Num(&out, p.d_effective[i]);
    }
    if (env) {
      for (int i = 0; i < n; ++i) {
        const auto& e = f.envelopes[static_cast<std::size_t>(i)];
        if (k < e.v.size()) {
          for (double v : {e.v[k], e.b[k], e.e1_bound[k], e.e1_bound_log[k]}) out += ',', Num(&out, v);
        } else {
          out += ",nan,nan,nan,nan";  // the channel was released (no envelope from here)
        }
      }
    }
    if (att != nullptr) {
      // The check drops a repeated final time, so match by time, not by index.
      double m = std::nan(""), bound = std::nan("");
      for (std::size_t j = std::min(k, att->samples.size() - 1) + 1; j-- > 0;) {
        if (att->samples[j].t_s == p.t) {
          m = att->samples[j].margin_Nm;
          bound = att->samples[j].margin_bound_Nm;
          break;
        }
        if (att->samples[j].t_s < p.t) break;
      }
      out += ',', Num(&out, m);
      out += ',', Num(&out, bound);
    }
    out += ',' + std::to_string(p.status) + ',' + std::to_string(p.released_mask) + ',' + std::to_string(p.allocation_status);
    for (double v : p.allocation_shortfall) out += ',', Num(&out, v);
    out += ',', Num(&out, p.collective_tilt_rad);
    out += ',', Num(&out, p.airspeed_m_s);
    out += '\n';
  }
  return out;
}

json Machine() {
  struct utsname u {};
  json m = {{"hardware_threads", std::thread::hardware_concurrency()}};
  if (uname(&u) == 0) m["os"] = std::string(u.sysname) + " " + u.release + " " + u.machine;
  return m;
}

json Provenance() {
  return {{"tool", "tricert"},
          {"version", kVersion},
          {"git_revision", kGitRevision},
          {"compiler", kCompiler},
          {"dependencies", {{"sundials", sim::SundialsVersion()}, {"boost", kBoostVersion}, {"tomlplusplus", kTomlVersion},
                            {"nlohmann_json", kJsonVersion}, {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." + std::to_string(EIGEN_MINOR_VERSION)}, {"mpfr", mpfr_get_version()}}},
          {"machine", Machine()}};
}

json AttainabilityJson(const verify::TrajectoryAttainability& a) {
  auto finite = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  return {{"time_outside_s", a.time_outside_s},
          {"samples_outside", a.samples_outside},
          {"samples", a.samples.size()},
          {"worst_margin_Nm", finite(a.worst_margin_Nm)},
          {"worst_margin_t_s", a.worst_margin_t_s},
          {"first_outside_s", Opt(a.first_outside_s)},
          {"time_thrust_unattainable_s", a.time_empty_s},
          {"sets_built", a.sets_built},
          {"sets_transported", a.sets_transported},
          {"samples_bounded", a.samples_bounded},
          {"method", "each commanded moment against the attainable moment set at the sample's commanded collective tilt, "
                     "thrust and airspeed (verify/attainability.h), the convex hull of its actuators' extreme moments (CGAL): "
                     "exact at a fixed tilt; over the differential-tilt window the hull of samples, within ~0.025 N m. The "
                     "margin is the Euclidean signed distance (>= 0 inside: to the boundary; < 0 outside: minus the distance "
                     "to the set). A set made for one sample serves the next while its certified Hausdorff bound to theirs "
                     "is at most a quarter of the margin (attainable_margin_bound_Nm: that sample's margin lies within "
                     "+- it; 0: computed on its own set), so every inside/outside decision is that of the sample's own "
                     "set; worst_margin is computed on its own set, within 0.025 N m (the set's own sampling error) of the least; null = a thrust the "
                     "rotors cannot produce"},
          {"evidence_file", "trajectory.csv columns attainable_margin_Nm, attainable_margin_bound_Nm"}};
}

json BudgetJson(const verify::IntegrationBudget& b, int n) {
  auto finite = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  auto rerun = [&](const verify::RerunComparison& c) {
    json e1 = json::object();
    for (int i = 0; i < n; ++i) e1[ChannelName(i)] = finite(c.max_e1_diff[i]);
    return json{{"integrator", c.integrator}, {"mode", sim::ModeName(c.mode)}, {"rtol", c.rtol}, {"atol", c.atol},
                {"flown", c.flown}, {"ok", c.ok}, {"message", c.message}, {"barrier_crossed", c.crossed}, {"t_compared_s", c.t_compared},
                {"max_state_diff", finite(c.max_state_diff)}, {"max_e1_diff", e1}};
  };
  json ch = json::object();
  for (int i = 0; i < n; ++i) {
    ch[ChannelName(i)] = {{"margin", finite(b.margin[i])}, {"e1_error", finite(b.e1_error[i])},
                          {"required_margin", finite(b.factor * b.e1_error[i])}};
  }
  json j = {{"tighten", b.tighten}, {"factor", b.factor}, {"checked", b.checked}, {"decisive", b.decisive},
            {"summary", b.summary}, {"state_error", finite(b.state_error)}, {"channels", ch},
            {"tightened", rerun(b.tightened)}, {"second_method", rerun(b.second_method)}};
  if (b.other_mode) j["other_mode"] = rerun(*b.other_mode);
  return j;
}

json ResultJson(const sim::Scenario& s, const verify::CheckedFlight& f) {
  const sim::SimulationResult& r = f.result;
  json j;
  j["schema"] = kResultSchema;
  j["scenario"] = {{"name", s.name}, {"file", s.file.string()}, {"hash", ScenarioHash(s)},
                   {"description", s.description},
                   {"plant", s.full_vehicle ? "full" : s.plant == model::PlantKind::kCascade ? "cascade" : "position_only"},
                   {"duration_s", s.duration_s}};
  j["gains"] = r.gains;
  j["mode"] = sim::ModeName(r.mode);
  j["seed"] = r.seed;
  j["verdict"] = verify::VerdictName(f.verdict);
  j["barrier_verdict"] = verify::VerdictName(verify::BarrierVerdict(f));
  j["reasons"] = f.reasons;
  const GainSet* gs = s.IsPid(r.gains) ? nullptr : &s.Gains(r.gains);
  json ch = json::object();
  for (int i = 0; i < r.num_channels; ++i) {
    const auto& c = r.channels[i];
    ch[ChannelName(i)] = {
        {"kb", s.kb[i]},
        {"unit", model::ChannelUnit(i)},
        {"max_barrier_ratio", c.max_barrier_ratio},
        {"first_violation_s", Opt(c.first_violation_s)},
        {"max_measured_barrier_ratio", c.max_measured_barrier_ratio},
        {"first_measured_crossing_s", Opt(c.first_measured_crossing_s)},
        {"margin", s.kb[i] - c.max_abs_error},
        {"rms_error", c.rms_error},
        {"rms_error_steady", Opt(c.rms_error_steady)},
        {"max_abs_error", c.max_abs_error},
        {"final_abs_error", c.final_abs_error},
        {"barrier_clamp_count", c.barrier_clamp_count},
        {"observer_rms_error_vs_injected", Opt(c.observer_rms_vs_injected)},
        {"observer_rms_error_vs_effective", Opt(c.observer_rms_vs_effective)}};
    if (gs != nullptr) {  // the BLF channel's gains and the paper's decay rate
      const auto& g = gs->channel[i];
      const auto an = controller::AnalyzeGains(g);
      ch[ChannelName(i)]["gains"] = {{"c_a", g.c_a}, {"c_b", g.c_b}, {"l", g.l}, {"tau_s", g.tau_s}};
      ch[ChannelName(i)]["rho"] = an.rho;
      ch[ChannelName(i)]["rho_binding"] = an.binding;
    }
    if (static_cast<std::size_t>(i) < f.envelopes.size()) ch[ChannelName(i)]["lyapunov"] = EnvelopeJson(f.envelopes[i]);
  }
  j["channels"] = ch;
  j["metrics_windows"] = {{"steady_state_after_s", s.steady_state_after_s},
                          {"observer_after_s", s.observer_after_s}};
  j["actuators"] = {{"peak_thrust_N", r.peak_thrust_N},
                    {"thrust_limits_N", {s.controller.thrust_min_N, s.controller.thrust_max_N}},
                    {"peak_moment_Nm", r.peak_moment_Nm},
                    {"moment_limits_Nm", s.controller.moment_limit_Nm},
                    {"thrust_saturated_s", r.thrust_saturated_s},
                    {"moment_saturated_s", r.moment_saturated_s},
                    {"attitude_ref_saturated_s", r.attitude_ref_saturated_s}};
  if (s.full_vehicle) {
    j["allocation"] = {{"short_s", r.allocation_short_s},
                       {"status_bits_seen", r.allocation_status_or},
                       {"max_abs_shortfall", {{"thrust_N", r.max_abs_allocation_shortfall[0]},
                                              {"mx_Nm", r.max_abs_allocation_shortfall[1]},
                                              {"my_Nm", r.max_abs_allocation_shortfall[2]},
                                              {"mz_Nm", r.max_abs_allocation_shortfall[3]}}}};
  }
  if (r.transition) j["transition"] = TransitionJson(*r.transition);
  j["integration"] = {{"method", r.integrator},
                      {"rtol", s.integration.rtol},
                      {"atol", s.integration.atol},
                      {"sample_period_s", s.integration.sample_period_s},
                      {"ok", r.integration_ok},
                      {"message", r.integration_message},
                      {"t_end_s", r.t_end},
                      {"diverged_at_s", Opt(r.diverged_at_s)},
                      {"steps", r.stats.steps},
                      {"rhs_evals", r.stats.rhs_evals},
                      {"error_test_failures", r.stats.error_test_failures},
                      {"solver_failures", r.stats.solver_failures},
                      {"restarts", r.stats.restarts}};
  // The method the scenario asked for; with "auto", the stiffness test that chose r.method.
  j["integration"]["configured_method"] =
      r.mode == sim::Mode::kContinuous ? s.integration.continuous_method : s.integration.sampled_method;
  if (r.method_choice) {
    const sim::MethodChoice& c = *r.method_choice;
    auto finite = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
    j["integration"]["method_choice"] = {
        {"rule", "auto (sim/stiffness.h): stiff (BDF) when rho(J(t0)) x sample_period_s > threshold; else ERK "
                 "Dormand-Prince when the loop restarts at every sample (held noise), else Adams"},
        {"spectral_radius_1_s", finite(c.estimate.spectral_radius_1_s)},
        {"slowest_1_s", c.estimate.slowest_1_s},
        {"stiffness_index", finite(c.stiffness_index)},
        {"threshold", c.threshold},
        {"stiff", c.stiff},
        {"restarts_every_sample", c.restarts_every_sample},
        {"eigenvalues_converged", c.estimate.converged},
        {"probe_rhs_evals", c.estimate.rhs_evals},
        {"method", c.method},
        {"reason", c.reason}};
  }
  if (f.budget) j["integration_budget"] = BudgetJson(*f.budget, r.num_channels);
  if (f.attainability) j["attainability"] = AttainabilityJson(*f.attainability);
  j["wall_time_s"] = r.wall_time_s;
  j["provenance"] = Provenance();
  return j;
}

std::vector<std::pair<std::string, std::string>> RunOutputFiles(const sim::Scenario& s, const verify::CheckedFlight& f) {
  return {{"trajectory.csv", TrajectoryCsv(s, f)},
          {"result.json", ResultJson(s, f).dump(2) + "\n"},
          {"verdict.json", VerdictJson(s, f).dump(2) + "\n"}};
}

void WriteRunOutputs(OutputFolder& folder, const sim::Scenario& s, const verify::CheckedFlight& f) {
  folder.Commit(RunOutputFiles(s, f));
}

void WriteRunOutputs(const std::filesystem::path& dir, const sim::Scenario& s, const verify::CheckedFlight& f) {
  OutputFolder folder(dir);
  WriteRunOutputs(folder, s, f);
}

nlohmann::ordered_json TransitionJson(const sim::TransitionSummary& t) {
  using json = nlohmann::ordered_json;
  const auto opt = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  json phases = json::object();
  for (int p = 0; p < sim::kNumTransitionPhases; ++p) {
    json ch = json::object();
    for (int i = 0; i < 6; ++i) ch[model::ChannelName(i)] = opt(t.max_barrier_ratio[p][i]);
    phases[sim::TransitionPhaseName(p)] = {{"duration_s", t.phase_duration_s[p]}, {"max_barrier_ratio", ch}};
  }
  json back = nullptr;
  if (t.back) {
    const sim::TransitionSummary::Back& b = *t.back;
    back = {{"commanded_s", b.commanded_s},
            {"start_s", opt(b.start_s)},
            {"tilt_back_s", opt(b.tilt_back_s)},
            {"handed_back_s", opt(b.handed_back_s)},
            {"duration_s", opt(b.duration_s)},
            {"stated_bound_s", b.duration_bound_s},
            {"airspeed_at_start_m_s", b.airspeed_at_start_m_s},
            {"blend_airspeed_m_s", b.blend_airspeed_m_s},
            {"start_altitude_m", b.start_altitude_m},
            {"max_drop_below_start_m", b.max_drop_below_start_m},
            {"final_ground_speed_m_s", b.final_ground_speed_m_s},
            {"final_x_hold_error_m", b.final_x_hold_error_m}};
  }
  json turn = nullptr;
  if (t.turn) {
    const sim::TurnSummary& u = *t.turn;
    const auto deg = [&](const std::optional<double>& v) { return v ? json(*v * kRadToDeg) : json(nullptr); };
    turn = {{"angle_deg", u.angle_rad * kRadToDeg},
            {"radius_m", u.radius_m},
            {"coordinated_bank_deg", u.coordinated_bank_rad * kRadToDeg},
            {"arc_start_s", opt(u.arc_start_s)},
            {"arc_end_s", opt(u.arc_end_s)},
            {"mid_arc_bank_deg", {{"mean", deg(u.mean_bank_rad)}, {"min", deg(u.min_bank_rad)}, {"max", deg(u.max_bank_rad)}}},
            {"max_cross_track_m", u.max_cross_track_m},
            {"final_course_deg", u.final_course_rad * kRadToDeg},
            {"final_yaw_error_deg", u.final_yaw_error_rad * kRadToDeg}};
  }
  return {{"completed", t.completed},
          {"not_completed", t.not_completed},
          {"start_s", opt(t.start_s)},
          {"transition_airspeed_reached_s", opt(t.p2_s)},
          {"full_tilt_s", opt(t.full_tilt_s)},
          {"final_tilt_deg", t.final_tilt_rad * kRadToDeg},
          {"final_pitch_deg", t.final_pitch_rad * kRadToDeg},
          {"final_airspeed_m_s", t.final_airspeed_m_s},
          {"max_airspeed_m_s", t.max_airspeed_m_s},
          {"min_airspeed_after_full_tilt_m_s", opt(t.min_airspeed_after_full_tilt_m_s)},
          {"cruise_airspeed_band_m_s", {t.cruise_airspeed_min_m_s, t.cruise_airspeed_max_m_s}},
          {"altitude", {{"start_m", t.start_altitude_m},
                        {"commanded_m", t.commanded_altitude_m},
                        {"max_drop_below_start_m", t.max_drop_below_start_m},
                        {"max_drop_below_command_m", t.max_drop_below_command_m},
                        {"max_rise_above_command_m", t.max_rise_above_command_m},
                        {"stated_bound_m", t.altitude_loss_bound_m}}},
          {"x_released_s", opt(t.x_released_s)},
          {"back_transition", back},
          {"turn", turn},
          {"phases", phases},
          {"saturation_after_start_s", {{"allocation_short", t.allocation_short_s},
                                        {"elevon_at_limit", t.elevon_at_limit_s},
                                        {"rotor_at_max", t.rotor_at_max_s},
                                        {"tilt_diff_at_limit", t.tilt_diff_at_limit_s},
                                        {"moment_clamp", t.moment_saturated_s}}}};
}

RunEntry MakeRunEntry(const sim::Scenario& s, const verify::CheckedFlight& f, const std::filesystem::path& dir) {
  RunEntry e;
  e.scenario = s.name;
  e.gains = f.result.gains;
  e.mode = f.result.mode;
  e.num_channels = f.result.num_channels;
  e.verdict = f.verdict;
  e.barrier = verify::BarrierVerdict(f);
  for (const verify::Requirement& q : f.requirements) {
    if (q.required && q.verdict != verify::Verdict::kPass) e.not_passed.push_back(q.id);
  }
  e.dir = dir;
  return e;
}

json RunSummaryJson(const std::vector<RunEntry>& runs) {
  json a = json::array();
  for (const RunEntry& e : runs) {
    a.push_back({{"scenario", e.scenario}, {"gains", e.gains}, {"mode", sim::ModeName(e.mode)},
                 {"verdict", verify::VerdictName(e.verdict)}, {"barrier_verdict", verify::VerdictName(e.barrier)},
                 {"not_passed", e.not_passed}, {"result", (e.dir / "result.json").string()},
                 {"verdict_file", (e.dir / "verdict.json").string()}});
  }
  return {{"schema", "tricert.run/2"}, {"runs", a}, {"provenance", Provenance()}};
}

}  // namespace tricert::reports
