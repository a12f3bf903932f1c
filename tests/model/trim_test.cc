// Tests of model/trim.h: hover trim (doc 01 s8's asymmetry from the rear cant) and
// wings-level trim in fixed-wing mode, with the limit that binds when there is none.

#include "model/trim.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "tests/common/compare.h"

namespace tricert::model {
namespace {

namespace fs = full_state;
using ::tricert::testing::CompareNear;

constexpr double kDeg = std::numbers::pi / 180.0;

double Unknown(const TrimResult& t, const std::string& name) {
  for (const auto& [n, v] : t.unknowns) {
    if (n == name) return v;
  }
  ADD_FAILURE() << "no unknown " << name;
  return std::nan("");
}

bool Binds(const TrimResult& t, const std::string& what) {
  for (const auto& b : t.binding_limits) {
    if (b.find(what) != std::string::npos) return true;
  }
  return false;
}

/// The 19 derivatives of the full plant (real actuators, aero on) at a trim.
FullState TrimDerivative(const VehicleParams& p, const TrimResult& t) {
  FullState f;
  FullPlant(p).CalcDerivative(t.state, t.command, {}, &f);
  return f;
}

TEST(HoverTrimTest, HoldsEveryStateOfTheFullPlant) {
  // GIVEN the default vehicle (rear cant 20 deg in y-z) WHEN the hover trim is solved
  const VehicleParams p;
  for (double yaw : {0.0, 1.0}) {
    const TrimResult t = SolveHoverTrim(p, {0.0, yaw});
    ASSERT_TRUE(t.converged) << t.message;
    EXPECT_EQ(t.message, "converged");
    // THEN all 19 derivatives of the full plant, actuators and aerodynamics included,
    // are below 1e-9 (the plant with the trim command holds the trim state)
    const FullState f = TrimDerivative(p, t);
    for (int i = 0; i < fs::kSize; ++i) EXPECT_LT(std::abs(f[i]), 1e-9) << "state " << i;
    EXPECT_LT(t.residual_scaled, 1e-13);
    EXPECT_EQ(t.state[fs::kPsi], yaw);
  }
  // AND the yaw does not change the trim
  const TrimResult a = SolveHoverTrim(p, {0.0, 0.0}), b = SolveHoverTrim(p, {0.0, 1.0});
  for (std::size_t i = 0; i < a.unknowns.size(); ++i) {
    EXPECT_TRUE(CompareNear(b.unknowns[i].second, a.unknowns[i].second, 1e-9, 1e-12)) << a.unknowns[i].first;
  }
}

TEST(HoverTrimTest, RearCantInYZNeedsDifferentialTiltAndRoll) {
  // GIVEN the rear rotor canted 20 deg in the y-z plane (default), collective tilt 0
  const VehicleParams p;
  // WHEN the hover trim is solved
  const TrimResult t = SolveHoverTrim(p);
  ASSERT_TRUE(t.converged) << t.message;
  std::printf("%s", Describe(t).c_str());
  const double delta = Unknown(t, "delta_rad"), phi = Unknown(t, "phi_rad"), theta = Unknown(t, "theta_rad");
  // THEN the cant's side force T2 sin g3 = 12.9 N is held by a roll of asin(-12.9 / (m g))
  // = -8.15 deg, and its yaw moment -L3 T2 sin g3 (less the rear reaction torque) by a
  // differential tilt delta = +12.6 deg (front left forward, front right back: a0 = +12.6,
  // a1 = -12.6 deg).
  // doc01 s8 reports +12.5 / -12.7 deg and -8 deg: the same differential tilt (12.6 deg)
  // about a collective of -0.1 deg. The two front thrusts differ by 0.5 N (the roll moment
  // of the tilted reaction torques, (km/kf) tan(delta) (T0 + T1) / (L1/2)), so their forward
  // components do not cancel: the independent model held the pitch at 0 and let the
  // collective absorb that 0.12 N; here the collective is given (0) and a +0.07 deg pitch
  // absorbs it. Same physics, different unknown.
  EXPECT_TRUE(CompareNear(delta, 12.62 * kDeg, 0.0, 0.05 * kDeg));
  EXPECT_TRUE(CompareNear(phi, -8.15 * kDeg, 0.0, 0.05 * kDeg));
  EXPECT_TRUE(CompareNear(theta, 0.07 * kDeg, 0.0, 0.02 * kDeg));
  EXPECT_TRUE(CompareNear(t.command.tilt_rad[0], delta, 0, 0));
  EXPECT_TRUE(CompareNear(t.command.tilt_rad[1], -delta, 0, 0));
  // AND the rear carries its share of the pitch balance: T2 cos g3 is about
  // m g cos(phi) L2 / (L2 + L3) (body-z weight; the rear reaction torque's pitch component
  // -km w2^2 sin g3 shifts it by 0.3 N)
  const double t2 = p.thrust_coeff_N_s2 * std::pow(Unknown(t, "w2_rad_s"), 2);
  const double l2 = p.front_rotor_offset_m, l3 = p.rear_rotor_offset_m;
  EXPECT_TRUE(CompareNear(t2 * std::cos(p.rear_cant_rad),
                          p.mass_kg * p.gravity_m_s2 * std::cos(phi) * l2 / (l2 + l3), 0.0, 0.5));
}

TEST(HoverTrimTest, RearCantInXZNeedsNoseUpPitch) {
  // GIVEN the rear cant in the x-z plane
  VehicleParams p;
  p.rear_cant_plane = RearCantPlane::kXZ;
  // WHEN the hover trim is solved
  const TrimResult t = SolveHoverTrim(p);
  ASSERT_TRUE(t.converged) << t.message;
  std::printf("%s", Describe(t).c_str());
  // THEN the forward force T2 sin g3 is held by a nose-up pitch of about +8 deg (doc01 s8),
  // no roll, and only the rear reaction torque is left to the differential tilt
  EXPECT_TRUE(CompareNear(Unknown(t, "theta_rad"), 8.21 * kDeg, 0.0, 0.05 * kDeg));
  EXPECT_TRUE(CompareNear(Unknown(t, "phi_rad"), 0.0, 0.0, 1e-9));
  EXPECT_LT(std::abs(Unknown(t, "delta_rad")), 2 * kDeg);
  const FullState f = TrimDerivative(p, t);
  for (int i = 0; i < fs::kSize; ++i) EXPECT_LT(std::abs(f[i]), 1e-9) << "state " << i;
}

TEST(HoverTrimTest, CollectiveTiltNeedsNoseUpPitch) {
  // GIVEN a collective front tilt of 20 deg WHEN the hover trim is solved
  const VehicleParams p;
  const TrimResult t = SolveHoverTrim(p, {20 * kDeg});
  ASSERT_TRUE(t.converged) << t.message;
  // THEN the nose is up by 12.9 deg, near doc01 s8's atan(0.6 tan a) = 12.3 deg (the
  // front rotors carry 60% of the weight, so the pitch that makes the total thrust
  // vertical is about atan(0.6 tan a); the rear cant shifts the split slightly)
  EXPECT_TRUE(CompareNear(Unknown(t, "theta_rad"), std::atan(0.6 * std::tan(20 * kDeg)), 0.0, 1.0 * kDeg));
  const FullState f = TrimDerivative(p, t);
  for (int i = 0; i < fs::kSize; ++i) EXPECT_LT(std::abs(f[i]), 1e-9) << "state " << i;
}

TEST(HoverTrimTest, ReportsTheRotorLimitWhenTheThrustIsShort) {
  // GIVEN rotors of 25 N each (75 N in all, against 88.2 N of weight)
  VehicleParams p;
  p.rotor_max_thrust_N = 25.0;
  // WHEN the hover trim is solved
  const TrimResult t = SolveHoverTrim(p);
  // THEN there is none, and every rotor at its maximum speed is named
  EXPECT_FALSE(t.converged);
  EXPECT_EQ(t.message.rfind("no trim within limits:", 0), 0u) << t.message;
  EXPECT_TRUE(Binds(t, "rotor FL at max speed")) << t.message;
  EXPECT_TRUE(Binds(t, "rotor rear at max speed")) << t.message;
  EXPECT_GT(t.residual_scaled, 0.1);
}

TEST(LevelTrimTest, ExistsAt18MetersPerSecondAndHoldsTheState) {
  // GIVEN fixed-wing mode at 18 m/s WHEN the level trim is solved
  const VehicleParams p;
  const TrimResult t = SolveLevelTrim(p, {18.0});
  ASSERT_TRUE(t.converged) << t.message;
  std::printf("%s", Describe(t).c_str());
  // THEN the front rotors are at 90 deg, the rear rotor off, the elevons symmetric
  EXPECT_EQ(t.command.tilt_rad[0], std::numbers::pi / 2);
  EXPECT_EQ(t.command.rotor_speed_rad_s[2], 0.0);
  EXPECT_EQ(t.command.elevon_rad[0], t.command.elevon_rad[1]);
  // AND every derivative but the northward speed is below 1e-9, the flight path level
  const FullState f = TrimDerivative(p, t);
  for (int i = 0; i < fs::kSize; ++i) {
    if (i == fs::kNorth) continue;
    EXPECT_LT(std::abs(f[i]), 1e-9) << "state " << i;
  }
  EXPECT_TRUE(CompareNear(f[fs::kNorth], 18.0, 1e-12, 0));
  // AND the lateral residuals Fy, Mx, Mz vanish (symmetric front pair, no sideslip)
  EXPECT_LT(std::abs(t.residual.force_N[1]), 1e-9);
  EXPECT_LT(std::abs(t.residual.moment_Nm[0]), 1e-9);
  EXPECT_LT(std::abs(t.residual.moment_Nm[2]), 1e-9);
  // AND the attitude is a plausible cruise: alpha = theta of 8.3 deg, elevator -2.0 deg
  EXPECT_TRUE(CompareNear(Unknown(t, "theta_rad"), 8.25 * kDeg, 0, 0.05 * kDeg));
  EXPECT_TRUE(CompareNear(Unknown(t, "delta_e_rad"), -1.98 * kDeg, 0, 0.05 * kDeg));
}

TEST(LevelTrimTest, TheWholeCruiseTrimsInsideTheElevonRangeWithNeutralElevonsAt20) {
  // GIVEN the default coefficients (cm0 chosen for the trim, see model/aerodynamics.h)
  const VehicleParams p;
  for (double va : {15.0, 18.0, 20.0, 22.0, 25.0}) {
    // WHEN the level trim is solved over the cruise range 15-25 m/s (doc01 s2)
    const TrimResult t = SolveLevelTrim(p, {va});
    // THEN it exists, with less than 7 deg of elevator
    ASSERT_TRUE(t.converged) << va << ": " << t.message;
    EXPECT_LT(std::abs(Unknown(t, "delta_e_rad")), 7 * kDeg) << va;
  }
  // AND at 20 m/s (the choice of cm0) the elevons are neutral
  EXPECT_LT(std::abs(Unknown(SolveLevelTrim(p, {20.0}), "delta_e_rad")), 0.05 * kDeg);
}

TEST(LevelTrimTest, TableE2PitchingMomentNeedsTheElevons) {
  // GIVEN Table E.2's coefficients as printed (cm0 = -0.02338)
  VehicleParams p;
  p.aero = AeroCoefficients::BeardMcLainAerosonde();
  // WHEN trimmed at 15 m/s THEN a trim exists but spends 12 deg of elevator
  const TrimResult t15 = SolveLevelTrim(p, {15.0});
  ASSERT_TRUE(t15.converged) << t15.message;
  EXPECT_TRUE(CompareNear(Unknown(t15, "delta_e_rad"), -12.0 * kDeg, 0, 0.1 * kDeg));
  // WHEN the elevons are taken away (+-0.06 deg) THEN 18 m/s has no trim (doc01 s8) and
  // the elevon is the limit that binds
  p.elevon_max_rad = 1e-3;
  const TrimResult t18 = SolveLevelTrim(p, {18.0});
  EXPECT_FALSE(t18.converged);
  EXPECT_TRUE(Binds(t18, "elevon at")) << t18.message;
}

TEST(LevelTrimTest, ReportsTheStallBelowTheMinimumSpeed) {
  // GIVEN 3 m/s in fixed-wing mode with the rear rotor off (and 12 m/s, just below the
  // 12.5 m/s where the level trim first exists)
  const VehicleParams p;
  for (double va : {3.0, 12.0}) {
    // WHEN the level trim is solved
    const TrimResult t = SolveLevelTrim(p, {va});
    // THEN there is none: the angle of attack sits at the stall (maximum lift, 23.6 deg)
    EXPECT_FALSE(t.converged) << va;
    EXPECT_EQ(t.message.rfind("no trim within limits:", 0), 0u) << t.message;
    EXPECT_TRUE(Binds(t, "angle of attack at +23.6 deg (the stall")) << t.message;
    EXPECT_GT(t.residual_scaled, 1e-3) << va;
  }
  EXPECT_TRUE(SolveLevelTrim(p, {12.5}).converged);
}

TEST(LevelTrimTest, ReportsTheRotorLimitAboveTheMaximumSpeed) {
  // GIVEN 60 m/s: drag about 57 N, within the two front rotors' 150 N, so a trim exists
  const VehicleParams p;
  EXPECT_TRUE(SolveLevelTrim(p, {60.0}).converged);
  // WHEN 110 m/s is asked (parasitic drag alone 0.0437 qbar S = 186 N)
  const TrimResult t = SolveLevelTrim(p, {110.0});
  // THEN there is no trim and the front rotors at maximum speed are the limit
  EXPECT_FALSE(t.converged);
  EXPECT_TRUE(Binds(t, "front rotor at max speed (967.2 rad/s)")) << t.message;
}

TEST(TrimReport, PrintsTheTrimsForTheReadme) {
  // GIVEN the default vehicle WHEN the README's trims are solved THEN they are printed
  // (and recorded as test properties in the XML report)
  const VehicleParams p;
  VehicleParams pxz;
  pxz.rear_cant_plane = RearCantPlane::kXZ;
  const TrimResult hover = SolveHoverTrim(p), hover_xz = SolveHoverTrim(pxz);
  ASSERT_TRUE(hover.converged && hover_xz.converged);
  std::printf("hover trim, rear cant y-z:\n%shover trim, rear cant x-z:\n%s", Describe(hover).c_str(),
              Describe(hover_xz).c_str());
  char buf[160];
  std::snprintf(buf, sizeof buf, "w = %.1f %.1f %.1f rad/s, a0 %+.2f a1 %+.2f deg, phi %+.2f theta %+.2f deg",
                hover.command.rotor_speed_rad_s[0], hover.command.rotor_speed_rad_s[1],
                hover.command.rotor_speed_rad_s[2], hover.command.tilt_rad[0] / kDeg,
                hover.command.tilt_rad[1] / kDeg, hover.state[fs::kPhi] / kDeg, hover.state[fs::kTheta] / kDeg);
  RecordProperty("hover_yz", buf);
  for (double va : {15.0, 18.0, 22.0, 25.0}) {
    const TrimResult t = SolveLevelTrim(p, {va});
    ASSERT_TRUE(t.converged) << va;
    std::printf("level trim at %.0f m/s:\n%s", va, Describe(t).c_str());
    std::snprintf(buf, sizeof buf, "w_front %.1f rad/s (T %.2f N each), delta_e %+.2f deg, alpha=theta %+.2f deg",
                  t.command.rotor_speed_rad_s[0],
                  p.thrust_coeff_N_s2 * t.command.rotor_speed_rad_s[0] * t.command.rotor_speed_rad_s[0],
                  t.command.elevon_rad[0] / kDeg, t.state[fs::kTheta] / kDeg);
    RecordProperty("level_" + std::to_string(static_cast<int>(va)), buf);
    std::printf("  %s\n", buf);
  }
}

}  // namespace
}  // namespace tricert::model
