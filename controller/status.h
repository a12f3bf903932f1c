#pragma once
/// @file
/// Status bits of a controller step (doc 00: the step returns a status word; NaN is never
/// an error channel). Bits of all channels are OR-ed into the controller's word.

#include <cstdint>

namespace tricert::controller {

enum StatusBit : std::uint32_t {
  kStatusOk = 0,
  /// A measured |e1| exceeded the clamp fraction of kb: the barrier term used the clamped
  /// error (doc 01 s5).
  kBarrierClamped = 1u << 0,
  /// A measured |e1| reached or crossed kb (the law is undefined there; clamped as above).
  kBarrierCrossed = 1u << 1,
  /// The attitude reference demanded by the position loop exceeded the attitude limit.
  kAttitudeRefSaturated = 1u << 2,
  /// The total thrust command was clamped to [thrust_min, thrust_max].
  kThrustSaturated = 1u << 3,
  /// A body moment command was clamped to its limit.
  kMomentSaturated = 1u << 4,
  /// cos(phi) cos(theta) of the measured attitude was below its guard: u1 used the guard.
  kTiltGuard = 1u << 5,
  /// The thrust was below the floor that makes ux = m v_x / u1 meaningful: the floor was used.
  kThrustFloor = 1u << 6,
  /// A comparison of the step's scalar could not be decided (interval scalars: the
  /// intervals overlapped; common/scalars.h): the branch taken is a guess and the output is
  /// not an enclosure. Never set for double or float.
  kUndecidedComparison = 1u << 7,
  /// Transition manager (controller/transition_manager.h): the phase of the step. None of
  /// the three: hover (multicopter). P1: tilted to the transition tilt, accelerating;
  /// P2: airspeed passed the transition airspeed, tilting to fixed-wing; fixed-wing: the
  /// commanded tilt is within the fixed-wing tolerance of the fixed-wing tilt.
  kTransitionP1 = 1u << 8,
  kTransitionP2 = 1u << 9,
  kFixedWing = 1u << 10,
  /// Channel i (model::Channel order) is not in charge at this step: it was released to
  /// another loop (the x channel to the airspeed loop once the transition starts) and its
  /// barrier is not checked. Bit kChannelReleased << i.
  kChannelReleased = 1u << 16,
};

}  // namespace tricert::controller
