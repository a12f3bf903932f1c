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

/// The arithmetic the controller computes in (issue 13, closed loop): the plant always
/// integrates in double; only the controller's step runs on the scalar named here, its
/// inputs rounded to that type at the boundary (what the chip sees) and its outputs and
/// states carried back as doubles (which hold every float value exactly). A fixed-point
/// format joins as a further enumerator with its own MakeController case (closed_loop.cc).
enum class ControllerArithmetic {
  kDouble,   ///< the reference: the double controller, no conversion at all
  kFloat32,  ///< the STM32F7's float32 (host float with the same IEEE operations)
  kQ15_16,   ///< Q15.16 fixed point (firmware/fixed_point.h: saturating, round to nearest)
};
/// "double", "float32", "q15_16" (the names of reports and CSV files).
inline const char* ArithmeticName(ControllerArithmetic a) noexcept {
  switch (a) {
    case ControllerArithmetic::kFloat32: return "float32";
    case ControllerArithmetic::kQ15_16: return "q15_16";
    case ControllerArithmetic::kDouble: break;
  }
  return "double";
}

/// Conversions of the controller's boundary types between scalars (To from From): a plain
/// cast per value, the identity for the same type.
template <class To, class From>
To ConvertScalar(const From& v) {
  if constexpr (std::is_same_v<To, From>) {
    return v;
  } else {
    return static_cast<To>(v);
  }
}
template <class To, class From, std::size_t N>
std::array<To, N> ConvertArray(const std::array<From, N>& a) {
  std::array<To, N> r{};
  for (std::size_t i = 0; i < N; ++i) r[i] = ConvertScalar<To>(a[i]);
  return r;
}
template <class To, class From>
controller::Reference<To> ConvertReference(const controller::Reference<From>& f) {
  controller::Reference<To> r;
  r.pos = ConvertArray<To>(f.pos);
  r.pos_dot = ConvertArray<To>(f.pos_dot);
  r.yaw = ConvertScalar<To>(f.yaw);
  r.airspeed_m_s = ConvertScalar<To>(f.airspeed_m_s);
  r.wind_ned_m_s = ConvertArray<To>(f.wind_ned_m_s);
  r.path.active = f.path.active;
  r.path.north_m = ConvertScalar<To>(f.path.north_m);
  r.path.east_m = ConvertScalar<To>(f.path.east_m);
  r.path.course_rad = ConvertScalar<To>(f.path.course_rad);
  r.path.turn_at_m = ConvertScalar<To>(f.path.turn_at_m);
  r.path.radius_m = ConvertScalar<To>(f.path.radius_m);
  r.path.turn_angle_rad = ConvertScalar<To>(f.path.turn_angle_rad);
  r.path.entry_length_m = ConvertScalar<To>(f.path.entry_length_m);
  return r;
}
template <class To, class From>
controller::ControllerOutput<To> ConvertOutput(const controller::ControllerOutput<From>& f) {
  controller::ControllerOutput<To> o;
  o.u1_N = ConvertScalar<To>(f.u1_N);
  o.ux = ConvertScalar<To>(f.ux);
  o.uy = ConvertScalar<To>(f.uy);
  o.moment_Nm = ConvertArray<To>(f.moment_Nm);
  o.attitude_cmd = ConvertArray<To>(f.attitude_cmd);
  for (int i = 0; i < 6; ++i) {
    o.input[i] = {ConvertScalar<To>(f.input[i].x1), ConvertScalar<To>(f.input[i].x2),
                  ConvertScalar<To>(f.input[i].r), ConvertScalar<To>(f.input[i].r_dot)};
    const auto& c = f.channel[i];
    auto& d = o.channel[i];
    d.v = ConvertScalar<To>(c.v);
    d.e1 = ConvertScalar<To>(c.e1);
    d.e2 = ConvertScalar<To>(c.e2);
    d.alpha = ConvertScalar<To>(c.alpha);
    d.xc_dot = ConvertScalar<To>(c.xc_dot);
    d.dhat = ConvertScalar<To>(c.dhat);
    d.barrier = ConvertScalar<To>(c.barrier);
    d.status = c.status;
  }
  o.v_applied = ConvertArray<To>(f.v_applied);
  o.status = f.status;
  o.released_mask = f.released_mask;
  const auto& t = f.transition;
  o.transition.active = t.active;
  o.transition.collective_tilt_rad = ConvertScalar<To>(t.collective_tilt_rad);
  o.transition.forward_thrust_N = ConvertScalar<To>(t.forward_thrust_N);
  o.transition.airspeed_m_s = ConvertScalar<To>(t.airspeed_m_s);
  o.transition.blend = ConvertScalar<To>(t.blend);
  o.transition.aero_ned_N = ConvertArray<To>(t.aero_ned_N);
  o.transition.path_course_rad = ConvertScalar<To>(t.path_course_rad);
  o.transition.path_accel = ConvertArray<To>(t.path_accel);
  return o;
}

/// Adapts controller C with state type S (a plain struct of C::Scalar values) to
/// HostController. C must satisfy the controller concept (controller/controller_concept.h).
/// On double nothing is converted. On another scalar T (ControllerArithmetic) the
/// measurement, the reference, dt and the achieved input are rounded to T on the way in, the
/// output and the state come back as doubles; the state array then holds T values exactly
/// (a float widened to double and narrowed back is the same float), so the controller
/// computes exactly what it would on the chip from the same inputs.
template <controller::FlightController C, class S>
class ControllerAdapter final : public HostController {
  using T = typename C::Scalar;
  static_assert(std::is_trivially_copyable_v<S> && sizeof(S) % sizeof(T) == 0,
                "a controller state must be a plain struct of the controller's scalar");
  static constexpr std::size_t kN = sizeof(S) / sizeof(T);
  static constexpr bool kSame = std::is_same_v<T, double>;

 public:
  ControllerAdapter(C controller, std::string name) : c_(std::move(controller)), name_(std::move(name)) {}
  int num_states() const override { return static_cast<int>(kN); }
  void InitialState(const Measurement& y, const Reference& ref, double* z) const override {
    Store(c_.InitialState(In(y), In(ref)), z);
  }
  Output CalcOutput(const Measurement& y, const Reference& ref, const double* z) const override {
    return Out(c_.CalcOutput(In(y), In(ref), Load(z)));
  }
  void CalcStateDerivative(const Output& out, const double* z, double* zdot) const override {
    Store(c_.CalcStateDerivative(In(out), Load(z)), zdot);
  }
  Output Step(double dt, const Measurement& y, const Reference& ref, double* z) const override {
    S s = Load(z);
    const auto out = c_.Step(ConvertScalar<T>(dt), In(y), In(ref), &s);
    Store(s, z);
    return Out(out);
  }
  void Advance(double dt, const Output& out, double* z) const override {
    S s = Load(z);
    const T dt_t = ConvertScalar<T>(dt);
    c_.Advance(dt_t, In(out), &s);
    Store(s, z);
  }
  void ApplyAchieved(const Measurement& y, const std::array<double, 3>& force_body_N,
                     const std::array<double, 3>& moment_Nm, Output* out) const override {
    if constexpr (controller::ObservingFlightController<C>) {
      if constexpr (kSame) {
        c_.SetAppliedInput(y, force_body_N, moment_Nm, out);
      } else {
        auto o = In(*out);
        c_.SetAppliedInput(In(y), ConvertArray<T>(force_body_N), ConvertArray<T>(moment_Nm), &o);
        *out = Out(o);
      }
    }
  }
  std::string name() const override { return name_; }

 private:
  static controller::Measurement<T> In(const Measurement& y) { return ConvertArray<T>(y); }
  static controller::Reference<T> In(const Reference& r) {
    if constexpr (kSame) {
      return r;
    } else {
      return ConvertReference<T>(r);
    }
  }
  static controller::ControllerOutput<T> In(const Output& o) {
    if constexpr (kSame) {
      return o;
    } else {
      return ConvertOutput<T>(o);
    }
  }
  static Output Out(const controller::ControllerOutput<T>& o) {
    if constexpr (kSame) {
      return o;
    } else {
      return ConvertOutput<double>(o);
    }
  }
  static S Load(const double* z) {
    S s;
    if constexpr (kSame) {
      std::memcpy(static_cast<void*>(&s), z, sizeof(S));
    } else {
      std::array<T, kN> v;
      for (std::size_t i = 0; i < kN; ++i) v[i] = ConvertScalar<T>(z[i]);
      std::memcpy(static_cast<void*>(&s), v.data(), sizeof(S));
    }
    return s;
  }
  static void Store(const S& s, double* z) {
    if constexpr (kSame) {
      std::memcpy(z, &s, sizeof(S));
    } else {
      static_assert(std::is_trivially_copyable_v<T>, "a controller scalar carried by value");
      std::array<T, kN> v;
      std::memcpy(static_cast<void*>(v.data()), &s, sizeof(S));
      for (std::size_t i = 0; i < kN; ++i) z[i] = ConvertScalar<double>(v[i]);
    }
  }

  C c_;
  std::string name_;
};

}  // namespace tricert::sim
