#include "sim/closed_loop.h"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "common/errors.h"
#include "controller/transition_controller.h"
#include "firmware/fixed_point.h"

namespace tricert::sim {

namespace {
constexpr std::uint64_t kMeasurementStream = 100;  // + state index
constexpr std::uint64_t kInputStream = 200;        // + input index

template <std::size_t N>
std::array<CounterRng, N> Streams(std::uint64_t seed, std::uint64_t base) {
  return [&]<std::size_t... I>(std::index_sequence<I...>) {
    return std::array<CounterRng, N>{CounterRng(seed, base + I)...};
  }(std::make_index_sequence<N>{});
}
}  // namespace

namespace {
/// A scenario built in C++ (a Monte-Carlo dispersion) gets the checks a file gets.
const Scenario& Validated(const Scenario& s) {
  ValidateOrThrow(s);
  return s;
}

template <typename T>
std::unique_ptr<HostController> MakeControllerOn(const Scenario& s, const std::string& name) {
  if (s.IsPid(name)) {
    if (auto why = s.SkipReason(name)) {
      throw ConfigError(s.file.string() + ": --gains PID: expected a BLF gain set (" + *why + ")");
    }
    using Pid = controller::PidController<T>;
    return std::make_unique<ControllerAdapter<Pid, controller::PidState<T>>>(
        Pid(*s.pid, s.ControllerFor(s.Gains(""))), Scenario::kPidName);
  }
  const GainSet& gains = s.Gains(name);
  if (s.transition) {  // the BLF gain set behind the transition manager
    using Tc = controller::TransitionController<T>;
    return std::make_unique<ControllerAdapter<Tc, controller::TransitionControllerState<T>>>(
        Tc(s.ControllerFor(gains), s.transition->config), gains.name);
  }
  using Blf = controller::BlfController<T>;
  return std::make_unique<ControllerAdapter<Blf, controller::ControllerState<T>>>(
      Blf(s.ControllerFor(gains)), gains.name);
}

/// The one place a controller arithmetic is mapped to its scalar (a fixed-point format
/// adds its case here).
std::unique_ptr<HostController> MakeController(const Scenario& s, const std::string& name,
                                               ControllerArithmetic arithmetic) {
  switch (arithmetic) {
    case ControllerArithmetic::kFloat32:
      return MakeControllerOn<float>(s, name);
    case ControllerArithmetic::kQ15_16:
      return MakeControllerOn<firmware::Fixed<16>>(s, name);
    case ControllerArithmetic::kDouble:
      break;
  }
  return MakeControllerOn<double>(s, name);
}
}  // namespace

ClosedLoop::ClosedLoop(const Scenario& s, const std::string& controller, std::uint64_t seed,
                       ControllerArithmetic arithmetic)
    : scenario_(Validated(s)),
      plant_(MakeHostPlant(s)),
      controller_(MakeController(s, controller, arithmetic)),
      meas_rng_(Streams<12>(seed, kMeasurementStream)),
      input_rng_(Streams<4>(seed, kInputStream)),
      path_(s.reference.Path()) {
  const auto& n = s.noise;
  for (int i = 0; i < 3; ++i) {
    meas_std_[2 * i] = n.position_std_m;
    meas_std_[2 * i + 1] = n.velocity_std_m_s;
    meas_std_[6 + 2 * i] = n.attitude_std_rad;
    meas_std_[7 + 2 * i] = n.rate_std_rad_s;
  }
  if (s.plant == model::PlantKind::kCascade) {
    input_std_ = {n.u1_std_N, n.moment_std_Nm[0], n.moment_std_Nm[1], n.moment_std_Nm[2]};
  } else {
    input_std_ = {n.u1_std_N, n.ux_std, n.uy_std, 0.0};
  }
  if (s.TurbulenceActive()) turbulence_.emplace(s.Dryden(), s.integration.sample_period_s, seed);
}

std::array<double, 3> ClosedLoop::WindNed(std::int64_t k) const {
  std::array<double, 3> w = scenario_.wind_ned_m_s;
  if (turbulence_) {
    const auto g = turbulence_->GustNed(k);
    for (int i = 0; i < 3; ++i) w[i] += g[i];
  }
  return w;
}

controller::Reference<double> ClosedLoop::ReferenceAt(double t) const {
  controller::Reference<double> r;
  scenario_.reference.At(t, &r.pos, &r.pos_dot);
  r.yaw = scenario_.reference.yaw_rad;
  r.path = path_;
  r.airspeed_m_s = scenario_.reference.AirspeedAt(t);
  // A wind estimator converges to the mean wind; it does not see the turbulence: the steady
  // [wind] only is known, the gust is a disturbance to the air data.
  if (scenario_.transition && scenario_.transition->wind_known) r.wind_ned_m_s = scenario_.wind_ned_m_s;
  return r;
}

controller::Measurement<double> ClosedLoop::Reading(std::int64_t k, const model::PlantState& x) const {
  controller::Measurement<double> y = x;
  const auto& n = scenario_.noise;
  const auto idx = static_cast<std::uint64_t>(k);
  for (int i = 0; i < 12; ++i) {
    if (meas_std_[i] > 0) y[i] += meas_std_[i] * meas_rng_[i].Normal(idx);
  }
  // Biases per group: position (h, x, y), velocity (their rates), attitude, Euler rates. A
  // zero bias adds nothing (not even + 0.0, which would turn a -0.0 into +0.0).
  const std::array<double, 4> bias = {n.position_bias_m, n.velocity_bias_m_s, n.attitude_bias_rad, n.rate_bias_rad_s};
  const std::array<double, 4> quantum = {n.position_quantum_m, n.velocity_quantum_m_s, n.attitude_quantum_rad,
                                         n.rate_quantum_rad_s};
  for (int i = 0; i < 3; ++i) y[2 * i] += n.position_bias_m;  // as before the other groups existed
  for (int g = 1; g < 4; ++g) {
    if (bias[g] == 0.0) continue;
    const int first = g < 2 ? 1 : (g == 2 ? 6 : 7);
    for (int i = 0; i < 3; ++i) y[first + 2 * i] += bias[g];
  }
  for (int g = 0; g < 4; ++g) {
    if (!(quantum[g] > 0)) continue;
    const int first = g == 0 ? 0 : g == 1 ? 1 : g == 2 ? 6 : 7;
    for (int i = 0; i < 3; ++i) {
      double& v = y[first + 2 * i];
      v = quantum[g] * std::round(v / quantum[g]);
    }
  }
  return y;
}

controller::Measurement<double> ClosedLoop::Measure(std::int64_t k, const model::PlantState& x) const {
  const auto& n = scenario_.noise;
  if (!n.SampledSensor()) return Reading(k, x);
  if (k == 0 && !readings_.empty() && readings_.back().first > 0) readings_.clear();  // a new flight
  if (readings_.empty() || k > readings_.back().first) {
    if (!readings_.empty() && k != readings_.back().first + 1) {
      throw std::logic_error("ClosedLoop::Measure: a sampled sensor reads every sample in order (sample " +
                             std::to_string(k) + " after " + std::to_string(readings_.back().first) + ")");
    }
    readings_.emplace_back(k, Reading(k, x));
    while (static_cast<std::int64_t>(readings_.size()) > n.measurement_delay_samples + 1) readings_.pop_front();
  } else if (k < readings_.back().first) {
    throw std::logic_error("ClosedLoop::Measure: sample " + std::to_string(k) + " asked for after sample " +
                           std::to_string(readings_.back().first));
  }
  // The reading of sample max(k - d, 0): the oldest one kept until k >= d.
  return readings_.front().second;
}

model::PlantInput ClosedLoop::AppliedInput(std::int64_t k, const controller::ControllerOutput<double>& out) const {
  const auto idx = static_cast<std::uint64_t>(k);
  auto noise = [&](int i) { return input_std_[i] > 0 ? input_std_[i] * input_rng_[i].Normal(idx) : 0.0; };
  const auto& n = scenario_.noise;
  // A bias is added only when set (the zero case stays bit-identical to before it existed).
  auto biased = [](double v, double bias) { return bias != 0.0 ? v + bias : v; };
  model::PlantInput u;
  u.u1_N = biased(out.u1_N + noise(0), n.u1_bias_N);
  u.tilt_commanded = out.transition.active;
  u.collective_tilt_rad = out.transition.collective_tilt_rad;
  u.forward_thrust_N = out.transition.forward_thrust_N;
  if (scenario_.plant == model::PlantKind::kCascade) {
    for (int i = 0; i < 3; ++i) u.moment_Nm[i] = biased(out.moment_Nm[i] + noise(1 + i), n.moment_bias_Nm[i]);
  } else {
    u.ux = biased(out.ux + noise(1), n.ux_bias);
    u.uy = biased(out.uy + noise(2), n.uy_bias);
  }
  return u;
}

void ClosedLoop::ContinuousRhs(double t, const double* z, double* zdot) const {
  const int np = plant_->size();
  const double* zc = z + np;
  const auto y = Measure(held_sample_, plant_->ControlView(z));
  auto out = controller_->CalcOutput(y, ReferenceAt(t), zc);
  const HeldInput u = Hold(held_sample_, t, z, y, &out);
  controller_->CalcStateDerivative(out, zc, zdot + np);
  plant_->Derivative(t, z, u, scenario_.disturbance.At(t), segment_t_, zdot);
}

void ClosedLoop::PlantRhs(double t, const double* x, const HeldInput& u, double* xdot) const {
  plant_->Derivative(t, x, u, scenario_.disturbance.At(t), segment_t_, xdot);
}

}  // namespace tricert::sim
