#pragma once
/// @file
/// The double-precision controller as the simulator flies it: any controller with the
/// BlfController interface (InitialState, CalcOutput, CalcStateDerivative, Step) behind one
/// virtual interface, its state a flat array of doubles (the ODE states of continuous mode).

#include <cstring>
#include <memory>
#include <string>
#include <type_traits>

#include "controller/blf_controller.h"

namespace tricert::verify {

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
  virtual std::string name() const = 0;
};

/// Adapts controller C with state type S (a plain struct of doubles) to HostController.
template <class C, class S>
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

}  // namespace tricert::verify
