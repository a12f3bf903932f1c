#include "sim/scenario.h"

#include <cmath>
#include <numbers>

#include "common/config_reader.h"
#include "common/errors.h"
#include "controller/allocation.h"
#include "controller/transition_config.h"
#include "model/aerodynamics.h"

namespace tricert::sim {

using model::kNumChannels;

const char* ModeName(Mode m) { return m == Mode::kContinuous ? "continuous" : "sampled"; }

void ReferenceConfig::At(double t, std::array<double, 3>* pos,
                         std::array<double, 3>* pos_dot) const {
  if (type == "circle") {
    const double w = 2.0 * std::numbers::pi / period_s;
    *pos = {altitude_m, radius_m * std::sin(w * t), radius_m * (1.0 - std::cos(w * t))};
    *pos_dot = {0.0, radius_m * w * std::cos(w * t), radius_m * w * std::sin(w * t)};
  } else {
    *pos = {altitude_m, x_m, y_m};
    *pos_dot = {0.0, 0.0, 0.0};
  }
}

std::array<double, 6> DisturbanceConfig::At(double t) const {
  std::array<double, 6> d{};
  for (int i = 0; i < 6; ++i) {
    for (const auto& s : terms[i]) d[i] += s.cos_amp * std::cos(s.w_rad_s * t) + s.sin_amp * std::sin(s.w_rad_s * t);
  }
  return d;
}

std::array<double, 6> DisturbanceConfig::DerivativeAt(double t) const {
  std::array<double, 6> d{};
  for (int i = 0; i < 6; ++i) {
    for (const auto& s : terms[i]) {
      d[i] += s.w_rad_s * (-s.cos_amp * std::sin(s.w_rad_s * t) + s.sin_amp * std::cos(s.w_rad_s * t));
    }
  }
  return d;
}

bool NoiseConfig::Any() const {
  return u1_std_N > 0 || ux_std > 0 || uy_std > 0 || moment_std_Nm[0] > 0 ||
         moment_std_Nm[1] > 0 || moment_std_Nm[2] > 0 || position_std_m > 0 ||
         velocity_std_m_s > 0 || attitude_std_rad > 0 || rate_std_rad_s > 0;
}

const GainSet& Scenario::Gains(const std::string& name) const {
  const std::string& want = name.empty() ? default_gains : name;
  std::string known;
  for (const auto& g : gain_sets) {
    if (g.name == want) return g;
    known += (known.empty() ? "" : ", ") + g.name;
  }
  throw ConfigError(file.string() + ": no gain set named \"" + want +
                    "\": expected one of " + known);
}

std::vector<std::string> Scenario::ControllerNames() const {
  std::vector<std::string> names;
  for (const auto& g : gain_sets) names.push_back(g.name);
  if (pid) names.emplace_back(kPidName);
  return names;
}

std::array<double, 6> Scenario::ModelDamping() const {
  const auto& v = vehicle;
  const double m = controller.mass_kg;
  const auto& j = controller.inertia_kg_m2;
  // a4..a6 = -G3/m, -G1/m, -G2/m; a1..a3 = -G4/Jx, -G5/Jy, -G6/Jz (doc 01 s4).
  return {-v.drag_translational_kg_s[2] / m, -v.drag_translational_kg_s[0] / m,
          -v.drag_translational_kg_s[1] / m, -v.damping_rotational_Nms[0] / j[0],
          -v.damping_rotational_Nms[1] / j[1], -v.damping_rotational_Nms[2] / j[2]};
}

controller::ControllerConfig Scenario::ControllerFor(const GainSet& gains) const {
  controller::ControllerConfig c = controller;
  const std::array<double, 6> a = ModelDamping();
  for (int i = 0; i < kNumChannels; ++i) {
    c.channels[i].gains = gains.channel[i];
    c.channels[i].kb = kb[i];
    c.channels[i].a = a[i];
    c.channels[i].barrier_clamp_fraction = controller.channels[0].barrier_clamp_fraction;
  }
  return c;
}

namespace {

constexpr double kHalfPi = std::numbers::pi / 2;

void ReadTriple(ConfigReader& t, const char* key, std::array<double, 3>* v, const Range& r) {
  if (auto sub = t.OptTable(key)) {
    (*v)[0] = sub->Number("x", (*v)[0], r);
    (*v)[1] = sub->Number("y", (*v)[1], r);
    (*v)[2] = sub->Number("z", (*v)[2], r);
    sub->Finish();
  }
}

void ReadVehicle(ConfigReader& t, model::VehicleParams* p) {
  p->mass_kg = t.Number("mass_kg", p->mass_kg, Range::Positive());
  p->gravity_m_s2 = t.Number("gravity_m_s2", p->gravity_m_s2, Range::Positive());
  ReadTriple(t, "inertia_rotor_mode_kg_m2", &p->inertia_rotor_mode_kg_m2, Range::Positive());
  ReadTriple(t, "inertia_fixed_wing_kg_m2", &p->inertia_fixed_wing_kg_m2, Range::Positive());
  ReadTriple(t, "drag_translational_kg_s", &p->drag_translational_kg_s, Range::NonNegative());
  ReadTriple(t, "damping_rotational_Nms", &p->damping_rotational_Nms, Range::NonNegative());
  p->rotor_max_thrust_N = t.Number("rotor_max_thrust_N", p->rotor_max_thrust_N, Range::Positive());
  // The full vehicle's (doc 01 s3, s8).
  p->rear_cant_rad = t.Angle("rear_cant", p->rear_cant_rad, Range::Open(-kHalfPi, kHalfPi));
  p->rear_cant_plane = t.Choice("rear_cant_plane", p->rear_cant_plane == model::RearCantPlane::kYZ ? "yz" : "xz",
                                {"yz", "xz"}) == "yz" ? model::RearCantPlane::kYZ : model::RearCantPlane::kXZ;
  p->tilt_min_rad = t.Angle("tilt_min", p->tilt_min_rad, Range::Closed(-kHalfPi, kHalfPi));
  p->tilt_max_rad = t.Angle("tilt_max", p->tilt_max_rad, Range::Closed(p->tilt_min_rad, std::numbers::pi));
  p->tilt_rate_limit_rad_s = t.Number("tilt_rate_limit_rad_s", p->tilt_rate_limit_rad_s, Range::Positive());
  p->tilt_diff_max_rad = t.Angle("tilt_diff_max", p->tilt_diff_max_rad, Range::Closed(0, std::numbers::pi / 4));
  p->elevon_max_rad = t.Angle("elevon_max", p->elevon_max_rad, Range::Open(0, kHalfPi));
  p->elevon_rate_limit_rad_s = t.Number("elevon_rate_limit_rad_s", p->elevon_rate_limit_rad_s, Range::Positive());
  p->Jxz_kg_m2 = t.Number("Jxz_kg_m2", p->Jxz_kg_m2, Range::Any());
  t.Finish();
}

controller::ChannelGains ReadGains(ConfigReader& t, controller::ChannelGains g) {
  g.c_a = t.Number("c_a", g.c_a, Range::Positive());
  g.c_b = t.Number("c_b", g.c_b, Range::Positive());
  g.l = t.Number("l", g.l, Range::NonNegative());
  g.tau_s = t.Number("tau_s", g.tau_s, Range::Positive());
  t.Finish();
  return g;
}

GainSet ReadGainSet(ConfigReader& t, const std::string& name) {
  GainSet set;
  set.name = name;
  set.where = t.Where();
  auto att = t.Table("attitude");
  auto pos = t.Table("position");
  const controller::ChannelGains ga = ReadGains(att, controller::ChannelGains{});
  const controller::ChannelGains gp = ReadGains(pos, controller::ChannelGains{});
  for (int i = 0; i < kNumChannels; ++i) {
    set.channel[i] = i < model::kRoll ? gp : ga;
    if (auto over = t.OptTable(model::ChannelName(i))) set.channel[i] = ReadGains(*over, set.channel[i]);
  }
  t.Finish();
  return set;
}

void ReadAxes(ConfigReader& t, const char* key, std::array<double, 3>* v, const Range& r) {
  if (auto sub = t.OptTable(key)) {
    (*v)[0] = sub->Number("roll", (*v)[0], r);
    (*v)[1] = sub->Number("pitch", (*v)[1], r);
    (*v)[2] = sub->Number("yaw", (*v)[2], r);
    sub->Finish();
  }
}

/// [pid]: every field of controller::PidGains, defaults from pid_controller.h; the ranges are
/// checked again by controller::ValidateOrThrow(PidGains) with the field names.
controller::PidGains ReadPid(ConfigReader& t, double gravity) {
  controller::PidGains g;
  const Range pos = Range::Positive(), nonneg = Range::NonNegative();
  g.pos_p_xy = t.Number("pos_p_xy", g.pos_p_xy, pos);
  g.pos_p_z = t.Number("pos_p_z", g.pos_p_z, pos);
  g.vel_max_xy_m_s = t.Number("vel_max_xy_m_s", g.vel_max_xy_m_s, pos);
  g.vel_max_up_m_s = t.Number("vel_max_up_m_s", g.vel_max_up_m_s, pos);
  g.vel_max_down_m_s = t.Number("vel_max_down_m_s", g.vel_max_down_m_s, pos);
  g.vel_p_xy = t.Number("vel_p_xy", g.vel_p_xy, pos);
  g.vel_i_xy = t.Number("vel_i_xy", g.vel_i_xy, nonneg);
  g.vel_d_xy = t.Number("vel_d_xy", g.vel_d_xy, nonneg);
  g.vel_p_z = t.Number("vel_p_z", g.vel_p_z, pos);
  g.vel_i_z = t.Number("vel_i_z", g.vel_i_z, nonneg);
  g.vel_d_z = t.Number("vel_d_z", g.vel_d_z, nonneg);
  g.vel_d_filter_tau_s = t.Number("vel_d_filter_tau_s", g.vel_d_filter_tau_s, pos);
  g.vel_integrator_limit_m_s2 = t.Number("vel_integrator_limit_m_s2", g.vel_integrator_limit_m_s2, nonneg);
  g.accel_max_xy_m_s2 = t.Number("accel_max_xy_m_s2", g.accel_max_xy_m_s2, pos);
  g.accel_max_up_m_s2 = t.Number("accel_max_up_m_s2", g.accel_max_up_m_s2, pos);
  g.accel_max_down_m_s2 = t.Number("accel_max_down_m_s2", g.accel_max_down_m_s2, Range::Open(0, gravity));
  g.accel_ff_gain = t.Number("accel_ff_gain", g.accel_ff_gain, Range::Closed(0, 1));
  g.accel_ff_tau_s = t.Number("accel_ff_tau_s", g.accel_ff_tau_s, pos);
  ReadAxes(t, "att_p", &g.att_p, pos);
  ReadAxes(t, "rate_max_rad_s", &g.rate_max_rad_s, pos);
  ReadAxes(t, "rate_p", &g.rate_p, pos);
  ReadAxes(t, "rate_i", &g.rate_i, nonneg);
  ReadAxes(t, "rate_d", &g.rate_d, nonneg);
  g.rate_d_filter_tau_s = t.Number("rate_d_filter_tau_s", g.rate_d_filter_tau_s, pos);
  ReadAxes(t, "rate_integrator_limit_rad_s2", &g.rate_integrator_limit_rad_s2, nonneg);
  t.Finish();
  controller::ValidateOrThrow(g, t.Where() + "pid", gravity);
  return g;
}

void ReadDisturbance(ConfigReader& t, DisturbanceConfig* d) {
  for (int i = 0; i < kNumChannels; ++i) {
    for (auto& term : t.TableArray(model::ChannelName(i))) {
      SinusoidTerm s;
      s.cos_amp = term.Number("cos", 0.0, Range::Any());
      s.sin_amp = term.Number("sin", 0.0, Range::Any());
      s.w_rad_s = term.Number("w_rad_s", Range::NonNegative());
      term.Finish();
      d->terms[i].push_back(s);
    }
  }
  t.Finish();
}

void ReadNoise(ConfigReader& t, NoiseConfig* n) {
  n->u1_std_N = t.Number("u1_std_N", 0.0, Range::NonNegative());
  n->ux_std = t.Number("ux_std", 0.0, Range::NonNegative());
  n->uy_std = t.Number("uy_std", 0.0, Range::NonNegative());
  n->moment_std_Nm[0] = t.Number("mx_std_Nm", 0.0, Range::NonNegative());
  n->moment_std_Nm[1] = t.Number("my_std_Nm", 0.0, Range::NonNegative());
  n->moment_std_Nm[2] = t.Number("mz_std_Nm", 0.0, Range::NonNegative());
  n->position_std_m = t.Number("position_std_m", 0.0, Range::NonNegative());
  n->position_bias_m = t.Number("position_bias_m", 0.0, Range::Any());
  n->velocity_std_m_s = t.Number("velocity_std_m_s", 0.0, Range::NonNegative());
  n->attitude_std_rad = t.Number("attitude_std_rad", 0.0, Range::NonNegative());
  n->rate_std_rad_s = t.Number("rate_std_rad_s", 0.0, Range::NonNegative());
  t.Finish();
}

/// [transition]: every field of controller::TransitionConfig (angles as _deg/_rad) and the
/// stated bounds; the cross-field conditions located at the field they are reported on.
void ReadTransition(ConfigReader& t, Scenario* s) {
  if (s->reference.type != "transition") {
    throw ConfigError(t.Where() + "[transition]: expected reference.type = \"transition\" (got \"" +
                      s->reference.type + "\")");
  }
  TransitionSettings ts;
  auto& c = ts.config;
  const Range pos = Range::Positive();
  c.blend_airspeed_m_s = t.Number("blend_airspeed_m_s", c.blend_airspeed_m_s, Range::Closed(0, 100));
  c.transition_airspeed_m_s =
      t.Number("transition_airspeed_m_s", c.transition_airspeed_m_s, Range::Open(c.blend_airspeed_m_s, 100));
  c.fixed_wing_tilt_rad = t.Angle("fixed_wing_tilt", c.fixed_wing_tilt_rad, Range::LeftOpen(0, kHalfPi));
  c.transition_tilt_rad = t.Angle("transition_tilt", c.transition_tilt_rad, Range::Open(0, c.fixed_wing_tilt_rad));
  c.fixed_wing_tilt_tolerance_rad =
      t.Angle("fixed_wing_tilt_tolerance", c.fixed_wing_tilt_tolerance_rad, Range::LeftOpen(0, 0.1));
  c.tilt_rate_rad_s = t.Number("tilt_rate_rad_s", c.tilt_rate_rad_s, Range::LeftOpen(0, s->vehicle.tilt_rate_limit_rad_s));
  const double dt = s->integration.sample_period_s;
  c.tilt_gain_1_s = t.Number("tilt_gain_1_s", c.tilt_gain_1_s, Range::Open(0, 1.0 / dt));
  c.p2_duration_s = t.Number("p2_duration_s", c.p2_duration_s, pos);
  c.transition_pitch_rad = t.Angle("transition_pitch", c.transition_pitch_rad,
                                   Range::Open(-std::numbers::pi / 4, std::numbers::pi / 4));
  const double stall = model::StallAngle(s->vehicle.aero);
  c.alpha_min_rad = t.Angle("alpha_min", c.alpha_min_rad, Range::Open(-kHalfPi, 0.0));
  c.alpha_max_transition_rad =
      t.Angle("alpha_max_transition", c.alpha_max_transition_rad, Range::Open(c.alpha_min_rad, stall));
  c.alpha_max_rad = t.Angle("alpha_max", c.alpha_max_rad, Range::LeftOpen(c.alpha_max_transition_rad, stall));
  c.airspeed_gain_1_s = t.Number("airspeed_gain_1_s", c.airspeed_gain_1_s, pos);
  c.forward_thrust_max_N = t.Number("forward_thrust_max_N", 2.0 * s->vehicle.rotor_max_thrust_N,
                                    Range::LeftOpen(0, 2.0 * s->vehicle.rotor_max_thrust_N));
  c.known_aero = t.Bool("known_aero", c.known_aero);
  ts.wind_known = t.Bool("wind_known", ts.wind_known);
  ts.max_altitude_loss_m = t.Number("max_altitude_loss_m", ts.max_altitude_loss_m, pos);
  ts.cruise_airspeed_min_m_s = t.Number("cruise_airspeed_min_m_s", ts.cruise_airspeed_min_m_s, pos);
  ts.cruise_airspeed_max_m_s =
      t.Number("cruise_airspeed_max_m_s", ts.cruise_airspeed_max_m_s, Range::Open(ts.cruise_airspeed_min_m_s, 1e308));
  const double v = s->reference.airspeed_m_s;
  if (!(v > c.transition_airspeed_m_s) || v < ts.cruise_airspeed_min_m_s || v > ts.cruise_airspeed_max_m_s) {
    throw ConfigError(t.Where("transition_airspeed_m_s") + "reference.airspeed_m_s = " + FormatNumber(v) +
                      ": expected a cruise airspeed above transition.transition_airspeed_m_s = " +
                      FormatNumber(c.transition_airspeed_m_s) + " and in [cruise_airspeed_min_m_s, "
                      "cruise_airspeed_max_m_s] = [" + FormatNumber(ts.cruise_airspeed_min_m_s) + ", " +
                      FormatNumber(ts.cruise_airspeed_max_m_s) + "]");
  }
  t.Finish();
  c = controller::TransitionAeroFromVehicle(s->vehicle, c);
  c.fixed_wing_cos_guard = controller::FromVehicle(s->vehicle).front_cos_guard;
  controller::ValidateOrThrow(c, t.Where() + "transition");
  s->transition = ts;
}

Scenario Load(ConfigReader& root) {
  Scenario s;
  std::string default_gains_where;
  s.file = root.file();
  {
    auto t = root.Table("scenario");
    s.name = t.String("name");
    s.description = t.String("description", "");
    const std::string plant = t.Choice("plant", "cascade", {"cascade", "position_only", "full"});
    s.plant = plant == "position_only" ? model::PlantKind::kPositionOnly : model::PlantKind::kCascade;
    s.full_vehicle = plant == "full";
    s.duration_s = t.Number("duration_s", Range::LeftOpen(0, 3600));
    s.seed = static_cast<std::uint64_t>(t.Integer("seed", 1, 0, INT64_MAX));
    s.default_gains = t.String("default_gains", "");
    default_gains_where = t.Where("default_gains");
    s.steady_state_after_s = t.Number("steady_state_after_s", 4.0, Range::NonNegative());
    s.observer_after_s = t.Number("observer_after_s", 2.0, Range::NonNegative());
    s.divergence_stop_ratio = t.Number("divergence_stop_ratio", s.divergence_stop_ratio, Range::Open(1, 1e308));
    t.Finish();
  }
  if (auto t = root.OptTable("integration")) {
    auto& in = s.integration;
    in.mode = t->Choice("mode", "sampled", {"continuous", "sampled"}) == "continuous" ? Mode::kContinuous : Mode::kSampled;
    in.continuous_method = t->Choice("continuous_method", "bdf", {"bdf", "adams"});
    in.sampled_method = t->Choice("sampled_method", "dormand_prince",
                                  {"dormand_prince", "bogacki_shampine", "cash_karp", "fehlberg", "verner"});
    in.rtol = t->Number("rtol", in.rtol, Range::Open(0, 1));
    in.atol = t->Number("atol", in.atol, Range::Positive());
    in.sample_period_s = t->Number("sample_period_s", in.sample_period_s, Range::Open(0, 1));
    in.max_steps = t->Integer("max_steps", in.max_steps, 1, 100000000);
    in.budget_tighten = t->Number("budget_tighten", in.budget_tighten, Range::Open(1, 1e12));
    in.budget_factor = t->Number("budget_factor", in.budget_factor, Range::Closed(1, 1e12));
    t->Finish();
  }
  if (auto t = root.OptTable("vehicle")) ReadVehicle(*t, &s.vehicle);
  if (auto t = root.OptTable("tilt")) {
    s.tilt.start_rad = t->Angle("start", 0.0, Range::Closed(0, kHalfPi));
    s.tilt.end_rad = t->Angle("end", 0.0, Range::Closed(0, kHalfPi));
    s.tilt.t_start_s = t->Number("t_start_s", 0.0, Range::NonNegative());
    s.tilt.t_end_s = t->Number("t_end_s", s.tilt.t_start_s, Range::Closed(s.tilt.t_start_s, 1e308));
    t->Finish();
  }
  {
    auto t = root.Table("reference");
    auto& r = s.reference;
    r.type = t.Choice("type", "circle", {"circle", "hover", "transition"});
    r.altitude_m = t.Number("altitude_m", Range::Any());
    r.yaw_rad = t.Angle("yaw", 0.0, Range::Closed(-std::numbers::pi, std::numbers::pi));
    if (r.type == "circle") {
      r.radius_m = t.Number("radius_m", Range::NonNegative());
      r.period_s = t.Number("period_s", Range::Positive());
    } else {
      r.x_m = t.Number("x_m", 0.0, Range::Any());
      r.y_m = t.Number("y_m", 0.0, Range::Any());
    }
    if (r.type == "transition") {
      r.start_s = t.Number("start_s", Range::NonNegative());
      r.airspeed_m_s = t.Number("airspeed_m_s", Range::Open(0, 100));
      if (!s.full_vehicle) {
        throw ConfigError(t.Where("type") + "reference.type = \"transition\": expected scenario.plant = \"full\" "
                          "(the transition needs the full vehicle's wing, tilts and allocation)");
      }
      if (!root.Has("transition")) {
        throw ConfigError(t.Where("type") + "reference.type = \"transition\": expected a [transition] table");
      }
    }
    t.Finish();
  }
  if (auto t = root.OptTable("transition")) ReadTransition(*t, &s);
  // Controller settings before the initial state: the initial check needs kb.
  auto& c = s.controller;
  c.mass_kg = s.vehicle.mass_kg;
  c.gravity_m_s2 = s.vehicle.gravity_m_s2;
  c.inertia_kg_m2 = s.vehicle.inertia_rotor_mode_kg_m2;
  c.thrust_max_N = 3 * s.vehicle.rotor_max_thrust_N;
  c.ideal_attitude = s.plant == model::PlantKind::kPositionOnly;
  if (auto t = root.OptTable("controller")) {
    c.attitude_limit_rad = t->Angle("attitude_limit", c.attitude_limit_rad, Range::Open(0, kHalfPi));
    c.command_filter_wn_rad_s = t->Number("command_filter_wn_rad_s", c.command_filter_wn_rad_s, Range::Positive());
    c.command_filter_zeta = t->Number("command_filter_zeta", c.command_filter_zeta, Range::Positive());
    c.channels[0].barrier_clamp_fraction =
        t->Number("barrier_clamp_fraction", 0.95, Range::Open(0, 1));
    c.thrust_min_N = t->Number("thrust_min_N", c.thrust_min_N, Range::NonNegative());
    c.thrust_max_N = t->Number("thrust_max_N", c.thrust_max_N, Range::Open(c.thrust_min_N, 1e308));
    c.moment_limit_Nm[0] = t->Number("roll_moment_limit_Nm", c.moment_limit_Nm[0], Range::Positive());
    c.moment_limit_Nm[1] = t->Number("pitch_moment_limit_Nm", c.moment_limit_Nm[1], Range::Positive());
    c.moment_limit_Nm[2] = t->Number("yaw_moment_limit_Nm", c.moment_limit_Nm[2], Range::Positive());
    c.tilt_cos_guard = t->Number("tilt_cos_guard", c.tilt_cos_guard, Range::LeftOpen(0, 1));
    c.thrust_floor_fraction = t->Number("thrust_floor_fraction", c.thrust_floor_fraction, Range::LeftOpen(0, 1));
    t->Finish();
  }
  auto barrier = root.Table("barrier");
  s.kb[model::kAltitude] = barrier.Number("altitude_m", Range::Positive());
  s.kb[model::kX] = barrier.Number("x_m", Range::Positive());
  s.kb[model::kY] = barrier.Number("y_m", Range::Positive());
  if (s.plant == model::PlantKind::kCascade) {
    s.kb[model::kRoll] = barrier.Angle("roll", Range::Open(0, kHalfPi));
    s.kb[model::kPitch] = barrier.Angle("pitch", Range::Open(0, kHalfPi));
    s.kb[model::kYaw] = barrier.Angle("yaw", Range::Open(0, std::numbers::pi));
  } else {  // no attitude channel flies; accepted for symmetry with cascade files
    s.kb[model::kRoll] = barrier.Angle("roll", s.kb[model::kRoll], Range::Open(0, kHalfPi));
    s.kb[model::kPitch] = barrier.Angle("pitch", s.kb[model::kPitch], Range::Open(0, kHalfPi));
    s.kb[model::kYaw] = barrier.Angle("yaw", s.kb[model::kYaw], Range::Open(0, std::numbers::pi));
  }
  barrier.Finish();

  {
    auto t = root.Table("initial");
    auto& x = s.initial;
    x[0] = t.Number("h_m", Range::Any());
    x[1] = t.Number("h_rate_m_s", 0.0, Range::Any());
    x[2] = t.Number("x_m", Range::Any());
    x[3] = t.Number("x_rate_m_s", 0.0, Range::Any());
    x[4] = t.Number("y_m", Range::Any());
    x[5] = t.Number("y_rate_m_s", 0.0, Range::Any());
    {  // ignored by the position-only plant (ideal attitude)
      x[6] = t.Angle("roll", 0.0, Range::Open(-kHalfPi, kHalfPi));
      x[7] = t.Number("roll_rate_rad_s", 0.0, Range::Any());
      x[8] = t.Angle("pitch", 0.0, Range::Open(-kHalfPi, kHalfPi));
      x[9] = t.Number("pitch_rate_rad_s", 0.0, Range::Any());
      x[10] = t.Angle("yaw", 0.0, Range::Closed(-std::numbers::pi, std::numbers::pi));
      x[11] = t.Number("yaw_rate_rad_s", 0.0, Range::Any());
    }
    // |e1(0)| < kb or the controller is undefined (doc 01 s5): refuse the run here, where
    // the line and column of the offending value are known. The attitude channels start at
    // e1 = 0 (their command filter starts at the initial attitude).
    std::array<double, 3> pos{}, pos_dot{};
    s.reference.At(0.0, &pos, &pos_dot);
    const char* keys[3] = {"h_m", "x_m", "y_m"};
    for (int i = 0; i < 3; ++i) {
      const double e = std::abs(x[2 * i] - pos[i]);
      if (!(e < s.kb[i])) {
        throw ConfigError(t.Where(keys[i]) + t.Path(keys[i]) + " = " + FormatNumber(x[2 * i]) +
                          ": the " + model::ChannelName(i) + " channel would start with |e1(0)| = " +
                          FormatNumber(e) + " m against the reference " + FormatNumber(pos[i]) +
                          " m; expected |e1(0)| < kb = " + FormatNumber(s.kb[i]) + " m");
      }
    }
    t.Finish();
  }

  {
    auto gains = root.Table("gains");
    for (const auto& name : gains.Keys()) {
      auto g = gains.Table(name);
      s.gain_sets.push_back(ReadGainSet(g, name));
    }
    gains.Finish();
    if (s.gain_sets.empty()) throw ConfigError(gains.Where() + "[gains] has no gain set: expected at least one, e.g. [gains.IAOBS]");
    for (const auto& g : s.gain_sets) {
      if (g.name == Scenario::kPidName) {
        throw ConfigError(g.where + "gains.PID: expected another name (\"PID\" names the [pid] baseline)");
      }
    }
    if (s.default_gains.empty()) s.default_gains = s.gain_sets.front().name;
    bool known = false;
    std::string names;
    for (const auto& g : s.gain_sets) {
      known = known || g.name == s.default_gains;
      names += (names.empty() ? "" : ", ") + g.name;
    }
    if (!known) {
      throw ConfigError(default_gains_where + "scenario.default_gains = \"" + s.default_gains +
                        "\": expected one of the [gains.NAME] tables: " + names);
    }
  }
  if (auto t = root.OptTable("plant_options")) {  // full vehicle: isolate a mechanism
    s.full_options.aerodynamics = t->Bool("aerodynamics", true);
    s.full_options.ideal_actuators = t->Bool("ideal_actuators", false);
    t->Finish();
  }
  if (auto t = root.OptTable("wind")) {  // steady wind in NED, full vehicle only
    s.wind_ned_m_s = {t->Number("north_m_s", 0.0, Range::Any()), t->Number("east_m_s", 0.0, Range::Any()),
                      t->Number("down_m_s", 0.0, Range::Any())};
    t->Finish();
  }
  if (auto t = root.OptTable("pid")) s.pid = ReadPid(*t, s.vehicle.gravity_m_s2);
  if (auto t = root.OptTable("disturbance")) ReadDisturbance(*t, &s.disturbance);
  if (auto t = root.OptTable("noise")) ReadNoise(*t, &s.noise);
  root.Finish();

  // Cross-field checks that need more than one table.
  const double dt = s.integration.sample_period_s;
  if (dt > s.duration_s) {
    throw ConfigError(s.file.string() + ": integration.sample_period_s = " + FormatNumber(dt) +
                      ": expected a value <= scenario.duration_s = " + FormatNumber(s.duration_s));
  }
  for (const auto& [field, tb] : {std::pair{"t_start_s", s.tilt.t_start_s}, std::pair{"t_end_s", s.tilt.t_end_s}}) {
    // The tilt rate jumps there; the integration restarts at sample instants only.
    const double k = tb / dt;
    if (std::abs(k - std::round(k)) > 1e-9 * std::max(1.0, k)) {
      throw ConfigError(s.file.string() + ": tilt." + field + " = " + FormatNumber(tb) +
                        ": expected a multiple of integration.sample_period_s = " + FormatNumber(dt));
    }
  }
  if (std::abs(s.duration_s / dt - std::round(s.duration_s / dt)) > 1e-9 * (s.duration_s / dt)) {
    throw ConfigError(s.file.string() + ": scenario.duration_s = " + FormatNumber(s.duration_s) +
                      ": expected a multiple of integration.sample_period_s = " + FormatNumber(dt));
  }
  if (s.plant == model::PlantKind::kCascade && c.command_filter_wn_rad_s * dt >= 1.0) {
    throw ConfigError(s.file.string() + ": controller.command_filter_wn_rad_s = " +
                      FormatNumber(c.command_filter_wn_rad_s) + ": expected wn * sample_period_s < 1 "
                      "(forward-Euler stability of the sampled filter), got " + FormatNumber(c.command_filter_wn_rad_s * dt));
  }
  for (const auto& g : s.gain_sets) {
    for (int i = 0; i < s.NumChannels(); ++i) {
      const auto& cg = g.channel[i];
      // The sampled-data form advances the filter and the observer by forward Euler.
      if (dt / cg.tau_s >= 1.0 || cg.l * dt >= 1.0) {
        throw ConfigError(g.where + "gains." + g.name + "." + model::ChannelName(i) +
                          ": tau_s = " + FormatNumber(cg.tau_s) + ", l = " + FormatNumber(cg.l) +
                          ": expected sample_period_s < tau_s and l * sample_period_s < 1 "
                          "(forward-Euler stability at sample_period_s = " + FormatNumber(dt) + ")");
      }
    }
  }
  controller::ValidateOrThrow(s.ControllerFor(s.Gains(s.default_gains)), s.file.string() + ": controller");
  return s;
}

}  // namespace

Scenario LoadScenario(const std::filesystem::path& path) {
  ConfigReader root = ConfigReader::ParseFile(path);
  return Load(root);
}

Scenario LoadScenarioFromString(const std::string& text, const std::string& name) {
  ConfigReader root = ConfigReader::ParseString(text, name);
  return Load(root);
}

}  // namespace tricert::sim
