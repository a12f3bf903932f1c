// Tests of model/aero_polar.h: the one C_L(alpha), C_D(alpha) of the plant
// (model/aerodynamics.h) and the transition manager's known lift
// (controller/transition_manager.h), in double and in float.

#include "model/aero_polar.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "model/aerodynamics.h"
#include "model/vehicle_params.h"
#include "tests/common/compare.h"

namespace tricert::model {
namespace {

using ::tricert::testing::CompareNear;
using ::tricert::testing::Tolerance;

/// The shipped wing's polar (doc 01 s2; model/vehicle_params.h).
AeroPolarParams ShippedPolar() {
  const VehicleParams p;
  return {.cl0 = p.aero.cl0, .cl_alpha = p.aero.cl_alpha, .cd_p = p.aero.cd_p, .oswald_e = p.aero.oswald_e,
          .aspect_ratio = p.AeroRef().AspectRatio(), .blend_m_1_rad = p.aero.blend_m_1_rad,
          .alpha0_rad = p.aero.alpha0_rad};
}

/// sigma, C_L, C_D of the shipped wing as model/aerodynamics.cc computed them before the
/// polar was shared (commit 719728e, printed with 17 digits), at alpha = deg pi / 180:
/// attached flow, the stall (23.6 deg, the C_L peak), the blend (27 deg, sigma = 0.5) and
/// the flat plate beyond it, on both sides.
struct Reference {
  double deg, sigma, cl, cd;
};
constexpr Reference kBefore[] = {
    {-179, 1, 0.00060908020090867762, 0.043710631534453356},
    {-90, 1, -1.2246467991473532e-16, 2.0436999999999999},
    {-60, 0.99999999999968925, -0.75000000000080269, 1.3427381056763579},
    {-20, 0.002222921680432477, -0.92271128921505574, 0.069502911441713625},
    {-5, 4.6031973788274172e-09, -0.02106929594170252, 0.043713345252266708},
    {0, 1.1723377824068848e-10, 0.27999999996717456, 0.046056907868089011},
    {5, 4.6031973788274172e-09, 0.58106929336391211, 0.053850382242640965},
    {10, 3.6137339609609853e-07, 0.88213829461901538, 0.067093763821460442},
    {20, 0.002222921680432477, 1.4814664530740138, 0.10996092423224185},
    {23.6, 0.049026984975415022, 1.6320514483013713, 0.13271511063509461},
    {27, 0.5004862253275939, 1.1357820619895878, 0.19190200423412065},
    {35, 0.99907358545789282, 0.54069802153872815, 0.42091086073884476},
    {45, 0.99999984959111032, 0.70710712449737734, 0.75080671524551845},
    {60, 0.99999999999968925, 0.75000000000097666, 1.3427381056763958},
    {89, 1, 0.034894181340113399, 2.0427863101118739},
    {90, 1, 1.2246467991473532e-16, 2.0436999999999999},
    {120, 1, -0.74999999999999978, 1.3427381056766583},
    {179, 1, -0.00060908020090867762, 0.043710631534453356},
};

double Alpha(double deg) { return deg * std::numbers::pi / 180.0; }

TEST(AeroPolarTest, DoubleKeepsThePlantsValuesToTheBit) {
  // GIVEN the shipped wing WHEN the shared polar is evaluated in double THEN sigma, C_L and
  // C_D are the plant's values from before the polar was shared, bit for bit (the same
  // operations in the same order), and the model's public functions return them
  const AeroPolar<double> polar = CastAeroPolar<double>(ShippedPolar());
  const VehicleParams p;
  for (const Reference& r : kBefore) {
    const double a = Alpha(r.deg);
    const LiftDrag<double> k = CalcLiftDrag(polar, a);
    EXPECT_EQ(k.sigma, r.sigma) << r.deg << " deg";
    EXPECT_EQ(k.cl, r.cl) << r.deg << " deg";
    EXPECT_EQ(k.cd, r.cd) << r.deg << " deg";
    EXPECT_EQ(CalcStallBlend(polar, a), r.sigma) << r.deg << " deg";
    EXPECT_EQ(StallBlend(p.aero, a), r.sigma) << r.deg << " deg";
    EXPECT_EQ(LiftCoefficient(p.aero, a), r.cl) << r.deg << " deg";
    EXPECT_EQ(DragCoefficient(p.aero, a, p.AeroRef().AspectRatio()), r.cd) << r.deg << " deg";
  }
}

TEST(AeroPolarTest, FloatAgreesWithDouble) {
  // GIVEN the same wing cast to float WHEN the polar is evaluated at the float nearest each
  // alpha THEN it agrees with double to float's rounding: relative 32 eps, and absolute
  // 32 eps where the value passes through zero (C_L at +-90 deg) or the blend is steep
  // (dC_L/dalpha ~ 15 / rad at 27 deg amplifies alpha's own rounding)
  const AeroPolar<float> polar = CastAeroPolar<float>(ShippedPolar());
  const double tol = Tolerance<float>::Rel(32);
  for (const Reference& r : kBefore) {
    const LiftDrag<float> k = CalcLiftDrag(polar, static_cast<float>(Alpha(r.deg)));
    EXPECT_TRUE(CompareNear(static_cast<double>(k.sigma), r.sigma, tol, tol)) << r.deg << " deg";
    EXPECT_TRUE(CompareNear(static_cast<double>(k.cl), r.cl, tol, tol)) << r.deg << " deg";
    EXPECT_TRUE(CompareNear(static_cast<double>(k.cd), r.cd, tol, tol)) << r.deg << " deg";
  }
}

TEST(AeroPolarTest, BlendAndFlatPlateLimits) {
  // GIVEN the shipped wing
  const AeroPolar<double> polar = CastAeroPolar<double>(ShippedPolar());
  const double pi = std::numbers::pi;
  // THEN far from the stall the blend is exact: attached flow at alpha = 0 ...
  const LiftDrag<double> zero = CalcLiftDrag(polar, 0.0);
  EXPECT_TRUE(CompareNear(zero.sigma, 0.0, 0.0, 1e-9));
  EXPECT_TRUE(CompareNear(zero.cl, polar.cl0, 1e-9, 0.0));
  EXPECT_TRUE(CompareNear(zero.cd, polar.cd_p + polar.cl0 * polar.cl0 / polar.pi_e_ar, 1e-9, 0.0));
  // ... and the flat plate at 90 deg: no lift, C_D = cd_p + 2 (the plate's normal force)
  const LiftDrag<double> ninety = CalcLiftDrag(polar, pi / 2);
  EXPECT_EQ(ninety.sigma, 1.0);
  EXPECT_TRUE(CompareNear(ninety.cn_plate, 2.0, Tolerance<double>::Rel(4), 0.0));
  EXPECT_TRUE(CompareNear(ninety.cl, 0.0, 0.0, 1e-15));
  EXPECT_TRUE(CompareNear(ninety.cd, polar.cd_p + 2.0, Tolerance<double>::Rel(4), 0.0));
  // ... at 45 deg on the plate: C_L = C_N cos = 2 sin^2 cos = 1/sqrt(2), C_D = cd_p + 1/sqrt(2)
  const LiftDrag<double> f45 = CalcLiftDrag(polar, pi / 4);
  EXPECT_TRUE(CompareNear(f45.cl, std::sqrt(0.5), 1e-6, 0.0));  // sigma = 1 - 1.5e-7 there
  EXPECT_TRUE(CompareNear(f45.cd, polar.cd_p + std::sqrt(0.5), 1e-6, 0.0));
  // ... lift is odd and drag even in alpha on the plate (the attached branch is not: cl0)
  for (double deg : {60.0, 120.0, 170.0}) {
    const LiftDrag<double> up = CalcLiftDrag(polar, Alpha(deg)), down = CalcLiftDrag(polar, Alpha(-deg));
    EXPECT_TRUE(CompareNear(down.cl, -up.cl, 1e-9, 1e-12)) << deg;
    EXPECT_TRUE(CompareNear(down.cd, up.cd, 1e-9, 1e-12)) << deg;
  }
  // ... and the logistic never overflows, in float either, far beyond any angle of attack
  for (float a : {-1e3f, -30.0f, 30.0f, 1e3f}) {
    const float s = CalcStallBlend(CastAeroPolar<float>(ShippedPolar()), a);
    EXPECT_TRUE(std::isfinite(s)) << a;
    EXPECT_EQ(s, 1.0f) << a;
  }
}

}  // namespace
}  // namespace tricert::model
