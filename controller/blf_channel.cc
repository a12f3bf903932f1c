#include "controller/blf_channel.h"
#include "controller/status.h"

#include <cmath>
#include <numbers>

#include "common/scalars.h"

namespace tricert::controller {

template <typename T>
BlfChannel<T>::BlfChannel(const ChannelConfig& c)
    : c_a_(Cast<T>(c.gains.c_a)),
      c_b_(Cast<T>(c.gains.c_b)),
      l_(Cast<T>(c.gains.l)),
      inv_tau_(Cast<T>(1.0 / c.gains.tau_s)),
      kb_(Cast<T>(c.kb)),
      a_(Cast<T>(c.a)),
      clamp_(Cast<T>(c.barrier_clamp_fraction * c.kb)),
      barrier_scale_(Cast<T>(std::numbers::pi / (2.0 * c.kb * c.kb))) {}

template <typename T>
ChannelState<T> BlfChannel<T>::InitialState(const ChannelInput<T>& in) const noexcept {
  ChannelState<T> s;
  s.xc = in.r_dot - c_a_ * (in.x1 - in.r);  // alpha(0)
  s.p = -l_ * in.x2;                        // dhat(0) = 0
  return s;
}

template <typename T>
ChannelOutput<T> BlfChannel<T>::CalcOutput(const ChannelInput<T>& in,
                                           const ChannelState<T>& state) const noexcept {
  using std::cos;
  const UndecidedScope<T> undecided;
  ChannelOutput<T> out;
  out.e1 = in.x1 - in.r;
  out.alpha = in.r_dot - c_a_ * out.e1;
  out.e2 = in.x2 - out.alpha;
  out.xc_dot = (out.alpha - state.xc) * inv_tau_;
  out.dhat = state.p + l_ * in.x2;

  bool clamped = false;
  const T e1b = Clamp(out.e1, T(-clamp_), clamp_, &clamped);
  if (clamped) {
    out.status |= kBarrierClamped;
    if (!IsLess(Abs(out.e1), kb_)) out.status |= kBarrierCrossed;
  }
  const T c = cos(barrier_scale_ * e1b * e1b);
  out.barrier = e1b / (c * c);
  out.v = -a_ * in.x2 - out.dhat + out.xc_dot - c_b_ * out.e2 - out.barrier;
  if (undecided.Raised()) out.status |= kUndecidedComparison;
  return out;
}

template <typename T>
ChannelState<T> BlfChannel<T>::CalcStateDerivative(const ChannelInput<T>& in,
                                                   const ChannelOutput<T>& out,
                                                   const T& v_applied) const noexcept {
  ChannelState<T> d;
  d.xc = out.xc_dot;
  d.p = -l_ * (a_ * in.x2 + v_applied + out.dhat);
  return d;
}

TRICERT_INSTANTIATE_ON_CONTROLLER_SCALARS(class BlfChannel)

}  // namespace tricert::controller
