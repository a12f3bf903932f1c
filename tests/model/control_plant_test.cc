// Tests of model/control_plant.h: the control-oriented plant of doc 01 s4 (NED, h = -z,
// Z-Y-X Euler angles), with every sign checked against an independent construction.

#include "model/control_plant.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include "common/rng.h"
#include "tests/common/compare.h"

namespace tricert::model {
namespace {

using ::tricert::testing::CompareNear;
using ::tricert::testing::Tolerance;
using Mat3 = std::array<std::array<double, 3>, 3>;
using Vec3 = std::array<double, 3>;

constexpr std::array<double, 6> kNoDisturbance{};

Mat3 Mul(const Mat3& a, const Mat3& b) {
  Mat3 c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) c[i][j] += a[i][k] * b[k][j];
  return c;
}
Vec3 Mul(const Mat3& a, const Vec3& v) {
  Vec3 r{};
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) r[i] += a[i][k] * v[k];
  return r;
}
/// Elementary rotations (body-to-world, right-handed, active).
Mat3 Rx(double a) { return {{{1, 0, 0}, {0, std::cos(a), -std::sin(a)}, {0, std::sin(a), std::cos(a)}}}; }
Mat3 Ry(double a) { return {{{std::cos(a), 0, std::sin(a)}, {0, 1, 0}, {-std::sin(a), 0, std::cos(a)}}}; }
Mat3 Rz(double a) { return {{{std::cos(a), -std::sin(a), 0}, {std::sin(a), std::cos(a), 0}, {0, 0, 1}}}; }

PlantState Level() { return PlantState{}; }

PlantState Derivative(const ControlPlant& plant, double t, const PlantState& x,
                      const PlantInput& u, const std::array<double, 6>& d = kNoDisturbance) {
  PlantState xdot;
  xdot.fill(std::nan(""));  // every entry must be written
  plant.CalcDerivative(t, x, u, d, &xdot);
  return xdot;
}

ControlPlant Cascade(const VehicleParams& p = {}) { return ControlPlant(p, {}, PlantKind::kCascade); }

TEST(ChannelNamesTest, OrderAndUnits) {
  // GIVEN the channel enum WHEN named THEN the order used in every array, CSV and JSON
  EXPECT_STREQ(ChannelName(kAltitude), "altitude");
  EXPECT_STREQ(ChannelName(kX), "x");
  EXPECT_STREQ(ChannelName(kY), "y");
  EXPECT_STREQ(ChannelName(kRoll), "roll");
  EXPECT_STREQ(ChannelName(kPitch), "pitch");
  EXPECT_STREQ(ChannelName(kYaw), "yaw");
  EXPECT_STREQ(ChannelName(6), "?");
  EXPECT_STREQ(ChannelUnit(kY), "m");
  EXPECT_STREQ(ChannelUnit(kRoll), "rad");
}

TEST(ControlPlantTest, HoverTrimHasZeroDerivatives) {
  // GIVEN level attitude at rest with u1 = m g and no moments
  const VehicleParams p;
  const ControlPlant plant = Cascade(p);
  PlantState x = Level();
  x[0] = 10.0;  // h: position does not enter the dynamics
  x[2] = -3.0;
  PlantInput u;
  u.u1_N = p.mass_kg * p.gravity_m_s2;
  // WHEN the derivative is taken
  const PlantState f = Derivative(plant, 0.0, x, u);
  // THEN every derivative is zero; h'' = (1/m) (m g) - g carries the rounding of m g, of
  // the quotient and of the subtraction: 3 roundings of g-sized numbers
  for (int i = 0; i < kPlantStateSize; ++i) {
    EXPECT_TRUE(CompareNear(f[i], 0.0, 0.0, Tolerance<double>::Rel(3) * p.gravity_m_s2))
        << "state " << i;
  }
}

TEST(ControlPlantTest, VelocitiesAreTheDerivativesOfPositions) {
  // GIVEN arbitrary rates WHEN the derivative is taken THEN x1' = x2 in every channel
  const ControlPlant plant = Cascade();
  PlantState x{};
  for (int i = 0; i < kPlantStateSize; ++i) x[i] = 0.1 * (i + 1);
  const PlantState f = Derivative(plant, 0.0, x, {});
  for (int c = 0; c < kNumChannels; ++c) EXPECT_EQ(f[2 * c], x[2 * c + 1]) << ChannelName(c);
}

TEST(ControlPlantTest, EachPositiveMomentGivesPositiveAngularAcceleration) {
  // GIVEN level hover and one positive body moment at a time
  const VehicleParams p;
  const ControlPlant plant = Cascade(p);
  for (int i = 0; i < 3; ++i) {
    PlantInput u;
    u.u1_N = p.mass_kg * p.gravity_m_s2;
    u.moment_Nm[i] = 2.0;
    // WHEN the derivative is taken
    const PlantState f = Derivative(plant, 0.0, Level(), u);
    // THEN only that axis accelerates, positively, by M / J (rotor-mode inertia at t = 0)
    for (int k = 0; k < 3; ++k) {
      const double acc = f[7 + 2 * k];
      if (k == i) {
        EXPECT_GT(acc, 0.0) << ChannelName(kRoll + i);
        EXPECT_TRUE(CompareNear(acc, 2.0 / p.inertia_rotor_mode_kg_m2[i], Tolerance<double>::Rel(2), 0.0));
      } else {
        EXPECT_EQ(acc, 0.0) << ChannelName(kRoll + k) << " under moment " << i;
      }
    }
  }
}

TEST(ControlPlantTest, RotationalDampingOpposesTheRate) {
  // GIVEN positive angular rates and no moment
  const VehicleParams p;
  const ControlPlant plant = Cascade(p);
  PlantState x = Level();
  x[7] = 1.0;
  x[9] = 2.0;
  x[11] = -3.0;
  // WHEN the derivative is taken THEN phi'' = a1 phi' with a1 = -G4/Jx (and so on)
  const PlantState f = Derivative(plant, 0.0, x, {});
  for (int i = 0; i < 3; ++i) {
    const double expected = -p.damping_rotational_Nms[i] * x[7 + 2 * i] / p.inertia_rotor_mode_kg_m2[i];
    EXPECT_TRUE(CompareNear(f[7 + 2 * i], expected, Tolerance<double>::Rel(3), 0.0)) << i;
    EXPECT_LT(f[7 + 2 * i] * x[7 + 2 * i], 0.0);
  }
}

TEST(ThrustDirectionTest, MatchesIndependentRotationMatrix) {
  // GIVEN 1000 random attitudes (seeded) in the full Euler range
  const CounterRng rng(2026, 1);
  for (std::uint64_t k = 0; k < 1000; ++k) {
    const double phi = std::numbers::pi * (2 * rng.Uniform(k, 0) - 1);
    const double theta = 0.5 * std::numbers::pi * (2 * rng.Uniform(k, 1) - 1);
    const double psi = std::numbers::pi * (2 * rng.Uniform(k, 2) - 1);
    // WHEN the thrust direction (-z_b in NED) is built by hand as R (0, 0, -1) with
    // R = Rz(psi) Ry(theta) Rx(phi), the Z-Y-X body-to-NED rotation of doc 01 s1
    const Vec3 n = Mul(Mul(Mul(Rz(psi), Ry(theta)), Rx(phi)), Vec3{0, 0, -1});
    double ux = 0, uy = 0;
    ThrustDirection(phi, theta, psi, &ux, &uy);
    // THEN (ux, uy, -cos(phi) cos(theta)) == R (0, 0, -1). Both sides are sums of at most
    // two products of three unit-bounded sines/cosines: within 8 roundings of 1
    const double tol = Tolerance<double>::Rel(8);
    EXPECT_TRUE(CompareNear(ux, n[0], 0.0, tol)) << "k=" << k;
    EXPECT_TRUE(CompareNear(uy, n[1], 0.0, tol)) << "k=" << k;
    EXPECT_TRUE(CompareNear(-std::cos(phi) * std::cos(theta), n[2], 0.0, tol)) << "k=" << k;
  }
}

TEST(ControlPlantTest, NoseUpPitchAcceleratesBackwardAndRightRollToTheRight) {
  // GIVEN hover thrust and heading north (psi = 0)
  const VehicleParams p;
  const ControlPlant plant = Cascade(p);
  PlantInput u;
  u.u1_N = p.mass_kg * p.gravity_m_s2;
  // WHEN the nose is up (theta > 0) THEN x'' < 0 (thrust tilts backward), y'' = 0
  PlantState x = Level();
  x[8] = 0.1;
  PlantState f = Derivative(plant, 0.0, x, u);
  EXPECT_LT(f[3], 0.0);
  EXPECT_TRUE(CompareNear(f[3], -p.gravity_m_s2 * std::sin(0.1), Tolerance<double>::Rel(4), 0.0));
  EXPECT_EQ(f[5], 0.0);
  // AND the vertical component drops: h'' = g (cos(theta) - 1) < 0
  EXPECT_LT(f[1], 0.0);
  // WHEN the right wing is down (phi > 0) THEN y'' > 0 (east), x'' = 0
  x = Level();
  x[6] = 0.1;
  f = Derivative(plant, 0.0, x, u);
  EXPECT_GT(f[5], 0.0);
  EXPECT_TRUE(CompareNear(f[5], p.gravity_m_s2 * std::sin(0.1), Tolerance<double>::Rel(4), 0.0));
  EXPECT_EQ(f[3], 0.0);
  // WHEN heading east (psi = pi/2) with the nose up THEN the vehicle accelerates west
  x = Level();
  x[8] = 0.1;
  x[10] = std::numbers::pi / 2;
  f = Derivative(plant, 0.0, x, u);
  EXPECT_LT(f[5], 0.0);
  EXPECT_TRUE(CompareNear(f[3], 0.0, 0.0, Tolerance<double>::Rel(4) * p.gravity_m_s2));
}

TEST(ControlPlantTest, TranslationalDragAndThrustEnterAsDocumented) {
  // GIVEN a tilted attitude, a velocity and a thrust
  const VehicleParams p;
  const ControlPlant plant = Cascade(p);
  PlantState x = Level();
  x[1] = 0.5;   // h'
  x[3] = -1.0;  // x'
  x[5] = 2.0;   // y'
  x[6] = 0.2;
  x[8] = -0.3;
  x[10] = 0.7;
  PlantInput u;
  u.u1_N = 100.0;
  // WHEN the derivative is taken
  const PlantState f = Derivative(plant, 0.0, x, u);
  // THEN h'' = -G3/m h' + cos(phi)cos(theta)/m u1 - g, x'' = -G1/m x' + u1/m ux, ...
  // (each a handful of roundings of terms up to ~11 m/s^2: 8 eps of 20 m/s^2)
  double ux = 0, uy = 0;
  ThrustDirection(0.2, -0.3, 0.7, &ux, &uy);
  const double m = p.mass_kg, tol = Tolerance<double>::Rel(8) * 20.0;
  const auto& g = p.drag_translational_kg_s;
  EXPECT_TRUE(CompareNear(f[1], -g[2] / m * 0.5 + std::cos(0.2) * std::cos(-0.3) / m * 100.0 - p.gravity_m_s2, 0.0, tol));
  EXPECT_TRUE(CompareNear(f[3], -g[0] / m * -1.0 + 100.0 / m * ux, 0.0, tol));
  EXPECT_TRUE(CompareNear(f[5], -g[1] / m * 2.0 + 100.0 / m * uy, 0.0, tol));
}

TEST(ControlPlantTest, InertiaFollowsTheTiltSchedule) {
  // GIVEN a tilt from 0 to pi/2 between t = 2 s and t = 10 s (doc 01 s7)
  const VehicleParams p;
  const TiltSchedule tilt{0.0, std::numbers::pi / 2, 2.0, 10.0};
  const ControlPlant plant(p, tilt, PlantKind::kCascade);
  const auto& jr = p.inertia_rotor_mode_kg_m2;
  const auto& jf = p.inertia_fixed_wing_kg_m2;
  // WHEN the inertia is asked before, at a quarter, in the middle of and after the span
  const auto j_before = plant.InertiaAt(1.0);
  const auto j_quarter = plant.InertiaAt(4.0);
  const auto j_mid = plant.InertiaAt(6.0);
  const auto j_after = plant.InertiaAt(11.0);
  // THEN rotor mode before, fixed-wing mode after, linear in between (few roundings)
  for (int i = 0; i < 3; ++i) {
    const double tol = Tolerance<double>::Rel(4);
    EXPECT_EQ(j_before[i], jr[i]);
    EXPECT_TRUE(CompareNear(j_quarter[i], 0.75 * jr[i] + 0.25 * jf[i], tol, 0.0)) << i;
    EXPECT_TRUE(CompareNear(j_mid[i], 0.5 * (jr[i] + jf[i]), tol, 0.0)) << i;
    EXPECT_TRUE(CompareNear(j_after[i], jf[i], tol, 0.0)) << i;
  }
  // AND the angular acceleration uses J(t): a unit roll moment at t = 6 gives 1 / J_mid
  PlantInput u;
  u.moment_Nm = {1.0, 0.0, 0.0};
  const PlantState f = Derivative(plant, 6.0, Level(), u);
  EXPECT_TRUE(CompareNear(f[7], 1.0 / j_mid[0], Tolerance<double>::Rel(2), 0.0));
  EXPECT_GT(std::abs(f[7] - 1.0 / jr[0]), 1e-3) << "the rotor-mode inertia was used";
}

TEST(ControlPlantTest, TimeVaryingInertiaAddsTheRateTerm) {
  // GIVEN the Case 1 tilt schedule (inertia rotor -> fixed-wing between 2 s and 10 s) and
  // unit body rates, no moment
  const VehicleParams p;
  const ControlPlant plant(p, {0.0, std::numbers::pi / 2, 2.0, 10.0}, PlantKind::kCascade);
  PlantState x = Level();
  x[7] = x[9] = x[11] = 1.0;
  // WHEN the derivative is taken mid-schedule
  const PlantState f = Derivative(plant, 6.0, x, {});
  // THEN each axis has w' = -(G + dJ/dt) w / J, dJ/dt = (J_fw - J_rotor) / 8 s
  const auto j = plant.InertiaAt(6.0);
  for (int i = 0; i < 3; ++i) {
    const double j_dot = (p.inertia_fixed_wing_kg_m2[i] - p.inertia_rotor_mode_kg_m2[i]) / 8.0;
    const double expected = -(p.damping_rotational_Nms[i] + j_dot) / j[i];
    EXPECT_TRUE(CompareNear(f[7 + 2 * i], expected, Tolerance<double>::Rel(8), 0.0)) << i;
  }
}

TEST(TiltScheduleTest, HoldsTheEndsAndInterpolates) {
  // GIVEN a schedule from 0.2 to 1.0 rad between 1 s and 3 s
  const TiltSchedule s{0.2, 1.0, 1.0, 3.0};
  // WHEN sampled THEN constant outside, linear inside
  EXPECT_EQ(s.TiltAt(0.0), 0.2);
  EXPECT_EQ(s.TiltAt(1.0), 0.2);
  EXPECT_TRUE(CompareNear(s.TiltAt(2.0), 0.6, Tolerance<double>::Rel(3), 0.0));
  EXPECT_EQ(s.TiltAt(3.0), 1.0);
  EXPECT_EQ(s.TiltAt(50.0), 1.0);
  // AND a zero-length schedule is a step at t_start
  const TiltSchedule step{0.0, 1.5, 2.0, 2.0};
  EXPECT_EQ(step.TiltAt(2.0), 0.0);
  EXPECT_EQ(step.TiltAt(2.0 + 1e-12), 1.5);
}

TEST(ControlPlantTest, PositionOnlyPlantUsesTheCommandedThrustDirection) {
  // GIVEN the position-only plant (Case 2) and a commanded (ux, uy), with an attitude
  // state that must be ignored
  const VehicleParams p;
  const ControlPlant plant(p, {}, PlantKind::kPositionOnly);
  PlantState x = Level();
  x[6] = 0.3;   // ignored
  x[7] = 1.0;   // ignored, and not integrated
  PlantInput u;
  u.u1_N = 95.0;
  u.ux = 0.3;
  u.uy = -0.4;
  u.moment_Nm = {5.0, 5.0, 5.0};  // ignored
  // WHEN the derivative is taken
  const PlantState f = Derivative(plant, 0.0, x, u);
  // THEN the vertical component is sqrt(1 - ux^2 - uy^2) = sqrt(0.75)
  const double m = p.mass_kg, tol = Tolerance<double>::Rel(6) * 20.0;
  EXPECT_TRUE(CompareNear(f[1], std::sqrt(0.75) / m * 95.0 - p.gravity_m_s2, 0.0, tol));
  EXPECT_TRUE(CompareNear(f[3], 95.0 / m * 0.3, 0.0, tol));
  EXPECT_TRUE(CompareNear(f[5], 95.0 / m * -0.4, 0.0, tol));
  // AND the attitude states are frozen
  for (int k = 6; k < kPlantStateSize; ++k) EXPECT_EQ(f[k], 0.0) << k;
  // AND a direction longer than 1 gives no vertical thrust instead of NaN
  u.ux = 0.9;
  u.uy = 0.9;
  const PlantState g = Derivative(plant, 0.0, x, u);
  EXPECT_TRUE(CompareNear(g[1], -p.gravity_m_s2, 0.0, 0.0));
}

TEST(ControlPlantTest, PositionOnlyAgreesWithCascadeForTheSameDirection) {
  // GIVEN an attitude and the thrust direction it implies
  const VehicleParams p;
  const double phi = 0.25, theta = -0.15, psi = 1.1;
  double ux = 0, uy = 0;
  ThrustDirection(phi, theta, psi, &ux, &uy);
  PlantState x = Level();
  x[6] = phi;
  x[8] = theta;
  x[10] = psi;
  PlantInput u;
  u.u1_N = 90.0;
  u.ux = ux;
  u.uy = uy;
  // WHEN both plants evaluate THEN the translational accelerations agree, because
  // ux^2 + uy^2 + (cos(phi) cos(theta))^2 = 1 (a few roundings of 10 m/s^2)
  const PlantState fc = Derivative(Cascade(p), 0.0, x, u);
  const PlantState fp = Derivative(ControlPlant(p, {}, PlantKind::kPositionOnly), 0.0, x, u);
  for (int k = 0; k < 6; ++k) {
    EXPECT_TRUE(CompareNear(fp[k], fc[k], 0.0, Tolerance<double>::Rel(8) * 10.0)) << k;
  }
}

TEST(ControlPlantTest, DisturbancesEnterAdditively) {
  // GIVEN a non-trivial state and input, and a disturbance vector d1..d6 (channel order)
  const ControlPlant plant = Cascade();
  PlantState x{};
  for (int i = 0; i < kPlantStateSize; ++i) x[i] = 0.05 * (i + 1) * (i % 2 ? -1 : 1);
  PlantInput u;
  u.u1_N = 80.0;
  u.moment_Nm = {1.0, -2.0, 0.5};
  const std::array<double, 6> d{0.5, -0.4, 0.3, 1.5, -2.5, 0.7};
  // WHEN the derivative is taken with and without it
  const PlantState f0 = Derivative(plant, 1.0, x, u);
  const PlantState f1 = Derivative(plant, 1.0, x, u, d);
  // THEN only the accelerations change, each by exactly its own d_i (one rounding of the
  // acceleration-sized sum)
  for (int c = 0; c < kNumChannels; ++c) {
    EXPECT_EQ(f1[2 * c], f0[2 * c]);
    EXPECT_TRUE(CompareNear(f1[2 * c + 1] - f0[2 * c + 1], d[c], 0.0,
                            Tolerance<double>::Rel(2) * (std::abs(f0[2 * c + 1]) + std::abs(d[c]))))
        << ChannelName(c);
  }
}

}  // namespace
}  // namespace tricert::model
