// Tests of model/aerodynamics.h: Beard & McLain (2012) ch. 4 aerodynamics with the
// post-stall blend, finite and smooth from hover (Va = 0) to cruise, with the signs of
// doc 01 s1 (FRD body axes, elevons positive trailing edge down).

#include "model/aerodynamics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "common/rng.h"
#include "model/vehicle_params.h"
#include "tests/common/compare.h"

namespace tricert::model {
namespace {

using ::tricert::testing::CompareNear;
using ::tricert::testing::Tolerance;

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

AeroOutput Aero(const Vec3& air, const Vec3& omega = {}, double el = 0.0, double er = 0.0) {
  const VehicleParams p;
  return CalcAerodynamics(p.aero, p.AeroRef(), air, omega, el, er);
}

/// Airspeed vector of magnitude va at angle of attack alpha and sideslip beta (B&M eq. 2.7).
Vec3 Air(double va, double alpha, double beta = 0.0) {
  return {va * std::cos(alpha) * std::cos(beta), va * std::sin(beta),
          va * std::sin(alpha) * std::cos(beta)};
}

TEST(AerodynamicsTest, ZeroAirspeedGivesZeroForceAndMoment) {
  // GIVEN no airspeed, but body rates and deflected elevons (hover in still air)
  // WHEN the aerodynamics are evaluated
  const AeroOutput a = Aero({0, 0, 0}, {1.0, -2.0, 0.5}, 0.3, -0.2);
  // THEN force and moment are exactly zero (the rate terms carry Va, nothing divides by it)
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(a.force_body_N[i], 0.0) << i;
    EXPECT_EQ(a.moment_body_Nm[i], 0.0) << i;
  }
  EXPECT_EQ(a.airspeed_m_s, 0.0);
  EXPECT_EQ(a.alpha_rad, 0.0);
  EXPECT_EQ(a.beta_rad, 0.0);
}

TEST(AerodynamicsTest, ForceIsAirspeedSquaredTimesAFunctionOfDirection) {
  // GIVEN 200 seeded airspeed directions over the whole sphere (forward, backward, up, down)
  const CounterRng rng(2026, 31);
  const Vec3 omega{0.7, -0.4, 0.3};
  for (std::uint64_t k = 0; k < 200; ++k) {
    const double z = 2 * rng.Uniform(k, 0) - 1, az = 2 * kPi * rng.Uniform(k, 1);
    const Vec3 dir{std::sqrt(1 - z * z) * std::cos(az), std::sqrt(1 - z * z) * std::sin(az), z};
    const AeroOutput unit_still = Aero(dir);
    const AeroOutput unit_rot = Aero(dir, omega);
    // WHEN the same direction is scaled to Va = h, down to 1e-9 m/s
    for (double h : {1e-1, 1e-3, 1e-6, 1e-9}) {
      const AeroOutput a = Aero({h * dir[0], h * dir[1], h * dir[2]}, omega);
      // THEN F(h) = h^2 F_still(1) + h (F_rot(1) - F_still(1)): the static part is O(Va^2),
      // the rate damping O(Va), so force and moment go to zero continuously as Va -> 0
      for (int i = 0; i < 3; ++i) {
        const double f = h * h * unit_still.force_body_N[i] +
                         h * (unit_rot.force_body_N[i] - unit_still.force_body_N[i]);
        const double m = h * h * unit_still.moment_body_Nm[i] +
                         h * (unit_rot.moment_body_Nm[i] - unit_still.moment_body_Nm[i]);
        // a few roundings of terms up to ~100 N x h
        EXPECT_TRUE(CompareNear(a.force_body_N[i], f, 0.0, Tolerance<double>::Rel(64) * 100 * h)) << k << " h=" << h;
        EXPECT_TRUE(CompareNear(a.moment_body_Nm[i], m, 0.0, Tolerance<double>::Rel(64) * 100 * h)) << k << " h=" << h;
      }
    }
  }
}

TEST(AerodynamicsTest, LiftAndDragAtACruisePointMatchAHandComputation) {
  // GIVEN 18 m/s at alpha = 5 deg, no sideslip, no rates, elevons neutral
  const VehicleParams p;
  const double alpha = 5 * kDeg;
  const AeroOutput a = Aero(Air(18.0, alpha));
  // WHEN lift and drag are taken back out of the body force (stability axes, B&M eq. 4.19)
  const double fx = a.force_body_N[0], fz = a.force_body_N[2];
  const double lift = fx * std::sin(alpha) - fz * std::cos(alpha);
  const double drag = -fx * std::cos(alpha) - fz * std::sin(alpha);
  // THEN, by hand: qbar S = 0.5 x 1.225 x 18^2 x (2.6 x 0.221) = 114.03 N;
  // C_L = 0.28 + 3.45 x 0.0872665 = 0.58107; L = 66.26 N (sigma(5 deg) = 4.6e-9: attached).
  // C_D = 0.0437 + 0.58107^2 / (pi 0.9 x 11.765) = 0.0437 + 0.010151 = 0.053851;
  // D = 6.1406 N.
  EXPECT_TRUE(CompareNear(lift, 66.26, 0.0, 0.01));
  EXPECT_TRUE(CompareNear(drag, 6.1406, 0.0, 0.001));
  const double qs = 0.5 * p.air_density_kg_m3 * 18.0 * 18.0 * p.WingArea();
  const double cl = p.aero.cl0 + p.aero.cl_alpha * alpha;
  const double cd = p.aero.cd_p + cl * cl / (kPi * p.aero.oswald_e * p.AeroRef().AspectRatio());
  // (the blend's 4.6e-9 share of the flat-plate value is the only difference: 1e-8 rel)
  EXPECT_TRUE(CompareNear(lift, qs * cl, 1e-8, 0.0));
  EXPECT_TRUE(CompareNear(drag, qs * cd, 1e-8, 0.0));
  // AND lift points up (-z body), the side force and the lateral moments are zero
  EXPECT_LT(fz, 0.0);
  EXPECT_EQ(a.force_body_N[1], 0.0);
  EXPECT_EQ(a.moment_body_Nm[0], 0.0);
  EXPECT_EQ(a.moment_body_Nm[2], 0.0);
  EXPECT_TRUE(CompareNear(a.alpha_rad, alpha, Tolerance<double>::Rel(4), 0.0));
  // AND the pitching moment is qbar S c (cm0 + cm_alpha alpha) (nose down above trim)
  EXPECT_TRUE(CompareNear(a.moment_body_Nm[1],
                          qs * p.mean_chord_m * (p.aero.cm0 + p.aero.cm_alpha * alpha), 1e-8, 0.0));
}

TEST(AerodynamicsTest, StallBlendEqualsBeardMcLainEq410) {
  // GIVEN B&M eq. 4.10 written out directly (safe from overflow for |alpha| < 1.5 rad)
  const AeroCoefficients c;
  for (double alpha = -1.5; alpha <= 1.5; alpha += 0.01) {
    const double a = std::exp(-c.blend_m_1_rad * (alpha - c.alpha0_rad));
    const double b = std::exp(c.blend_m_1_rad * (alpha + c.alpha0_rad));
    const double sigma = (1 + a + b) / ((1 + a) * (1 + b));
    // WHEN the implementation's overflow-free form is evaluated THEN they agree
    EXPECT_TRUE(CompareNear(StallBlend(c, alpha), sigma, 0.0, Tolerance<double>::Rel(16))) << alpha;
  }
}

TEST(AerodynamicsTest, CoefficientsAreBoundedAndContinuousForEveryAngleOfAttack) {
  // GIVEN alpha sampled over [-pi, pi] on a fine grid
  const VehicleParams p;
  const AeroCoefficients& c = p.aero;
  const double ar = p.AeroRef().AspectRatio();
  constexpr int kN = 200000;
  const double h = 2 * kPi / kN;
  double prev_cl = LiftCoefficient(c, -kPi), prev_cd = DragCoefficient(c, -kPi, ar);
  double prev_cm = PitchCoefficient(c, -kPi);
  double max_jump = 0.0;
  for (int k = 0; k <= kN; ++k) {
    const double alpha = -kPi + k * h;
    const double sigma = StallBlend(c, alpha);
    const double cl = LiftCoefficient(c, alpha), cd = DragCoefficient(c, alpha, ar);
    const double cm = PitchCoefficient(c, alpha);
    // THEN the blend is in [0, 1], every coefficient finite and bounded, drag positive
    ASSERT_TRUE(std::isfinite(cl) && std::isfinite(cd) && std::isfinite(cm)) << alpha;
    ASSERT_GE(sigma, 0.0);
    ASSERT_LE(sigma, 1.0);
    ASSERT_LE(std::abs(cl), 2.0) << alpha;
    ASSERT_GT(cd, 0.0) << alpha;
    ASSERT_LE(cd, 2.1) << alpha;
    ASSERT_LE(std::abs(cm), 1.0) << alpha;
    // AND no jumps: the steepest slope is the blend's, about M/4 x |C_attached - C_plate|
    // < 50 per rad, so neighbours differ by less than 50 h
    max_jump = std::max({max_jump, std::abs(cl - prev_cl), std::abs(cd - prev_cd), std::abs(cm - prev_cm)});
    prev_cl = cl;
    prev_cd = cd;
    prev_cm = cm;
  }
  EXPECT_LT(max_jump, 50 * h);
  // AND the ends meet (flying backwards, alpha = +-pi, is one attitude)
  EXPECT_TRUE(CompareNear(LiftCoefficient(c, kPi), LiftCoefficient(c, -kPi), 0.0, 1e-12));
  EXPECT_TRUE(CompareNear(DragCoefficient(c, kPi, ar), DragCoefficient(c, -kPi, ar), 0.0, 1e-12));
  EXPECT_TRUE(CompareNear(PitchCoefficient(c, kPi), PitchCoefficient(c, -kPi), 0.0, 1e-12));
  // AND at 90 deg (transition: the wing broadside to the flow) the flat plate remains:
  // no lift, drag cd_p + 2
  EXPECT_TRUE(CompareNear(LiftCoefficient(c, kPi / 2), 0.0, 0.0, 1e-12));
  EXPECT_TRUE(CompareNear(DragCoefficient(c, kPi / 2, ar), c.cd_p + 2.0, 1e-12, 0.0));
}

TEST(AerodynamicsTest, StallAngleIsTheMaximumOfLift) {
  // GIVEN the default coefficients WHEN the stall angle is searched
  const AeroCoefficients c;
  const double a_stall = StallAngle(c);
  // THEN it lies just below alpha0 (23.6 deg for M = 50, alpha0 = 27 deg) and C_L is maximal
  EXPECT_GT(a_stall, 20 * kDeg);
  EXPECT_LT(a_stall, c.alpha0_rad);
  for (double d : {-1e-3, 1e-3, -0.1, 0.1, 0.5}) {
    EXPECT_LT(LiftCoefficient(c, a_stall + d), LiftCoefficient(c, a_stall)) << d;
  }
  EXPECT_GT(LiftCoefficient(c, a_stall), 1.6);
}

TEST(AerodynamicsTest, ElevatorAndAileronSigns) {
  // GIVEN 18 m/s at alpha = 4 deg
  const VehicleParams p;
  const Vec3 air = Air(18.0, 4 * kDeg);
  const AeroOutput neutral = Aero(air);
  // WHEN both elevons go trailing edge down (delta_e = +5 deg)
  const double d = 5 * kDeg;
  const AeroOutput elev = Aero(air, {}, d, d);
  // THEN the nose pitches down by qbar S c cm_delta_e delta_e and lift increases (cl_de > 0);
  // roll and yaw do not change
  const double qs = 0.5 * p.air_density_kg_m3 * 18.0 * 18.0 * p.WingArea();
  EXPECT_LT(elev.moment_body_Nm[1] - neutral.moment_body_Nm[1], 0.0);
  EXPECT_TRUE(CompareNear(elev.moment_body_Nm[1] - neutral.moment_body_Nm[1],
                          qs * p.mean_chord_m * p.aero.cm_delta_e * d, 1e-12, 1e-12));
  EXPECT_LT(elev.force_body_N[2], neutral.force_body_N[2]);
  EXPECT_EQ(elev.moment_body_Nm[0], 0.0);
  EXPECT_EQ(elev.moment_body_Nm[2], 0.0);
  // WHEN the left elevon goes down and the right up (delta_a = +5 deg)
  const AeroOutput ail = Aero(air, {}, d, -d);
  // THEN the right wing goes down (positive roll moment qbar S b c_ell_delta_a delta_a), the
  // yaw moment is qbar S b cn_delta_a delta_a, and pitch and lift are unchanged
  EXPECT_GT(ail.moment_body_Nm[0], 0.0);
  EXPECT_TRUE(CompareNear(ail.moment_body_Nm[0], qs * p.wing_span_m * p.aero.c_ell_delta_a * d, 1e-12, 0.0));
  EXPECT_TRUE(CompareNear(ail.moment_body_Nm[2], qs * p.wing_span_m * p.aero.cn_delta_a * d, 1e-12, 0.0));
  EXPECT_EQ(ail.moment_body_Nm[1], neutral.moment_body_Nm[1]);
  EXPECT_EQ(ail.force_body_N[2], neutral.force_body_N[2]);
}

TEST(AerodynamicsTest, RatesAreDampedAndSideslipIsStable) {
  // GIVEN 20 m/s straight ahead
  const Vec3 air = Air(20.0, 0.0);
  const AeroOutput still = Aero(air);
  // WHEN the vehicle rolls, pitches or yaws at +1 rad/s THEN the moment on that axis opposes
  // it (c_ell_p, cm_q, cn_r < 0)
  for (int i = 0; i < 3; ++i) {
    Vec3 omega{};
    omega[i] = 1.0;
    const AeroOutput a = Aero(air, omega);
    EXPECT_LT(a.moment_body_Nm[i] - still.moment_body_Nm[i], 0.0) << "axis " << i;
  }
  // WHEN the air comes from the right (v_r > 0, beta > 0)
  const AeroOutput side = Aero(Air(20.0, 0.0, 5 * kDeg));
  // THEN the side force pushes left, the nose turns into the wind (cn_beta > 0) and the
  // dihedral effect rolls away from it (c_ell_beta < 0)
  EXPECT_TRUE(CompareNear(side.beta_rad, 5 * kDeg, Tolerance<double>::Rel(8), 0.0));
  EXPECT_LT(side.force_body_N[1], 0.0);
  EXPECT_GT(side.moment_body_Nm[2], 0.0);
  EXPECT_LT(side.moment_body_Nm[0], 0.0);
}

TEST(AerodynamicsTest, DefaultsDifferFromTableE2OnlyWhereDocumented) {
  // GIVEN the defaults and Table E.2 as printed
  const AeroCoefficients d, e2 = AeroCoefficients::BeardMcLainAerosonde();
  // THEN only cm0 (trim, see the header) and the sign of cl_delta_e differ
  EXPECT_EQ(e2.cm0, -0.02338);
  EXPECT_EQ(e2.cl_delta_e, -0.36);
  EXPECT_EQ(d.cl_delta_e, 0.36);
  EXPECT_EQ(d.cm0, 0.0375);
  AeroCoefficients same = d;
  same.cm0 = e2.cm0;
  same.cl_delta_e = e2.cl_delta_e;
  EXPECT_EQ(same.cm_alpha, e2.cm_alpha);
  EXPECT_EQ(same.cm_delta_e, e2.cm_delta_e);
  EXPECT_EQ(same.c_ell_delta_a, e2.c_ell_delta_a);
  EXPECT_EQ(same.cn_delta_a, e2.cn_delta_a);
  // AND the allocation's three control derivatives have the documented signs
  EXPECT_GT(d.c_ell_delta_a, 0.0);
  EXPECT_LT(d.cm_delta_e, 0.0);
}

}  // namespace
}  // namespace tricert::model
