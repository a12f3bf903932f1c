#include "sim/scenario.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <utility>

#include "common/config_reader.h"
#include "common/errors.h"
#include "common/output_folder.h"
#include "common/validate.h"
#include "controller/allocation.h"
#include "controller/gains.h"
#include "controller/transition_config.h"
#include "controller/transition_controller.h"
#include "model/aerodynamics.h"
#include "model/vehicle_validation.h"

namespace tricert::sim {

using model::kNumChannels;

const char* ModeName(Mode m) { return m == Mode::kContinuous ? "continuous" : "sampled"; }

controller::PathLeg<double> ReferenceConfig::Path() const {
  controller::PathLeg<double> p;
  if (type != "transition") return p;
  p.active = true;
  p.north_m = x_m;
  p.east_m = y_m;
  p.course_rad = yaw_rad;
  if (turn_angle_rad != 0.0) {
    p.turn_at_m = turn_at_m;
    p.radius_m = turn_radius_m;
    p.turn_angle_rad = turn_angle_rad;
    p.entry_length_m = turn_entry_m;
  }
  return p;
}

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

DrydenParameters Scenario::Dryden() const {
  const auto& w = wind_ned_m_s;
  const double horizontal = std::hypot(w[0], w[1]);
  // V: the transition's cruise airspeed (the flight condition it is flown to), else the
  // speed at which the steady wind carries the field past the vehicle.
  const double v = reference.type == "transition" ? reference.airspeed_m_s : std::hypot(horizontal, w[2]);
  const double heading = horizontal > 0 ? std::atan2(w[1], w[0]) : 0.0;
  return MakeDrydenParameters(*turbulence, reference.altitude_m, v, heading);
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
  if (pid && !SkipReason(kPidName)) names.emplace_back(kPidName);
  return names;
}

std::optional<std::string> Scenario::SkipReason(const std::string& name) const {
  if (IsPid(name) && transition) {
    return "the transition manager flies the BLF channels; the PID baseline has no transition";
  }
  return std::nullopt;
}

std::vector<std::pair<std::string, std::string>> Scenario::SkippedControllers() const {
  std::vector<std::pair<std::string, std::string>> out;
  if (pid) {
    if (auto why = SkipReason(kPidName)) out.emplace_back(kPidName, *why);
  }
  return out;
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
constexpr const char* kAxes[3] = {"roll", "pitch", "yaw"};

// ---- Reading: types, names and where each value came from; no ranges (those are the
// ---- ValidateOrThrow functions below, which the loader calls on the whole Scenario).

void ReadTriple(ConfigReader& t, const char* key, std::array<double, 3>* v) {
  if (auto sub = t.OptTable(key)) {
    (*v)[0] = sub->Number("x", (*v)[0]);
    (*v)[1] = sub->Number("y", (*v)[1]);
    (*v)[2] = sub->Number("z", (*v)[2]);
    sub->Finish();
  }
}

void ReadVehicle(ConfigReader& t, model::VehicleParams* p) {
  p->mass_kg = t.Number("mass_kg", p->mass_kg);
  p->gravity_m_s2 = t.Number("gravity_m_s2", p->gravity_m_s2);
  ReadTriple(t, "inertia_rotor_mode_kg_m2", &p->inertia_rotor_mode_kg_m2);
  ReadTriple(t, "inertia_fixed_wing_kg_m2", &p->inertia_fixed_wing_kg_m2);
  ReadTriple(t, "drag_translational_kg_s", &p->drag_translational_kg_s);
  ReadTriple(t, "damping_rotational_Nms", &p->damping_rotational_Nms);
  p->rotor_max_thrust_N = t.Number("rotor_max_thrust_N", p->rotor_max_thrust_N);
  // The full vehicle's (doc 01 s3, s8).
  p->rear_cant_rad = t.Angle("rear_cant", p->rear_cant_rad);
  p->rear_cant_plane = t.Choice("rear_cant_plane", p->rear_cant_plane == model::RearCantPlane::kYZ ? "yz" : "xz",
                                {"yz", "xz"}) == "yz" ? model::RearCantPlane::kYZ : model::RearCantPlane::kXZ;
  p->tilt_min_rad = t.Angle("tilt_min", p->tilt_min_rad);
  p->tilt_max_rad = t.Angle("tilt_max", p->tilt_max_rad);
  p->tilt_rate_limit_rad_s = t.Number("tilt_rate_limit_rad_s", p->tilt_rate_limit_rad_s);
  p->tilt_diff_max_rad = t.Angle("tilt_diff_max", p->tilt_diff_max_rad);
  p->elevon_max_rad = t.Angle("elevon_max", p->elevon_max_rad);
  p->elevon_rate_limit_rad_s = t.Number("elevon_rate_limit_rad_s", p->elevon_rate_limit_rad_s);
  p->Jxz_kg_m2 = t.Number("Jxz_kg_m2", p->Jxz_kg_m2);
  ReadTriple(t, "cg_offset_m", &p->cg_offset_m);  // full vehicle only (ValidateOrThrow)
  // Rotors and actuators (Table 2), so that a campaign can disperse them.
  p->thrust_coeff_N_s2 = t.Number("thrust_coeff_N_s2", p->thrust_coeff_N_s2);
  p->torque_coeff_Nm_s2 = t.Number("torque_coeff_Nm_s2", p->torque_coeff_Nm_s2);
  p->servo_time_constant_s = t.Number("servo_time_constant_s", p->servo_time_constant_s);
  p->rotor_time_constant_s = t.Number("rotor_time_constant_s", p->rotor_time_constant_s);
  p->elevon_time_constant_s = t.Number("elevon_time_constant_s", p->elevon_time_constant_s);
  p->air_density_kg_m3 = t.Number("air_density_kg_m3", p->air_density_kg_m3);
  if (auto a = t.OptTable("aero")) {  // [vehicle.aero]: model/aerodynamics.h, full vehicle only
    for (const auto& [key, field] : model::kAeroFields) p->aero.*field = a->Number(key, p->aero.*field);
    a->Finish();
  }
  t.Finish();
}

constexpr const char* kGainKeys[4] = {"c_a", "c_b", "l", "tau_s"};

controller::ChannelGains ReadGains(ConfigReader& t, controller::ChannelGains g) {
  g.c_a = t.Number("c_a", g.c_a);
  g.c_b = t.Number("c_b", g.c_b);
  g.l = t.Number("l", g.l);
  g.tau_s = t.Number("tau_s", g.tau_s);
  t.Finish();
  return g;
}

/// A table that gives every gain (c_a, c_b, l, tau_s): no hidden defaults.
controller::ChannelGains ReadCompleteGains(ConfigReader& t) {
  // Unknown keys first (a misspelt key is reported as such, not as the one it misses).
  const double none = std::numeric_limits<double>::quiet_NaN();
  controller::ChannelGains g;
  g.c_a = t.Number("c_a", none);
  g.c_b = t.Number("c_b", none);
  g.l = t.Number("l", none);
  g.tau_s = t.Number("tau_s", none);
  t.Finish();
  for (const char* k : kGainKeys) {
    if (!t.Has(k)) (void)t.Number(k);  // the reader's located "missing field"
  }
  return g;
}

GainSet ReadGainSet(ConfigReader& t, const std::string& name, bool attitude_flies) {
  GainSet set;
  set.name = name;
  set.where = t.Where();
  // [position] and, where attitude channels fly, [attitude] give every gain of their
  // channels; a channel's own table may then override some of them.
  auto pos = t.Table("position");
  const controller::ChannelGains gp = ReadCompleteGains(pos);
  controller::ChannelGains ga = gp;
  if (attitude_flies) {
    auto att = t.Table("attitude");
    ga = ReadCompleteGains(att);
  } else {
    for (const char* k : {"attitude", "roll", "pitch", "yaw"}) {
      if (t.Has(k)) {
        throw ConfigError(t.Where(k) + t.Path(k) + " does not apply: plant = \"position_only\" flies the altitude, x and y "
                          "channels only (ideal attitude); expected no attitude gains");
      }
    }
  }
  for (int i = 0; i < (attitude_flies ? kNumChannels : model::kRoll); ++i) {
    set.channel[i] = i < model::kRoll ? gp : ga;
    // A channel's value comes from [attitude] or [position] unless its own table has it.
    for (const char* k : kGainKeys) {
      t.Alias(t.Path(std::string(model::ChannelName(i)) + "." + k),
              t.Path(std::string(i < model::kRoll ? "position." : "attitude.") + k));
    }
    if (auto over = t.OptTable(model::ChannelName(i))) set.channel[i] = ReadGains(*over, set.channel[i]);
  }
  t.Finish();
  return set;
}

void ReadAxes(ConfigReader& t, const char* key, std::array<double, 3>* v) {
  if (auto sub = t.OptTable(key)) {
    for (int i = 0; i < 3; ++i) (*v)[i] = sub->Number(kAxes[i], (*v)[i]);
    sub->Finish();
  }
}

/// [pid]: every field of controller::PidGains under its own name, defaults from
/// pid_controller.h.
controller::PidGains ReadPid(ConfigReader& t) {
  controller::PidGains g;
  for (auto [key, field] : std::initializer_list<std::pair<const char*, double*>>{
           {"pos_p_xy", &g.pos_p_xy}, {"pos_p_z", &g.pos_p_z}, {"vel_max_xy_m_s", &g.vel_max_xy_m_s},
           {"vel_max_up_m_s", &g.vel_max_up_m_s}, {"vel_max_down_m_s", &g.vel_max_down_m_s},
           {"vel_p_xy", &g.vel_p_xy}, {"vel_i_xy", &g.vel_i_xy}, {"vel_d_xy", &g.vel_d_xy},
           {"vel_p_z", &g.vel_p_z}, {"vel_i_z", &g.vel_i_z}, {"vel_d_z", &g.vel_d_z},
           {"vel_d_filter_tau_s", &g.vel_d_filter_tau_s},
           {"vel_integrator_limit_m_s2", &g.vel_integrator_limit_m_s2},
           {"accel_max_xy_m_s2", &g.accel_max_xy_m_s2}, {"accel_max_up_m_s2", &g.accel_max_up_m_s2},
           {"accel_max_down_m_s2", &g.accel_max_down_m_s2}, {"accel_ff_gain", &g.accel_ff_gain},
           {"accel_ff_tau_s", &g.accel_ff_tau_s}, {"rate_d_filter_tau_s", &g.rate_d_filter_tau_s}}) {
    *field = t.Number(key, *field);
  }
  ReadAxes(t, "att_p", &g.att_p);
  ReadAxes(t, "rate_max_rad_s", &g.rate_max_rad_s);
  ReadAxes(t, "rate_p", &g.rate_p);
  ReadAxes(t, "rate_i", &g.rate_i);
  ReadAxes(t, "rate_d", &g.rate_d);
  ReadAxes(t, "rate_integrator_limit_rad_s2", &g.rate_integrator_limit_rad_s2);
  t.Finish();
  return g;
}

void ReadDisturbance(ConfigReader& t, DisturbanceConfig* d) {
  for (int i = 0; i < kNumChannels; ++i) {
    for (auto& term : t.TableArray(model::ChannelName(i))) {
      SinusoidTerm s;
      s.cos_amp = term.Number("cos", 0.0);
      s.sin_amp = term.Number("sin", 0.0);
      s.w_rad_s = term.Number("w_rad_s");
      term.Finish();
      d->terms[i].push_back(s);
    }
  }
  t.Finish();
}

void ReadNoise(ConfigReader& t, NoiseConfig* n) {
  n->u1_std_N = t.Number("u1_std_N", 0.0);
  n->ux_std = t.Number("ux_std", 0.0);
  n->uy_std = t.Number("uy_std", 0.0);
  n->moment_std_Nm[0] = t.Number("mx_std_Nm", 0.0);
  n->moment_std_Nm[1] = t.Number("my_std_Nm", 0.0);
  n->moment_std_Nm[2] = t.Number("mz_std_Nm", 0.0);
  n->position_std_m = t.Number("position_std_m", 0.0);
  n->position_bias_m = t.Number("position_bias_m", 0.0);
  n->velocity_std_m_s = t.Number("velocity_std_m_s", 0.0);
  n->attitude_std_rad = t.Number("attitude_std_rad", 0.0);
  n->rate_std_rad_s = t.Number("rate_std_rad_s", 0.0);
  n->u1_bias_N = t.Number("u1_bias_N", 0.0);
  n->ux_bias = t.Number("ux_bias", 0.0);
  n->uy_bias = t.Number("uy_bias", 0.0);
  n->moment_bias_Nm[0] = t.Number("mx_bias_Nm", 0.0);
  n->moment_bias_Nm[1] = t.Number("my_bias_Nm", 0.0);
  n->moment_bias_Nm[2] = t.Number("mz_bias_Nm", 0.0);
  n->velocity_bias_m_s = t.Number("velocity_bias_m_s", 0.0);
  n->attitude_bias_rad = t.Number("attitude_bias_rad", 0.0);
  n->rate_bias_rad_s = t.Number("rate_bias_rad_s", 0.0);
  n->position_quantum_m = t.Number("position_quantum_m", 0.0);
  n->velocity_quantum_m_s = t.Number("velocity_quantum_m_s", 0.0);
  n->attitude_quantum_rad = t.Number("attitude_quantum_rad", 0.0);
  n->rate_quantum_rad_s = t.Number("rate_quantum_rad_s", 0.0);
  n->measurement_delay_samples = t.Integer("measurement_delay_samples", 0);
  t.Finish();
}

/// [transition]: every field of controller::TransitionConfig (angles as _deg/_rad) and the
/// stated bounds of TransitionSettings.
TransitionSettings ReadTransition(ConfigReader& t, const Scenario& s) {
  TransitionSettings ts;
  auto& c = ts.config;
  c.blend_airspeed_m_s = t.Number("blend_airspeed_m_s", c.blend_airspeed_m_s);
  c.transition_airspeed_m_s = t.Number("transition_airspeed_m_s", c.transition_airspeed_m_s);
  c.fixed_wing_tilt_rad = t.Angle("fixed_wing_tilt", c.fixed_wing_tilt_rad);
  c.transition_tilt_rad = t.Angle("transition_tilt", c.transition_tilt_rad);
  c.fixed_wing_tilt_tolerance_rad = t.Angle("fixed_wing_tilt_tolerance", c.fixed_wing_tilt_tolerance_rad);
  c.tilt_rate_rad_s = t.Number("tilt_rate_rad_s", c.tilt_rate_rad_s);
  c.tilt_gain_1_s = t.Number("tilt_gain_1_s", c.tilt_gain_1_s);
  c.p2_duration_s = t.Number("p2_duration_s", c.p2_duration_s);
  c.back_tilt_duration_s = t.Number("back_tilt_duration_s", c.back_tilt_duration_s);
  c.back_ramp_s = t.Number("back_ramp_s", c.back_ramp_s);
  c.back_deceleration_m_s2 = t.Number("back_deceleration_m_s2", c.back_deceleration_m_s2);
  c.back_duration_s = t.Number("back_duration_s", c.back_duration_s);
  c.back_handback_airspeed_m_s = t.Number("back_handback_airspeed_m_s", c.back_handback_airspeed_m_s);
  c.hold_gain_1_s = t.Number("hold_gain_1_s", c.hold_gain_1_s);
  c.transition_pitch_rad = t.Angle("transition_pitch", c.transition_pitch_rad);
  c.alpha_min_rad = t.Angle("alpha_min", c.alpha_min_rad);
  c.alpha_max_transition_rad = t.Angle("alpha_max_transition", c.alpha_max_transition_rad);
  c.alpha_max_rad = t.Angle("alpha_max", c.alpha_max_rad);
  c.airspeed_gain_1_s = t.Number("airspeed_gain_1_s", c.airspeed_gain_1_s);
  c.forward_thrust_max_N = t.Number("forward_thrust_max_N", 2.0 * s.DesignVehicle().rotor_max_thrust_N);
  c.known_aero = t.Bool("known_aero", c.known_aero);
  ts.wind_known = t.Bool("wind_known", ts.wind_known);
  ts.max_altitude_loss_m = t.Number("max_altitude_loss_m", ts.max_altitude_loss_m);
  ts.max_back_transition_s = t.Number("max_back_transition_s", ts.max_back_transition_s);
  ts.cruise_airspeed_min_m_s = t.Number("cruise_airspeed_min_m_s", ts.cruise_airspeed_min_m_s);
  ts.cruise_airspeed_max_m_s = t.Number("cruise_airspeed_max_m_s", ts.cruise_airspeed_max_m_s);
  t.Finish();
  c = controller::TransitionAeroFromVehicle(s.DesignVehicle(), c);
  c.fixed_wing_cos_guard = controller::FromVehicle(s.DesignVehicle()).front_cos_guard;
  return ts;
}

/// The readers of the scenario's gain files (kept for Locate) and which sets each gave.
struct GainFileReaders {
  std::vector<ConfigReader> files;
  std::map<std::string, std::size_t> set_file;  ///< gain set name -> index into files
};

/// [scenario] gain_files: each file's [gains.NAME] tables appended to s->gain_sets. A file
/// holds [gains.*] tables only; a name already defined (inline or by an earlier file) is an
/// error naming both places.
void ReadGainFiles(ConfigReader& scenario_table, Scenario* s, GainFileReaders* readers) {
  const std::filesystem::path folder = std::filesystem::path(scenario_table.file()).parent_path();
  for (std::size_t k = 0; k < s->gain_files.size(); ++k) {
    const std::string field = "gain_files[" + std::to_string(k) + "]";
    const std::string& rel = s->gain_files[k];
    const std::filesystem::path path = std::filesystem::path(rel).is_absolute() ? std::filesystem::path(rel) : folder / rel;
    std::error_code ec;
    if (rel.empty() || !std::filesystem::is_regular_file(path, ec)) {
      ConfigErrorInfo i;
      i.field = scenario_table.Path(field);
      i.value = "\"" + rel + "\"";
      i.expected = "a readable TOML file of [gains.NAME] tables (" + path.string() +
                   " is not a file; paths are relative to the scenario's folder)";
      i.position = scenario_table.Position("gain_files");
      throw ConfigError(std::move(i));
    }
    ConfigReader file = ConfigReader::ParseFile(path);
    for (const auto& key : file.Keys()) {
      if (key != "gains") {
        throw ConfigError(file.Where(key) + key + " does not apply: a gain file (" + scenario_table.Path(field) +
                          " of " + scenario_table.file() + ") holds [gains.NAME] tables only");
      }
    }
    auto gains = file.Table("gains");
    for (const auto& name : gains.Keys()) {
      for (const auto& g : s->gain_sets) {
        if (g.name == name) {
          throw ConfigError(gains.Where(name) + gains.Path(name) + " is already defined at " +
                            g.where.substr(0, g.where.size() - 2) + ": expected a name no other gain set has");
        }
      }
      auto g = gains.Table(name);
      s->gain_sets.push_back(ReadGainSet(g, name, s->plant == model::PlantKind::kCascade));
      readers->set_file[name] = readers->files.size();
    }
    gains.Finish();
    file.Finish();
    readers->files.push_back(std::move(file));
  }
}

Scenario Read(ConfigReader& root, const model::VehicleParams* design, GainFileReaders* gain_files) {
  Scenario s;
  s.file = root.file();
  {
    auto t = root.Table("scenario");
    s.name = t.String("name");
    s.description = t.String("description", "");
    const std::string plant = t.Choice("plant", "cascade", {"cascade", "position_only", "full"});
    s.plant = plant == "position_only" ? model::PlantKind::kPositionOnly : model::PlantKind::kCascade;
    s.full_vehicle = plant == "full";
    s.duration_s = t.Number("duration_s");
    const std::int64_t seed = t.Integer("seed", 1);
    if (seed < 0) {
      ConfigErrorInfo i;
      i.field = t.Path("seed");
      i.value = std::to_string(seed);
      i.expected = "an integer >= 0";
      i.position = t.Position("seed");
      throw ConfigError(std::move(i));
    }
    s.seed = static_cast<std::uint64_t>(seed);
    s.default_gains = t.String("default_gains", "");
    s.gain_files = t.Strings("gain_files");
    s.steady_state_after_s = t.Number("steady_state_after_s", s.steady_state_after_s);
    s.observer_after_s = t.Number("observer_after_s", s.observer_after_s);
    s.divergence_stop_ratio = t.Number("divergence_stop_ratio", s.divergence_stop_ratio);
    t.Finish();
  }
  if (auto t = root.OptTable("integration")) {
    auto& in = s.integration;
    in.mode = t->Choice("mode", "sampled", {"continuous", "sampled"}) == "continuous" ? Mode::kContinuous : Mode::kSampled;
    // Names are checked by ValidateOrThrow(IntegrationConfig); Load() adds the position.
    in.continuous_method = t->String("continuous_method", in.continuous_method);
    in.sampled_method = t->String("sampled_method", in.sampled_method);
    in.rtol = t->Number("rtol", in.rtol);
    in.atol = t->Number("atol", in.atol);
    in.sample_period_s = t->Number("sample_period_s", in.sample_period_s);
    in.max_steps = t->Integer("max_steps", in.max_steps);
    in.max_wall_s = t->Number("max_wall_s", in.max_wall_s);
    in.budget_tighten = t->Number("budget_tighten", in.budget_tighten);
    in.budget_factor = t->Number("budget_factor", in.budget_factor);
    t->Finish();
  }
  if (auto t = root.OptTable("vehicle")) ReadVehicle(*t, &s.vehicle);
  // What the controller is designed for: every term derived below from the vehicle is the
  // design vehicle's (explicit [controller] and [transition] values still override).
  if (design != nullptr) s.design_vehicle = *design;
  const model::VehicleParams& dv = s.DesignVehicle();
  if (auto t = root.OptTable("tilt")) {
    s.tilt.start_rad = t->Angle("start", 0.0);
    s.tilt.end_rad = t->Angle("end", 0.0);
    s.tilt.t_start_s = t->Number("t_start_s", 0.0);
    s.tilt.t_end_s = t->Number("t_end_s", s.tilt.t_start_s);
    t->Finish();
  }
  {
    auto t = root.Table("reference");
    auto& r = s.reference;
    r.type = t.Choice("type", "circle", {"circle", "hover", "transition"});
    r.altitude_m = t.Number("altitude_m");
    r.yaw_rad = t.Angle("yaw", 0.0);
    if (r.type == "circle") {
      r.radius_m = t.Number("radius_m");
      r.period_s = t.Number("period_s");
    } else {
      r.x_m = t.Number("x_m", 0.0);
      r.y_m = t.Number("y_m", 0.0);
    }
    if (r.type == "transition") {
      r.start_s = t.Number("start_s");
      r.airspeed_m_s = t.Number("airspeed_m_s");
      if (t.Has("back_start_s")) r.back_start_s = t.Number("back_start_s");
      if (t.Has("turn_at_m") || t.Has("turn_radius_m") || t.Has("turn_angle_deg") || t.Has("turn_angle_rad") ||
          t.Has("turn_entry_m")) {
        // The turn leg: all four or none (a turn without its radius is not a default).
        r.turn_at_m = t.Number("turn_at_m");
        r.turn_radius_m = t.Number("turn_radius_m");
        r.turn_angle_rad = t.Angle("turn_angle");
        r.turn_entry_m = t.Number("turn_entry_m");
      }
    }
    t.Finish();
  }
  if (auto t = root.OptTable("transition")) s.transition = ReadTransition(*t, s);
  auto& c = s.controller;
  c.mass_kg = dv.mass_kg;
  c.gravity_m_s2 = dv.gravity_m_s2;
  c.inertia_kg_m2 = dv.inertia_rotor_mode_kg_m2;
  c.thrust_max_N = 3 * dv.rotor_max_thrust_N;
  c.ideal_attitude = s.plant == model::PlantKind::kPositionOnly;
  c.channels[0].barrier_clamp_fraction = 0.95;
  root.Alias("controller.channel.altitude.barrier_clamp_fraction", "controller.barrier_clamp_fraction");
  for (int i = 0; i < 3; ++i) {
    root.Alias(std::string("controller.moment_limit_Nm.") + kAxes[i],
               std::string("controller.") + kAxes[i] + "_moment_limit_Nm");
  }
  if (auto t = root.OptTable("controller")) {
    c.attitude_limit_rad = t->Angle("attitude_limit", c.attitude_limit_rad);
    c.command_filter_wn_rad_s = t->Number("command_filter_wn_rad_s", c.command_filter_wn_rad_s);
    c.command_filter_zeta = t->Number("command_filter_zeta", c.command_filter_zeta);
    c.channels[0].barrier_clamp_fraction = t->Number("barrier_clamp_fraction", c.channels[0].barrier_clamp_fraction);
    c.thrust_min_N = t->Number("thrust_min_N", c.thrust_min_N);
    c.thrust_max_N = t->Number("thrust_max_N", c.thrust_max_N);
    c.moment_limit_Nm[0] = t->Number("roll_moment_limit_Nm", c.moment_limit_Nm[0]);
    c.moment_limit_Nm[1] = t->Number("pitch_moment_limit_Nm", c.moment_limit_Nm[1]);
    c.moment_limit_Nm[2] = t->Number("yaw_moment_limit_Nm", c.moment_limit_Nm[2]);
    c.tilt_cos_guard = t->Number("tilt_cos_guard", c.tilt_cos_guard);
    c.thrust_floor_fraction = t->Number("thrust_floor_fraction", c.thrust_floor_fraction);
    // The observers' known input on the full vehicle (ObserverFeed): a key given for
    // another plant is refused here, with its position (ValidateOrThrow refuses a
    // non-default value of a scenario built in C++).
    for (const char* key : {"observer_force", "observer_actuators", "front_pair", "airmode"}) {
      if (s.full_vehicle || !t->Has(key)) continue;
      try {
        FailField("controller", key, "\"" + t->String(key) + "\"",
                  "no controller." + std::string(key) + ": it applies to plant = \"full\" only");
      } catch (const ConfigError& e) {
        throw t->Locate(e);
      }
    }
    s.observer_feed.force = t->Choice("observer_force", "thrust_axis", {"thrust_axis", "rotor_force"}) == "rotor_force"
                                ? ObserverForce::kRotorForce : ObserverForce::kThrustAxis;
    s.observer_feed.actuators = t->Choice("observer_actuators", "commanded", {"commanded", "measured"}) == "measured"
                                    ? ObserverActuators::kMeasured : ObserverActuators::kCommanded;
    s.front_pair = t->Choice("front_pair", "along_collective", {"along_collective", "equal_tilts"}) == "equal_tilts"
                       ? controller::FrontPairRule::kEqualTilts : controller::FrontPairRule::kAlongCollective;
    s.airmode = t->Choice("airmode", "disabled", {"disabled", "roll_pitch"}) == "roll_pitch"
                    ? controller::Airmode::kRollPitch : controller::Airmode::kDisabled;
    t->Finish();
  }
  {
    auto barrier = root.Table("barrier");
    // Read with a NaN fallback, unknown keys first (altitude_deg is an unknown key, not a
    // missing altitude_m), then the missing ones with the reader's located error.
    const double none = std::numeric_limits<double>::quiet_NaN();
    const char* pos_keys[3] = {"altitude_m", "x_m", "y_m"};
    for (int i = 0; i < 3; ++i) s.kb[i] = barrier.Number(pos_keys[i], none);
    const bool attitude = s.plant == model::PlantKind::kCascade;
    if (attitude) {
      for (int i = model::kRoll; i <= model::kYaw; ++i) s.kb[i] = barrier.Angle(model::ChannelName(i), none);
    } else {  // no attitude channel flies: an attitude barrier does not apply
      for (int i = model::kRoll; i <= model::kYaw; ++i) {
        for (const std::string k : {std::string(model::ChannelName(i)) + "_deg", std::string(model::ChannelName(i)) + "_rad"}) {
          if (barrier.Has(k)) {
            throw ConfigError(barrier.Where(k) + barrier.Path(k) + " does not apply: plant = \"position_only\" flies no attitude "
                              "channel; expected no attitude barrier");
          }
        }
      }
    }
    barrier.Finish();
    for (int i = 0; i < 3; ++i) {
      if (!barrier.Has(pos_keys[i])) (void)barrier.Number(pos_keys[i]);
    }
    if (attitude) {
      for (int i = model::kRoll; i <= model::kYaw; ++i) {
        const std::string n = model::ChannelName(i);
        if (!barrier.Has(n + "_deg") && !barrier.Has(n + "_rad")) (void)barrier.Angle(n);
      }
    }
  }
  {
    auto t = root.Table("initial");
    auto& x = s.initial;
    x[0] = t.Number("h_m");
    x[1] = t.Number("h_rate_m_s", 0.0);
    x[2] = t.Number("x_m");
    x[3] = t.Number("x_rate_m_s", 0.0);
    x[4] = t.Number("y_m");
    x[5] = t.Number("y_rate_m_s", 0.0);
    // ignored by the position-only plant (ideal attitude)
    x[6] = t.Angle("roll", 0.0);
    x[7] = t.Number("roll_rate_rad_s", 0.0);
    x[8] = t.Angle("pitch", 0.0);
    x[9] = t.Number("pitch_rate_rad_s", 0.0);
    x[10] = t.Angle("yaw", 0.0);
    x[11] = t.Number("yaw_rate_rad_s", 0.0);
    t.Finish();
  }
  {
    // [gains] may be left to the gain files; without any, it is required.
    std::optional<ConfigReader> gains = s.gain_files.empty() ? std::optional<ConfigReader>(root.Table("gains"))
                                                             : root.OptTable("gains");
    if (gains) {
      for (const auto& name : gains->Keys()) {
        auto g = gains->Table(name);
        s.gain_sets.push_back(ReadGainSet(g, name, s.plant == model::PlantKind::kCascade));
      }
      gains->Finish();
    }
    if (!s.gain_files.empty()) {
      auto t = root.Table("scenario");
      ReadGainFiles(t, &s, gain_files);
    }
    // scenarios/README.md: the default is the first set of the file (inline sets first,
    // then the gain files' in order).
    if (s.default_gains.empty() && !s.gain_sets.empty()) s.default_gains = s.gain_sets.front().name;
  }
  if (auto t = root.OptTable("tune")) s.tune = ReadTune(*t, s.NumChannels(), s.full_vehicle);
  if (auto t = root.OptTable("plant_options")) {  // full vehicle: isolate a mechanism
    s.full_options.aerodynamics = t->Bool("aerodynamics", true);
    s.full_options.ideal_actuators = t->Bool("ideal_actuators", false);
    t->Finish();
  }
  if (auto t = root.OptTable("wind")) {  // steady wind in NED, full vehicle only
    s.wind_ned_m_s = {t->Number("north_m_s", 0.0), t->Number("east_m_s", 0.0), t->Number("down_m_s", 0.0)};
    t->Finish();
  }
  if (auto t = root.OptTable("turbulence")) {  // Dryden gusts, full vehicle only (ValidateOrThrow)
    TurbulenceConfig c;
    c.wind_speed_20ft_m_s = t->Number("wind_speed_20ft_m_s");
    c.enabled = t->Bool("enabled", c.enabled);
    c.min_altitude_m = t->Number("min_altitude_m", c.min_altitude_m);
    c.min_airspeed_m_s = t->Number("min_airspeed_m_s", c.min_airspeed_m_s);
    if (t->Has("airspeed_m_s")) c.airspeed_m_s = t->Number("airspeed_m_s");
    t->Finish();
    s.turbulence = c;
  }
  if (auto t = root.OptTable("pid")) s.pid = ReadPid(*t);
  if (auto t = root.OptTable("disturbance")) ReadDisturbance(*t, &s.disturbance);
  if (auto t = root.OptTable("noise")) ReadNoise(*t, &s.noise);
  root.Finish();
  return s;
}

Scenario Load(ConfigReader& root, const model::VehicleParams* design = nullptr) {
  GainFileReaders gain_files;
  Scenario s = Read(root, design, &gain_files);
  try {
    ValidateOrThrow(s);
    if (s.tune) ValidateTune(s);
  } catch (const ConfigError& e) {
    // The file adds only file:line:column: a gain file's set is located in that file.
    const std::string& field = e.info().field;
    for (const auto& [name, k] : gain_files.set_file) {
      const std::string prefix = "gains." + name;
      if (field == prefix || field.rfind(prefix + ".", 0) == 0) throw gain_files.files[k].Locate(e);
    }
    throw root.Locate(e);
  }
  return s;
}

/// The multiple of the sample period a time must be (the integration restarts only there).
bool IsMultiple(double t, double dt) {
  const double k = t / dt;
  return std::abs(k - std::round(k)) <= 1e-9 * std::max(1.0, k);
}

}  // namespace

void ValidateTune(const Scenario& s) {
  const TuneConfig& tc = *s.tune;
  ValidateOrThrow(tc, "tune", s.NumChannels());
  const GainSet* before = nullptr;
  std::string names;
  for (const auto& g : s.gain_sets) {
    if (g.name == tc.before) before = &g;
    names += (names.empty() ? "" : ", ") + g.name;
  }
  if (before == nullptr) FailField("tune", "before", "\"" + tc.before + "\"", "one of the gain sets: " + names);
  const double dt = s.integration.sample_period_s;
  constexpr double controller::ChannelGains::*fields[4] = {
      &controller::ChannelGains::c_a, &controller::ChannelGains::c_b, &controller::ChannelGains::l,
      &controller::ChannelGains::tau_s};
  constexpr const char* units[4] = {"1/s", "1/s", "1/s", "s"};
  for (int i = 0; i < s.NumChannels(); ++i) {
    const std::string ch = std::string("tune.") + model::ChannelName(i);
    const GainBox& b = tc.box[i];
    for (int k = 0; k < 4; ++k) {
      const double lo = b.lo.*fields[k], hi = b.hi.*fields[k], v = before->channel[i].*fields[k];
      const std::string box = "[" + FormatNumber(lo) + ", " + FormatNumber(hi) + "] " + units[k];
      if (!(lo <= v && v <= hi)) {
        FailField(ch, kGainKeys[k], box,
                  "a box containing gains." + tc.before + "." + model::ChannelName(i) + "." + kGainKeys[k] + " = " +
                      FormatNumber(v) + " " + units[k] + " (tune.before: the search starts from it and is compared with it)");
      }
    }
    if (!(b.lo.tau_s > dt)) {
      FailField(ch, "tau_s", "[" + FormatNumber(b.lo.tau_s) + ", " + FormatNumber(b.hi.tau_s) + "] s",
                "lo > integration.sample_period_s = " + FormatNumber(dt) + " s (forward-Euler stability of the sampled filter)");
    }
    if (!(b.hi.l * dt < 1.0)) {
      FailField(ch, "l", "[" + FormatNumber(b.lo.l) + ", " + FormatNumber(b.hi.l) + "] 1/s",
                "hi * integration.sample_period_s < 1 (forward-Euler stability of the sampled observer at sample_period_s = " +
                    FormatNumber(dt) + " s)");
    }
  }
}


// ---- Validation: one function per config struct; field paths are the file's (doc 00). ----

void ValidateOrThrow(const IntegrationConfig& in, std::string_view where) {
  CheckChoice(where, "continuous_method", in.continuous_method, kContinuousMethods);
  CheckChoice(where, "sampled_method", in.sampled_method, kErkTables);
  Check(where, "rtol", in.rtol, Range::Open(0, 1));
  Check(where, "atol", in.atol, Range::Positive());
  Check(where, "sample_period_s", in.sample_period_s, Range::Open(0, 1), "s");
  CheckInteger(where, "max_steps", in.max_steps, 1, 100000000);
  Check(where, "max_wall_s", in.max_wall_s, Range::LeftOpen(0, 86400), "s");
  Check(where, "budget_tighten", in.budget_tighten, Range::Open(1, 1e12));
  Check(where, "budget_factor", in.budget_factor, Range::Closed(1, 1e12));
}

void ValidateOrThrow(const ReferenceConfig& r, std::string_view where) {
  CheckChoice(where, "type", r.type, {"circle", "hover", "transition"});
  Check(where, "altitude_m", r.altitude_m, Range::Any(), "m");
  Check(where, "yaw_rad", r.yaw_rad, Range::Closed(-std::numbers::pi, std::numbers::pi), "rad");
  if (r.type == "circle") {
    Check(where, "radius_m", r.radius_m, Range::NonNegative(), "m");
    Check(where, "period_s", r.period_s, Range::Positive(), "s");
  } else {
    Check(where, "x_m", r.x_m, Range::Any(), "m");
    Check(where, "y_m", r.y_m, Range::Any(), "m");
  }
  if (r.type == "transition") {
    Check(where, "start_s", r.start_s, Range::NonNegative(), "s");
    Check(where, "airspeed_m_s", r.airspeed_m_s, Range::Open(0, 100), "m/s");
    if (r.back_start_s) Check(where, "back_start_s", *r.back_start_s, Range::Above(r.start_s), "s", "start_s");
    Check(where, "turn_angle_rad", r.turn_angle_rad, Range::Closed(-std::numbers::pi, std::numbers::pi), "rad");
    if (r.turn_angle_rad != 0.0) {
      Check(where, "turn_at_m", r.turn_at_m, Range::NonNegative(), "m");
      Check(where, "turn_radius_m", r.turn_radius_m, Range::Closed(1.0, 1e5), "m");
      Check(where, "turn_entry_m", r.turn_entry_m, Range::RightOpen(0, r.turn_radius_m * std::abs(r.turn_angle_rad)),
            "m", "the arc's length turn_radius_m |turn_angle_rad|");
    }
  } else {
    const std::string why = "no value: it applies to type = \"transition\" only (got \"" + r.type + "\")";
    if (r.back_start_s) FailField(where, "back_start_s", FormatNumber(*r.back_start_s) + " s", why);
    if (r.turn_angle_rad != 0.0) FailField(where, "turn_angle_rad", FormatNumber(r.turn_angle_rad) + " rad", why);
  }
}

void ValidateOrThrow(const TransitionSettings& ts, std::string_view where) {
  controller::ValidateOrThrow(ts.config, where);
  Check(where, "max_altitude_loss_m", ts.max_altitude_loss_m, Range::Positive(), "m");
  Check(where, "max_back_transition_s", ts.max_back_transition_s, Range::Positive(), "s");
  Check(where, "cruise_airspeed_min_m_s", ts.cruise_airspeed_min_m_s, Range::Positive(), "m/s");
  Check(where, "cruise_airspeed_max_m_s", ts.cruise_airspeed_max_m_s, Range::Above(ts.cruise_airspeed_min_m_s),
        "m/s", "cruise_airspeed_min_m_s");
}

void ValidateOrThrow(const DisturbanceConfig& d, std::string_view where) {
  for (int i = 0; i < kNumChannels; ++i) {
    // Each term costs a sin and a cos per right-hand side: a bound keeps the flight's cost
    // bounded (issue 9: 1e6 terms took minutes).
    CheckInteger(where, std::string(model::ChannelName(i)) + " (number of terms)",
                 static_cast<std::int64_t>(d.terms[i].size()), 0, 1000);
    for (std::size_t k = 0; k < d.terms[i].size(); ++k) {
      const std::string term = JoinPath(where, model::ChannelName(i)) + "[" + std::to_string(k) + "]";
      Check(term, "cos", d.terms[i][k].cos_amp, Range::Any());
      Check(term, "sin", d.terms[i][k].sin_amp, Range::Any());
      Check(term, "w_rad_s", d.terms[i][k].w_rad_s, Range::Closed(0, 1e4), "rad/s");
    }
  }
}

void ValidateOrThrow(const NoiseConfig& n, std::string_view where) {
  const Range nonneg = Range::NonNegative();
  Check(where, "u1_std_N", n.u1_std_N, nonneg, "N");
  Check(where, "ux_std", n.ux_std, nonneg);
  Check(where, "uy_std", n.uy_std, nonneg);
  Check(where, "mx_std_Nm", n.moment_std_Nm[0], nonneg, "N m");
  Check(where, "my_std_Nm", n.moment_std_Nm[1], nonneg, "N m");
  Check(where, "mz_std_Nm", n.moment_std_Nm[2], nonneg, "N m");
  Check(where, "position_std_m", n.position_std_m, nonneg, "m");
  Check(where, "position_bias_m", n.position_bias_m, Range::Any(), "m");
  Check(where, "velocity_std_m_s", n.velocity_std_m_s, nonneg, "m/s");
  Check(where, "attitude_std_rad", n.attitude_std_rad, nonneg, "rad");
  Check(where, "rate_std_rad_s", n.rate_std_rad_s, nonneg, "rad/s");
  Check(where, "u1_bias_N", n.u1_bias_N, Range::Closed(-100, 100), "N");
  Check(where, "ux_bias", n.ux_bias, Range::Closed(-1, 1));
  Check(where, "uy_bias", n.uy_bias, Range::Closed(-1, 1));
  Check(where, "mx_bias_Nm", n.moment_bias_Nm[0], Range::Closed(-10, 10), "N m");
  Check(where, "my_bias_Nm", n.moment_bias_Nm[1], Range::Closed(-10, 10), "N m");
  Check(where, "mz_bias_Nm", n.moment_bias_Nm[2], Range::Closed(-10, 10), "N m");
  Check(where, "velocity_bias_m_s", n.velocity_bias_m_s, Range::Closed(-10, 10), "m/s");
  Check(where, "attitude_bias_rad", n.attitude_bias_rad, Range::Closed(-std::numbers::pi / 8, std::numbers::pi / 8), "rad");
  Check(where, "rate_bias_rad_s", n.rate_bias_rad_s, Range::Closed(-1, 1), "rad/s");
  Check(where, "position_quantum_m", n.position_quantum_m, Range::Closed(0, 1), "m");
  Check(where, "velocity_quantum_m_s", n.velocity_quantum_m_s, Range::Closed(0, 1), "m/s");
  Check(where, "attitude_quantum_rad", n.attitude_quantum_rad, Range::Closed(0, 0.1), "rad");
  Check(where, "rate_quantum_rad_s", n.rate_quantum_rad_s, Range::Closed(0, 1), "rad/s");
  CheckInteger(where, "measurement_delay_samples", n.measurement_delay_samples, 0, 100);
}

void ValidateOrThrow(const GainSet& g, std::string_view where) {
  for (int i = 0; i < kNumChannels; ++i) controller::ValidateOrThrow(g.channel[i], JoinPath(where, model::ChannelName(i)));
}

void ValidateOrThrow(const Scenario& s) {
  const Range pos = Range::Positive();
  // Names become output folders (common/output_folder.h): data, never paths.
  if (!IsValidName(s.name)) {
    FailField("scenario", "name", "\"" + s.name + "\"",
              "a name of 1 to 64 characters from A-Z a-z 0-9 _ . - not starting with '.' (it names an output folder)");
  }
  for (const auto& g : s.gain_sets) {
    if (!IsValidName(g.name)) {
      FailField("gains", g.name, "a gain set named \"" + g.name + "\"",
                "a name of 1 to 64 characters from A-Z a-z 0-9 _ . - not starting with '.' (it names an output folder)");
    }
  }
  // [scenario]
  Check("scenario", "duration_s", s.duration_s, Range::LeftOpen(0, 3600), "s");
  // The metric windows must hold samples (a window past the flight's end would report no
  // samples for every flight: refused before any).
  Check("scenario", "steady_state_after_s", s.steady_state_after_s, Range::RightOpen(0, s.duration_s), "s",
        "scenario.duration_s");
  Check("scenario", "observer_after_s", s.observer_after_s, Range::RightOpen(0, s.duration_s), "s",
        "scenario.duration_s");
  Check("scenario", "divergence_stop_ratio", s.divergence_stop_ratio, Range::Above(1));
  ValidateOrThrow(s.integration, "integration");
  model::ValidateOrThrow(s.vehicle, "vehicle");
  if (s.design_vehicle) model::ValidateOrThrow(*s.design_vehicle, "design_vehicle");
  model::ValidateOrThrow(s.tilt, "tilt");
  ValidateOrThrow(s.reference, "reference");
  const double dt = s.integration.sample_period_s;
  // The transition: the reference type, the plant and the [transition] table go together.
  if (s.reference.type == "transition") {
    if (!s.full_vehicle) {
      FailField("reference", "type", "\"transition\"", "scenario.plant = \"full\" (the transition needs "
                "the full vehicle's wing, tilts and allocation)");
    }
    if (!s.transition) FailField("reference", "type", "\"transition\"", "a [transition] table");
  }
  if (s.transition) {
    if (s.reference.type != "transition") {
      FailField("transition", "", "a table", "reference.type = \"transition\" (got \"" + s.reference.type + "\")");
    }
    const auto& ts = *s.transition;
    const auto& c = ts.config;
    ValidateOrThrow(ts, "transition");
    const double stall = model::StallAngle(s.vehicle.aero);
    Check("transition", "tilt_rate_rad_s", c.tilt_rate_rad_s, Range::LeftOpen(0, s.vehicle.tilt_rate_limit_rad_s),
          "rad/s", "vehicle.tilt_rate_limit_rad_s");
    Check("transition", "tilt_gain_1_s", c.tilt_gain_1_s, Range::Open(0, 1.0 / dt), "1/s",
          "1 / integration.sample_period_s");
    Check("transition", "hold_gain_1_s", c.hold_gain_1_s, Range::Open(0, 1.0 / dt), "1/s",
          "1 / integration.sample_period_s");
    // The tilt-back rate fixed_wing_tilt / back_tilt_duration_s within the servo's.
    Check("transition", "back_tilt_duration_s", c.back_tilt_duration_s,
          Range::Closed(c.fixed_wing_tilt_rad / s.vehicle.tilt_rate_limit_rad_s, 10), "s",
          "fixed_wing_tilt / vehicle.tilt_rate_limit_rad_s");
    if (const auto& b = s.reference.back_start_s) {
      // Inside the flight, at a sample instant (the forward thrust is cut there).
      Check("reference", "back_start_s", *b, Range::Open(s.reference.start_s, s.duration_s), "s",
            "reference.start_s and scenario.duration_s");
      if (!IsMultiple(*b, dt)) {
        FailField("reference", "back_start_s", FormatNumber(*b) + " s",
                  "a multiple of integration.sample_period_s = " + FormatNumber(dt) + " s");
      }
    }
    Check("transition", "alpha_max_transition_rad", c.alpha_max_transition_rad, Range::Open(c.alpha_min_rad, stall),
          "rad", "alpha_min_rad and the stall angle");
    Check("transition", "alpha_max_rad", c.alpha_max_rad, Range::RightOpen(c.alpha_max_transition_rad, stall), "rad",
          "alpha_max_transition_rad and the stall angle");
    Check("transition", "forward_thrust_max_N", c.forward_thrust_max_N,
          Range::LeftOpen(0, 2.0 * s.vehicle.rotor_max_thrust_N), "N", "2 vehicle.rotor_max_thrust_N");
    const double v = s.reference.airspeed_m_s;
    if (!(v > c.transition_airspeed_m_s) || v < ts.cruise_airspeed_min_m_s || v > ts.cruise_airspeed_max_m_s) {
      FailField("reference", "airspeed_m_s", FormatNumber(v) + " m/s",
                "a cruise airspeed above transition.transition_airspeed_m_s = " +
                    FormatNumber(c.transition_airspeed_m_s) + " m/s and in [cruise_airspeed_min_m_s, "
                    "cruise_airspeed_max_m_s] = [" + FormatNumber(ts.cruise_airspeed_min_m_s) + ", " +
                    FormatNumber(ts.cruise_airspeed_max_m_s) + "] m/s");
    }
    if (s.reference.turn_angle_rad != 0.0) {
      // The path coordinates are exact for |e| < R (controller/path.h): R well outside the
      // cross-track barrier; and the coordinated bank at the cruise airspeed,
      // atan(V^2 / (g R)), inside the attitude limit, or the turn is not flyable as commanded.
      const double r_min = 10.0 * s.kb[model::kY];
      const double bank_limit = s.controller.attitude_limit_rad;
      const double r_bank = v * v / (s.vehicle.gravity_m_s2 * std::tan(bank_limit));
      Check("reference", "turn_radius_m", s.reference.turn_radius_m, Range::Closed(std::max(r_min, r_bank), 1e5), "m",
            "10 barrier.y_m and the radius whose coordinated bank at reference.airspeed_m_s is "
            "controller.attitude_limit");
    }
  }
  // [barrier]
  const char* kb_keys[6] = {"altitude_m", "x_m", "y_m", "roll_rad", "pitch_rad", "yaw_rad"};
  for (int i = 0; i < kNumChannels; ++i) {
    // A position barrier up to 10 km: beyond it V = (kb^2/pi) tan(...) loses its meaning long
    // before it overflows (kb ~ 1e154 m did, and failed LYAP at t = 0).
    const Range r = i < model::kRoll ? Range::LeftOpen(0, 1e4)
                                     : Range::Open(0, i == model::kYaw ? std::numbers::pi : kHalfPi);
    Check("barrier", kb_keys[i], s.kb[i], r, i < model::kRoll ? "m" : "rad");
  }
  // [initial]: |e1(0)| < kb or the controller is undefined (doc 01 s5). The attitude
  // channels start at e1 = 0 (their command filter starts at the initial attitude).
  const auto& x = s.initial;
  const char* rates[3] = {"h_rate_m_s", "x_rate_m_s", "y_rate_m_s"};
  const char* angle_rates[3] = {"roll_rate_rad_s", "pitch_rate_rad_s", "yaw_rate_rad_s"};
  const char* pos_keys[3] = {"h_m", "x_m", "y_m"};
  for (int i = 0; i < 3; ++i) {
    Check("initial", pos_keys[i], x[2 * i], Range::Any(), "m");
    Check("initial", rates[i], x[2 * i + 1], Range::Any(), "m/s");
    Check("initial", std::string(kAxes[i]) + "_rad", x[6 + 2 * i],
          i == 2 ? Range::Closed(-std::numbers::pi, std::numbers::pi) : Range::Open(-kHalfPi, kHalfPi), "rad");
    Check("initial", angle_rates[i], x[7 + 2 * i], Range::Any(), "rad/s");
  }
  std::array<double, 3> ref{}, ref_dot{};
  s.reference.At(0.0, &ref, &ref_dot);
  std::array<double, 3> e0{x[0] - ref[0], x[2] - ref[1], x[4] - ref[2]};
  if (s.reference.type == "transition") {
    // The transition controller's x and y errors are along and across its path.
    controller::Reference<double> r;
    r.pos = ref;
    r.path = s.reference.Path();
    const auto pc = controller::PathCoordinatesOf(x, r);
    e0[1] = pc.x[0] - pc.r[0];
    e0[2] = pc.x[2] - pc.r[2];
  }
  for (int i = 0; i < 3; ++i) {
    const double e = std::abs(e0[i]);
    if (!(e < s.kb[i])) {
      FailField("initial", pos_keys[i], FormatNumber(x[2 * i]) + " m",
                "|e1(0)| < kb = " + FormatNumber(s.kb[i]) + " m: the " + model::ChannelName(i) +
                    " channel would start with |e1(0)| = " + FormatNumber(e) + " m against the reference " +
                    FormatNumber(ref[i]) + " m");
    }
  }
  // [gains]
  if (s.gain_sets.empty()) FailField("gains", "", "no gain set", "at least one, e.g. [gains.IAOBS]");
  std::string names;
  bool known = false;
  for (const auto& g : s.gain_sets) {
    if (g.name == Scenario::kPidName) {
      FailField("gains", g.name, "a gain set", "another name (\"PID\" names the [pid] baseline)");
    }
    ValidateOrThrow(g, "gains." + g.name);
    known = known || g.name == s.default_gains;
    names += (names.empty() ? "" : ", ") + g.name;
  }
  if (!known) {
    FailField("scenario", "default_gains", "\"" + s.default_gains + "\"",
              "one of the [gains.NAME] tables: " + names);
  }
  if (s.pid) controller::ValidateOrThrow(*s.pid, "pid", s.vehicle.gravity_m_s2);
  ValidateOrThrow(s.disturbance, "disturbance");
  ValidateOrThrow(s.noise, "noise");
  for (int i = 0; i < 3; ++i) {
    // The aerodynamic model (Beard & McLain's low-speed, incompressible coefficients) and a
    // vehicle that cruises at 15-25 m/s: a steady wind beyond 50 m/s is outside both.
    const char* wind[3] = {"north_m_s", "east_m_s", "down_m_s"};
    Check("wind", wind[i], s.wind_ned_m_s[i], Range::Closed(-50, 50), "m/s");
  }
  if (s.turbulence && s.full_vehicle) {
    ValidateOrThrow(*s.turbulence, "turbulence");
    // The low-altitude model (MIL-F-8785C, h < 1000 ft); above it the medium/high-altitude
    // model applies, which is not implemented: refused, not extrapolated.
    Check("reference", "altitude_m", s.reference.altitude_m, Range::AtMost(1000 * 0.3048), "m",
          "1000 ft, the [turbulence] low-altitude model's ceiling");
  }
  // Fields that do not apply to the chosen plant are errors, never ignored (issue 9).
  const auto must_be_zero = [](const char* where, std::string field, double v, const char* why) {
    if (v != 0.0) FailField(where, field, FormatNumber(v), std::string("no value: it does not apply, ") + why);
  };
  if (s.plant == model::PlantKind::kPositionOnly) {
    const char* why = "plant = \"position_only\" flies ideal attitude (no moment, attitude or rate channel)";
    for (int i = 0; i < 3; ++i) must_be_zero("noise", std::string("m") + "xyz"[i] + "_std_Nm", s.noise.moment_std_Nm[i], why);
    must_be_zero("noise", "attitude_std_rad", s.noise.attitude_std_rad, why);
    must_be_zero("noise", "rate_std_rad_s", s.noise.rate_std_rad_s, why);
    for (int i = 0; i < 3; ++i) must_be_zero("noise", std::string("m") + "xyz"[i] + "_bias_Nm", s.noise.moment_bias_Nm[i], why);
    must_be_zero("noise", "attitude_bias_rad", s.noise.attitude_bias_rad, why);
    must_be_zero("noise", "rate_bias_rad_s", s.noise.rate_bias_rad_s, why);
    must_be_zero("noise", "attitude_quantum_rad", s.noise.attitude_quantum_rad, why);
    must_be_zero("noise", "rate_quantum_rad_s", s.noise.rate_quantum_rad_s, why);
    for (int i = model::kRoll; i <= model::kYaw; ++i) {
      if (!s.disturbance.terms[i].empty()) {
        FailField("disturbance", model::ChannelName(i), std::to_string(s.disturbance.terms[i].size()) + " terms",
                  std::string("no terms: it does not apply, ") + why);
      }
    }
    for (int i = 0; i < 3; ++i) {
      must_be_zero("initial", std::string(kAxes[i]) + "_rad", s.initial[6 + 2 * i], why);
      must_be_zero("initial", angle_rates[i], s.initial[7 + 2 * i], why);
    }
  } else {
    const char* why = "ux and uy are the inputs of plant = \"position_only\"; this plant's are u1 and the moments";
    must_be_zero("noise", "ux_std", s.noise.ux_std, why);
    must_be_zero("noise", "uy_std", s.noise.uy_std, why);
    must_be_zero("noise", "ux_bias", s.noise.ux_bias, why);
    must_be_zero("noise", "uy_bias", s.noise.uy_bias, why);
  }
  if (!s.full_vehicle) {
    const char* why = "wind, [turbulence] and [plant_options] act on plant = \"full\" only";
    if (s.turbulence) {
      FailField("turbulence", "wind_speed_20ft_m_s", FormatNumber(s.turbulence->wind_speed_20ft_m_s) + " m/s",
                std::string("no [turbulence]: ") + why);
    }
    for (int i = 0; i < 3; ++i) {
      must_be_zero("wind", std::array<const char*, 3>{"north_m_s", "east_m_s", "down_m_s"}[i], s.wind_ned_m_s[i], why);
    }
    for (int i = 0; i < 3; ++i) {
      must_be_zero("vehicle", std::string("cg_offset_m.") + "xyz"[i], s.vehicle.cg_offset_m[i],
                   "the CG offset moves the full vehicle's rotor arms; plant = \"full\" only");
    }
    // The wing's coefficients and the actuators' lags exist on the full vehicle only.
    const model::VehicleParams nominal;
    for (const auto& [key, field] : model::kAeroFields) {
      if (s.vehicle.aero.*field != nominal.aero.*field) {
        FailField("vehicle", std::string("aero.") + key, FormatNumber(s.vehicle.aero.*field),
                  "no value: it does not apply, the wing's aerodynamics act on plant = \"full\" only");
      }
    }
    const std::pair<const char*, double model::VehicleParams::*> lags[] = {
        {"servo_time_constant_s", &model::VehicleParams::servo_time_constant_s},
        {"rotor_time_constant_s", &model::VehicleParams::rotor_time_constant_s},
        {"elevon_time_constant_s", &model::VehicleParams::elevon_time_constant_s}};
    for (const auto& [key, field] : lags) {
      if (s.vehicle.*field != nominal.*field) {
        FailField("vehicle", key, FormatNumber(s.vehicle.*field) + " s",
                  "no value: it does not apply, the actuators' lags are the full vehicle's (plant = \"full\")");
      }
    }
    const model::FullPlantOptions defaults;
    if (s.full_options.aerodynamics != defaults.aerodynamics || s.full_options.ideal_actuators != defaults.ideal_actuators ||
        s.full_options.inertia_rate_term != defaults.inertia_rate_term) {
      FailField("plant_options", "", "set", std::string("no [plant_options]: ") + why);
    }
    const ObserverFeed feed;
    const char* set = s.observer_feed.force != feed.force           ? "observer_force"
                      : s.observer_feed.actuators != feed.actuators ? "observer_actuators"
                      : s.front_pair != controller::FrontPairRule::kAlongCollective ? "front_pair"
                      : s.airmode != controller::Airmode::kDisabled ? "airmode"
                                                                    : nullptr;
    if (set != nullptr) {
      FailField("controller", set, "set", std::string("no controller.") + set + ": it applies to plant = \"full\" only");
    }
  }
  // The controller of each gain set, as it will fly (kb, damping and the [controller] table).
  for (const auto& g : s.gain_sets) controller::ValidateOrThrow(s.ControllerFor(g), "controller");

  // Cross-field conditions on the sample period (the sampled form advances by forward Euler,
  // and the integration restarts at sample instants only).
  Check("integration", "sample_period_s", dt, Range::LeftOpen(0, s.duration_s), "s", "scenario.duration_s");
  if (!IsMultiple(s.duration_s, dt)) {
    FailField("scenario", "duration_s", FormatNumber(s.duration_s) + " s",
              "a multiple of integration.sample_period_s = " + FormatNumber(dt) + " s");
  }
  for (const auto& [field, tb] : {std::pair{"t_start_s", s.tilt.t_start_s}, std::pair{"t_end_s", s.tilt.t_end_s}}) {
    if (!IsMultiple(tb, dt)) {  // the tilt rate jumps there
      FailField("tilt", field, FormatNumber(tb) + " s",
                "a multiple of integration.sample_period_s = " + FormatNumber(dt) + " s");
    }
  }
  if (s.plant == model::PlantKind::kCascade && s.controller.command_filter_wn_rad_s * dt >= 1.0) {
    FailField("controller", "command_filter_wn_rad_s", FormatNumber(s.controller.command_filter_wn_rad_s) + " rad/s",
              "wn * sample_period_s < 1 (forward-Euler stability of the sampled filter), got " +
                  FormatNumber(s.controller.command_filter_wn_rad_s * dt));
  }
  for (const auto& g : s.gain_sets) {
    for (int i = 0; i < s.NumChannels(); ++i) {
      const auto& cg = g.channel[i];
      if (dt / cg.tau_s >= 1.0 || cg.l * dt >= 1.0) {
        FailField("gains." + g.name, model::ChannelName(i),
                  "{tau_s = " + FormatNumber(cg.tau_s) + " s, l = " + FormatNumber(cg.l) + " 1/s}",
                  "sample_period_s < tau_s and l * sample_period_s < 1 (forward-Euler stability at "
                  "sample_period_s = " + FormatNumber(dt) + " s)");
      }
    }
  }
}

Scenario LoadScenario(const std::filesystem::path& path) {
  ConfigReader root = ConfigReader::ParseFile(path);
  return Load(root);
}

Scenario LoadScenarioFromString(const std::string& text, const std::string& name) {
  ConfigReader root = ConfigReader::ParseString(text, name);
  return Load(root);
}

Scenario LoadScenarioFromString(const std::string& text, const std::string& name,
                                const model::VehicleParams& design_vehicle) {
  ConfigReader root = ConfigReader::ParseString(text, name);
  return Load(root, &design_vehicle);
}

}  // namespace tricert::sim
