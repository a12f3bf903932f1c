#include "firmware/record_inputs.h"

#include <cstring>

#include "common/errors.h"
#include "sim/host_plant.h"
#include "sim/simulate.h"

namespace tricert::firmware {

FlightParams ParamsFor(const sim::Scenario& s, const std::string& controller) {
  if (s.transition) {
    throw ConfigError(s.file.string() + ": [transition]: the firmware step (firmware/flight_step.h) flies the BLF "
                      "or the PID law, not the transition manager: expected a scenario without [transition]");
  }
  FlightParams p;
  p.allocate = s.full_vehicle ? 1u : 0u;
  p.allocation = sim::AllocationFor(s);
  if (s.IsPid(controller)) {
    if (auto why = s.SkipReason(controller)) {
      throw ConfigError(s.file.string() + ": controller PID: expected a BLF gain set (" + *why + ")");
    }
    p.law = FlightLaw::kPid;
    p.pid = *s.pid;
    p.controller = s.ControllerFor(s.Gains(""));
  } else {
    p.law = FlightLaw::kBlf;
    p.controller = s.ControllerFor(s.Gains(controller));
  }
  return p;
}

namespace {
/// The adapter's flat state (its struct's bytes) in flight_step.h's layout.
template <class S>
std::array<double, kMaxStates> FlatState(const double* z, int n) {
  static_assert(sizeof(S) % sizeof(double) == 0);
  if (n * sizeof(double) != sizeof(S)) {
    throw std::logic_error("RecordInputs: the flown controller has " + std::to_string(n) + " states, expected " +
                           std::to_string(sizeof(S) / sizeof(double)));
  }
  S s;
  std::memcpy(static_cast<void*>(&s), z, sizeof(S));
  std::array<double, kMaxStates> flat{};
  Flatten(s, &flat);
  return flat;
}
}  // namespace

std::vector<StepInput<double>> RecordInputs(const sim::Scenario& s, const std::string& controller,
                                            std::optional<std::uint64_t> seed) {
  const FlightParams p = ParamsFor(s, controller);
  std::vector<StepInput<double>> inputs;
  sim::RunOptions opt;
  opt.gains = controller;
  opt.mode = sim::Mode::kSampled;
  opt.seed = seed;
  opt.record = false;
  opt.on_controller_sample = [&](const sim::ControllerSampleView& v) {
    StepInput<double> in;
    in.dt = v.dt;
    in.y = *v.y;
    in.pos = v.ref->pos;
    in.pos_dot = v.ref->pos_dot;
    in.yaw = v.ref->yaw;
    in.collective_tilt_rad = v.collective_tilt_rad;
    in.airspeed_m_s = v.airspeed_m_s;
    in.state = p.law == FlightLaw::kBlf ? FlatState<controller::ControllerState<double>>(v.state, v.num_states)
                                        : FlatState<controller::PidState<double>>(v.state, v.num_states);
    inputs.push_back(in);
  };
  (void)sim::Simulate(s, opt);
  return inputs;
}

}  // namespace tricert::firmware
