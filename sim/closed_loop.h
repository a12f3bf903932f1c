#pragma once
/// @file
/// The closed loop of one scenario: the plant, the controller (double, or float32 with
/// conversions at its boundary: ControllerArithmetic), the
/// disturbances and the held noise, as right-hand sides for the integrators.
///
/// Continuous mode integrates z = [plant (12 or 19) | controller state] (the BLF controller: per
/// channel xc, p, then the command filter's q, q': 18 states). Sampled-data mode integrates
/// the plant alone with the controller's output held over each sample interval. Noise is drawn per sample index from counter-based
/// streams and held over the interval, so a run depends only on its seed.

#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <utility>

#include "common/rng.h"
#include "controller/blf_controller.h"

#include "sim/host_controller.h"
#include "sim/host_plant.h"
#include "model/control_plant.h"
#include "sim/integrators.h"
#include "sim/scenario.h"
#include "sim/turbulence.h"

namespace tricert::sim {

class ClosedLoop {
 public:
  /// @param controller  a BLF gain set of the scenario ("" = its default) or "PID"
  ///        (Scenario::kPidName). Throws ConfigError for an unknown name.
  /// @param arithmetic  the scalar the controller computes in (the plant is always double).
  ClosedLoop(const Scenario& scenario, const std::string& controller, std::uint64_t seed,
             ControllerArithmetic arithmetic = ControllerArithmetic::kDouble);

  const Scenario& scenario() const { return scenario_; }
  const HostPlant& plant() const { return *plant_; }
  const HostController& controller() const { return *controller_; }
  /// Size of the continuous-mode state: the plant's plus the controller's.
  int continuous_size() const { return plant_->size() + controller_->num_states(); }

  /// Reference (position, heading) at time t.
  controller::Reference<double> ReferenceAt(double t) const;
  /// The measured state at sample k (NoiseConfig): the sensors' reading of sample
  /// max(k - d, 0), d the measurement delay; a reading is Q(x + bias + the noise of its
  /// sample). Without a quantum or a delay the reading of x itself (today's path, also inside
  /// the continuous right-hand side). With one (NoiseConfig::SampledSensor) the first call for
  /// each k takes the reading, so x must then be the true state at the sample instant k
  /// (Simulate's calls are); later calls for that k (the continuous right-hand side) return it
  /// whatever their x. Samples are asked for in increasing order (k = 0 after a later sample starts a new
  /// flight).
  controller::Measurement<double> Measure(std::int64_t k, const model::PlantState& x) const;
  /// The wind held over sample interval k, NED [m/s]: the steady [wind] plus the Dryden gust
  /// of sample k when [turbulence] is active (a pure function of (seed, k)).
  std::array<double, 3> WindNed(std::int64_t k) const;
  /// The plant input applied over sample k: the command plus the input noise of sample k.
  model::PlantInput AppliedInput(std::int64_t k, const controller::ControllerOutput<double>& out) const;
  /// The held input of a segment starting at (t, x): AppliedInput through the plant's
  /// command path (the allocation for the full vehicle).
  /// When the allocation ran, the observers of `out` are told what it achieved.
  HeldInput Hold(std::int64_t k, double t, const double* x, const controller::Measurement<double>& y,
                 controller::ControllerOutput<double>* out) const {
    HeldInput h = plant_->Command(t, x, AppliedInput(k, *out), WindNed(k));
    if (h.allocated) {
      controller_->ApplyAchieved(y, h.observer_force_body_N, h.observer_moment_Nm, out);
    }
    return h;
  }


  /// The continuous-mode closed loop dz/dt with the noise of sample `held_sample_`.
  void ContinuousRhs(double t, const double* z, double* zdot) const;
  /// The plant with a held input.
  void PlantRhs(double t, const double* x, const HeldInput& u, double* xdot) const;

  /// The right-hand sides as OdeRhs objects for the integrators.
  class ContinuousSystem final : public OdeRhs {
   public:
    explicit ContinuousSystem(const ClosedLoop& loop) : loop_(loop) {}
    void operator()(double t, const double* y, double* ydot) override { loop_.ContinuousRhs(t, y, ydot); }
   private:
    const ClosedLoop& loop_;
  };
  class SampledPlant final : public OdeRhs {
   public:
    explicit SampledPlant(const ClosedLoop& loop) : loop_(loop) {}
    void operator()(double t, const double* y, double* ydot) override { loop_.PlantRhs(t, y, held_input, ydot); }
    HeldInput held_input;
   private:
    const ClosedLoop& loop_;
  };

  /// The segment [t_k, t_k+1] being integrated: its noise is held, and its midpoint selects
  /// the piece of piecewise schedules (model::ControlPlant::CalcDerivative).
  void set_segment(std::int64_t k) {
    held_sample_ = k;
    segment_t_ = (static_cast<double>(k) + 0.5) * scenario_.integration.sample_period_s;
  }
  double segment_t() const { return segment_t_; }

 private:
  const Scenario& scenario_;
  std::unique_ptr<HostPlant> plant_;
  std::unique_ptr<HostController> controller_;
  std::array<CounterRng, 12> meas_rng_;
  std::array<CounterRng, 4> input_rng_;
  controller::PathLeg<double> path_;  ///< scenario_.reference.Path(), once
  std::array<double, 12> meas_std_{};
  std::array<double, 4> input_std_{};
  std::optional<DrydenTurbulence> turbulence_;
  /// SampledSensor(): the readings of the last d + 1 samples, oldest first.
  mutable std::deque<std::pair<std::int64_t, controller::Measurement<double>>> readings_;
  /// The sensors' reading of sample k of the true state x (noise, biases, quantisation).
  controller::Measurement<double> Reading(std::int64_t k, const model::PlantState& x) const;
  std::int64_t held_sample_{0};
  double segment_t_{0.0};
};

}  // namespace tricert::sim
