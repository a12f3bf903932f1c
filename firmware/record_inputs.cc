#include "firmware/record_inputs.h"

#include <cmath>
#include <cstring>
#include <memory>

#include "common/errors.h"
#include "common/rng.h"
#include "controller/allocation.h"
#include "sim/closed_loop.h"
#include "sim/integrators.h"
#include "sim/simulate.h"

namespace tricert::firmware {

namespace {

void RefuseTransition(const sim::Scenario& s) {
  if (s.transition) {
    throw ConfigError(s.file.string() + ": [transition]: expected a scenario without a transition manager "
                      "(the firmware's flight step flies the BLF or PID controller only)");
  }
}

/// The name of a BLF gain set as the simulator resolves it ("" = the default), or "PID".
std::string Resolve(const sim::Scenario& s, const std::string& controller) {
  if (controller == sim::Scenario::kPidName) {
    if (!s.pid) throw ConfigError(s.file.string() + ": controller = \"PID\": expected a scenario with a [pid] table");
    if (auto why = s.SkipReason(controller)) throw ConfigError(s.file.string() + ": controller = \"PID\": " + *why);
    return controller;
  }
  return s.Gains(controller).name;
}

/// The flat step state of the simulator's controller state (HostController's doubles, the
/// memory of ControllerState<double> or PidState<double>).
std::array<double, kMaxStates> FlatState(bool pid, const std::vector<double>& z) {
  std::array<double, kMaxStates> flat{};
  if (pid) {
    controller::PidState<double> s;
    static_assert(sizeof s % sizeof(double) == 0);
    if (z.size() * sizeof(double) != sizeof s) throw std::logic_error("RecordInputs: PID state size");
    std::memcpy(static_cast<void*>(&s), z.data(), sizeof s);
    Flatten(s, &flat);
  } else {
    controller::ControllerState<double> s;
    if (z.size() * sizeof(double) != sizeof s) throw std::logic_error("RecordInputs: BLF state size");
    std::memcpy(static_cast<void*>(&s), z.data(), sizeof s);
    Flatten(s, &flat);
  }
  return flat;
}

}  // namespace

FlightParams ParamsFor(const sim::Scenario& s, const std::string& controller) {
  RefuseTransition(s);
  const std::string name = Resolve(s, controller);
  FlightParams p;
  p.allocate = s.full_vehicle ? 1u : 0u;
  if (name == sim::Scenario::kPidName) {
    p.law = FlightLaw::kPid;
    p.pid = *s.pid;
    p.controller = s.ControllerFor(s.Gains(""));  // the PID's vehicle terms, as sim/closed_loop.cc
  } else {
    p.law = FlightLaw::kBlf;
    p.controller = s.ControllerFor(s.Gains(name));
  }
  // The allocation as sim/host_plant.cc builds it (no transition: no blend airspeeds).
  p.allocation = controller::FromVehicle(s.DesignVehicle());
  p.allocation.front_pair = s.front_pair;
  p.allocation.airmode = s.airmode;
  controller::ValidateOrThrow(p.controller, s.file.string() + ": [controller]");
  controller::ValidateOrThrow(p.allocation, s.file.string() + ": allocation");
  return p;
}

std::vector<StepInput<double>> RecordInputs(const sim::Scenario& s, const std::string& controller) {
  RefuseTransition(s);
  const std::string name = Resolve(s, controller);
  const bool pid = name == sim::Scenario::kPidName;
  // The sampled-data loop of sim/simulate.cc, with the step's input taken at every sample.
  sim::ClosedLoop loop(s, name, s.seed);
  const sim::HostPlant& plant = loop.plant();
  const sim::HostController& ctrl = loop.controller();
  sim::IntegrationConfig cfg = s.integration;
  cfg.mode = sim::Mode::kSampled;
  const double dt = cfg.sample_period_s;
  const auto n = static_cast<std::int64_t>(std::llround(s.duration_s / dt));
  std::vector<double> x = plant.InitialState();
  std::vector<double> z(static_cast<std::size_t>(ctrl.num_states()));
  ctrl.InitialState(loop.Measure(0, plant.ControlView(x.data())), loop.ReferenceAt(0.0), z.data());
  sim::ClosedLoop::SampledPlant sys(loop);
  std::unique_ptr<sim::Integrator> integ = sim::SundialsFactory()(sys, plant.size(), 0.0, x.data(), cfg);
  std::vector<StepInput<double>> inputs;
  inputs.reserve(static_cast<std::size_t>(n));
  for (std::int64_t k = 0; k < n; ++k) {
    const double tk = static_cast<double>(k) * dt;
    const auto y = loop.Measure(k, plant.ControlView(x.data()));
    const auto ref = loop.ReferenceAt(tk);
    StepInput<double> in;
    in.dt = dt;
    in.y = y;
    in.pos = ref.pos;
    in.pos_dot = ref.pos_dot;
    in.yaw = ref.yaw;
    in.state = FlatState(pid, z);
    auto out = ctrl.CalcOutput(y, ref, z.data());
    sys.held_input = loop.Hold(k, tk, x.data(), y, &out);
    in.collective_tilt_rad = sys.held_input.collective_tilt_rad;
    in.airspeed_m_s = plant.Airspeed(x.data(), sys.held_input.wind_ned_m_s);
    inputs.push_back(in);
    ctrl.Advance(dt, out, z.data());
    loop.set_segment(k);
    if (k > 0) integ->Restart(tk, x.data());
    integ->AdvanceTo(static_cast<double>(k + 1) * dt, x.data(), static_cast<double>(k + 1) * dt);
    bool finite = true;
    for (double v : x) finite = finite && std::isfinite(v);
    if (!finite) break;  // a diverged flight: what it recorded so far
  }
  return inputs;
}

std::vector<StepInput<double>> EnvelopeInputs(const sim::Scenario& s, const std::string& controller,
                                              const std::vector<StepInput<double>>& recorded, int count,
                                              std::uint64_t seed) {
  const bool pid = Resolve(s, controller) == sim::Scenario::kPidName;
  const CounterRng rng(seed, 0x454E56);  // "ENV"
  const auto uniform = [&rng](std::uint64_t k, std::uint64_t j) {
    return static_cast<double>(rng.Bits(k, j) >> 11) * 0x1.0p-53;  // [0, 1)
  };
  std::vector<StepInput<double>> out;
  if (recorded.empty()) return out;
  out.reserve(static_cast<std::size_t>(count));
  const int channels = s.NumChannels();
  for (int i = 0; i < count; ++i) {
    const auto k = static_cast<std::uint64_t>(i);
    StepInput<double> in = recorded[(k * 7919u) % recorded.size()];
    const int ch = i % channels;
    const double sign = (i / channels) % 2 == 0 ? 1.0 : -1.0;
    const double e1 = sign * (0.9 + 0.099 * uniform(k, 0)) * s.kb[static_cast<std::size_t>(ch)];
    // The channel's x1 and its reference: h, x, y against the position reference; phi,
    // theta, psi against the command filter's q (BLF; the PID against the command itself,
    // which its state does not hold: its reference yaw, and level roll and pitch).
    const int xi = 2 * ch;
    double r = 0.0;
    if (ch < 3) {
      r = in.pos[static_cast<std::size_t>(ch)];
    } else if (!pid) {
      r = in.state[static_cast<std::size_t>(12 + 2 * (ch - 3))];
    } else if (ch == 5) {
      r = in.yaw;
    }
    if (i % 4 == 3) {  // large angles, except the channel pushed to its barrier
      if (ch != 3) in.y[6] = (2.0 * uniform(k, 1) - 1.0) * 1.2;
      if (ch != 4) in.y[8] = (2.0 * uniform(k, 2) - 1.0) * 1.2;
      for (std::uint64_t j = 0; j < 3; ++j) in.y[7 + 2 * j] = (2.0 * uniform(k | ((j + 1) << 40), 3) - 1.0) * 3.0;
    }
    in.y[xi] = r + e1;
    out.push_back(in);
  }
  return out;
}

StepInput<float> ToFloat(const StepInput<double>& in) {
  StepInput<double> src = in;
  StepInput<float> f;
  std::vector<double> flat;
  VisitInput(src, [&flat](const char*, double& v) { flat.push_back(v); });
  std::size_t k = 0;
  VisitInput(f, [&](const char*, float& v) { v = static_cast<float>(flat[k++]); });
  return f;
}

}  // namespace tricert::firmware
