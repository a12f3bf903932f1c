// Tests of the path geometry of controller/path.h (issue 11, the coordinated-turn leg): the
// closest point on each leg, continuity across the tangent points, the path-frame kinematics
// e' = v_n and v_n' = a_n - kappa s' v_t checked by finite differences along a motion, the
// smoothed curvature, and the float instantiation against double.

#include "controller/path.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace tricert::controller {
namespace {

constexpr double kPi = std::numbers::pi;

PathLeg<double> RightTurn() {
  PathLeg<double> p;
  p.active = true;
  p.north_m = 10.0;
  p.east_m = -5.0;
  p.course_rad = 0.3;
  p.turn_at_m = 100.0;
  p.radius_m = 80.0;
  p.turn_angle_rad = kPi / 2;
  p.entry_length_m = 20.0;
  return p;
}

TEST(PathTest, StraightLegIsTheRotatedOffset) {
  PathLeg<double> p = RightTurn();
  p.turn_angle_rad = 0.0;
  // 30 m along chi0, 2 m to its right.
  const double n = p.north_m + 30 * std::cos(0.3) - 2 * std::sin(0.3);
  const double e = p.east_m + 30 * std::sin(0.3) + 2 * std::cos(0.3);
  const auto c = ClosestPathPoint(p, n, e);
  EXPECT_NEAR(c.s, 30.0, 1e-12);
  EXPECT_NEAR(c.e, 2.0, 1e-12);
  EXPECT_EQ(c.course, 0.3);
  EXPECT_EQ(c.curvature, 0.0);
}

TEST(PathTest, NorthCourseFromOriginIsExactlyNed) {
  // The shipped transitions before the turn: s = x and e = y bit for bit (no rounding).
  PathLeg<double> p;
  p.active = true;
  const auto c = ClosestPathPoint(p, 123.456789, -0.0123456789);
  EXPECT_EQ(c.s, 123.456789);
  EXPECT_EQ(c.e, -0.0123456789);
  const auto v = ToPathFrame(0.0, 17.5, 0.25);
  EXPECT_EQ(v[0], 17.5);
  EXPECT_EQ(v[1], 0.25);
}

TEST(PathTest, PointsOnTheArcAndTheFinalLeg) {
  const PathLeg<double> p = RightTurn();
  // The arc's centre: the tangent point plus R along the right normal.
  const double c0 = std::cos(0.3), s0 = std::sin(0.3);
  const double cn = p.north_m + 100 * c0 - 80 * s0, ce = p.east_m + 100 * s0 + 80 * c0;
  for (double frac : {0.1, 0.5, 0.9}) {
    const double chi = 0.3 + frac * kPi / 2;
    for (double off : {-3.0, 0.0, 4.0}) {  // off > 0: right of the path (toward the centre)
      const double r = 80.0 - off;
      const double n = cn + r * std::sin(chi), e = ce - r * std::cos(chi);
      const auto c = ClosestPathPoint(p, n, e);
      EXPECT_NEAR(c.s, 100.0 + 80.0 * frac * kPi / 2, 1e-9) << frac << " " << off;
      EXPECT_NEAR(c.e, off, 1e-9);
      EXPECT_NEAR(c.course, chi, 1e-12);
      EXPECT_DOUBLE_EQ(c.curvature, 1.0 / 80.0);
    }
  }
  // The final leg: 25 m past the arc's end on chi0 + 90 deg, 1 m left of it.
  const double chi = 0.3 + kPi / 2;
  const double en = cn + 80 * std::sin(chi), ee = ce - 80 * std::cos(chi);
  const auto c = ClosestPathPoint(p, en + 25 * std::cos(chi) + std::sin(chi), ee + 25 * std::sin(chi) - std::cos(chi));
  EXPECT_NEAR(c.s, 100.0 + 40.0 * kPi + 25.0, 1e-9);
  EXPECT_NEAR(c.e, -1.0, 1e-9);
  EXPECT_NEAR(c.course, chi, 1e-15);
  EXPECT_EQ(c.curvature, 0.0);
}

TEST(PathTest, LeftTurnMirrorsTheRightOne) {
  PathLeg<double> r = RightTurn(), l = RightTurn();
  r.course_rad = l.course_rad = 0.0;
  r.north_m = r.east_m = l.north_m = l.east_m = 0.0;
  l.turn_angle_rad = -r.turn_angle_rad;
  for (double n : {50.0, 120.0, 160.0, 200.0}) {
    for (double e : {-90.0, -30.0, 2.0, 40.0, 95.0}) {
      const auto a = ClosestPathPoint(r, n, e), b = ClosestPathPoint(l, n, -e);
      EXPECT_NEAR(a.s, b.s, 1e-9) << n << " " << e;
      EXPECT_NEAR(a.e, -b.e, 1e-9);
      EXPECT_NEAR(a.course, -b.course, 1e-12);
      EXPECT_NEAR(a.curvature, -b.curvature, 1e-15);
    }
  }
}

/// A motion that crosses both tangent points at a few metres off the path: e' = v_n and
/// v_n' = a_n - kappa s' v_t (and v_t' = a_t + kappa s' v_n) by central differences.
TEST(PathTest, FrameKinematicsMatchFiniteDifferences) {
  const PathLeg<double> p = RightTurn();
  const auto pos = [](double t) {  // a smooth curve through the turn region, NED [m]
    return std::array<double, 2>{10 + 19 * t - 0.35 * t * t, -5 + 6 * t + 0.9 * t * t};
  };
  const double h = 1e-4;
  int on_arc = 0, checked = 0;
  for (double t = 0.5; t < 12.0; t += 0.137) {
    const auto x = pos(t), xp = pos(t + h), xm = pos(t - h);
    const std::array<double, 2> v{(xp[0] - xm[0]) / (2 * h), (xp[1] - xm[1]) / (2 * h)};
    const std::array<double, 2> a{(xp[0] - 2 * x[0] + xm[0]) / (h * h), (xp[1] - 2 * x[1] + xm[1]) / (h * h)};
    const auto c = ClosestPathPoint(p, x[0], x[1]);
    const auto cp = ClosestPathPoint(p, xp[0], xp[1]), cm = ClosestPathPoint(p, xm[0], xm[1]);
    if (cp.curvature != cm.curvature || std::abs(c.e) >= p.radius_m / 2) continue;  // a tangent point inside the stencil
    const auto vf = ToPathFrame(c.course, v[0], v[1]);
    const auto af = ToPathFrame(c.course, a[0], a[1]);
    EXPECT_NEAR((cp.e - cm.e) / (2 * h), vf[1], 1e-5) << t;
    const double s_dot = vf[0] / (1 - c.curvature * c.e);
    EXPECT_NEAR((cp.s - cm.s) / (2 * h), s_dot, 1e-5) << t;
    // v_n and v_t at t +- h in their own frames, differenced.
    const auto vp = ToPathFrame(cp.course, (pos(t + 2 * h)[0] - x[0]) / (2 * h), (pos(t + 2 * h)[1] - x[1]) / (2 * h));
    const auto vm = ToPathFrame(cm.course, (x[0] - pos(t - 2 * h)[0]) / (2 * h), (x[1] - pos(t - 2 * h)[1]) / (2 * h));
    EXPECT_NEAR((vp[1] - vm[1]) / (2 * h), af[1] - c.curvature * s_dot * vf[0], 2e-3) << t;
    EXPECT_NEAR((vp[0] - vm[0]) / (2 * h), af[0] + c.curvature * s_dot * vf[1], 2e-3) << t;
    on_arc += c.curvature != 0.0;
    ++checked;
  }
  EXPECT_GT(on_arc, 5);
  EXPECT_GT(checked - on_arc, 5);
}

TEST(PathTest, ContinuousAcrossTangentPoints) {
  const PathLeg<double> p = RightTurn();
  const double c0 = std::cos(0.3), s0 = std::sin(0.3);
  for (double off : {-2.0, 0.5, 3.0}) {
    const double n = p.north_m + 100 * c0 - off * s0, e = p.east_m + 100 * s0 + off * c0;
    const auto before = ClosestPathPoint(p, n - 1e-9 * c0, e - 1e-9 * s0);
    const auto after = ClosestPathPoint(p, n + 1e-9 * c0, e + 1e-9 * s0);
    EXPECT_NEAR(before.s, after.s, 1e-8);
    EXPECT_NEAR(before.e, after.e, 1e-8);
    EXPECT_NEAR(before.course, after.course, 1e-9);
    EXPECT_EQ(before.curvature, 0.0);
    EXPECT_DOUBLE_EQ(after.curvature, 1.0 / 80.0);
  }
}

TEST(PathTest, SmoothedCurvatureRampsAcrossEachTangentPoint) {
  const PathLeg<double> p = RightTurn();
  const double k = 1.0 / 80.0, end = 100.0 + 40.0 * kPi;
  EXPECT_EQ(SmoothedCurvature(p, 89.9), 0.0);
  EXPECT_NEAR(SmoothedCurvature(p, 95.0), 0.25 * k, 1e-15);
  EXPECT_NEAR(SmoothedCurvature(p, 100.0), 0.5 * k, 1e-15);
  EXPECT_NEAR(SmoothedCurvature(p, 110.0), k, 1e-15);
  EXPECT_NEAR(SmoothedCurvature(p, end), 0.5 * k, 1e-15);
  EXPECT_EQ(SmoothedCurvature(p, end + 10.0), 0.0);
  PathLeg<double> step = p;
  step.entry_length_m = 0.0;
  EXPECT_EQ(SmoothedCurvature(step, 99.0), 0.0);
  EXPECT_EQ(SmoothedCurvature(step, 101.0), k);
  step.turn_angle_rad = -step.turn_angle_rad;
  EXPECT_EQ(SmoothedCurvature(step, 101.0), -k);
}

TEST(PathTest, CoordinatedHeadingHasNoSideslip) {
  // Level flight along the course chi at roll phi, pitch theta, heading chi + the offset:
  // the body y-axis (BodyToNed's second column) is perpendicular to the velocity.
  for (double phi : {-0.4, -0.1, 0.0, 0.2, 0.35}) {
    for (double theta : {-0.1, 0.05, 0.14, 0.3}) {
      const double chi = 0.7, psi = chi + CoordinatedHeadingOffset(phi, theta);
      const double cf = std::cos(phi), sf = std::sin(phi), st = std::sin(theta);
      const double cp = std::cos(psi), sp = std::sin(psi);
      const double y_n = sf * st * cp - cf * sp, y_e = sf * st * sp + cf * cp;
      EXPECT_NEAR(y_n * std::cos(chi) + y_e * std::sin(chi), 0.0, 1e-15) << phi << " " << theta;
      // and with the nose on the course it slips by sin(phi) sin(theta)
      const double y_n0 = sf * st * std::cos(chi) - cf * std::sin(chi), y_e0 = sf * st * std::sin(chi) + cf * std::cos(chi);
      EXPECT_NEAR(y_n0 * std::cos(chi) + y_e0 * std::sin(chi), sf * st, 1e-15);
    }
  }
  EXPECT_GT(CoordinatedHeadingOffset(0.2, 0.14), 0.0);  // into a right turn, nose up
}

TEST(PathTest, WindCorrectionAngleTracksTheCourseThroughTheAir) {
  // The air velocity at the crabbed heading plus the wind points along the course.
  for (double chi : {0.0, 0.7, -2.0}) {
    for (const auto& w : {std::array<double, 2>{0.0, 3.0}, std::array<double, 2>{-2.0, 1.0}, std::array<double, 2>{4.0, -4.0}}) {
      bool limited = false;  // set (never cleared) when the ratio is limited
      const double psi = chi + WindCorrectionAngle(chi, w[0], w[1], 18.0, &limited);
      EXPECT_FALSE(limited);
      const double gn = 18.0 * std::cos(psi) + w[0], ge = 18.0 * std::sin(psi) + w[1];
      EXPECT_NEAR(-gn * std::sin(chi) + ge * std::cos(chi), 0.0, 1e-12) << chi;  // no cross-track speed
    }
  }
  // A wind from the west on a north course: crab left, into it.
  bool limited = false;
  EXPECT_LT(WindCorrectionAngle(0.0, 0.0, 3.0, 18.0, &limited), 0.0);
  // A crosswind above half the airspeed: limited to 30 deg, and said so.
  EXPECT_NEAR(WindCorrectionAngle(0.0, 0.0, 12.0, 18.0, &limited), -std::asin(0.5), 1e-15);
  EXPECT_TRUE(limited);
}

TEST(PathTest, FloatAgreesWithDoubleToItsPrecision) {
  const PathLeg<double> d = RightTurn();
  PathLeg<float> f;
  f.active = true;
  f.north_m = static_cast<float>(d.north_m);
  f.east_m = static_cast<float>(d.east_m);
  f.course_rad = static_cast<float>(d.course_rad);
  f.turn_at_m = static_cast<float>(d.turn_at_m);
  f.radius_m = static_cast<float>(d.radius_m);
  f.turn_angle_rad = static_cast<float>(d.turn_angle_rad);
  f.entry_length_m = static_cast<float>(d.entry_length_m);
  // Positions up to ~300 m: float's spacing there is 3e-5 m; a few dozen ulps of the
  // coordinates (the arc's centre and radius are formed from them).
  const double tol = 300.0 * 64 * 6e-8;
  for (double n = -20; n < 260; n += 23.7) {
    for (double e = -30; e < 200; e += 19.3) {
      const auto a = ClosestPathPoint(d, n, e);
      if (std::abs(a.e) > 0.5 * d.radius_m) continue;
      const auto b = ClosestPathPoint(f, static_cast<float>(n), static_cast<float>(e));
      if (a.curvature != static_cast<double>(b.curvature)) continue;  // on a boundary within float rounding
      EXPECT_NEAR(b.s, a.s, tol) << n << " " << e;
      EXPECT_NEAR(b.e, a.e, tol);
      EXPECT_NEAR(b.course, a.course, 64 * 6e-8);
    }
  }
}

}  // namespace
}  // namespace tricert::controller
