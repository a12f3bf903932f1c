#pragma once
/// @file
/// The horizontal path a transition flight follows (issue 11, the coordinated-turn leg): a
/// straight leg from the hover point on the initial course chi0, optionally a circular arc of
/// radius R turning by delta (delta > 0: to the right, the course increasing), then a
/// straight leg on chi0 + delta. The position channels of the transition controller work in
/// its path coordinates (controller/transition_controller.h): s, the distance along the path
/// of the closest point, and e, the signed cross-track distance (> 0 to the right of the
/// path), so that the x channel is along-track (released to the airspeed loop in cruise) and
/// the y channel cross-track through every leg, as a fixed-wing navigator's (PX4's NPFG,
/// L1) cross-track error is.
///
/// The law's centripetal feed-forward uses the curvature averaged over entry_length_m
/// (SmoothedCurvature): a step in bank at each tangent point asks the roll actuators for
/// what they do not have in wing-borne flight (the elevons' few N m).
///
/// Frames: NED horizontal, t = (cos chi, sin chi) the path's tangent, n = (-sin chi, cos chi)
/// its right normal; the signed curvature kappa = d chi / ds (+1/R on a right turn, 0 on a
/// straight leg). With p the position, c(s) the closest point and v the ground velocity:
///   e = (p - c) . n,  e' = v_n,   v_n' = a_n - kappa s' v_t,
///   s' = v_t / (1 - kappa e),      v_t' = a_t + kappa s' v_n,
/// exact for |e| < R (the closest point is unique on the arc's side); so a channel that
/// tracks e with a lateral acceleration a_n needs the centripetal feed-forward kappa s' v_t
/// (the coordinated turn: bank atan(V^2 kappa / g) in steady flight). On the along-track
/// channel x2 = v_t stands for s' = v_t / (1 - kappa e) (off by |e| / R, only on the arc).
///
/// Header-only and written once for every scalar T (doc 00): the branches that pick the
/// leg go through IsLess; noexcept and allocation-free.

#include <array>
#include <cmath>

#include "common/scalars.h"

namespace tricert::controller {

/// The path: origin (the hover point), initial course, and the turn (turn_angle = 0: one
/// straight leg). @pre radius > 0 when turn_angle != 0, |turn_angle| <= pi, turn_at >= 0.
template <typename T>
struct PathLeg {
  bool active{false};     ///< false: no path (the BLF and PID controllers, circle/hover flights)
  T north_m{0};           ///< origin, NED [m]
  T east_m{0};
  T course_rad{0};        ///< chi0 [rad]
  T turn_at_m{0};         ///< distance along the first leg where the arc starts [m]
  T radius_m{1};          ///< R [m]
  T turn_angle_rad{0};    ///< delta [rad], > 0 right
  /// The feed-forward's curvature is the path's averaged over this length centred on the
  /// closest point (SmoothedCurvature): it ramps in over entry_length_m across each tangent
  /// point instead of stepping, so the bank rolls in at a rate the roll actuators can give
  /// (a clothoid's curvature profile, on the circular path). 0: the step. [m], less than
  /// the arc's length.
  T entry_length_m{0};
};

/// Path coordinates of a position and the path's frame at its closest point.
template <typename T>
struct PathPoint {
  T s{0};          ///< along-track distance of the closest point from the origin [m]
  T e{0};          ///< cross-track distance, > 0 right of the path [m]
  T course{0};     ///< chi at the closest point [rad] (continuous: chi0 + the turn so far)
  T curvature{0};  ///< kappa = d chi / ds [1/m]
};

/// The closest point of the path to (north, east) and its frame.
template <typename T>
PathPoint<T> ClosestPathPoint(const PathLeg<T>& p, const T& north, const T& east) noexcept {
  using std::atan2;
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T dn = north - p.north_m, de = east - p.east_m;
  const T c0 = cos(p.course_rad), s0 = sin(p.course_rad);
  PathPoint<T> out{T(dn * c0 + de * s0), T(-dn * s0 + de * c0), p.course_rad, T(0)};
  // No turn, or still before the arc's start normal: the first leg.
  if (!IsLess(T(0), Abs(p.turn_angle_rad)) || !IsLess(p.turn_at_m, out.s)) return out;
  const T sigma = IsLess(T(0), p.turn_angle_rad) ? T(1) : T(-1);
  const T sweep = Abs(p.turn_angle_rad);
  // The arc's centre C = start + sigma R n0; the radius vector at the start u0 = -sigma n0.
  const T cn = p.north_m + p.turn_at_m * c0 - sigma * p.radius_m * s0;
  const T ce = p.east_m + p.turn_at_m * s0 + sigma * p.radius_m * c0;
  const T rn = north - cn, re = east - ce;
  const T u0n = sigma * s0, u0e = -sigma * c0;
  // The angle swept from u0 to r, in the turn's sense.
  const T phi = sigma * atan2(T(u0n * re - u0e * rn), T(u0n * rn + u0e * re));
  if (IsLess(phi, T(0))) return out;  // behind the start normal after all (|e| >= R)
  if (!IsLess(sweep, phi)) {
    const T dist = sqrt(rn * rn + re * re);
    return {T(p.turn_at_m + p.radius_m * phi), T(sigma * (p.radius_m - dist)), T(p.course_rad + sigma * phi),
            T(sigma / p.radius_m)};
  }
  // The second leg, from the arc's end on the final course.
  const T chi = p.course_rad + p.turn_angle_rad;
  const T c2 = cos(chi), s2 = sin(chi);
  const T en = cn - sigma * p.radius_m * (-s2), ee = ce - sigma * p.radius_m * c2;
  const T d2n = north - en, d2e = east - ee;
  return {T(p.turn_at_m + p.radius_m * sweep + d2n * c2 + d2e * s2), T(-d2n * s2 + d2e * c2), chi, T(0)};
}

/// The path's curvature averaged over [s - L/2, s + L/2], L = entry_length_m: (the arc's
/// length inside that window / L) kappa_arc; the curvature itself for L = 0. Continuous in s
/// for L > 0, piecewise linear: the turn's feed-forward ramps across each tangent point.
template <typename T>
T SmoothedCurvature(const PathLeg<T>& p, const T& s) noexcept {
  if (!IsLess(T(0), Abs(p.turn_angle_rad))) return T(0);
  const T kappa = IsLess(T(0), p.turn_angle_rad) ? T(T(1) / p.radius_m) : T(T(-1) / p.radius_m);
  const T start = p.turn_at_m, end = p.turn_at_m + p.radius_m * Abs(p.turn_angle_rad);
  if (!IsLess(T(0), p.entry_length_m)) return IsLess(s, start) || IsLess(end, s) ? T(0) : kappa;
  const T half = p.entry_length_m / T(2);
  const T overlap = Max(T(0), T(Min(T(s + half), end) - Max(T(s - half), start)));
  return kappa * overlap / p.entry_length_m;
}

/// The heading minus the course at which a vehicle in level flight along the course with
/// roll phi and pitch theta has no sideslip: the body y-axis is perpendicular to the velocity
/// when sin(phi) sin(theta) cos(psi - chi) + cos(phi) sin(chi - psi) = 0, i.e.
/// psi - chi = atan(tan(phi) sin(theta)) (into the turn for a nose-up bank; 0 wings level).
/// A turn coordinator's heading: with the nose on the course instead, the banked vehicle
/// slips by V sin(phi) sin(theta) and the side force cy_beta q S beta pushes it out.
template <typename T>
T CoordinatedHeadingOffset(const T& phi, const T& theta) noexcept {
  using std::atan;
  using std::sin;
  using std::tan;
  return atan(T(tan(phi) * sin(theta)));
}

/// The wind correction angle: the heading minus the course at which the air-relative
/// velocity of airspeed Va, plus the wind (north, east), tracks the course: -asin(w_n / Va)
/// with w_n the wind's component across the course (> 0 blowing to its right: crab left, into
/// it). |w_n / Va| is limited to 0.5 (30 deg); *limited says when it was.
template <typename T>
T WindCorrectionAngle(const T& chi, const T& wind_north, const T& wind_east, const T& airspeed,
                      bool* limited) noexcept {
  using std::asin;
  using std::cos;
  using std::sin;
  const T w_n = -wind_north * sin(chi) + wind_east * cos(chi);
  const T ratio = w_n / Max(airspeed, T(1));
  return -asin(Clamp(ratio, T(-0.5), T(0.5), limited));
}

/// Components of a horizontal NED vector (north, east) along the path's tangent and normal
/// at course chi, and back.
template <typename T>
std::array<T, 2> ToPathFrame(const T& chi, const T& north, const T& east) noexcept {
  using std::cos;
  using std::sin;
  const T c = cos(chi), s = sin(chi);
  return {T(north * c + east * s), T(-north * s + east * c)};
}
template <typename T>
std::array<T, 2> FromPathFrame(const T& chi, const T& along, const T& cross) noexcept {
  using std::cos;
  using std::sin;
  const T c = cos(chi), s = sin(chi);
  return {T(along * c - cross * s), T(along * s + cross * c)};
}

}  // namespace tricert::controller
