#pragma once
/// @file
/// The double-precision controller as the simulator flies it: any controller satisfying
/// controller::FlightController (InitialState, CalcOutput, CalcStateDerivative, Step)
/// behind one virtual interface, its state a flat array of doubles (the ODE states of continuous mode).

#include <array>
#include <concepts>
#include <cstring>
#include <memory>
#include <string>
#include <type_traits>

#include "controller/blf_controller.h"
#include "controller/controller_concept.h"

namespace tricert::sim {

class HostController {
 public:
  using Measurement = controller::Measurement<double>;
  using Reference = controller::Reference<double>;
  using Output = controller::ControllerOutput<double>;

  virtual ~HostController() = default;
  /// Number of doubles in the controller's state.
  virtual int num_states() const = 0;
  virtual void InitialState(const Measurement& y, const Reference& ref, double* z) const = 0;
  virtual Output CalcOutput(const Measurement& y, const Reference& ref, const double* z) const = 0;
  virtual void CalcStateDerivative(const Output& out, const double* z, double* zdot) const = 0;
  /// Sampled form: the output at this sample; z advanced by dt.
  virtual Output Step(double dt, const Measurement& y, const Reference& ref, double* z) const = 0;
  /// Sampled form in two halves, for a plant whose actuators may fall short (the full
  /// vehicle): Advance z by dt for an output after ApplyAchieved has told the observers
  /// what the allocation achieved. A controller without observers ignores ApplyAchieved.
  virtual void Advance(double dt, const Output& out, double* z) const = 0;
  virtual void ApplyAchieved(const Measurement& y, const std::array<double, 3>& force_body_N,
                             const std::array<double, 3>& moment_Nm, Output* out) const = 0;
  virtual std::string name() const = 0;
};

/// Adapts controller C with state type S (a plain struct of doubles) to HostController. C
/// must satisfy the controller concept (controller/controller_concept.h) on double.
template <controller::FlightController C, class S>
  requires std::same_as<typename C::Scalar, double>
class ControllerAdapter final : public HostController {
  static_assert(std::is_trivially_copyable_v<S> && sizeof(S) % sizeof(double) == 0,
                "a controller state must be a plain struct of doubles");

 public:
  ControllerAdapter(C controller, std::string name) : c_(std::move(controller)), name_(std::move(name)) {}
  int num_states() const override { return static_cast<int>(sizeof(S) / sizeof(double)); }
  void InitialState(const Measurement& y, const Reference& ref, double* z) const override {
    Store(c_.InitialState(y, ref), z);
  }
  Output CalcOutput(const Measurement& y, const Reference& ref, const double* z) const override {
    return c_.CalcOutput(y, ref, Load(z));
  }
  void CalcStateDerivative(const Output& out, const double* z, double* zdot) const override {
    Store(c_.CalcStateDerivative(out, Load(z)), zdot);
  }
  Output Step(double dt, const Measurement& y, const Reference& ref, double* z) const override {
    S s = Load(z);
    const Output out = c_.Step(dt, y, ref, &s);
    Store(s, z);
    return out;
  }
  void Advance(double dt, const Output& out, double* z) const override {
    S s = Load(z);
    if constexpr (requires { c_.Advance(dt, out, &s); }) {
      c_.Advance(dt, out, &s);
    } else {  // forward Euler of the continuous form, as Step does
      S d = c_.CalcStateDerivative(out, s);
      double* ps = reinterpret_cast<double*>(&s);
      const double* pd = reinterpret_cast<const double*>(&d);
      for (std::size_t i = 0; i < sizeof(S) / sizeof(double); ++i) ps[i] += dt * pd[i];
    }
    Store(s, z);
  }
  void ApplyAchieved(const Measurement& y, const std::array<double, 3>& force_body_N,
                     const std::array<double, 3>& moment_Nm, Output* out) const override {
    if constexpr (requires { c_.SetAppliedInput(y, force_body_N, moment_Nm, out); }) {
      c_.SetAppliedInput(y, force_body_N, moment_Nm, out);
    }
  }
  std::string name() const override { return name_; }

 private:
  static S Load(const double* z) {
    S s;
    std::memcpy(static_cast<void*>(&s), z, sizeof(S));
    return s;
  }
  static void Store(const S& s, double* z) { std::memcpy(z, &s, sizeof(S)); }

  C c_;
  std::string name_;
};

}  // namespace tricert::sim
