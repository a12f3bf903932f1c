#pragma once
/// @file
/// The controller step as it flies (doc 05; issue 13): one sample of the BLF controller
/// (the six channels, the attitude reference and its command filter) or of the PID, then
/// the control allocation, the observers told what the allocation achieved, and the states
/// advanced by one forward-Euler step. Written once for every scalar T: the Cortex-M7
/// harness (firmware/target/) runs it on float, the host emulation on float, and the
/// numerics analysis (firmware/numerics.h) on every type of the scalar list, so that the
/// three compute the same sequence of operations. Noexcept, no heap, freestanding.
///
/// A step is a pure function of its input: the controller state before the step travels
/// with the measurement, so that every recorded or sampled input vector is independent and
/// a bit difference never accumulates across records.
///
/// The wire format of the QEMU harness: every input and output field is one 32-bit word
/// (float32 bits, or an unsigned integer for the status words), in the order of the
/// visitors below, which both sides use.

#include <array>
#include <cstddef>
#include <cstdint>

#include "controller/allocation.h"
#include "controller/blf_controller.h"
#include "controller/pid_controller.h"

namespace tricert::firmware {

/// Which control law flies.
enum class FlightLaw : std::uint32_t { kBlf = 0, kPid = 1 };

/// Everything the step needs, as host-side doubles (each controller casts them once). A
/// plain, trivially copyable struct: the QEMU harness receives its bytes as they are (both
/// sides are little-endian with 8-byte aligned doubles; the harness checks kLayoutWord).
struct FlightParams {
  FlightLaw law{FlightLaw::kBlf};
  /// true: the allocation runs (the full vehicle); false: the step ends at the controller's
  /// thrust and moments (the paper's control-oriented plant) and the observers keep the
  /// commanded input.
  std::uint32_t allocate{1};
  controller::ControllerConfig controller{};
  controller::PidGains pid{};
  controller::AllocationConfig allocation{};
};

/// A word both builds compute from the struct layout; the harness refuses parameters whose
/// word differs from its own (a host and a target that disagree on a field's offset).
constexpr std::uint32_t LayoutWord() noexcept {
  return static_cast<std::uint32_t>(sizeof(FlightParams)) * 65536u +
         static_cast<std::uint32_t>(offsetof(FlightParams, allocation)) * 16u +
         static_cast<std::uint32_t>(alignof(FlightParams));
}

/// The number of state values of the larger controller (BLF: 6 x (xc, p) + 3 x (q, q')).
inline constexpr int kMaxStates = 18;

/// One step's input.
template <typename T>
struct StepInput {
  T dt{0};                              ///< control period [s]
  controller::Measurement<T> y{};       ///< measured state, model::PlantState order
  std::array<T, 3> pos{};               ///< h_d, x_d, y_d [m]
  std::array<T, 3> pos_dot{};           ///< their derivatives [m/s]
  T yaw{0};                             ///< psi_d [rad]
  T collective_tilt_rad{0};             ///< a_c for the allocation [rad]
  T airspeed_m_s{0};                    ///< Va for the allocation [m/s], >= 0
  std::array<T, kMaxStates> state{};    ///< the controller state before the step (flat)
};

/// The number of scalars of a StepInput (VisitInput's calls): dt, 12 measurements, 7
/// reference values, tilt, airspeed and the state.
inline constexpr int kInputFields = 22 + kMaxStates;

/// One step's output.
template <typename T>
struct StepOutput {
  T u1_N{0};                             ///< total thrust command [N]
  std::array<T, 3> moment_Nm{};          ///< Mx, My, Mz commands [N m]
  std::array<T, 3> attitude_cmd{};       ///< phi_d, theta_d, psi_d before the filter [rad]
  std::array<T, 6> v{};                  ///< each channel's input term (BLF; 0 for the PID)
  std::array<T, 3> rotor_speed_rad_s{};  ///< allocation (0 when it does not run)
  std::array<T, 2> tilt_rad{};
  std::array<T, 2> elevon_rad{};
  std::array<T, 4> achieved{};           ///< thrust, Mx, My, Mz the outputs produce
  std::array<T, kMaxStates> state{};     ///< the controller state after the step (flat)
  std::uint32_t status{0};               ///< controller/status.h StatusBit
  std::uint32_t allocation_status{0};    ///< AllocationStatusBit
};

/// Calls f(name, T&) for every scalar of an input, in the wire order (names for reports).
template <typename T, class F>
void VisitInput(StepInput<T>& in, F&& f) {
  static constexpr const char* kY[12] = {"h", "h_dot", "x", "x_dot", "y", "y_dot",
                                         "phi", "phi_dot", "theta", "theta_dot", "psi", "psi_dot"};
  f("dt", in.dt);
  for (int i = 0; i < 12; ++i) f(kY[i], in.y[i]);
  static constexpr const char* kPos[3] = {"h_d", "x_d", "y_d"};
  static constexpr const char* kPosDot[3] = {"h_d_dot", "x_d_dot", "y_d_dot"};
  for (int i = 0; i < 3; ++i) f(kPos[i], in.pos[i]);
  for (int i = 0; i < 3; ++i) f(kPosDot[i], in.pos_dot[i]);
  f("psi_d", in.yaw);
  f("collective_tilt", in.collective_tilt_rad);
  f("airspeed", in.airspeed_m_s);
  static constexpr const char* kState[kMaxStates] = {
      "s0", "s1", "s2", "s3", "s4", "s5", "s6", "s7", "s8",
      "s9", "s10", "s11", "s12", "s13", "s14", "s15", "s16", "s17"};
  for (int i = 0; i < kMaxStates; ++i) f(kState[i], in.state[i]);
}

/// An input as one array in VisitInput order, and back (the analyses' boxes and searches).
template <typename T>
std::array<T, kInputFields> ToArray(StepInput<T> in) {
  std::array<T, kInputFields> a{};
  std::size_t k = 0;
  VisitInput(in, [&](const char*, T& v) { a[k++] = v; });
  return a;
}
template <typename T>
StepInput<T> FromArray(const std::array<T, kInputFields>& a) {
  StepInput<T> in{};
  std::size_t k = 0;
  VisitInput(in, [&](const char*, T& v) { v = a[k++]; });
  return in;
}

/// Calls f(name, T&) for every scalar of an output and g(name, std::uint32_t&) for each
/// status word, in the wire order.
template <typename T, class F, class G>
void VisitOutput(StepOutput<T>& out, F&& f, G&& g) {
  f("u1", out.u1_N);
  static constexpr const char* kM[3] = {"Mx", "My", "Mz"};
  static constexpr const char* kAtt[3] = {"phi_d", "theta_d", "psi_d"};
  static constexpr const char* kV[6] = {"v_h", "v_x", "v_y", "v_phi", "v_theta", "v_psi"};
  for (int i = 0; i < 3; ++i) f(kM[i], out.moment_Nm[i]);
  for (int i = 0; i < 3; ++i) f(kAtt[i], out.attitude_cmd[i]);
  for (int i = 0; i < 6; ++i) f(kV[i], out.v[i]);
  static constexpr const char* kW[3] = {"w0", "w1", "w2"};
  for (int i = 0; i < 3; ++i) f(kW[i], out.rotor_speed_rad_s[i]);
  f("tilt0", out.tilt_rad[0]);
  f("tilt1", out.tilt_rad[1]);
  f("elevon_l", out.elevon_rad[0]);
  f("elevon_r", out.elevon_rad[1]);
  static constexpr const char* kA[4] = {"achieved_thrust", "achieved_Mx", "achieved_My", "achieved_Mz"};
  for (int i = 0; i < 4; ++i) f(kA[i], out.achieved[i]);
  static constexpr const char* kState[kMaxStates] = {
      "next_s0", "next_s1", "next_s2", "next_s3", "next_s4", "next_s5",
      "next_s6", "next_s7", "next_s8", "next_s9", "next_s10", "next_s11",
      "next_s12", "next_s13", "next_s14", "next_s15", "next_s16", "next_s17"};
  for (int i = 0; i < kMaxStates; ++i) f(kState[i], out.state[i]);
  g("status", out.status);
  g("allocation_status", out.allocation_status);
}

/// The BLF state as the flat array of StepInput/StepOutput: channel i's (xc, p) at 2i,
/// 2i + 1, then the command filter's (q, q') of phi_d, theta_d, psi_d at 12..17.
template <typename T>
void Unflatten(const std::array<T, kMaxStates>& z, controller::ControllerState<T>* s) noexcept {
  for (int i = 0; i < 6; ++i) {
    s->channel[i].xc = z[2 * i];
    s->channel[i].p = z[2 * i + 1];
  }
  for (int i = 0; i < 3; ++i) {
    s->attitude_filter[i].q = z[12 + 2 * i];
    s->attitude_filter[i].q_dot = z[13 + 2 * i];
  }
}
template <typename T>
void Flatten(const controller::ControllerState<T>& s, std::array<T, kMaxStates>* z) noexcept {
  for (int i = 0; i < 6; ++i) {
    (*z)[2 * i] = s.channel[i].xc;
    (*z)[2 * i + 1] = s.channel[i].p;
  }
  for (int i = 0; i < 3; ++i) {
    (*z)[12 + 2 * i] = s.attitude_filter[i].q;
    (*z)[13 + 2 * i] = s.attitude_filter[i].q_dot;
  }
}
/// The PID state: velocity integrators, velocity filters, reference filters, rate
/// integrators, rate filters (3 each) at 0..14; 15..17 unused (zero).
template <typename T>
void Unflatten(const std::array<T, kMaxStates>& z, controller::PidState<T>* s) noexcept {
  for (int i = 0; i < 3; ++i) {
    s->vel_integral[i] = z[i];
    s->vel_filter[i] = z[3 + i];
    s->ref_vel_filter[i] = z[6 + i];
    s->rate_integral[i] = z[9 + i];
    s->rate_filter[i] = z[12 + i];
  }
}
template <typename T>
void Flatten(const controller::PidState<T>& s, std::array<T, kMaxStates>* z) noexcept {
  for (int i = 0; i < 3; ++i) {
    (*z)[i] = s.vel_integral[i];
    (*z)[3 + i] = s.vel_filter[i];
    (*z)[6 + i] = s.ref_vel_filter[i];
    (*z)[9 + i] = s.rate_integral[i];
    (*z)[12 + i] = s.rate_filter[i];
  }
  for (int i = 15; i < kMaxStates; ++i) (*z)[i] = T(0);
}

/// The step. Construction casts the parameters (host or start-up); operator() is the
/// sample: noexcept, no heap.
template <typename T>
class FlightStep {
 public:
  /// @pre the three configs of `p` passed their ValidateOrThrow (host side).
  explicit FlightStep(const FlightParams& p)
      : law_(p.law), allocate_(p.allocate != 0), blf_(p.controller), pid_(p.pid, p.controller),
        allocator_(p.allocation) {}

  /// The initial controller state (flat) for the first measurement, as the simulator starts.
  std::array<T, kMaxStates> InitialState(const controller::Measurement<T>& y,
                                         const controller::Reference<T>& ref) const noexcept {
    std::array<T, kMaxStates> z{};
    if (law_ == FlightLaw::kBlf) {
      Flatten(blf_.InitialState(y, ref), &z);
    } else {
      Flatten(pid_.InitialState(y, ref), &z);
    }
    return z;
  }

  StepOutput<T> operator()(const StepInput<T>& in) const noexcept {
    controller::Reference<T> ref{};
    ref.pos = in.pos;
    ref.pos_dot = in.pos_dot;
    ref.yaw = in.yaw;
    StepOutput<T> o{};
    if (law_ == FlightLaw::kBlf) {
      controller::ControllerState<T> s{};
      Unflatten(in.state, &s);
      controller::ControllerOutput<T> out = blf_.CalcOutput(in.y, ref, s);
      if (allocate_) {
        Allocate(in, out, &o);
        // Doc 01 s6: the observers take the input as applied (the thrust the allocation
        // achieved along -z_b and its moments), as sim/host_plant.cc's default feed.
        blf_.SetAppliedInput(in.y, {T(0), T(0), T(-o.achieved[0])},
                             {o.achieved[1], o.achieved[2], o.achieved[3]}, &out);
      }
      blf_.Advance(in.dt, out, &s);
      Flatten(s, &o.state);
      Collect(out, &o);
    } else {
      controller::PidState<T> s{};
      Unflatten(in.state, &s);
      controller::ControllerOutput<T> out = pid_.CalcOutput(in.y, ref, s);
      if (allocate_) Allocate(in, out, &o);
      pid_.Advance(in.dt, out, &s);
      Flatten(s, &o.state);
      Collect(out, &o);
    }
    return o;
  }

 private:
  void Allocate(const StepInput<T>& in, const controller::ControllerOutput<T>& out,
                StepOutput<T>* o) const noexcept {
    controller::AllocationInput<T> a;
    a.thrust_N = out.u1_N;
    a.moment_Nm = out.moment_Nm;
    a.collective_tilt_rad = in.collective_tilt_rad;
    a.airspeed_m_s = in.airspeed_m_s;
    const controller::AllocationOutput<T> r = allocator_.Allocate(a);
    o->rotor_speed_rad_s = r.rotor_speed_rad_s;
    o->tilt_rad = r.tilt_rad;
    o->elevon_rad = r.elevon_rad;
    o->achieved = r.achieved;
    o->allocation_status = r.status;
  }
  static void Collect(const controller::ControllerOutput<T>& out, StepOutput<T>* o) noexcept {
    o->u1_N = out.u1_N;
    o->moment_Nm = out.moment_Nm;
    o->attitude_cmd = out.attitude_cmd;
    for (int i = 0; i < 6; ++i) o->v[i] = out.channel[i].v;
    o->status = out.status;
  }

  FlightLaw law_;
  bool allocate_;
  controller::BlfController<T> blf_;
  controller::PidController<T> pid_;
  controller::ControlAllocator<T> allocator_;
};

}  // namespace tricert::firmware
