#pragma once
/// @file
/// The status-flag registry: every flag of every controller and of the allocation, in one
/// place (doc 00: status flags live in one registry header with a static_assert that none
/// overlap). A controller step returns a status word (NaN is never an error channel); the
/// bits of all channels are OR-ed into the controller's word. A mask with a meaning of its
/// own (which channels are released to another loop) is its own field
/// (ControllerOutput::released_mask), never bits borrowed from the status word.

#include <cstdint>
#include <initializer_list>

namespace tricert::controller {

/// Bits of the controller status word (ControllerOutput::status, ChannelOutput::status).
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
  /// PID baseline (controller/pid_controller.h). kThrustSaturated, kMomentSaturated,
  /// kAttitudeRefSaturated, kTiltGuard and kThrustFloor keep their meaning there.
  kPidVelocityLimited = 1u << 11,  ///< a velocity set-point was clamped to its limit
  kPidAccelLimited = 1u << 12,     ///< an acceleration command was clamped to its limit
  kPidRateLimited = 1u << 13,      ///< an angular-rate set-point was clamped to its limit
  kPidIntegratorHeld = 1u << 14,   ///< anti-windup held an integrator this instant
  /// Transition manager: the back-transition (the airspeed command back at 0 after a front
  /// transition; tilting back, braking, until the x channel is handed back).
  kBackTransition = 1u << 15,
};

/// Bits of the allocation's status word (AllocationOutput::status; a word of its own).
enum AllocationStatusBit : std::uint32_t {
  kAllocationOk = 0,
  kRotorAtMax = 1u << 0,             ///< a rotor is at w_max
  kRotorAtZero = 1u << 1,            ///< a rotor is at zero speed
  kTiltDiffAtLimit = 1u << 2,        ///< delta is at its limit (tilt_diff_max or the tilt range)
  kElevonAtLimit = 1u << 3,          ///< an elevon is at +-elevon_max
  kThrustReduced = 1u << 4,          ///< achieved thrust below the demand (shortfall > tol)
  kThrustRaised = 1u << 5,           ///< achieved thrust above the demand (shortfall < -tol)
  kYawReduced = 1u << 6,             ///< |Mz shortfall| > tol
  kRollPitchReduced = 1u << 7,       ///< |Mx| or |My shortfall| > tol
  kFixedWingGuard = 1u << 8,         ///< cos(a_c) < front_cos_guard: rotors at zero
  kCollectiveTiltClamped = 1u << 9,  ///< a_c was outside [tilt_min, tilt_max]
  kInputInvalid = 1u << 10,          ///< a non-finite input was replaced by 0
  /// A comparison could not be decided (interval scalars, common/scalars.h): a branch was
  /// guessed and the outputs are not an enclosure. Never set for double or float.
  kAllocationUndecided = 1u << 11,
  /// front_pair = kAlongCollective: a tilt or a rotor limit left the front pair a force
  /// across the collective direction (allocation.h, "The front pair's force").
  kFrontPairForceLeft = 1u << 12,
};

/// The allocation fell short of a demand (any shortfall bit).
inline constexpr std::uint32_t kAllocationShortfall =
    kThrustReduced | kThrustRaised | kYawReduced | kRollPitchReduced;

/// True when every flag is one bit and no two flags share a bit.
constexpr bool NoOverlap(std::initializer_list<std::uint32_t> flags) noexcept {
  std::uint32_t seen = 0;
  for (const std::uint32_t f : flags) {
    if (f == 0 || (f & (f - 1)) != 0 || (seen & f) != 0) return false;
    seen |= f;
  }
  return true;
}

static_assert(NoOverlap({kBarrierClamped, kBarrierCrossed, kAttitudeRefSaturated, kThrustSaturated,
                         kMomentSaturated, kTiltGuard, kThrustFloor, kUndecidedComparison, kTransitionP1,
                         kTransitionP2, kFixedWing, kPidVelocityLimited, kPidAccelLimited, kPidRateLimited,
                         kPidIntegratorHeld, kBackTransition}),
              "controller status flags overlap");
static_assert(NoOverlap({kRotorAtMax, kRotorAtZero, kTiltDiffAtLimit, kElevonAtLimit, kThrustReduced,
                         kThrustRaised, kYawReduced, kRollPitchReduced, kFixedWingGuard,
                         kCollectiveTiltClamped, kInputInvalid, kAllocationUndecided, kFrontPairForceLeft}),
              "allocation status flags overlap");

}  // namespace tricert::controller
