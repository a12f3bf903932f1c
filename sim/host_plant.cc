#include "sim/host_plant.h"

#include <cmath>
#include <cstring>

namespace tricert::sim {

controller::AllocationConfig AllocationFor(const Scenario& s) {
  controller::AllocationConfig c = controller::FromVehicle(s.DesignVehicle());
  c.front_pair = s.front_pair;
  c.airmode = s.airmode;
  if (s.transition) {
    c.blend_airspeed_m_s = s.transition->config.blend_airspeed_m_s;
    c.transition_airspeed_m_s = s.transition->config.transition_airspeed_m_s;
  }
  return c;
}

namespace {

class ControlOrientedPlant final : public HostPlant {
 public:
  explicit ControlOrientedPlant(const Scenario& s) : s_(s), plant_(s.vehicle, s.tilt, s.plant) {}
  int size() const override { return model::kPlantStateSize; }
  std::vector<double> InitialState() const override {
    return {s_.initial.begin(), s_.initial.end()};
  }
  model::PlantState ControlView(const double* x) const override {
    model::PlantState v;
    std::memcpy(v.data(), x, sizeof(v));
    return v;
  }
  using HostPlant::Command;
  HeldInput Command(double t, const double*, const model::PlantInput& u,
                    const std::array<double, 3>&) const override {
    HeldInput h;
    h.control = u;
    h.collective_tilt_rad = s_.tilt.TiltAt(t);
    return h;
  }
  void Derivative(double t, const double* x, const HeldInput& u, const std::array<double, 6>& d,
                  double segment_t, double* xdot) const override {
    model::PlantState xs, dx;
    std::memcpy(xs.data(), x, sizeof(xs));
    plant_.CalcDerivative(t, xs, u.control, d, &dx, segment_t);
    std::memcpy(xdot, dx.data(), sizeof(dx));
  }
  model::PlantState ControlViewRate(const double*, const double* xdot) const override {
    return ControlView(xdot);
  }
  double Airspeed(const double*, const std::array<double, 3>&) const override { return 0.0; }

 private:
  const Scenario& s_;
  model::ControlPlant plant_;
};


class FullVehicle final : public HostPlant {
 public:
  explicit FullVehicle(const Scenario& s)
      : s_(s), plant_(s.vehicle, s.full_options), allocator_(AllocationFor(s)) {}
  int size() const override { return model::full_state::kSize; }

  std::vector<double> InitialState() const override {
    using namespace model::full_state;
    model::FullState x{};
    const auto& c = s_.initial;  // control-oriented layout
    x[kPhi] = c[6];
    x[kTheta] = c[8];
    x[kPsi] = c[10];
    x[kNorth] = c[2];
    x[kEast] = c[4];
    x[kDown] = -c[0];
    // Body velocity from the NED velocity (x', y', -h'); body rates from the Euler rates
    // (omega = E(phi, theta) * euler_rates).
    const auto v_body = model::ToBody(model::BodyToNed(c[6], c[8], c[10]), {c[3], c[5], -c[1]});
    const auto pqr = model::BodyRatesFromEulerRates(c[6], c[8], {c[7], c[9], c[11]});
    for (int i = 0; i < 3; ++i) {
      x[kU + i] = v_body[i];
      x[kP + i] = pqr[i];
    }
    const double cphi = std::cos(c[6]), cth = std::cos(c[8]);
    // Actuators where the allocation puts them for hover thrust at the initial attitude.
    model::PlantInput hover;
    hover.u1_N = s_.vehicle.mass_kg * s_.vehicle.gravity_m_s2 / std::max(0.5, cphi * cth);
    const HeldInput h = Command(0.0, x.data(), hover);
    for (int i = 0; i < 3; ++i) x[kRotor0 + i] = h.actuators.rotor_speed_rad_s[i];
    for (int i = 0; i < 2; ++i) x[kTilt0 + i] = h.actuators.tilt_rad[i];
    for (int i = 0; i < 2; ++i) x[kElevonL + i] = h.actuators.elevon_rad[i];
    return {x.begin(), x.end()};
  }

  model::PlantState ControlView(const double* x) const override {
    return model::ToControlState(Full(x));
  }

  using HostPlant::Command;
  std::array<double, 3> SteadyWind() const override { return s_.wind_ned_m_s; }
  HeldInput Command(double t, const double* x, const model::PlantInput& u,
                    const std::array<double, 3>& wind_ned_m_s) const override {
    HeldInput h;
    h.control = u;
    h.wind_ned_m_s = wind_ned_m_s;
    h.collective_tilt_rad = u.tilt_commanded ? u.collective_tilt_rad : s_.tilt.TiltAt(t);
    controller::AllocationInput<double> in;
    in.forward_thrust_N = u.tilt_commanded ? u.forward_thrust_N : 0.0;
    in.thrust_N = u.u1_N;
    in.moment_Nm = u.moment_Nm;
    in.collective_tilt_rad = h.collective_tilt_rad;
    in.airspeed_m_s = Airspeed(x, wind_ned_m_s);
    const auto out = allocator_.Allocate(in);
    h.actuators.rotor_speed_rad_s = out.rotor_speed_rad_s;
    h.actuators.tilt_rad = out.tilt_rad;
    h.actuators.elevon_rad = out.elevon_rad;
    h.allocation_status = out.status;
    h.allocation_shortfall = out.shortfall;
    h.allocated = true;
    h.allocation_achieved = out.achieved;
    ObserverInput(x, in.airspeed_m_s, u.tilt_commanded, wind_ned_m_s, out, &h);
    return h;
  }

  void Derivative(double, const double* x, const HeldInput& u, const std::array<double, 6>& d,
                  double, double* xdot) const override {
    const model::FullState xs = Full(x);
    // The injected channel disturbances as an external force (NED accelerations d4, d5, d6
    // times m, h = -down) and moment (angular accelerations d1..d3 times J, rotor mode).
    model::ExternalInput ext;
    ext.wind_ned_m_s = u.wind_ned_m_s;
    const auto r = model::BodyToNed(xs[model::full_state::kPhi], xs[model::full_state::kTheta],
                                    xs[model::full_state::kPsi]);
    const double m = s_.vehicle.mass_kg;
    ext.force_body_N = model::ToBody(r, {m * d[model::kX], m * d[model::kY], -m * d[model::kAltitude]});
    for (int i = 0; i < 3; ++i) ext.moment_body_Nm[i] = s_.vehicle.inertia_rotor_mode_kg_m2[i] * d[model::kRoll + i];
    model::FullState dx;
    plant_.CalcDerivative(xs, u.actuators, ext, &dx);
    std::memcpy(xdot, dx.data(), sizeof(dx));
  }

  model::PlantState ControlViewRate(const double* x, const double* xdot) const override {
    // Central difference of the view along xdot: the view is smooth (kinematics only).
    constexpr double h = 1e-6;
    model::FullState a = Full(x), b = Full(x);
    for (int i = 0; i < model::full_state::kSize; ++i) {
      a[i] += h * xdot[i];
      b[i] -= h * xdot[i];
    }
    const auto va = model::ToControlState(a), vb = model::ToControlState(b);
    model::PlantState rate;
    for (int i = 0; i < model::kPlantStateSize; ++i) rate[i] = (va[i] - vb[i]) / (2 * h);
    return rate;
  }

  double Airspeed(const double* x, const std::array<double, 3>& wind_ned_m_s) const override {
    const auto va = plant_.AirspeedBody(Full(x), wind_ned_m_s);
    return std::sqrt(va[0] * va[0] + va[1] * va[1] + va[2] * va[2]);
  }

 private:
  /// The observers' known input (Scenario::observer_feed): the force and moments, in the
  /// body frame, of the commanded or the present actuators.
  void ObserverInput(const double* x, double airspeed_m_s, bool tilt_commanded, const std::array<double, 3>& wind_ned_m_s,
                     const controller::AllocationOutput<double>& out, HeldInput* h) const {
    using namespace model::full_state;
    controller::AllocationOutput<double> act = out;
    std::array<double, 4> wrench = out.achieved;  // thrust along -z_b, Mx, My, Mz
    if (s_.observer_feed.actuators == ObserverActuators::kMeasured) {
      for (int i = 0; i < 3; ++i) act.rotor_speed_rad_s[i] = x[kRotor0 + i];
      for (int i = 0; i < 2; ++i) act.tilt_rad[i] = x[kTilt0 + i];
      for (int i = 0; i < 2; ++i) act.elevon_rad[i] = x[kElevonL + i];
      wrench = allocator_.CalcProducedWrench(act, airspeed_m_s);
    }
    model::ActuatorCommand a;
    a.rotor_speed_rad_s = act.rotor_speed_rad_s;
    a.tilt_rad = act.tilt_rad;
    a.elevon_rad = act.elevon_rad;
    // The observers' model of the actuators: the vehicle the controller is designed for.
    const model::VehicleParams& design = s_.DesignVehicle();
    const model::Vec3 rotors = model::CalcRotorWrench(design, a).force_N;
    if (s_.observer_feed.force == ObserverForce::kRotorForce) {
      h->observer_force_body_N = rotors;
    } else {  // doc 01 s6: the controller's inputs only (u1 along -z_b; the commanded tilt's)
      double forward = 0.0;
      if (tilt_commanded) {  // the front pair's force along +x_b (not an x-z cant's rear rotor)
        model::ActuatorCommand front = a;
        front.rotor_speed_rad_s[2] = 0.0;
        forward = model::CalcRotorWrench(design, front).force_N[0];
      }
      h->observer_force_body_N = {forward, 0.0, -wrench[0]};
    }
    if (s_.transition && s_.full_options.aerodynamics) {
      // With the transition manager the wing is a known term of the observers, so the
      // elevons' own lift and drag (what the commanded surfaces add to the wing's) are part of
      // the actuators' known force: otherwise the elevator's lift (cl_delta_e, up to 18 N at
      // 18 m/s) is estimated as a disturbance of the altitude channel in fixed-wing flight.
      const model::FullState xs = Full(x);
      const auto air = plant_.AirspeedBody(xs, wind_ned_m_s);
      const model::Vec3 omega{xs[kP], xs[kQ], xs[kR]};
      const auto with = model::CalcAerodynamics(design.aero, design.AeroRef(), air, omega, a.elevon_rad[0],
                                                a.elevon_rad[1]);
      const auto without = model::CalcAerodynamics(design.aero, design.AeroRef(), air, omega, 0.0, 0.0);
      for (int i = 0; i < 3; ++i) h->observer_force_body_N[i] += with.force_body_N[i] - without.force_body_N[i];
    }
    h->observer_moment_Nm = {wrench[1], wrench[2], wrench[3]};
  }

  static model::FullState Full(const double* x) {
    model::FullState s;
    std::memcpy(s.data(), x, sizeof(s));
    return s;
  }
  const Scenario& s_;
  model::FullPlant plant_;
  controller::ControlAllocator<double> allocator_;
};

}  // namespace

std::unique_ptr<HostPlant> MakeHostPlant(const Scenario& scenario) {
  if (scenario.full_vehicle) return std::make_unique<FullVehicle>(scenario);
  return std::make_unique<ControlOrientedPlant>(scenario);
}

}  // namespace tricert::sim
