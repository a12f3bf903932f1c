#pragma once
/// @file
/// One barrier-Lyapunov backstepping channel (doc 01 s5; paper eqs. (6)-(21) with the signs
/// restored). The channel is x1' = x2, x2' = a x2 + v + d, where v is the channel's input
/// term (b u for attitude, (cos(phi)cos(theta)/m) u1 - g, (u1/m) ux, (u1/m) uy for position);
/// the six-channel controller solves v for the physical inputs.
/// The step is noexcept and allocation-free for every T in common/scalars.h.

#include <cstdint>

#include "controller/gains.h"

namespace tricert::controller {

/// Host-side configuration of one channel.
struct ChannelConfig {
  ChannelGains gains;
  double kb{1.0};                      ///< barrier on |e1| [m or rad], > 0
  double a{0.0};                       ///< model damping a of x2' = a x2 + v + d [1/s]
  double barrier_clamp_fraction{0.95}; ///< |e1| used in the barrier term <= this * kb, (0, 1)
};

/// The channel's own states: the first-order filter state xc and the observer state p.
template <typename T>
struct ChannelState {
  T xc{0};  ///< filter state, tau xc' = alpha - xc
  T p{0};   ///< observer state, dhat = p + l x2
};

/// What the channel sees at one instant.
template <typename T>
struct ChannelInput {
  T x1{0};     ///< measured x1 [m or rad]
  T x2{0};     ///< measured x2 [m/s or rad/s]
  T r{0};      ///< reference
  T r_dot{0};  ///< reference derivative
};

/// What the channel computes.
template <typename T>
struct ChannelOutput {
  T v{0};        ///< commanded input term v [m/s^2 or rad/s^2]
  T e1{0};       ///< x1 - r (measured)
  T e2{0};       ///< x2 - alpha
  T alpha{0};    ///< virtual control r' - c_a e1
  T xc_dot{0};   ///< filter output, the estimate of alpha'
  T dhat{0};     ///< disturbance estimate p + l x2
  T barrier{0};  ///< the barrier term e1b / cos(s)^2 with the clamped e1b
  std::uint32_t status{0};
};

template <typename T>
class BlfChannel {
 public:
  /// @pre ValidateOrThrow(config.gains, ...) passed and kb > 0 (host side).
  explicit BlfChannel(const ChannelConfig& config);

  /// The state that starts the filter at alpha(0) (xc' = 0) and the observer at dhat = 0.
  ChannelState<T> InitialState(const ChannelInput<T>& in) const noexcept;

  /// The control law, doc 01 s5:
  ///   e1 = x1 - r, alpha = r' - c_a e1, e2 = x2 - alpha, xc' = (alpha - xc)/tau,
  ///   s = pi e1b^2 / (2 kb^2), v = -a x2 - dhat + xc' - c_b e2 - e1b / cos(s)^2,
  /// where e1b is e1 clamped to +-clamp_fraction kb (status kBarrierClamped; also
  /// kBarrierCrossed when |e1| >= kb). Never NaN, inf or a sign flip for finite inputs.
  ChannelOutput<T> CalcOutput(const ChannelInput<T>& in,
                              const ChannelState<T>& state) const noexcept;

  /// The channel states' derivative, with the input as applied (doc 01 s5-6):
  ///   xc' = (alpha - xc)/tau,   p' = -l (a x2 + v_applied + dhat).
  ChannelState<T> CalcStateDerivative(const ChannelInput<T>& in, const ChannelOutput<T>& out,
                                      const T& v_applied) const noexcept;

  const T& kb() const { return kb_; }

 private:
  T c_a_, c_b_, l_, inv_tau_, kb_, a_, clamp_, barrier_scale_;
};

}  // namespace tricert::controller
