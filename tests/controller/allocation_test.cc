// Tests of controller/allocation.h: the control allocation (issue 3). Conventions (the
// header's, shared with the full plant): body FRD; rotor 0 front left at (L2, -L1/2, 0),
// rotor 1 front right at (L2, L1/2, 0), rotor 2 rear at (-L3, 0, 0); thrust kf w^2 along
// d_i, front (sin a_i, 0, -cos a_i), rear (0, sin g3, -cos g3) (y-z cant) or
// (sin g3, 0, -cos g3) (x-z cant); moment r_i x T_i d_i - s_i (km/kf) T_i d_i with
// s = (+1, -1, +1); a_0 = a_c + delta, a_1 = a_c - delta; e_L = de + da, e_R = de - da;
// surface moments q S (b cl_da da, c cm_de de, b cn_da da).
//
// This program replaces the global operator new to count allocations (the step must not
// allocate); every test in it runs with the counting operator, which changes nothing else.

#include "controller/allocation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <new>
#include <numbers>
#include <type_traits>
#include <utility>

#include "common/rng.h"
#include "common/scalars.h"
#include "model/full_plant.h"
#include "model/vehicle_params.h"
#include "tests/common/compare.h"
#include "tests/common/scalar_types.h"

#include "tests/common/allocation_counter.h"

using tricert::testing::g_allocations;

namespace tricert::controller {
namespace {

using ::tricert::testing::CompareNear;
using ::tricert::testing::Tolerance;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kWeightN = 9.0 * 9.8;  // u1 at hover, m g = 88.2 N
/// The largest thrust or moment magnitude the rotors produce: 3 x 75 N.
constexpr double kScaleN = 225.0;
/// Round-trip tolerance in double [N or N m]. Over the grids below the Newton iteration
/// has converged to round-off (measured: 4 iterations at a_c = 0, 6 at 75 deg; 10 are run),
/// so what is left is rounding: each output passes through ~16 rounding steps of
/// quantities up to kScaleN; 64 epsilon x kScaleN = 3.2e-12 allows a factor 4.
const double kRoundTripTol = Tolerance<double>::Rel(64) * kScaleN;

using Shortfall = std::array<double, 4>;

template <typename T>
std::array<double, 3> Thrusts(const AllocationOutput<T>& out, const AllocationConfig& c = {}) {
  std::array<double, 3> t{};
  for (int i = 0; i < 3; ++i) {
    const double w = static_cast<double>(out.rotor_speed_rad_s[i]);
    t[i] = c.thrust_coeff_N_s2 * w * w;
  }
  return t;
}

template <typename T>
AllocationInput<T> Demand(double thrust, double mx, double my, double mz, double tilt_deg = 0.0,
                          double airspeed = 0.0) {
  return {static_cast<T>(thrust),
          {static_cast<T>(mx), static_cast<T>(my), static_cast<T>(mz)},
          static_cast<T>(tilt_deg * kDeg),
          static_cast<T>(airspeed)};
}

// ---- An independent forward model: the conventions, written as cross products ----

using Vec = std::array<double, 3>;
Vec Cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

/// (thrust along -z_b, Mx, My, Mz) of thrusts T_i at tilts a_0, a_1 and elevons e_L, e_R.
std::array<double, 4> ReferenceWrench(const AllocationConfig& c, const std::array<double, 3>& t,
                                      double a0, double a1, double e_l, double e_r,
                                      double airspeed) {
  const double l1 = c.front_rotor_spacing_m, l2 = c.front_rotor_offset_m;
  const double l3 = c.rear_rotor_offset_m, g3 = c.rear_cant_rad;
  const double ratio = c.torque_coeff_Nm_s2 / c.thrust_coeff_N_s2;
  const std::array<Vec, 3> r{Vec{l2, -l1 / 2, 0}, Vec{l2, l1 / 2, 0}, Vec{-l3, 0, 0}};
  const Vec rear = c.rear_cant_plane == RearCantPlane::kYZ ? Vec{0, std::sin(g3), -std::cos(g3)}
                                                           : Vec{std::sin(g3), 0, -std::cos(g3)};
  const std::array<Vec, 3> d{Vec{std::sin(a0), 0, -std::cos(a0)},
                             Vec{std::sin(a1), 0, -std::cos(a1)}, rear};
  const std::array<double, 3> spin{+1, -1, +1};
  Vec force{}, moment{};
  for (int i = 0; i < 3; ++i) {
    const Vec f{t[i] * d[i][0], t[i] * d[i][1], t[i] * d[i][2]};
    const Vec m = Cross(r[i], f);
    for (int j = 0; j < 3; ++j) {
      force[j] += f[j];
      moment[j] += m[j] - spin[i] * ratio * f[j];
    }
  }
  const double q = 0.5 * c.air_density_kg_m3 * airspeed * airspeed;
  const double de = 0.5 * (e_l + e_r), da = 0.5 * (e_l - e_r);
  moment[0] += q * c.wing_area_m2 * c.wing_span_m * c.c_ell_delta_a * da;
  moment[1] += q * c.wing_area_m2 * c.mean_chord_m * c.c_m_delta_e * de;
  moment[2] += q * c.wing_area_m2 * c.wing_span_m * c.c_n_delta_a * da;
  return {-force[2], moment[0], moment[1], moment[2]};
}

// The step and the forward map never throw (doc 00), for every scalar.
template <typename T>
constexpr bool kStepIsNoexcept = noexcept(std::declval<const ControlAllocator<T>&>().Allocate(
    std::declval<const AllocationInput<
        T>&>())) && noexcept(std::declval<const ControlAllocator<T>&>()
                                 .CalcProducedWrench(std::declval<const AllocationOutput<T>&>(),
                                                     std::declval<const T&>()));
static_assert(kStepIsNoexcept<double>);
static_assert(kStepIsNoexcept<float>);

/// Every output within its limits and finite; `achieved` is the forward map of the
/// outputs and `shortfall` is demand - achieved, both bit for bit.
template <typename T>
::testing::AssertionResult OutputIsConsistent(const ControlAllocator<T>& alloc,
                                              const AllocationConfig& c,
                                              const AllocationInput<T>& in,
                                              const AllocationOutput<T>& out) {
  // The limits as T holds them, plus the rounding of the final sqrt (2 eps).
  const double eps = Epsilon<T>();
  const double w_max = static_cast<double>(alloc.rotor_max_speed_rad_s());
  for (int i = 0; i < 3; ++i) {
    const double w = static_cast<double>(out.rotor_speed_rad_s[i]);
    if (!(w >= 0.0 && w <= w_max)) {
      return ::testing::AssertionFailure()
             << "rotor " << i << " speed " << w << " outside [0, " << w_max << "]";
    }
  }
  const double a0 = static_cast<double>(out.tilt_rad[0]), a1 = static_cast<double>(out.tilt_rad[1]);
  const double tilt_slack = 4 * eps * c.tilt_max_rad;
  for (double a : {a0, a1}) {
    if (!(a >= c.tilt_min_rad - tilt_slack && a <= c.tilt_max_rad + tilt_slack)) {
      return ::testing::AssertionFailure() << "tilt " << a << " outside the tilt range";
    }
  }
  // The solve's differential is within its window whatever the rule; with kEqualTilts the
  // tilts are a_c +- delta (so |a0 - a1| <= 2 tilt_diff_max); with kAlongCollective they are
  // realigned from those and only the servo range (above) binds them (allocation.h, "The
  // front pair's force": a lightly loaded rotor may tilt to ~90 deg).
  const double delta = static_cast<double>(out.delta_rad);
  if (!(std::abs(delta) <= c.tilt_diff_max_rad + tilt_slack)) {
    return ::testing::AssertionFailure() << "|delta| = " << std::abs(delta) << " beyond tilt_diff_max";
  }
  if (c.front_pair == FrontPairRule::kEqualTilts) {
    if (!(std::abs(a0 - a1) <= 2 * c.tilt_diff_max_rad + tilt_slack)) {
      return ::testing::AssertionFailure()
             << "|a0 - a1| = " << std::abs(a0 - a1) << " beyond 2 tilt_diff_max";
    }
    // a0 - a1 = (a_c + delta) - (a_c - delta): two roundings of angles up to tilt_max.
    if (!(std::abs((a0 - a1) - 2 * delta) <= tilt_slack)) {
      return ::testing::AssertionFailure()
             << "a0 - a1 = " << a0 - a1 << " is not 2 delta = " << 2 * delta;
    }
  }
  for (int i = 0; i < 2; ++i) {
    const double e = static_cast<double>(out.elevon_rad[i]);
    if (!(std::abs(e) <= c.elevon_max_rad + 4 * eps)) {
      return ::testing::AssertionFailure() << "elevon " << i << " = " << e << " beyond the limit";
    }
  }
  const std::array<T, 4> w = alloc.CalcProducedWrench(out, in.airspeed_m_s);
  const std::array<T, 4> demand{in.thrust_N, in.moment_Nm[0], in.moment_Nm[1], in.moment_Nm[2]};
  const bool valid = (out.status & kInputInvalid) == 0;
  for (int i = 0; i < 4; ++i) {
    if (!std::isfinite(static_cast<double>(out.achieved[i])) ||
        !std::isfinite(static_cast<double>(out.shortfall[i]))) {
      return ::testing::AssertionFailure() << "non-finite achieved/shortfall " << i;
    }
    if (!(w[i] == out.achieved[i])) {
      return ::testing::AssertionFailure()
             << "achieved[" << i << "] = " << out.achieved[i] << " is not the forward map " << w[i];
    }
    if (valid && !(out.shortfall[i] == T(demand[i] - out.achieved[i]))) {
      return ::testing::AssertionFailure() << "shortfall[" << i << "] is not demand - achieved";
    }
  }
  return ::testing::AssertionSuccess();
}

/// achieved == demand within `tol` on all four axes.
template <typename T>
::testing::AssertionResult MeetsDemand(const AllocationInput<T>& in, const AllocationOutput<T>& out,
                                       double tol) {
  const double demand[4] = {static_cast<double>(in.thrust_N), static_cast<double>(in.moment_Nm[0]),
                            static_cast<double>(in.moment_Nm[1]),
                            static_cast<double>(in.moment_Nm[2])};
  for (int i = 0; i < 4; ++i) {
    const auto r = CompareNear(static_cast<double>(out.achieved[i]), demand[i], 0.0, tol);
    if (!r) return ::testing::AssertionFailure() << "axis " << i << ": " << r.message();
  }
  return ::testing::AssertionSuccess();
}

// ---- The front pair's redundant degree of freedom (allocation.h, "The front pair's force") ----

/// The config with the other rule for the front pair.
AllocationConfig WithRule(AllocationConfig c, FrontPairRule rule) {
  c.front_pair = rule;
  return c;
}

/// The plant's parameters with the rotor geometry of an allocation config (the fields
/// model::CalcRotorWrench reads; the spins keep their default (+1, -1, +1), the allocation's
/// convention), so that the plant's own rotor model checks the allocation's outputs.
model::VehicleParams RotorParams(const AllocationConfig& c) {
  model::VehicleParams p;
  p.front_rotor_spacing_m = c.front_rotor_spacing_m;
  p.front_rotor_offset_m = c.front_rotor_offset_m;
  p.rear_rotor_offset_m = c.rear_rotor_offset_m;
  p.rear_cant_rad = c.rear_cant_rad;
  p.rear_cant_plane = c.rear_cant_plane;
  p.thrust_coeff_N_s2 = c.thrust_coeff_N_s2;
  p.torque_coeff_Nm_s2 = c.torque_coeff_Nm_s2;
  return p;
}

/// The front pair's force (FRD) [N] for the outputs, by the plant's model::CalcRotorWrench
/// with the rear rotor off.
template <typename T>
model::Vec3 FrontPairForce(const AllocationConfig& c, const AllocationOutput<T>& out) {
  model::ActuatorCommand a;
  a.rotor_speed_rad_s = {static_cast<double>(out.rotor_speed_rad_s[0]),
                         static_cast<double>(out.rotor_speed_rad_s[1]), 0.0};
  a.tilt_rad = {static_cast<double>(out.tilt_rad[0]), static_cast<double>(out.tilt_rad[1])};
  return model::CalcRotorWrench(RotorParams(c), a).force_N;
}

/// Q_0 + Q_1 [N]: the pair's force along p = (cos a_c, 0, sin a_c), across the collective
/// direction (rotor i pushes (H_i, 0, -V_i), so f . p = H_i cos a_c - V_i sin a_c = Q_i).
template <typename T>
double ForceAcrossCollective(const AllocationConfig& c, const AllocationOutput<T>& out, double ac) {
  const model::Vec3 f = FrontPairForce(c, out);
  return f[0] * std::cos(ac) + f[2] * std::sin(ac);
}

/// The allocator's thrust tolerance (allocation.cc, tol_t_): a rotor within it of a limit is
/// reported at the limit, and a force across the collective above it sets kFrontPairForceLeft.
template <typename T>
double ThrustTolerance(const AllocationConfig& c) {
  return (c.limit_tolerance + 64.0 * Epsilon<T>()) * c.rotor_max_thrust_N;
}
/// The allocator's angle tolerance (allocation.cc, tol_angle_).
template <typename T>
double AngleTolerance(const AllocationConfig& c) {
  return c.limit_tolerance * (c.tilt_max_rad - c.tilt_min_rad) + 64.0 * Epsilon<T>() * std::numbers::pi;
}

/// Thrust and moments of the two rules for one demand [N, N m]: both share the solve bit for
/// bit (the same thrusts and delta before step 4); kAlongCollective then recomputes V_i and
/// H_i, the shifted H_i + s, T_i = sqrt(V_i^2 + (H_i + s)^2) and a_i = atan2(H_i + s, V_i),
/// about 8 roundings of quantities up to T_max = kScaleN / 3 per front rotor (~6 kScaleN
/// roundings for the pair), and each forward map (`achieved`) adds the ~16 roundings of
/// quantities up to kScaleN of the round trip (kRoundTripTol): 16 + 16 + 6 = 38 < 64. In
/// the coarser of T and double: the allocator's constants come from the double config
/// (inv_kf = 1 / kf rounded in double), so in MPFR each rotor's achieved thrust carries a
/// relative double epsilon that differs between the rules as their T_i do (measured
/// 9e-15 N).
template <typename T>
double RuleTolerance() {
  return Tolerance<T>::VsDouble(64) * kScaleN;
}
/// Q_0 + Q_1 computed in double from T's outputs [N]: the outputs' own rounding (w_i to
/// T_i = kf w_i^2: 3 roundings; the tilt through sin and cos: 2) and the allocator's s
/// (about 6 roundings of sums up to 2 T_max, its 1 / (2 cos a_c) undone by Q = 2 cos a_c
/// (s - target)), then 4 products and sums of up to T_max each: 16 roundings of quantities up
/// to kScaleN, in the coarser of T and double.
template <typename T>
double AcrossTolerance() {
  return Tolerance<T>::VsDouble(16) * kScaleN;
}

/// A limit that kAlongCollective respects binds in `out`: a front tilt at an end of the servo
/// range, or a front rotor at zero or at T_max (a rotor at zero can only push towards +x_b:
/// its H_i + s >= V_i tan(tilt_min) = 0).
template <typename T>
bool APairLimitBinds(const AllocationConfig& c, const AllocationOutput<T>& out) {
  const double tol_a = AngleTolerance<T>(c), tol_t = ThrustTolerance<T>(c);
  const auto t = Thrusts(out, c);
  for (int i = 0; i < 2; ++i) {
    const double a = static_cast<double>(out.tilt_rad[i]);
    if (a <= c.tilt_min_rad + tol_a || a >= c.tilt_max_rad - tol_a) return true;
    if (t[i] <= tol_t || t[i] >= c.rotor_max_thrust_N - tol_t) return true;
  }
  return false;
}

/// The equal-offset solution has a loaded front rotor tilted past 90 deg (V_i < 0 as T
/// evaluates it), where AlignFrontPair leaves it standing (allocation.cc).
template <typename T>
bool PastNinetyDegrees(const AllocationOutput<T>& eq) {
  using std::cos;
  for (int i = 0; i < 2; ++i) {
    if (cos(eq.tilt_rad[i]) < T(0) && eq.rotor_speed_rad_s[i] > T(0)) return true;
  }
  return false;
}

/// kAlongCollective's outputs `a` against kEqualTilts' `e` for the same demand at a_c = ac:
/// (1) the same solve (delta and the status bit for bit, but for kFrontPairForceLeft and the
/// rotor-limit bits, which describe the realigned thrusts) and the same thrust and moments
/// within RuleTolerance; (2) Q_0 + Q_1 = 0 within the allocator's thrust tolerance when
/// kFrontPairForceLeft is clear, and above it (and a limit binding) when it is set, each up
/// to AcrossTolerance; (3) each tilt in [tilt_min, tilt_max] and each rotor speed in
/// [0, w_max] as T holds them. `across` returns |Q_0 + Q_1| of `a`. For equal-offset tilts
/// within +-90 deg (PastNinetyDegrees false), the domain of the realignment.
template <typename T>
::testing::AssertionResult AlongCollectiveMatchesEqualTilts(const ControlAllocator<T>& alloc,
                                                            const AllocationConfig& c, double ac,
                                                            const AllocationOutput<T>& a,
                                                            const AllocationOutput<T>& e,
                                                            double* across = nullptr) {
  constexpr std::uint32_t kRuleBits = kFrontPairForceLeft | kRotorAtMax | kRotorAtZero;
  if (!(a.delta_rad == e.delta_rad)) {
    return ::testing::AssertionFailure() << "delta " << a.delta_rad << " vs " << e.delta_rad;
  }
  if ((e.status & kFrontPairForceLeft) != 0 || (a.status & ~kRuleBits) != (e.status & ~kRuleBits)) {
    return ::testing::AssertionFailure() << "status " << a.status << " vs " << e.status;
  }
  for (int i = 0; i < 4; ++i) {
    const double d = static_cast<double>(T(a.achieved[i] - e.achieved[i]));
    if (!(std::abs(d) <= RuleTolerance<T>())) {
      return ::testing::AssertionFailure() << "achieved[" << i << "] differs by " << d << " (tol "
                                           << RuleTolerance<T>() << ")";
    }
  }
  const T w_max = alloc.rotor_max_speed_rad_s();
  for (int i = 0; i < 3; ++i) {
    if (!(a.rotor_speed_rad_s[i] >= T(0) && a.rotor_speed_rad_s[i] <= w_max)) {
      return ::testing::AssertionFailure() << "rotor " << i << " speed " << a.rotor_speed_rad_s[i];
    }
  }
  for (int i = 0; i < 2; ++i) {
    if (!(a.tilt_rad[i] >= Cast<T>(c.tilt_min_rad) && a.tilt_rad[i] <= Cast<T>(c.tilt_max_rad))) {
      return ::testing::AssertionFailure() << "tilt " << i << " = " << a.tilt_rad[i]
                                           << " outside the servo range";
    }
  }
  const double q = std::abs(ForceAcrossCollective(c, a, ac));
  if (across != nullptr) *across = q;
  const double tol_t = ThrustTolerance<T>(c), r = AcrossTolerance<T>();
  if ((a.status & kFrontPairForceLeft) == 0) {
    if (!(q <= tol_t + r)) {
      return ::testing::AssertionFailure() << "bit clear with |Q_0 + Q_1| = " << q << " N (tol "
                                           << tol_t + r << ")";
    }
  } else {
    if (!(q >= tol_t - r)) {
      return ::testing::AssertionFailure() << "bit set with |Q_0 + Q_1| = " << q << " N only";
    }
    if (!APairLimitBinds(c, a)) {
      return ::testing::AssertionFailure() << "bit set with no limit binding (tilts " << a.tilt_rad[0]
                                           << ", " << a.tilt_rad[1] << ")";
    }
  }
  return ::testing::AssertionSuccess();
}

// ---- Configuration ----

TEST(AllocationConfigTest, DefaultsAreValid) {
  // GIVEN the documented defaults WHEN checked THEN no field is reported
  const AllocationConfigIssue issue = CheckAllocationConfig(AllocationConfig{});
  EXPECT_TRUE(issue.ok()) << issue.field;
}

TEST(AllocationConfigTest, CheckNamesTheFieldTheValueAndTheRange) {
  // GIVEN configs with one bad field each WHEN checked THEN that field is named with its
  // value and the accepted range
  AllocationConfig a;
  a.tilt_diff_max_rad = -0.1;
  const AllocationConfigIssue ia = CheckAllocationConfig(a);
  ASSERT_FALSE(ia.ok());
  EXPECT_STREQ(ia.field, "tilt_diff_max_rad");
  EXPECT_EQ(ia.value, -0.1);
  EXPECT_EQ(ia.range.lo, 0.0);
  EXPECT_EQ(ia.range.hi, std::numbers::pi / 4);
  EXPECT_FALSE(ia.range.lo_open);
  EXPECT_FALSE(ia.range.hi_open);
  EXPECT_STREQ(ia.unit, "rad");

  AllocationConfig b;
  b.transition_airspeed_m_s = b.blend_airspeed_m_s;
  EXPECT_STREQ(CheckAllocationConfig(b).field, "transition_airspeed_m_s");

  AllocationConfig n;
  n.rotor_max_thrust_N = std::numeric_limits<double>::quiet_NaN();
  EXPECT_STREQ(CheckAllocationConfig(n).field, "rotor_max_thrust_N");

  AllocationConfig it;
  it.newton_iterations = 0;
  EXPECT_STREQ(CheckAllocationConfig(it).field, "newton_iterations");
}

TEST(AllocationConfigTest, FromVehicleTakesTheFieldsTheVehicleHas) {
  // GIVEN a vehicle with every allocation-relevant field changed
  model::VehicleParams p;
  p.front_rotor_spacing_m = 1.1;
  p.front_rotor_offset_m = 0.4;
  p.rear_rotor_offset_m = 0.6;
  p.rear_cant_rad = 0.3;
  p.thrust_coeff_N_s2 = 9e-5;
  p.torque_coeff_Nm_s2 = 2e-6;
  p.rotor_max_thrust_N = 80.0;
  p.wing_span_m = 2.5;
  p.mean_chord_m = 0.2;
  p.rear_cant_plane = model::RearCantPlane::kXZ;
  p.tilt_min_rad = -0.4;
  p.tilt_max_rad = 1.9;
  p.tilt_diff_max_rad = 0.45;
  p.elevon_max_rad = 0.35;
  p.air_density_kg_m3 = 1.1;
  p.aero.c_ell_delta_a = 0.15;
  p.aero.cm_delta_e = -0.8;
  p.aero.cn_delta_a = 0.05;
  // WHEN converted
  const AllocationConfig c = FromVehicle(p);
  // THEN those fields are copied, S = span x chord, and the rest keep their defaults
  EXPECT_EQ(c.front_rotor_spacing_m, 1.1);
  EXPECT_EQ(c.front_rotor_offset_m, 0.4);
  EXPECT_EQ(c.rear_rotor_offset_m, 0.6);
  EXPECT_EQ(c.rear_cant_rad, 0.3);
  EXPECT_EQ(c.thrust_coeff_N_s2, 9e-5);
  EXPECT_EQ(c.torque_coeff_Nm_s2, 2e-6);
  EXPECT_EQ(c.rotor_max_thrust_N, 80.0);
  EXPECT_EQ(c.wing_span_m, 2.5);
  EXPECT_EQ(c.mean_chord_m, 0.2);
  EXPECT_EQ(c.wing_area_m2, 2.5 * 0.2);
  EXPECT_EQ(c.rear_cant_plane, model::RearCantPlane::kXZ);
  EXPECT_EQ(c.tilt_min_rad, -0.4);
  EXPECT_EQ(c.tilt_max_rad, 1.9);
  EXPECT_EQ(c.tilt_diff_max_rad, 0.45);
  EXPECT_EQ(c.elevon_max_rad, 0.35);
  EXPECT_EQ(c.air_density_kg_m3, 1.1);
  EXPECT_EQ(c.c_ell_delta_a, 0.15);
  EXPECT_EQ(c.c_m_delta_e, -0.8);
  EXPECT_EQ(c.c_n_delta_a, 0.05);
  const AllocationConfig d;
  EXPECT_EQ(c.blend_airspeed_m_s, d.blend_airspeed_m_s);
  EXPECT_EQ(c.transition_airspeed_m_s, d.transition_airspeed_m_s);
  EXPECT_TRUE(CheckAllocationConfig(c).ok());
}

// ---- The forward map ----

TEST(AllocationForwardMapTest, MatchesTheCrossProductsOfTheConventions) {
  // GIVEN random actuator settings, both cant planes, with and without airspeed
  const CounterRng rng(2026, 31);
  for (RearCantPlane plane : {RearCantPlane::kYZ, RearCantPlane::kXZ}) {
    AllocationConfig c;
    c.rear_cant_plane = plane;
    const ControlAllocator<double> alloc(c);
    const double w_max = alloc.rotor_max_speed_rad_s();
    for (std::uint64_t k = 0; k < 200; ++k) {
      AllocationOutput<double> out;
      for (int i = 0; i < 3; ++i)
        out.rotor_speed_rad_s[i] = w_max * rng.Uniform(k, 0) * (i + 1) / 3;
      out.tilt_rad = {(-30 + 150 * rng.Uniform(k, 1)) * kDeg,
                      (-30 + 150 * rng.Uniform(k, 2)) * kDeg};
      out.elevon_rad = {(2 * rng.Uniform(k, 3) - 1) * 0.4,
                        (2 * rng.Uniform(k + 1000, 3) - 1) * 0.4};
      const double va = k % 2 ? 17.0 : 0.0;
      // WHEN the allocator's forward map and the cross products are evaluated
      const auto w = alloc.CalcProducedWrench(out, va);
      const auto ref = ReferenceWrench(c, Thrusts(out, c), out.tilt_rad[0], out.tilt_rad[1],
                                       out.elevon_rad[0], out.elevon_rad[1], va);
      // THEN they agree to rounding (terms up to 225 N, ~20 rounding steps each side)
      for (int i = 0; i < 4; ++i) {
        EXPECT_TRUE(CompareNear(w[i], ref[i], 0.0, Tolerance<double>::Rel(64) * kScaleN))
            << "plane " << static_cast<int>(plane) << " k " << k << " axis " << i;
      }
    }
  }
}

// ---- Hover ----

TEST(AllocationHoverTest, TrimBalancesPitchAndCancelsTheRearCantsYaw) {
  // GIVEN the hover trim demand u1 = m g = 88.2 N, no moment, a_c = 0, Va = 0, with equal
  // and opposite front tilts (kEqualTilts: the geometry this test checks; the default rule
  // realigns them, TrimAlongTheCollectiveHasTheIndependentModelsTilts)
  const AllocationConfig c = WithRule({}, FrontPairRule::kEqualTilts);
  const ControlAllocator<double> alloc(c);
  const auto in = Demand<double>(kWeightN, 0, 0, 0);
  // WHEN allocated
  const auto out = alloc.Allocate(in);
  const auto t = Thrusts(out);
  const double delta = 0.5 * (out.tilt_rad[0] - out.tilt_rad[1]);
  // (at a_c = 0 the tilts are +-delta exactly, so the solve's delta is recovered bit for bit)
  EXPECT_EQ(out.delta_rad, delta);
  // THEN the demand is met without any limit reached
  EXPECT_EQ(out.status, kAllocationOk);
  EXPECT_TRUE(MeetsDemand(in, out, kRoundTripTol));
  EXPECT_TRUE(OutputIsConsistent(alloc, c, in, out));
  // AND the front rotors give ~27 N each (27.67 left, 27.16 right), the rear ~37 N (36.93)
  EXPECT_TRUE(CompareNear(t[0], 27.665, 0.0, 5e-3));
  EXPECT_TRUE(CompareNear(t[1], 27.157, 0.0, 5e-3));
  EXPECT_TRUE(CompareNear(t[2], 36.931, 0.0, 5e-3));
  // AND pitch balances: L2 (T0 cos a0 + T1 cos a1) = (L3 cos g3 + (km/kf) sin g3) T2 exactly
  // (the second term is the rear's reaction torque, canted into pitch), and within 1.5 %
  // the rule of thumb L2 (T0 + T1) cos(delta) = L3 T2 cos g3
  const double k = c.torque_coeff_Nm_s2 / c.thrust_coeff_N_s2;
  const double cg = std::cos(c.rear_cant_rad), sg = std::sin(c.rear_cant_rad);
  const double front = c.front_rotor_offset_m *
                       (t[0] * std::cos(out.tilt_rad[0]) + t[1] * std::cos(out.tilt_rad[1]));
  EXPECT_TRUE(CompareNear(front, (c.rear_rotor_offset_m * cg + k * sg) * t[2], 0.0, 1e-9));
  EXPECT_TRUE(CompareNear(c.front_rotor_offset_m * (t[0] + t[1]) * std::cos(delta),
                          c.rear_rotor_offset_m * t[2] * cg, 0.015, 0.0));
  // AND the differential tilt is delta = +12.62 deg: the rear thrust's +y component at the
  // tail (x = -L3) and its canted reaction torque yaw the nose LEFT by
  // (L3 sin g3 - (km/kf) cos g3) T2 = 6.00 N m; delta > 0 tilts the left rotor forward
  // (+x force at y = -L1/2) and the right one back, which yaws the nose RIGHT.
  EXPECT_TRUE(CompareNear(delta / kDeg, 12.62, 0.0, 0.01));
  EXPECT_TRUE(CompareNear(out.tilt_rad[0], -out.tilt_rad[1], 0.0, 1e-15));
  const auto rear = alloc.CalcRotorWrench({0.0, 0.0, t[2]}, 0.0, 0.0);
  EXPECT_TRUE(CompareNear(rear[3], -(c.rear_rotor_offset_m * sg - k * cg) * t[2], 0.0, 1e-12));
  EXPECT_TRUE(CompareNear(rear[3], -6.00, 0.0, 0.005));
  // AND the left rotor carries slightly more than the right: its forward tilt's reaction
  // torque -(km/kf) T0 sin a0 rolls left, balanced by the thrust difference.
  EXPECT_LT(t[1], t[0]);
  // AND so the equal offsets leave the pair a forward force (T0 - T1) sin(delta) = 0.11 N
  EXPECT_TRUE(CompareNear(FrontPairForce(c, out)[0], (t[0] - t[1]) * std::sin(delta), 0.0,
                          AcrossTolerance<double>()));
  EXPECT_GT(FrontPairForce(c, out)[0], 0.1);
}

TEST(AllocationHoverTest, TrimAlongTheCollectiveHasTheIndependentModelsTilts) {
  // GIVEN the hover trim demand (88.2 N, no moment, a_c = 0) with the default rule
  // (kAlongCollective) and with kEqualTilts
  const AllocationConfig c;
  ASSERT_EQ(c.front_pair, FrontPairRule::kAlongCollective);
  const AllocationConfig ce = WithRule(c, FrontPairRule::kEqualTilts);
  const ControlAllocator<double> alloc(c), equal(ce);
  const auto in = Demand<double>(kWeightN, 0, 0, 0);
  // WHEN allocated
  const auto out = alloc.Allocate(in);
  const auto eq = equal.Allocate(in);
  // THEN the demand is met with no limit reached and no force left across the collective
  EXPECT_EQ(out.status, kAllocationOk);
  EXPECT_TRUE(MeetsDemand(in, out, kRoundTripTol));
  EXPECT_TRUE(OutputIsConsistent(alloc, c, in, out));
  // AND it is the equal-offset solution realigned: the same solve (delta = +12.62 deg), the
  // same thrust and moments, each tilt in range, Q_0 + Q_1 = 0
  EXPECT_TRUE(AlongCollectiveMatchesEqualTilts(alloc, c, 0.0, out, eq));
  EXPECT_TRUE(CompareNear(out.delta_rad / kDeg, 12.62, 0.0, 0.01));
  // AND at a_c = 0 Q_0 + Q_1 is the body x force, zero to rounding (the bit is clear and the
  // shift was not clamped)
  EXPECT_TRUE(CompareNear(FrontPairForce(c, out)[0], 0.0, 0.0, AcrossTolerance<double>()));
  // AND each rotor keeps its V_i = T_i cos a_i (the pitch balance and the thrust), and the
  // pair its D = H_0 - H_1 (the yaw), to the rule's rounding
  const auto t = Thrusts(out), te = Thrusts(eq);
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(CompareNear(t[i] * std::cos(out.tilt_rad[i]), te[i] * std::cos(eq.tilt_rad[i]), 0.0,
                            RuleTolerance<double>())) << i;
  }
  EXPECT_TRUE(CompareNear(t[0] * std::sin(out.tilt_rad[0]) - t[1] * std::sin(out.tilt_rad[1]),
                          te[0] * std::sin(eq.tilt_rad[0]) - te[1] * std::sin(eq.tilt_rad[1]), 0.0,
                          RuleTolerance<double>()));
  // AND the tilts are doc 01 s8's independent model's hover trim, +12.5 / -12.7 deg, to
  // 0.05 deg (measured +12.51 / -12.73): that model put its collective (-0.1 deg) where the
  // pair's forward force vanishes (tests/model/trim_test.cc)
  EXPECT_TRUE(CompareNear(out.tilt_rad[0] / kDeg, 12.5, 0.0, 0.05));
  EXPECT_TRUE(CompareNear(out.tilt_rad[1] / kDeg, -12.7, 0.0, 0.05));
  // AND the kEqualTilts trim is equal and opposite
  EXPECT_EQ(eq.tilt_rad[0], -eq.tilt_rad[1]);
  EXPECT_EQ(eq.tilt_rad[0], eq.delta_rad);
  std::printf("[ measured ] hover trim tilts: along_collective %+.3f / %+.3f deg, equal_tilts %+.3f / %+.3f deg\n",
              out.tilt_rad[0] / kDeg, out.tilt_rad[1] / kDeg, eq.tilt_rad[0] / kDeg, eq.tilt_rad[1] / kDeg);
}

TEST(AllocationHoverTest, RoundTripOverAGridOfFeasibleDemands) {
  // GIVEN a grid of demands at hover (a_c = 0, Va = 0): thrust 60..150 N, roll and pitch
  // up to +-10 N m, and yaw in the band attainable over that whole grid. That band is
  // only [-8.1, -3.1] N m (measured): the rear cant's -6 N m at hover thrust uses most of
  // the 15 deg delta limit's positive travel (the hover yaw range at zero roll and pitch is
  // about [-13, +1.2] N m), and a nose-down pitch at low thrust loads the rear rotor more.
  // Allocated with kEqualTilts (the equal-offset solve, whose limits define the grid) and
  // with the default kAlongCollective.
  const AllocationConfig ce = WithRule({}, FrontPairRule::kEqualTilts), c;
  const ControlAllocator<double> equal(ce), alloc(c);
  double worst = 0.0, worst_across = 0.0;
  int n = 0, force_left = 0;
  for (double z = 60; z <= 150; z += 10) {
    for (double mx : {-10.0, -5.0, 0.0, 5.0, 10.0}) {
      for (double my : {-10.0, -5.0, 0.0, 5.0, 10.0}) {
        for (double mz : {-8.0, -5.5, -3.2}) {
          const auto in = Demand<double>(z, mx, my, mz);
          // WHEN allocated
          const auto eq = equal.Allocate(in);
          const auto out = alloc.Allocate(in);
          // THEN with equal tilts no limit is reached and the outputs reproduce the demand
          EXPECT_EQ(eq.status, kAllocationOk) << z << " " << mx << " " << my << " " << mz;
          EXPECT_TRUE(MeetsDemand(in, eq, kRoundTripTol))
              << z << " " << mx << " " << my << " " << mz;
          EXPECT_TRUE(OutputIsConsistent(equal, ce, in, eq));
          // AND along the collective too, with the same thrust and moments and no force
          // across the collective, except where the servo range stops the realignment
          // (measured: 2, at 60 N with roll +-10 and pitch -10 N m: a light rotor at a limit)
          EXPECT_EQ(out.status & ~kFrontPairForceLeft, kAllocationOk)
              << z << " " << mx << " " << my << " " << mz;
          if (out.status & kFrontPairForceLeft) ++force_left;
          EXPECT_TRUE(MeetsDemand(in, out, kRoundTripTol))
              << z << " " << mx << " " << my << " " << mz;
          EXPECT_TRUE(OutputIsConsistent(alloc, c, in, out));
          double across = 0;
          EXPECT_TRUE(AlongCollectiveMatchesEqualTilts(alloc, c, 0.0, out, eq, &across))
              << z << " " << mx << " " << my << " " << mz;
          if (!(out.status & kFrontPairForceLeft)) worst_across = std::max(worst_across, across);
          for (double s : eq.shortfall) worst = std::max(worst, std::abs(s));
          for (double s : out.shortfall) worst = std::max(worst, std::abs(s));
          ++n;
        }
      }
    }
  }
  EXPECT_LE(force_left, 2);
  ::testing::Test::RecordProperty("hover_round_trip_worst_N", std::to_string(worst));
  std::printf("[ measured ] hover grid: %d demands, worst |demand - achieved| = %.3g (tol %.3g); "
              "along the collective: %d with a force left, worst |Q0 + Q1| otherwise %.3g N\n",
              n, worst, kRoundTripTol, force_left, worst_across);
}

TEST(AllocationTiltTest, RoundTripAtThirtyAndSixtyDegrees) {
  // GIVEN demands at a_c = 30 and 60 deg within the attainable set there: thrust 60..150 N
  // at 30 deg, 50..100 N at 60 deg (the front rotors give half their thrust vertically),
  // roll and pitch up to +-5 N m, yaw in the band attainable over the whole grid (measured:
  // [-7.35, -2.75] N m at 30 deg, [-9.75, +1.0] N m at 60 deg); allocated with kEqualTilts
  // and with the default kAlongCollective
  const AllocationConfig ce = WithRule({}, FrontPairRule::kEqualTilts), c;
  const ControlAllocator<double> equal(ce), alloc(c);
  struct Grid {
    double tilt, z_min, z_max;
    std::array<double, 4> yaw;
  };
  double worst_across = 0.0;
  for (const Grid& g :
       {Grid{30, 60, 150, {-7.0, -5.0, -4.0, -3.0}}, Grid{60, 50, 100, {-9.0, -4.0, 0.0, 0.8}}}) {
    const double tilt = g.tilt;
    for (double z = g.z_min; z <= g.z_max; z += 10) {
      for (double mx : {-5.0, -2.5, 0.0, 2.5, 5.0}) {
        for (double my : {-5.0, -2.5, 0.0, 2.5, 5.0}) {
          for (double mz : g.yaw) {
            const auto in = Demand<double>(z, mx, my, mz, tilt);
            // WHEN allocated
            const auto eq = equal.Allocate(in);
            const auto out = alloc.Allocate(in);
            // THEN no limit is reached and the demand is reproduced, by both rules
            EXPECT_EQ(eq.status, kAllocationOk)
                << tilt << ": " << z << " " << mx << " " << my << " " << mz;
            EXPECT_EQ(out.status, kAllocationOk)
                << tilt << ": " << z << " " << mx << " " << my << " " << mz;
            EXPECT_TRUE(MeetsDemand(in, eq, kRoundTripTol)) << tilt << ": " << z;
            EXPECT_TRUE(MeetsDemand(in, out, kRoundTripTol)) << tilt << ": " << z;
            EXPECT_TRUE(OutputIsConsistent(equal, ce, in, eq));
            EXPECT_TRUE(OutputIsConsistent(alloc, c, in, out));
            // AND with equal tilts the front tilts straddle the collective: a_0 + a_1 = 2 a_c
            EXPECT_TRUE(
                CompareNear(eq.tilt_rad[0] + eq.tilt_rad[1], 2 * tilt * kDeg, 0.0, 1e-14));
            // AND along the collective the thrust and moments are the same and the pair's
            // force across the collective is zero to rounding (the bit is clear)
            double across = 0;
            EXPECT_TRUE(AlongCollectiveMatchesEqualTilts(alloc, c, tilt * kDeg, out, eq, &across))
                << tilt << ": " << z << " " << mx << " " << my << " " << mz;
            EXPECT_LE(across, AcrossTolerance<double>());
            worst_across = std::max(worst_across, across);
          }
        }
      }
    }
  }
  std::printf("[ measured ] a_c = 30, 60 deg grids along the collective: worst |Q0 + Q1| = %.3g N (tol %.3g)\n",
              worst_across, AcrossTolerance<double>());
}

TEST(AllocationTiltTest, ReproducesEveryAttainableDemandUpToSeventyFiveDegrees) {
  // GIVEN demands made attainable by construction: the forward map of random actuator
  // settings within the limits (T_i in [0, 75] N, |delta| <= 15 deg, a_c in [-30, 75] deg)
  const AllocationConfig c;
  const ControlAllocator<double> alloc(c);
  const CounterRng rng(2026, 32);
  double worst = 0.0;
  int n = 0;
  for (std::uint64_t k = 0; k < 20000; ++k) {
    const double ac = (-30 + 105 * rng.Uniform(k, 0)) * kDeg;
    const double d = (2 * rng.Uniform(k, 1) - 1) * c.tilt_diff_max_rad;
    if (ac - std::abs(d) < c.tilt_min_rad) continue;
    const std::array<double, 3> t{75 * rng.Uniform(k, 2), 75 * rng.Uniform(k, 3),
                                  75 * rng.Uniform(k + 100000, 0)};
    const auto v = alloc.CalcRotorWrench(t, ac + d, ac - d);
    const AllocationInput<double> in{v[0], {v[1], v[2], v[3]}, ac, 0.0};
    // WHEN allocated
    const auto out = alloc.Allocate(in);
    // THEN the demand is met (not necessarily by the same settings) and nothing is reported
    // reduced
    EXPECT_TRUE(MeetsDemand(in, out, kRoundTripTol)) << "k " << k;
    EXPECT_EQ(out.status & (kThrustReduced | kThrustRaised | kYawReduced | kRollPitchReduced), 0u)
        << "k " << k;
    for (double s : out.shortfall) worst = std::max(worst, std::abs(s));
    ++n;
  }
  std::printf("[ measured ] %d attainable demands, a_c in [-30, 75] deg: worst error %.3g\n", n,
              worst);
}

// ---- Airspeed: elevons ----

TEST(AllocationAirspeedTest, AtFifteenMetresPerSecondTheElevonsCarryRollAndPitch) {
  // GIVEN hover thrust with roll 3 and pitch 2 N m at Va = 15 m/s (above the 10 m/s
  // transition airspeed: the elevons are asked for all of roll and pitch)
  const AllocationConfig c;
  const ControlAllocator<double> alloc(c);
  const auto in = Demand<double>(kWeightN, 3, 2, 0, 0, 15);
  // WHEN allocated
  const auto out = alloc.Allocate(in);
  // THEN the demand is met, no limit reached
  EXPECT_EQ(out.status, kAllocationOk);
  EXPECT_TRUE(MeetsDemand(in, out, kRoundTripTol));
  EXPECT_TRUE(OutputIsConsistent(alloc, c, in, out));
  // AND the rotors' share of roll and pitch is zero, they only cancel the elevons' yaw
  // q S b cn_da da (and still the rear cant's)
  const auto t = Thrusts(out);
  const auto rotors = alloc.CalcRotorWrench({t[0], t[1], t[2]}, out.tilt_rad[0], out.tilt_rad[1]);
  EXPECT_TRUE(CompareNear(rotors[1], 0.0, 0.0, kRoundTripTol));
  EXPECT_TRUE(CompareNear(rotors[2], 0.0, 0.0, kRoundTripTol));
  const double q = 0.5 * 1.225 * 15 * 15;
  const double da = 3.0 / (q * c.wing_area_m2 * c.wing_span_m * c.c_ell_delta_a);
  const double de = 2.0 / (q * c.wing_area_m2 * c.mean_chord_m * c.c_m_delta_e);
  EXPECT_TRUE(CompareNear(out.elevon_rad[0], de + da, 0.0, 1e-12));
  EXPECT_TRUE(CompareNear(out.elevon_rad[1], de - da, 0.0, 1e-12));
  EXPECT_TRUE(CompareNear(rotors[3], -q * c.wing_area_m2 * c.wing_span_m * c.c_n_delta_a * da, 0.0,
                          kRoundTripTol));
  // AND compared with the same demand at hover, the rotors differ (their share was reduced)
  const auto hover = alloc.Allocate(Demand<double>(kWeightN, 3, 2, 0, 0, 0));
  EXPECT_GT(std::abs(Thrusts(hover)[0] - Thrusts(hover)[1]), 0.5);
  EXPECT_EQ(hover.elevon_rad[0], 0.0);
}

TEST(AllocationAirspeedTest, BetweenBlendAndTransitionTheElevonsTakeTheirShare) {
  // GIVEN Va = 9 m/s, halfway between the blend (8) and transition (10) airspeeds
  const AllocationConfig c;
  const ControlAllocator<double> alloc(c);
  const auto in = Demand<double>(kWeightN, 2, 1, 0, 0, 9);
  // WHEN allocated
  const auto out = alloc.Allocate(in);
  // THEN the demand is met and the elevons give half the roll and half the pitch
  EXPECT_EQ(out.status, kAllocationOk);
  EXPECT_TRUE(MeetsDemand(in, out, kRoundTripTol));
  const double q = 0.5 * 1.225 * 81;
  const double da = 0.5 * (out.elevon_rad[0] - out.elevon_rad[1]);
  const double de = 0.5 * (out.elevon_rad[0] + out.elevon_rad[1]);
  EXPECT_TRUE(
      CompareNear(q * c.wing_area_m2 * c.wing_span_m * c.c_ell_delta_a * da, 1.0, 0.0, 1e-12));
  EXPECT_TRUE(
      CompareNear(q * c.wing_area_m2 * c.mean_chord_m * c.c_m_delta_e * de, 0.5, 0.0, 1e-12));
  // AND below the blend airspeed the elevons stay at zero
  const auto slow = alloc.Allocate(Demand<double>(kWeightN, 2, 1, 0, 0, 7.9));
  EXPECT_EQ(slow.elevon_rad[0], 0.0);
  EXPECT_EQ(slow.elevon_rad[1], 0.0);
}

TEST(AllocationAirspeedTest, SaturatedElevonsAreFilledInByTheRotors) {
  // GIVEN a roll demand of 20 N m at 15 m/s, beyond the elevons' ~8 N m there
  const AllocationConfig c;
  const ControlAllocator<double> alloc(c);
  const auto in = Demand<double>(kWeightN, 20, -3, 0, 0, 15);
  // WHEN allocated
  const auto out = alloc.Allocate(in);
  // THEN the elevons are at their limit (|de| + |da| = 25 deg), the rotors give the rest,
  // and the demand is met
  EXPECT_EQ(out.status, kElevonAtLimit);
  EXPECT_TRUE(CompareNear(std::max(std::abs(out.elevon_rad[0]), std::abs(out.elevon_rad[1])),
                          c.elevon_max_rad, 0.0, 1e-12));
  EXPECT_TRUE(MeetsDemand(in, out, kRoundTripTol));
  EXPECT_TRUE(OutputIsConsistent(alloc, c, in, out));
}

// ---- Saturation and the stated priority ----

TEST(AllocationSaturationTest, ThrustBeyondTheRotorsIsReducedWithTheMomentsKept) {
  // GIVEN 300 N of thrust at hover, more than the rotors give with pitch balanced
  const AllocationConfig c;
  const ControlAllocator<double> alloc(c);
  const auto in = Demand<double>(300, 0, 0, 0);
  // WHEN allocated
  const auto out = alloc.Allocate(in);
  // THEN the rear rotor is at its maximum (it binds first: T2 = L2 u1 / (L2 cg + ly)), the
  // thrust is reduced to what that allows, and no moment is given up
  EXPECT_EQ(out.status, kRotorAtMax | kThrustReduced);
  const double k = c.torque_coeff_Nm_s2 / c.thrust_coeff_N_s2;
  const double cg = std::cos(c.rear_cant_rad), sg = std::sin(c.rear_cant_rad);
  const double ly = c.rear_rotor_offset_m * cg + k * sg;
  const double z_max = 75.0 * (c.front_rotor_offset_m * cg + ly) / c.front_rotor_offset_m;
  EXPECT_TRUE(CompareNear(out.achieved[0], z_max, 0.0, 1e-9));  // 179.12 N
  EXPECT_TRUE(CompareNear(Thrusts(out)[2], 75.0, 0.0, 1e-9));
  for (int i = 1; i < 4; ++i) EXPECT_TRUE(CompareNear(out.achieved[i], 0.0, 0.0, kRoundTripTol));
  EXPECT_TRUE(OutputIsConsistent(alloc, c, in, out));
  EXPECT_EQ(out.shortfall[0], 300 - out.achieved[0]);
}

TEST(AllocationSaturationTest, RollIsKeptAndThrustReducedAt240Newtons) {
  // GIVEN 240 N of thrust with 5 N m of roll
  const AllocationConfig c;
  const ControlAllocator<double> alloc(c);
  const auto in = Demand<double>(240, 5, 0, 0);
  // WHEN allocated
  const auto out = alloc.Allocate(in);
  // THEN the roll (and zero pitch and yaw) is achieved, the thrust is reduced
  EXPECT_EQ(out.status, kRotorAtMax | kThrustReduced);
  EXPECT_TRUE(CompareNear(out.achieved[1], 5.0, 0.0, 1e-9));
  EXPECT_TRUE(CompareNear(out.achieved[2], 0.0, 0.0, 1e-9));
  EXPECT_TRUE(CompareNear(out.achieved[3], 0.0, 0.0, 1e-9));
  EXPECT_LT(out.achieved[0], 180.0);
  EXPECT_GT(out.shortfall[0], 60.0);
  EXPECT_TRUE(OutputIsConsistent(alloc, c, in, out));
}

TEST(AllocationSaturationTest, RollBeyondTheRotorsIsScaledAndReported) {
  // GIVEN 100 N m of roll at hover (one front rotor at 75 N, the other at zero gives ~37),
  // with the thrust free to rise (airmode roll_pitch, PX4's MC_AIRMODE 1)
  AllocationConfig c;
  c.airmode = Airmode::kRollPitch;
  const ControlAllocator<double> alloc(c);
  const auto in = Demand<double>(kWeightN, 100, 0, 0);
  // WHEN allocated
  const auto out = alloc.Allocate(in);
  // THEN the roll is reduced and reported, the pitch stays zero (roll and pitch are scaled
  // together, so their ratio is kept), and the thrust moved (lowest priority)
  EXPECT_NE(out.status & kRollPitchReduced, 0u);
  EXPECT_NE(out.status & kRotorAtMax, 0u);
  EXPECT_NE(out.status & kRotorAtZero, 0u);
  EXPECT_GT(out.achieved[1], 35.0);
  EXPECT_LT(out.achieved[1], 40.0);
  EXPECT_TRUE(CompareNear(out.achieved[2], 0.0, 0.0, 1e-9));
  EXPECT_TRUE(CompareNear(out.shortfall[1], 100 - out.achieved[1], 0.0, 0.0));
  EXPECT_TRUE(OutputIsConsistent(alloc, c, in, out));
  // AND with the default airmode (disabled, PX4's MC_AIRMODE 0) the thrust is not raised:
  // the roll is reduced further, in the same direction, the thrust at most the demand
  const AllocationConfig d;
  const auto off = ControlAllocator<double>(d).Allocate(in);
  EXPECT_NE(off.status & kRollPitchReduced, 0u);
  EXPECT_EQ(off.status & kThrustRaised, 0u);
  EXPECT_LE(off.achieved[0], kWeightN + 1e-9);
  EXPECT_GT(off.achieved[1], 10.0);
  EXPECT_LE(off.achieved[1], out.achieved[1] + 1e-9);
  EXPECT_TRUE(CompareNear(off.achieved[2], 0.0, 0.0, 1e-9));
  EXPECT_TRUE(OutputIsConsistent(ControlAllocator<double>(d), d, in, off));
}

TEST(AllocationSaturationTest, WithAirmodeDisabledTheThrustNeverRisesAndRollPitchNeverReverses) {
  // GIVEN the default allocation (airmode disabled, PX4's MC_AIRMODE 0) and demands across
  // and beyond the actuators' reach: thrust 0..250 N, moments up to +-80 N m, tilts 0..60 deg
  const AllocationConfig c;
  AllocationConfig r = c;
  r.airmode = Airmode::kRollPitch;
  const ControlAllocator<double> alloc(c), rising(r);
  const CounterRng rng(11, 0);
  int saturated = 0;
  for (std::uint64_t k = 0; k < 20000; ++k) {
    AllocationInput<double> in;
    in.thrust_N = 250.0 * rng.Uniform(k, 0);
    for (int i = 0; i < 3; ++i) in.moment_Nm[i] = 160.0 * (rng.Uniform(k, 1 + i) - 0.5);
    in.collective_tilt_rad = 60.0 * kDeg * rng.Uniform(k, 4);
    // WHEN allocated
    const auto out = alloc.Allocate(in);
    // THEN the achieved thrust is never above the demand (beyond the shortfall tolerance)
    EXPECT_LE(out.achieved[0], in.thrust_N + c.shortfall_tolerance) << "k " << k;
    EXPECT_EQ(out.status & kThrustRaised, 0u) << "k " << k;
    // AND with either airmode the roll/pitch achieved is never against the demand (a bug
    // this test found: 20 of 20,000 were, when the solve or the passes had not converged)
    for (const auto& o : {out, rising.Allocate(in)}) {
      EXPECT_GE(o.achieved[1] * in.moment_Nm[0] + o.achieved[2] * in.moment_Nm[1], 0.0) << "k " << k;
    }
    if (out.status & kAllocationShortfall) ++saturated;
  }
  // (most of these demands saturate: the property is exercised)
  EXPECT_GT(saturated, 10000);
}

TEST(AllocationSaturationTest, RollAndPitchAreScaledTogether) {
  // GIVEN roll 80 and pitch 40 N m at hover, both beyond reach
  const AllocationConfig c;
  const ControlAllocator<double> alloc(c);
  const auto out = alloc.Allocate(Demand<double>(kWeightN, 80, 40, 0));
  // THEN the direction of the (roll, pitch) demand is kept
  EXPECT_NE(out.status & kRollPitchReduced, 0u);
  EXPECT_TRUE(CompareNear(out.achieved[2] / out.achieved[1], 0.5, 1e-6, 0.0));
  EXPECT_GT(out.achieved[1], 10.0);
}

TEST(AllocationSaturationTest, YawBeyondTheTiltDifferenceIsReduced) {
  // GIVEN 50 N m of yaw at hover (beyond the differential tilt's reach either way), with
  // the thrust free to rise for yaw within its 15 % band (airmode roll_pitch)
  AllocationConfig c;
  c.airmode = Airmode::kRollPitch;
  const AllocationConfig ce = WithRule(c, FrontPairRule::kEqualTilts);
  const ControlAllocator<double> alloc(c), equal(ce);
  for (double mz : {50.0, -50.0}) {
    // (with the default airmode, disabled, the thrust stays at the demand: the yaw is
    // reduced further, delta at its limit, roll and pitch kept)
    const AllocationConfig d;
    const auto off = ControlAllocator<double>(d).Allocate(Demand<double>(kWeightN, 0, 0, mz));
    EXPECT_EQ(off.status, kTiltDiffAtLimit | kYawReduced) << mz;
    EXPECT_TRUE(CompareNear(off.achieved[0], kWeightN, 0.0, 1e-9)) << mz;
    EXPECT_GT(off.achieved[3] * mz, 0.0);
    const auto in = Demand<double>(kWeightN, 0, 0, mz);
    // WHEN allocated (default kAlongCollective, and kEqualTilts)
    const auto out = alloc.Allocate(in);
    const auto eq = equal.Allocate(in);
    // THEN delta is at its limit, yaw is reduced, roll and pitch are kept, and the thrust
    // was raised by the 15 % yaw may claim (the yaw authority grows with the thrust)
    EXPECT_EQ(out.status, kTiltDiffAtLimit | kYawReduced | kThrustRaised) << mz;
    EXPECT_TRUE(CompareNear(std::abs(out.delta_rad), c.tilt_diff_max_rad, 0.0, 1e-12));
    EXPECT_TRUE(CompareNear(out.achieved[0], 1.15 * kWeightN, 0.0, 1e-9)) << mz;
    EXPECT_TRUE(CompareNear(out.achieved[1], 0.0, 0.0, 1e-9));
    EXPECT_TRUE(CompareNear(out.achieved[2], 0.0, 0.0, 1e-9));
    EXPECT_GT(out.achieved[3] * mz, 0.0);  // in the demanded direction
    EXPECT_TRUE(OutputIsConsistent(alloc, c, in, out));
    // AND with equal tilts the same, the tilts a_c +- delta at the differential limit
    EXPECT_EQ(eq.status, kTiltDiffAtLimit | kYawReduced | kThrustRaised) << mz;
    EXPECT_TRUE(CompareNear(std::abs(0.5 * (eq.tilt_rad[0] - eq.tilt_rad[1])),
                            c.tilt_diff_max_rad, 0.0, 1e-12));
    EXPECT_TRUE(OutputIsConsistent(equal, ce, in, eq));
    // AND the realigned tilts give that yaw and thrust with no force across the collective
    EXPECT_TRUE(AlongCollectiveMatchesEqualTilts(alloc, c, 0.0, out, eq)) << mz;
  }
}

TEST(AllocationSaturationTest, UnboundedYawPriorityRaisesTheThrustAsFarAsNeeded) {
  // GIVEN yaw +2 N m at hover: attainable only with more thrust (delta at 15 deg)
  const auto in = Demand<double>(kWeightN, 0, 0, 2);
  // WHEN the thrust may rise (airmode roll_pitch) but only 15 % for yaw (default band)
  AllocationConfig c;
  c.airmode = Airmode::kRollPitch;
  const auto bounded = ControlAllocator<double>(c).Allocate(in);
  // THEN the yaw is reduced and the thrust is at +15 %
  EXPECT_EQ(bounded.status, kTiltDiffAtLimit | kYawReduced | kThrustRaised);
  EXPECT_TRUE(CompareNear(bounded.achieved[0], 1.15 * kWeightN, 0.0, 1e-9));
  // WHEN instead the order is unbounded (roll/pitch > yaw > thrust), with either rule
  AllocationConfig u;
  u.airmode = Airmode::kRollPitch;
  u.yaw_thrust_band = 1e12;
  const AllocationConfig ue = WithRule(u, FrontPairRule::kEqualTilts);
  const ControlAllocator<double> alloc(u), equal(ue);
  const auto out = alloc.Allocate(in);
  const auto eq = equal.Allocate(in);
  // THEN the yaw is achieved and the thrust raised to 149.7 N to get it
  for (const auto* o : {&out, &eq}) {
    EXPECT_EQ(o->status, kTiltDiffAtLimit | kThrustRaised);
    EXPECT_TRUE(CompareNear(o->achieved[3], 2.0, 0.0, 1e-9));
    EXPECT_TRUE(CompareNear(o->achieved[0], 149.665, 0.0, 1e-3));
  }
  EXPECT_TRUE(OutputIsConsistent(alloc, u, in, out));
  EXPECT_TRUE(OutputIsConsistent(equal, ue, in, eq));
  EXPECT_TRUE(AlongCollectiveMatchesEqualTilts(alloc, u, 0.0, out, eq));
}

TEST(AllocationSaturationTest, WhenDeltaCannotCancelTheCantYawIsGivenUpNotThrust) {
  // GIVEN a_c = -20 deg: a_1 = a_c - delta >= -30 deg leaves delta <= 10 deg, short of the
  // 12.6 deg that cancels the rear cant's yaw
  const AllocationConfig c, ce = WithRule(c, FrontPairRule::kEqualTilts);
  const ControlAllocator<double> alloc(c), equal(ce);
  const auto in = Demand<double>(kWeightN, 1, -1, 0, -20);
  // WHEN allocated (default kAlongCollective, and kEqualTilts)
  const auto out = alloc.Allocate(in);
  const auto eq = equal.Allocate(in);
  // THEN thrust, roll and pitch are met, delta is at 10 deg, the cant's residual yaw reported
  for (const auto* o : {&out, &eq}) {
    EXPECT_EQ(o->status, kTiltDiffAtLimit | kYawReduced);
    EXPECT_TRUE(CompareNear(o->achieved[0], kWeightN, 0.0, 1e-9));
    EXPECT_TRUE(CompareNear(o->achieved[1], 1.0, 0.0, 1e-9));
    EXPECT_TRUE(CompareNear(o->achieved[2], -1.0, 0.0, 1e-9));
    EXPECT_LT(o->achieved[3], -0.3);
    EXPECT_TRUE(CompareNear(-20 * kDeg - o->delta_rad, c.tilt_min_rad, 0.0, 1e-12));
  }
  // AND with equal tilts the right rotor is at the servo's lower limit
  EXPECT_TRUE(CompareNear(eq.tilt_rad[1], c.tilt_min_rad, 0.0, 1e-12));
  EXPECT_TRUE(OutputIsConsistent(equal, ce, in, eq));
  // AND along the collective the realignment tilts both rotors forward (s > 0: the pair's
  // equal-offset force across the collective pointed aft), off that limit, and leaves no force
  EXPECT_GT(out.tilt_rad[1], c.tilt_min_rad);
  EXPECT_GT(out.tilt_rad[0], eq.tilt_rad[0]);
  EXPECT_TRUE(OutputIsConsistent(alloc, c, in, out));
  EXPECT_TRUE(AlongCollectiveMatchesEqualTilts(alloc, c, -20 * kDeg, out, eq));
}

// ---- Guards ----

TEST(AllocationGuardTest, FixedWingTiltGivesNoRotorThrustAndReportsIt) {
  // GIVEN the front rotors at 90 deg (fixed-wing), hover thrust and some roll/pitch, at
  // rest and at 20 m/s
  const AllocationConfig c;
  const ControlAllocator<double> alloc(c);
  for (double va : {0.0, 20.0}) {
    const auto in = Demand<double>(kWeightN, 5, -2, 0, 90, va);
    // WHEN allocated
    const auto out = alloc.Allocate(in);
    // THEN the rotors are at zero, the tilts at 90 deg, the thrust demand is the shortfall
    EXPECT_NE(out.status & kFixedWingGuard, 0u);
    EXPECT_NE(out.status & kThrustReduced, 0u);
    EXPECT_NE(out.status & kRotorAtZero, 0u);
    for (double w : out.rotor_speed_rad_s) EXPECT_EQ(w, 0.0);
    EXPECT_TRUE(CompareNear(out.tilt_rad[0], 90 * kDeg, 0.0, 1e-15));
    EXPECT_EQ(out.shortfall[0], kWeightN);
    EXPECT_TRUE(OutputIsConsistent(alloc, c, in, out));
    if (va > 0) {
      // AND at 20 m/s the elevons give the roll and pitch
      EXPECT_TRUE(CompareNear(out.achieved[1], 5.0, 0.0, 1e-12));
      EXPECT_TRUE(CompareNear(out.achieved[2], -2.0, 0.0, 1e-12));
    } else {
      // AND at rest nothing: the moments are reported as not achieved
      EXPECT_NE(out.status & kRollPitchReduced, 0u);
      EXPECT_EQ(out.elevon_rad[0], 0.0);
    }
  }
}

TEST(AllocationGuardTest, ApproachingFixedWingTheThrustFadesContinuously) {
  // GIVEN hover demand at a_c rising towards the guard (cos a_c = 0.01, 89.43 deg)
  const AllocationConfig c;
  const ControlAllocator<double> alloc(c);
  double previous = 1e9;
  for (double tilt : {70.0, 80.0, 85.0, 88.0, 89.0, 89.4}) {
    const auto out = alloc.Allocate(Demand<double>(kWeightN, 0, 0, 0, tilt));
    // THEN the achieved thrust decreases, the moments are kept, and just below the guard
    // it is under 3 N, so the guard's switch to zero is a step of at most that
    EXPECT_LT(out.achieved[0], previous) << tilt;
    previous = out.achieved[0];
    for (int i = 1; i < 4; ++i) EXPECT_TRUE(CompareNear(out.achieved[i], 0.0, 0.0, 1e-9)) << tilt;
    EXPECT_EQ(out.status & kFixedWingGuard, 0u) << tilt;
  }
  EXPECT_LT(previous, 3.0);
}

TEST(AllocationGuardTest, NonFiniteInputsAreReplacedAndReported) {
  // GIVEN NaN and infinite inputs
  const AllocationConfig c;
  const ControlAllocator<double> alloc(c);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const AllocationInput<double> cases[] = {{nan, {0, 0, 0}, 0, 0},
                                           {kWeightN, {inf, 0, 0}, 0, 0},
                                           {kWeightN, {0, 0, 0}, nan, 0},
                                           {kWeightN, {0, 0, 0}, 0, nan},
                                           {kWeightN, {0, -inf, nan}, inf, -inf}};
  for (const auto& in : cases) {
    // WHEN allocated
    const auto out = alloc.Allocate(in);
    // THEN the input is flagged, the outputs are finite and within their limits
    EXPECT_NE(out.status & kInputInvalid, 0u);
    EXPECT_TRUE(OutputIsConsistent(alloc, c, in, out));
  }
}

TEST(AllocationGuardTest, CollectiveTiltOutsideTheRangeIsClamped) {
  const AllocationConfig c;
  const ControlAllocator<double> alloc(c);
  // GIVEN a_c = 130 deg and -45 deg WHEN allocated THEN a_c is clamped and reported
  const auto high = alloc.Allocate(Demand<double>(kWeightN, 0, 0, 0, 130));
  EXPECT_NE(high.status & kCollectiveTiltClamped, 0u);
  EXPECT_TRUE(CompareNear(high.tilt_rad[0], c.tilt_max_rad, 0.0, 1e-15));
  const auto low = alloc.Allocate(Demand<double>(kWeightN, 0, 0, 0, -45));
  EXPECT_NE(low.status & kCollectiveTiltClamped, 0u);
  EXPECT_TRUE(CompareNear(low.tilt_rad[0], c.tilt_min_rad, 0.0, 1e-15));
  EXPECT_TRUE(CompareNear(low.achieved[0], kWeightN, 0.0, 1e-9));
}

TEST(AllocationGuardTest, TheStepAllocatesNothing) {
  // GIVEN an allocator built on the host (construction may allocate; the step may not)
  const AllocationConfig c;
  const ControlAllocator<double> alloc(c);
  const ControlAllocator<float> alloc_f(c);
  // WHEN saturated and unsaturated demands are allocated many times
  const long before = g_allocations.load();
  double sink = 0;
  for (int k = 0; k < 200; ++k) {
    sink += alloc.Allocate(Demand<double>(60 + k, 100 - k, 3, -50 + k * 0.5, 0.3 * k, 0.1 * k))
                .achieved[0];
    sink += alloc_f.Allocate(Demand<float>(60 + k, 3, 2, 1, 0.3 * k, 0.1 * k)).achieved[1];
  }
  // THEN not one allocation happened
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

// ---- The front pair's force ----

TEST(AllocationFrontPairTest, ARollDemandAtHoverPushesForwardOnlyWithEqualTilts) {
  // GIVEN the vehicle's hover trim thrust (m g) with a roll demand of +-20 N m, a_c = 0, at
  // rest: T_0 - T_1 is about 2 Mx / L1 = 40 N, so one front rotor carries ~7 N
  const model::VehicleParams p;
  const AllocationConfig c = FromVehicle(p), ce = WithRule(c, FrontPairRule::kEqualTilts);
  ASSERT_EQ(c.front_pair, FrontPairRule::kAlongCollective);
  const ControlAllocator<double> alloc(c), equal(ce);
  const double weight = p.mass_kg * p.gravity_m_s2;
  for (double mx : {20.0, -20.0}) {
    const auto in = Demand<double>(weight, mx, 0, 0);
    // WHEN allocated with each rule
    const auto out = alloc.Allocate(in);
    const auto eq = equal.Allocate(in);
    // THEN both meet the demand (the solve reaches no limit)
    EXPECT_EQ(out.status & ~kFrontPairForceLeft, kAllocationOk) << mx;
    EXPECT_EQ(eq.status, kAllocationOk) << mx;
    EXPECT_TRUE(MeetsDemand(in, out, kRoundTripTol)) << mx;
    EXPECT_TRUE(MeetsDemand(in, eq, kRoundTripTol)) << mx;
    EXPECT_TRUE(AlongCollectiveMatchesEqualTilts(alloc, c, 0.0, out, eq)) << mx;
    // AND with equal tilts the front pair's body x force (the plant's model::CalcRotorWrench)
    // is (T_0 - T_1) sin(delta) (H_0 + H_1 at a_0 = -a_1 = delta), several N in the direction
    // of the roll (measured +7.8 / -10.1 N: ~0.05 m/s^2 per N m, the header's figure)
    const auto te = Thrusts(eq, ce);
    const double fx_eq = FrontPairForce(ce, eq)[0];
    EXPECT_TRUE(CompareNear(fx_eq, (te[0] - te[1]) * std::sin(eq.delta_rad), 0.0,
                            AcrossTolerance<double>())) << mx;
    EXPECT_GT(fx_eq * mx, 0.0) << mx;
    EXPECT_GT(std::abs(fx_eq), 5.0) << mx;
    // AND along the collective it is the least the servo range allows. At a_c = 0,
    // Q = H_0 + H_1 with D = H_0 - H_1 and V_i fixed by the demand, so Q = D + 2 H_1 and zero
    // needs H_1 = -D / 2, within the light rotor's range H_1 >= V_1 tan(tilt_min).
    const double fx = FrontPairForce(c, out)[0];
    const double v1 = te[1] * std::cos(eq.tilt_rad[1]);
    const double d = te[0] * std::sin(eq.tilt_rad[0]) - te[1] * std::sin(eq.tilt_rad[1]);
    const double least = std::max(0.0, d + 2 * v1 * std::tan(c.tilt_min_rad));
    if (mx < 0) {
      // -20 N m: the light rotor is the left one, tilted forward (its range is up to
      // 120 deg): the force goes, well below 0.5 N (zero to rounding; the bit is clear)
      EXPECT_EQ(least, 0.0);
      EXPECT_EQ(out.status, kAllocationOk);
      EXPECT_LT(std::abs(fx), 0.5) << mx;
      EXPECT_TRUE(CompareNear(fx, 0.0, 0.0, AcrossTolerance<double>())) << mx;
    } else {
      // +20 N m: the light right rotor (V_1 ~ 7 N) would have to tilt to about -37 deg,
      // past the servo's -30 deg: it stops there and 2.8 N are left (kFrontPairForceLeft),
      // a third of the equal tilts' 7.8 N. No allocation with this demand's V_i and D does
      // better, so "below 0.5 N" is not attainable here.
      EXPECT_GT(least, 0.5);
      EXPECT_NE(out.status & kFrontPairForceLeft, 0u);
      EXPECT_TRUE(CompareNear(out.tilt_rad[1], c.tilt_min_rad, 0.0, AngleTolerance<double>(c)));
      EXPECT_TRUE(CompareNear(fx, least, 0.0, RuleTolerance<double>())) << mx;
      EXPECT_LT(fx, 0.5 * fx_eq);
    }
    std::printf("[ measured ] roll %+.0f N m at hover: front pair x force %.3g N along the collective "
                "(least attainable %.3g N; tilts %+.2f / %+.2f deg), %.3g N with equal tilts "
                "(T0 - T1 = %.2f N, delta %.2f deg)\n",
                mx, fx, least, out.tilt_rad[0] / kDeg, out.tilt_rad[1] / kDeg, fx_eq, te[0] - te[1],
                eq.delta_rad / kDeg);
  }
}

TEST(AllocationFrontPairTest, PastNinetyDegreesTheBitIsSetOnlyWhenAForceIsLeft) {
  // (A bug this test found: past 90 deg (V_i < 0) AlignFrontPair keeps the equal-offset
  // solution, and it set kFrontPairForceLeft even when that pair has no force across the
  // collective, e.g. T_0 = T_1, where Q_0 + Q_1 = (T_0 - T_1) sin(delta) = 0.)
  // GIVEN the vehicle's allocation (30 deg differential) and the demand of T_0 = T_1 = 60 N
  // at a_c = 70 deg, delta = -25 deg (a_1 = 95 deg), rear 30 N
  const model::VehicleParams p;
  const AllocationConfig c = FromVehicle(p), ce = WithRule(c, FrontPairRule::kEqualTilts);
  const ControlAllocator<double> alloc(c), equal(ce);
  const double ac = 70 * kDeg, d = -25 * kDeg;
  const auto v = alloc.CalcRotorWrench({60.0, 60.0, 30.0}, ac + d, ac - d);
  const AllocationInput<double> in{v[0], {v[1], v[2], v[3]}, ac, 0.0};
  // WHEN allocated
  const auto out = alloc.Allocate(in);
  const auto eq = equal.Allocate(in);
  ASSERT_TRUE(PastNinetyDegrees(eq));
  // THEN the equal-offset pair has no force across the collective, and the bit says so
  const double q = ForceAcrossCollective(ce, eq, ac);
  EXPECT_LE(std::abs(q), ThrustTolerance<double>(c)) << q;
  EXPECT_EQ(out.status & kFrontPairForceLeft, 0u) << "Q_0 + Q_1 = " << q << " N";
}

// ---- Over the scalar list ----

template <typename T>
class AllocationAllScalarsTest : public ::testing::Test {};
TYPED_TEST_SUITE(AllocationAllScalarsTest, ::tricert::testing::FlightScalars);

TYPED_TEST(AllocationAllScalarsTest, RandomDemandsStayWithinTheLimits) {
  using T = TypeParam;
  // GIVEN 10000 seeded random demands, most far outside the attainable set: thrust
  // -100..400 N, moments +-150 N m, a_c -40..130 deg, Va 0..40 m/s, and every 97th
  // demand huge (1e20)
  const AllocationConfig c;
  const ControlAllocator<T> alloc(c);
  const CounterRng rng(2026, 33);
  for (std::uint64_t k = 0; k < 10000; ++k) {
    const double huge = k % 97 == 0 ? 1e20 : 1.0;
    const auto in =
        Demand<T>(huge * (-100 + 500 * rng.Uniform(k, 0)), -150 + 300 * rng.Uniform(k, 1),
                  huge * (-150 + 300 * rng.Uniform(k, 2)), -80 + 160 * rng.Uniform(k, 3),
                  -40 + 170 * rng.Uniform(k + 50000, 0), 40 * rng.Uniform(k + 50000, 1));
    // WHEN allocated
    const auto out = alloc.Allocate(in);
    // THEN every output is finite and within its limits, and achieved/shortfall are exact
    EXPECT_TRUE(OutputIsConsistent(alloc, c, in, out)) << "k " << k;
  }
}

template <typename T>
class AllocationFloatTest : public ::testing::Test {};
TYPED_TEST_SUITE(AllocationFloatTest, ::tricert::testing::ReducedPrecisionScalars);

TYPED_TEST(AllocationFloatTest, MatchesTheDoubleReference) {
  using T = TypeParam;
  // GIVEN feasible demands at a_c = 0, 30, 60 deg, with and without airspeed, and
  // saturated ones (thrust, roll and yaw beyond reach)
  const AllocationConfig c;
  const ControlAllocator<double> ref(c);
  const ControlAllocator<T> alloc(c);
  struct Case {
    double z, mx, my, mz, tilt_deg, va;
  };
  const Case cases[] = {{88.2, 0, 0, 0, 0, 0},    {120, 8, -6, -4, 0, 0}, {60, -9, 9, 0.3, 0, 0},
                        {88.2, 3, 2, -2, 30, 0},  {70, -5, 4, 0, 60, 0},  {88.2, 3, 2, 0, 0, 15},
                        {88.2, 20, -3, 0, 0, 15}, {300, 0, 0, 0, 0, 0},   {240, 5, 0, 0, 0, 0},
                        {88.2, 100, 0, 0, 0, 0},  {88.2, 0, 0, 50, 0, 0}, {88.2, 1, -1, 0, -20, 0}};
  // Tolerance: the float solve stops at float round-off like the double one at double's,
  // so the difference is float rounding of quantities up to 225 N (measured 0.5 epsilon x
  // 225 N on the feasible cases), except where roll/pitch is reduced: there the allocator
  // backs the roll/pitch scale off its vertex by 64 epsilon, and the thrust at the vertex
  // moves ~100 N per unit scale (measured 0.78 mN at roll 100 N m). So 64 float epsilons x
  // 225 N = 1.7 mN (N m) on thrusts and wrench, 16 epsilons on the angles (measured 1.2).
  const double tol_n = Tolerance<T>::Rel(64) * kScaleN;
  const double tol_rad = Tolerance<T>::Rel(16);
  double worst_n = 0, worst_rad = 0;
  for (const Case& k : cases) {
    // WHEN allocated in T and in double
    const auto in = Demand<T>(k.z, k.mx, k.my, k.mz, k.tilt_deg, k.va);
    const auto out = alloc.Allocate(in);
    const auto exp = ref.Allocate(Demand<double>(k.z, k.mx, k.my, k.mz, k.tilt_deg, k.va));
    // THEN the same status, thrusts, tilts, elevons and achieved wrench within T's tolerance
    EXPECT_EQ(out.status, exp.status) << k.z << " " << k.mx << " " << k.mz;
    const auto t = Thrusts(out), te = Thrusts(exp);
    for (int i = 0; i < 3; ++i) {
      EXPECT_TRUE(CompareNear(t[i], te[i], 0.0, tol_n)) << k.z << " rotor " << i;
      worst_n = std::max(worst_n, std::abs(t[i] - te[i]));
    }
    for (int i = 0; i < 2; ++i) {
      EXPECT_TRUE(CompareNear(out.tilt_rad[i], exp.tilt_rad[i], 0.0, tol_rad)) << k.z;
      EXPECT_TRUE(CompareNear(out.elevon_rad[i], exp.elevon_rad[i], 0.0, tol_rad)) << k.z;
      worst_rad = std::max({worst_rad, std::abs(out.tilt_rad[i] - exp.tilt_rad[i]),
                            std::abs(out.elevon_rad[i] - exp.elevon_rad[i])});
    }
    for (int i = 0; i < 4; ++i) {
      EXPECT_TRUE(CompareNear(out.achieved[i], exp.achieved[i], 0.0, tol_n)) << k.z << " " << i;
      worst_n = std::max(worst_n, std::abs(static_cast<double>(out.achieved[i]) - exp.achieved[i]));
    }
  }
  std::printf("[ measured ] float vs double: worst %.3g N (tol %.3g), %.3g rad (tol %.3g)\n",
              worst_n, tol_n, worst_rad, tol_rad);
}

// ---- Every scalar of the list (double, float, interval, MPFR) vs the double reference ----

template <typename T>
class AllocationEveryScalarTest : public ::testing::Test {};
// Not Q15.16: the allocation cannot run in its range (max 32768). The rotor speed is
// sqrt(T_i / kf) with T_i / kf ~ 3.7e5 (rad/s)^2 at hover and w_max^2 = 9.4e5, so the product
// saturates, and kf = 8.0e-5 N s^2 is 5 LSB (4.8% off). AllocationFixedPointTest below shows
// that the saturation is counted (the hazard the numerics analysis reports).
TYPED_TEST_SUITE(AllocationEveryScalarTest, ::tricert::testing::ControllerScalarsInRange);

TYPED_TEST(AllocationEveryScalarTest, FeasibleDemandsMatchTheDoubleReference) {
  using T = TypeParam;
  // GIVEN feasible demands (no limit binds) at a_c = 0, 30 and 60 deg, with and without
  // airspeed; their values are exact in every type of the list
  const AllocationConfig c;
  const ControlAllocator<double> ref(c);
  const ControlAllocator<T> alloc(c);
  struct Case {
    double z, mx, my, mz, tilt_deg, va;
  };
  const Case cases[] = {{88.25, 0, 0, 0, 0, 0},  {120, 8, -6, -4, 0, 0},  {60, -9, 9, 0.25, 0, 0},
                        {88.25, 3, 2, -2, 30, 0}, {70, -5, 4, 0, 60, 0},   {88.25, 3, 2, 0, 0, 15}};
  for (const Case& k : cases) {
    // WHEN allocated in T and in double
    const auto out = alloc.Allocate(Demand<T>(k.z, k.mx, k.my, k.mz, k.tilt_deg, k.va));
    const auto exp = ref.Allocate(Demand<double>(k.z, k.mx, k.my, k.mz, k.tilt_deg, k.va));
    if constexpr (::tricert::testing::kIsInterval<T>) {
      // THEN (interval) the step returns and says that its result is not an enclosure:
      // naive interval evaluation of the fixed Newton and regula-falsi iterations widens a
      // point demand by about a factor 2 per iteration (measured: thrusts +-50..100 N after
      // the solve), until the limit checks overlap and cannot be decided. The other bits
      // are then guesses; the outputs stay finite (clamped to their limits). (A tight
      // interval allocation needs an interval Newton operator: not done.)
      EXPECT_NE(out.status & kAllocationUndecided, 0u) << k.z;
      for (const T& w : out.rotor_speed_rad_s) {
        EXPECT_TRUE(std::isfinite(::tricert::testing::LowerBound(w)) &&
                    std::isfinite(::tricert::testing::UpperBound(w)));
      }
      continue;
    }
    // THEN the same status, and the outputs and the achieved wrench within 64 epsilons of
    // the coarser type of the scale they live on (AllocationFloatTest: the solve stops at
    // round-off)
    EXPECT_EQ(out.status, exp.status) << k.z << " " << k.mx << " " << k.tilt_deg;
    const double w_max = ref.rotor_max_speed_rad_s();
    for (int i = 0; i < 3; ++i) {
      EXPECT_TRUE(CompareNear(out.rotor_speed_rad_s[i], exp.rotor_speed_rad_s[i], 0.0,
                              Tolerance<T>::VsDouble(64) * w_max))
          << k.z << " rotor " << i;
    }
    for (int i = 0; i < 2; ++i) {
      EXPECT_TRUE(CompareNear(out.tilt_rad[i], exp.tilt_rad[i], 0.0, Tolerance<T>::VsDouble(64))) << k.z;
      EXPECT_TRUE(CompareNear(out.elevon_rad[i], exp.elevon_rad[i], 0.0, Tolerance<T>::VsDouble(64))) << k.z;
    }
    for (int i = 0; i < 4; ++i) {
      EXPECT_TRUE(CompareNear(out.achieved[i], exp.achieved[i], 0.0, Tolerance<T>::VsDouble(64) * kScaleN))
          << k.z << " " << i;
    }
  }
}

template <typename T>
class FrontPairEveryScalarTest : public ::testing::Test {};
// Not Q15.16, for the reason given at AllocationEveryScalarTest (w^2 beyond its range).
TYPED_TEST_SUITE(FrontPairEveryScalarTest, ::tricert::testing::ControllerScalarsInRange);

TYPED_TEST(FrontPairEveryScalarTest, AlignmentKeepsTheWrenchAndRemovesTheForceAcrossTheCollective) {
  using T = TypeParam;
  // GIVEN demands made attainable by construction (the forward map of in-limit settings:
  // a_c in [-30, 75] deg, delta in its window, T_i in [0, T_max]), each setting at its lower
  // limit, its upper limit or uniform inside (a third each, so that the rotor and servo
  // limits bind often), at rest; the vehicle's allocation with either rule. The flight types
  // take 6000 draws, the extended ones (interval, MPFR; ~100x slower) 150.
  const model::VehicleParams p;
  const AllocationConfig c = FromVehicle(p), ce = WithRule(c, FrontPairRule::kEqualTilts);
  const ControlAllocator<double> ref(c);
  const ControlAllocator<T> alloc(c), equal(ce);
  const CounterRng rng(2026, 34);
  constexpr bool kFlight = std::is_same_v<T, double> || std::is_same_v<T, float>;
  const std::uint64_t draws = kFlight ? 6000 : 150;
  int n = 0, force_left = 0, realigned = 0, past_ninety = 0, decided = 0;
  double worst_across = 0.0, least_left = kScaleN, worst_wrench = 0.0;
  for (std::uint64_t k = 0; k < draws; ++k) {
    const auto pick = [&](std::uint64_t j, double lo, double hi) {
      const double u = rng.Uniform(k, j);
      if (u < 1.0 / 3.0) return lo;
      if (u < 2.0 / 3.0) return hi;
      return lo + (hi - lo) * rng.Uniform(k + 10000, j);
    };
    const double ac = (-30 + 105 * rng.Uniform(k + 20000, 0)) * kDeg;
    const double d_lo = std::max(-c.tilt_diff_max_rad, c.tilt_min_rad - ac);
    const double d_hi = std::min(c.tilt_diff_max_rad, ac - c.tilt_min_rad);
    const double d = pick(1, d_lo, d_hi);
    const std::array<double, 3> t{pick(2, 0.0, c.rotor_max_thrust_N), pick(3, 0.0, c.rotor_max_thrust_N),
                                  pick(4, 0.0, c.rotor_max_thrust_N)};
    const auto v = ref.CalcRotorWrench(t, ac + d, ac - d);
    // (a_c and the demand as T holds them; the checks use a_c as T holds it)
    const AllocationInput<T> in{Cast<T>(v[0]), {Cast<T>(v[1]), Cast<T>(v[2]), Cast<T>(v[3])}, Cast<T>(ac), T(0)};
    const double ac_t = ::tricert::testing::ToDouble(in.collective_tilt_rad);
    // WHEN allocated with each rule
    const auto out = alloc.Allocate(in);
    const auto eq = equal.Allocate(in);
    ++n;
    if constexpr (::tricert::testing::kIsInterval<T>) {
      // THEN (interval) mostly the step says its result is not an enclosure
      // (AllocationEveryScalarTest: naive interval Newton widens the solve until its limit
      // checks cannot be decided), and there is no wrench to compare; where both steps
      // decided, both achieved wrenches enclose the same exact one (the realignment keeps it
      // in exact arithmetic), so they intersect. Either way the outputs stay finite, within
      // the servo range and [0, w_max].
      using ::tricert::testing::LowerBound;
      using ::tricert::testing::UpperBound;
      if (((out.status | eq.status) & kAllocationUndecided) == 0) {
        ++decided;
        for (int i = 0; i < 4; ++i) {
          EXPECT_LE(LowerBound(out.achieved[i]), UpperBound(eq.achieved[i])) << "k " << k;
          EXPECT_LE(LowerBound(eq.achieved[i]), UpperBound(out.achieved[i])) << "k " << k;
        }
      }
      const double w_max = ref.rotor_max_speed_rad_s();
      const double slack = Tolerance<T>::VsDouble(4);
      for (const T& w : out.rotor_speed_rad_s) {
        EXPECT_GE(LowerBound(w), 0.0) << "k " << k;
        EXPECT_LE(UpperBound(w), w_max * (1 + slack)) << "k " << k;
      }
      for (const T& a : out.tilt_rad) {
        EXPECT_GE(LowerBound(a), c.tilt_min_rad - slack) << "k " << k;
        EXPECT_LE(UpperBound(a), c.tilt_max_rad + slack) << "k " << k;
      }
      continue;
    } else {
      if (PastNinetyDegrees(eq)) {
        // THEN past 90 deg (a_c + |delta| > 90 deg: the vehicle's 30 deg differential) the
        // equal-offset solution stands, bit for bit, flagged when it leaves a force
        // (PastNinetyDegreesTheBitIsSetOnlyWhenAForceIsLeft checks the flag exactly)
        ++past_ninety;
        EXPECT_EQ(out.status & ~kFrontPairForceLeft, eq.status) << "k " << k;
        for (int i = 0; i < 3; ++i) EXPECT_TRUE(out.rotor_speed_rad_s[i] == eq.rotor_speed_rad_s[i]) << "k " << k;
        for (int i = 0; i < 2; ++i) EXPECT_TRUE(out.tilt_rad[i] == eq.tilt_rad[i]) << "k " << k;
        for (int i = 0; i < 4; ++i) EXPECT_TRUE(out.achieved[i] == eq.achieved[i]) << "k " << k;
        continue;
      }
      // THEN (1) the same solve and the same thrust and moments, (2) no force across the
      // collective exactly when kFrontPairForceLeft is clear, (3) tilts and speeds in range
      double across = 0;
      EXPECT_TRUE(AlongCollectiveMatchesEqualTilts(alloc, c, ac_t, out, eq, &across))
          << "k " << k << ": a_c " << ac / kDeg << " deg, delta " << d / kDeg << " deg, T " << t[0]
          << " " << t[1] << " " << t[2];
      for (int i = 0; i < 4; ++i) {
        worst_wrench = std::max(worst_wrench, std::abs(static_cast<double>(T(out.achieved[i] - eq.achieved[i]))));
      }
      if (out.status & kFrontPairForceLeft) {
        ++force_left;
        least_left = std::min(least_left, across);
      } else {
        worst_across = std::max(worst_across, across);
        // the equal-offset pair had a force to remove
        if (std::abs(ForceAcrossCollective(c, eq, ac_t)) > ThrustTolerance<T>(c)) ++realigned;
      }
    }
  }
  if constexpr (::tricert::testing::kIsInterval<T>) {
    std::printf("[ measured ] interval: %d of %d draws decided by both rules\n", decided, n);
  } else {
    // AND the draws exercise both outcomes
    EXPECT_GT(realigned, n / 4);
    EXPECT_GT(force_left, 0);
    std::printf("[ measured ] %d attainable demands: %d realigned, %d with a force left (least %.3g N), "
                "%d past 90 deg; worst |Q0 + Q1| with the bit clear %.3g N (tol %.3g + %.3g); worst "
                "wrench change %.3g (tol %.3g)\n",
                n, realigned, force_left, least_left, past_ninety, worst_across, ThrustTolerance<T>(c),
                AcrossTolerance<T>(), worst_wrench, RuleTolerance<T>());
  }
}

TYPED_TEST(AllocationEveryScalarTest, HugeAndTinyInputsUseTheTypesGuards) {
  using T = TypeParam;
  // GIVEN demands at and beyond the type's input limit (ScalarTraits<T>::kInputLimit)
  const AllocationConfig c;
  const ControlAllocator<T> alloc(c);
  const double limit = ScalarTraits<T>::kInputLimit;
  // WHEN allocated THEN a demand at the limit counts as invalid (replaced by 0: zero
  // thrust, rotors at zero), one just below it is capped and is not
  const auto out = alloc.Allocate(Demand<T>(limit, 0, 0, 0));
  EXPECT_NE(out.status & kInputInvalid, 0u);
  EXPECT_TRUE(CompareNear(out.achieved[0], 0.0, 0.0, Tolerance<T>::VsDouble(64) * kScaleN));
  const auto big = alloc.Allocate(Demand<T>(limit / 2, 0, 0, 0));
  EXPECT_EQ(big.status & kInputInvalid, 0u);
  EXPECT_NE(big.status & kThrustReduced, 0u);
}

#if defined(TRICERT_EXTENDED_SCALARS)
// ---- Q15.16: where the allocation leaves the range, and that it is counted ----

TEST(AllocationFixedPointTest, RotorSpeedSquaredSaturatesAndIsCounted) {
  using Q16 = ::tricert::testing::Q16;
  const double q16_max = static_cast<double>(Q16::Max());
  // GIVEN the shipped allocation and a hover demand (88.25 N, no moment), whose rotor speeds
  // the double allocation finds with w^2 = T_i / kf beyond Q15.16's largest value
  const AllocationConfig c;
  const ControlAllocator<double> ref(c);
  const auto exp = ref.Allocate(Demand<double>(88.25, 0, 0, 0));
  ASSERT_GT(exp.rotor_speed_rad_s[0] * exp.rotor_speed_rad_s[0], q16_max);
  // WHEN allocated in Q15.16, the event counters reset before the step
  const ControlAllocator<Q16> alloc(c);
  auto& events = ::tricert::firmware::FixedEventCounters();
  events.Reset();
  const auto out = alloc.Allocate(Demand<Q16>(88.25, 0, 0, 0));
  // THEN the step counted saturations (the hazard is reported, not hidden), and the rotor
  // speed it returns is the square root of the saturated value, sqrt(32768) = 181 rad/s,
  // not the 600-odd rad/s the demand needs: the thrust it achieves is far below the demand
  std::printf("[ measured ] Q15.16 hover allocation: %llu overflow events; w0 = %.2f rad/s "
              "(double: %.2f), achieved thrust %.2f N (double: %.2f N)\n",
              static_cast<unsigned long long>(events.overflow),
              static_cast<double>(out.rotor_speed_rad_s[0]), exp.rotor_speed_rad_s[0],
              static_cast<double>(out.achieved[0]), exp.achieved[0]);
  EXPECT_GT(events.overflow, 0u);
  EXPECT_LE(static_cast<double>(out.rotor_speed_rad_s[0]), std::sqrt(q16_max) + 1.0);
  EXPECT_LT(static_cast<double>(out.achieved[0]), 0.5 * exp.achieved[0]);
}
#endif

}  // namespace
}  // namespace tricert::controller
