#pragma once
/// @file
/// The plant as the simulator flies it: the control-oriented model (doc 01 s4) or the full
/// vehicle (doc 01 s3: rigid body, actuators, aerodynamics) behind one interface. The full
/// vehicle receives the controller's thrust and moments through the control allocation,
/// computed once per sample in sampled-data mode (as the firmware would) and inside the
/// right-hand side in continuous mode.

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "controller/allocation.h"
#include "model/control_plant.h"
#include "model/full_plant.h"
#include "sim/scenario.h"

namespace tricert::sim {

/// What the plant receives over one segment.
struct HeldInput {
  model::PlantInput control;          ///< u1, ux, uy, moments (with the input noise)
  model::ActuatorCommand actuators;   ///< full vehicle: the allocation's commands
  std::uint32_t allocation_status{0}; ///< controller::AllocationStatusBit
  std::array<double, 4> allocation_shortfall{};  ///< thrust, Mx, My, Mz demanded - achieved
  /// The allocation ran (full vehicle): allocation_achieved is what the actuators were asked
  /// to produce (thrust along -z_b [N], Mx, My, Mz [N m]).
  bool allocated{false};
  std::array<double, 4> allocation_achieved{};
  /// The observers' known input (Scenario::observer_feed, doc 01 s6): the force (FRD) and
  /// the moments the controller is told its inputs produced, from the commanded (default)
  /// or the present actuators; by default the thrust along -z_b only.
  std::array<double, 3> observer_force_body_N{};
  std::array<double, 3> observer_moment_Nm{};
  double collective_tilt_rad{0};      ///< the tilt the schedule commanded
  /// Full vehicle: the wind held over the segment, NED [m/s]: the steady [wind] plus the
  /// [turbulence] gust of the segment's sample (ClosedLoop::WindNed).
  std::array<double, 3> wind_ned_m_s{};
};

class HostPlant {
 public:
  virtual ~HostPlant() = default;
  virtual int size() const = 0;
  /// The state at t = 0 from the scenario's [initial] table.
  virtual std::vector<double> InitialState() const = 0;
  /// The control-oriented view (h, h', x, x', y, y', phi, phi', ...): what is measured and
  /// what the barriers are checked on.
  virtual model::PlantState ControlView(const double* x) const = 0;
  /// The input over a segment starting at (t, x) for the controller's (noisy) command, with
  /// the wind held over the segment (NED [m/s]; full vehicle only: the allocation's airspeed,
  /// the observers' elevon terms and the plant's aerodynamics see it).
  virtual HeldInput Command(double t, const double* x, const model::PlantInput& u,
                            const std::array<double, 3>& wind_ned_m_s) const = 0;
  /// The same with the scenario's steady wind (no gust).
  HeldInput Command(double t, const double* x, const model::PlantInput& u) const {
    return Command(t, x, u, SteadyWind());
  }
  /// The scenario's steady [wind] (zero for the control-oriented model).
  virtual std::array<double, 3> SteadyWind() const { return {}; }
  /// dx/dt with a held input and the injected channel disturbances d (doc 01 s4 order);
  /// segment_t selects the piece of piecewise schedules (model::ControlPlant).
  virtual void Derivative(double t, const double* x, const HeldInput& u,
                          const std::array<double, 6>& d, double segment_t, double* xdot) const = 0;
  /// d/dt of the control-oriented view along xdot (for the effective disturbance).
  virtual model::PlantState ControlViewRate(const double* x, const double* xdot) const = 0;
  /// Airspeed magnitude [m/s] in the wind `wind_ned_m_s` (0 for the control-oriented model).
  virtual double Airspeed(const double* x, const std::array<double, 3>& wind_ned_m_s) const = 0;
};

/// The allocation of the scenario's vehicle (the full plant's, and the firmware step's:
/// firmware/record_inputs.h); with a transition manager its elevon blend uses the manager's
/// blend and transition airspeeds (one pair of speeds for both blends).
controller::AllocationConfig AllocationFor(const Scenario& scenario);

/// Makes the scenario's plant.
std::unique_ptr<HostPlant> MakeHostPlant(const Scenario& scenario);

}  // namespace tricert::sim
