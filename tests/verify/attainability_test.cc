// Tests of verify/attainability.h: the attainable moment set (doc 02 s4) and the trajectory
// check. Conventions are controller/allocation.h's; the known-answer case (fixed tilt, thrust
// free: a parallelepiped) is checked against an independent forward model written with
// cross products, as in tests/controller/allocation_test.cc.

#include "verify/attainability.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "common/errors.h"
#include "common/rng.h"
#include "controller/allocation.h"
#include "model/trim.h"
#include "model/vehicle_params.h"
#include "tests/common/compare.h"

namespace tricert::verify {
namespace {

using ::testing::HasSubstr;
using ::tricert::testing::CompareNear;
using ::tricert::testing::Tolerance;
using controller::AllocationConfig;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kInf = std::numeric_limits<double>::infinity();
using Vec = std::array<double, 3>;

Vec Sub(const Vec& a, const Vec& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double Dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec Cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double Norm(const Vec& a) { return std::sqrt(Dot(a, a)); }

/// The flight configuration: model::VehicleParams through the allocator's FromVehicle.
AllocationConfig Flight() { return controller::FromVehicle(model::VehicleParams{}); }

/// Moment (Mx, My, Mz) of unit thrust on rotor i at front tilts a0, a1: r_i x d_i -
/// s_i (km/kf) d_i, written independently of the allocator (its header's conventions).
Vec Column(const AllocationConfig& c, int i, double a0, double a1) {
  const double l1 = c.front_rotor_spacing_m, l2 = c.front_rotor_offset_m;
  const double l3 = c.rear_rotor_offset_m, g3 = c.rear_cant_rad;
  const double ratio = c.torque_coeff_Nm_s2 / c.thrust_coeff_N_s2;
  const std::array<Vec, 3> r{Vec{l2, -l1 / 2, 0}, Vec{l2, l1 / 2, 0}, Vec{-l3, 0, 0}};
  const std::array<Vec, 3> d{Vec{std::sin(a0), 0, -std::cos(a0)},
                             Vec{std::sin(a1), 0, -std::cos(a1)},
                             Vec{0, std::sin(g3), -std::cos(g3)}};
  const std::array<double, 3> spin{+1, -1, +1};
  const Vec m = Cross(r[i], d[i]);
  return {m[0] - spin[i] * ratio * d[i][0], m[1] - spin[i] * ratio * d[i][1],
          m[2] - spin[i] * ratio * d[i][2]};
}

/// The exact parallelepiped {A T : T in [0, Tmax]^3}, A = [m_0 m_1 m_2]: for each i the
/// unit normal n_i of the faces T_i = 0 and T_i = Tmax (n_i . m_i > 0), with the faces
/// -n_i . m <= 0 and n_i . m <= Tmax n_i . m_i.
struct Parallelepiped {
  std::array<Vec, 3> col{};
  std::array<Facet, 6> facets{};
  double volume{0};
  double tmax{0};
  Vec Map(const std::array<double, 3>& t) const {
    Vec m{};
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) m[j] += col[i][j] * t[i];
    }
    return m;
  }
  /// The exact signed margin: min over the six faces of (offset - n . m).
  double Margin(const Vec& m) const {
    double v = kInf;
    for (const Facet& f : facets) v = std::min(v, f.offset - Dot(f.normal, m));
    return v;
  }
};

/// The exact Euclidean distance from m to the parallelepiped, by its faces: the nearest
/// point A T minimises |A T - m|^2 over the box, so its free coordinates (those strictly
/// inside (0, Tmax)) solve the least-squares problem with the others fixed at 0 or Tmax.
/// Every choice of fixed coordinates and values is solved (Cramer's rule on the normal
/// equations, at most 3x3) and the feasible solutions compared.
double ExactDistance(const Parallelepiped& p, const Vec& m) {
  double best = kInf;
  for (int code = 0; code < 27; ++code) {  // each coordinate: 0 free, 1 at 0, 2 at Tmax
    std::array<int, 3> how{code % 3, code / 3 % 3, code / 9};
    std::array<double, 3> t{};
    std::vector<int> free;
    Vec rhs = m;
    for (int i = 0; i < 3; ++i) {
      if (how[i] == 0) {
        free.push_back(i);
      } else {
        t[i] = how[i] == 1 ? 0.0 : p.tmax;
        for (int j = 0; j < 3; ++j) rhs[j] -= p.col[i][j] * t[i];
      }
    }
    const std::size_t n = free.size();
    if (n > 0) {
      // Normal equations G x = b, G_ab = col_a . col_b, b_a = col_a . rhs.
      std::array<std::array<double, 3>, 3> g{};
      std::array<double, 3> b{};
      for (std::size_t a = 0; a < n; ++a) {
        b[a] = Dot(p.col[free[a]], rhs);
        for (std::size_t c = 0; c < n; ++c) g[a][c] = Dot(p.col[free[a]], p.col[free[c]]);
      }
      const auto det = [&](const std::array<std::array<double, 3>, 3>& q) {
        if (n == 1) return q[0][0];
        if (n == 2) return q[0][0] * q[1][1] - q[0][1] * q[1][0];
        return q[0][0] * (q[1][1] * q[2][2] - q[1][2] * q[2][1]) - q[0][1] * (q[1][0] * q[2][2] - q[1][2] * q[2][0]) +
               q[0][2] * (q[1][0] * q[2][1] - q[1][1] * q[2][0]);
      };
      const double d = det(g);
      bool feasible = true;
      for (std::size_t a = 0; a < n; ++a) {
        auto q = g;
        for (std::size_t r = 0; r < n; ++r) q[r][a] = b[r];
        t[free[a]] = det(q) / d;
        feasible = feasible && t[free[a]] >= 0.0 && t[free[a]] <= p.tmax;
      }
      if (!feasible) continue;
    }
    best = std::min(best, Norm(Sub(p.Map(t), m)));
  }
  return best;
}

Parallelepiped ExactParallelepiped(const AllocationConfig& c, double a0, double a1) {
  Parallelepiped p;
  p.tmax = c.rotor_max_thrust_N;
  for (int i = 0; i < 3; ++i) p.col[i] = Column(c, i, a0, a1);
  for (int i = 0; i < 3; ++i) {
    Vec n = Cross(p.col[(i + 1) % 3], p.col[(i + 2) % 3]);
    const double len = Norm(n);
    n = {n[0] / len, n[1] / len, n[2] / len};
    if (Dot(n, p.col[i]) < 0) n = {-n[0], -n[1], -n[2]};
    p.facets[2 * i] = {n, p.tmax * Dot(n, p.col[i])};
    p.facets[2 * i + 1] = {{-n[0], -n[1], -n[2]}, 0.0};
  }
  p.volume = std::abs(Dot(p.col[0], Cross(p.col[1], p.col[2]))) * p.tmax * p.tmax * p.tmax;
  return p;
}

AttainabilityOptions FixedDelta(double delta, bool thrust_constrained) {
  AttainabilityOptions o;
  o.fixed_delta_rad = delta;
  o.thrust_constrained = thrust_constrained;
  return o;
}

// ---- The known answer: fixed tilt, thrust free ----

struct TiltCase {
  const char* name;
  double ac_deg, delta_deg;
};

class ParallelepipedTest : public ::testing::TestWithParam<TiltCase> {};

INSTANTIATE_TEST_SUITE_P(Tilts, ParallelepipedTest,
                         ::testing::Values(TiltCase{"Ac0Delta0", 0, 0}, TiltCase{"Ac0Delta12", 0, 12.62},
                                           TiltCase{"Ac30Delta10", 30, 10},
                                           TiltCase{"Ac75DeltaMinus20", 75, -20},
                                           TiltCase{"Ac100Delta15", 100, 15}),
                         [](const ::testing::TestParamInfo<TiltCase>& info) {
                           return std::string(info.param.name);
                         });

/// Tolerances of the parallelepiped comparisons, from double epsilon: each vertex is a sum of
/// up to three products (a few roundings of magnitude |vertex|); a face normal is the cross
/// product of two vertex differences, whose relative error is that of the differences times
/// 1 / sin(angle between them) (the condition of the cross product), and the merged facet's
/// normal is a sum of two such. 64 epsilon covers the rounding steps with margin.
struct Tolerances {
  double normal, offset, volume;
};
Tolerances ParallelepipedTolerances(const Parallelepiped& p) {
  double inv_sin = 1.0, extent = 0.0;
  for (int i = 0; i < 3; ++i) {
    const Vec a = p.col[(i + 1) % 3], b = p.col[(i + 2) % 3];
    inv_sin = std::max(inv_sin, Norm(a) * Norm(b) / Norm(Cross(a, b)));
    extent += Norm(p.col[i]) * p.tmax;
  }
  // The volume is a sum of 12 triple products about the centroid, each rounded to a few
  // epsilon of the product of its vectors' lengths (<= the columns' x Tmax): an absolute
  // error, large against |det A| when the columns are nearly coplanar (a_c = 0).
  const double prod = Norm(p.col[0]) * Norm(p.col[1]) * Norm(p.col[2]) * std::pow(p.tmax, 3);
  const double normal = Tolerance<double>::Rel(64) * inv_sin;
  return {normal, normal * extent + Tolerance<double>::Rel(64) * extent, Tolerance<double>::Rel(64) * prod};
}

TEST_P(ParallelepipedTest, FacetsAndVolumeAreTheExactOnes) {
  // GIVEN fixed front tilts a_c +- delta, the thrust free, no airspeed (no elevons)
  const AllocationConfig c = Flight();
  const double ac = GetParam().ac_deg * kDeg, delta = GetParam().delta_deg * kDeg;
  const Parallelepiped exact = ExactParallelepiped(c, ac + delta, ac - delta);
  const Tolerances tol = ParallelepipedTolerances(exact);
  // WHEN the set is built
  const AttainableMomentSet set(c, {ac, 0.0, 0.0}, FixedDelta(delta, false));
  // THEN it is the parallelepiped image of the thrust cube: 6 facets (12 triangles merged),
  // each an exact face (unit outward normal and offset), and volume |det A| Tmax^3
  ASSERT_EQ(set.Dimension(), 3);
  ASSERT_EQ(set.FacetCount(), 6u);
  EXPECT_EQ(set.Vertices().size(), 8u);
  std::array<int, 6> matched{};
  for (const Facet& f : set.Facets()) {
    EXPECT_TRUE(CompareNear(Norm(f.normal), 1.0, 0.0, Tolerance<double>::Rel(4)));
    int best = 0;
    for (int k = 1; k < 6; ++k) {
      if (Dot(f.normal, exact.facets[k].normal) > Dot(f.normal, exact.facets[best].normal)) best = k;
    }
    ++matched[best];
    for (int j = 0; j < 3; ++j) {
      EXPECT_TRUE(CompareNear(f.normal[j], exact.facets[best].normal[j], 0.0, tol.normal))
          << "facet " << best << " normal[" << j << "]";
    }
    EXPECT_TRUE(CompareNear(f.offset, exact.facets[best].offset, 0.0, tol.offset)) << "facet " << best;
  }
  for (int k = 0; k < 6; ++k) EXPECT_EQ(matched[k], 1) << "exact face " << k;
  EXPECT_TRUE(CompareNear(set.Volume(), exact.volume, 0.0, tol.volume));
}

TEST_P(ParallelepipedTest, RandomPointsAreClassifiedAndMarginsAreExact) {
  // GIVEN the parallelepiped case and random thrusts inside and outside the cube
  const AllocationConfig c = Flight();
  const double ac = GetParam().ac_deg * kDeg, delta = GetParam().delta_deg * kDeg;
  const Parallelepiped exact = ExactParallelepiped(c, ac + delta, ac - delta);
  const Tolerances tol = ParallelepipedTolerances(exact);
  const AttainableMomentSet set(c, {ac, 0.0, 0.0}, FixedDelta(delta, false));
  const CounterRng rng(2026, 41);
  const double tmax = exact.tmax;
  for (std::uint64_t k = 0; k < 500; ++k) {
    // WHEN T is inside the cube by at least 1 % of Tmax
    std::array<double, 3> t_in{};
    for (int i = 0; i < 3; ++i) t_in[i] = tmax * (0.01 + 0.98 * rng.Uniform(k, i));
    const Vec m_in = exact.Map(t_in);
    // THEN A T is inside, and its margin is the exact distance to the boundary
    EXPECT_TRUE(set.Contains(m_in)) << "k = " << k;
    EXPECT_TRUE(CompareNear(set.SignedDistance(m_in), exact.Margin(m_in), 0.0, tol.offset)) << "k = " << k;
    // WHEN one thrust is outside [0, Tmax] by 2 % to 50 % of Tmax (A is invertible, so A T
    // is outside the parallelepiped)
    std::array<double, 3> t_out = t_in;
    const int i = static_cast<int>(rng.Bits(k, 3) % 3);
    const double excess = tmax * (0.02 + 0.48 * rng.Uniform(k + 100000, 0));
    t_out[i] = rng.Uniform(k + 100000, 1) < 0.5 ? -excess : tmax + excess;
    const Vec m_out = exact.Map(t_out);
    // THEN it is outside and its margin is minus its exact Euclidean distance to the set:
    // at least the largest plane violation, at most the distance to a point of the set
    EXPECT_FALSE(set.Contains(m_out)) << "k = " << k;
    const double margin = set.SignedDistance(m_out);
    EXPECT_TRUE(CompareNear(margin, -ExactDistance(exact, m_out), 0.0, tol.offset)) << "k = " << k;
    EXPECT_LE(margin, exact.Margin(m_out) + tol.offset) << "k = " << k;
    std::array<double, 3> t_clamped = t_out;
    for (double& v : t_clamped) v = std::clamp(v, 0.0, tmax);
    EXPECT_LE(-margin, Norm(Sub(m_out, exact.Map(t_clamped))) + tol.offset) << "k = " << k;
  }
}

// ---- The flight case: thrust constrained, delta sampled ----

/// (u1, M) of a hover trim command through the allocator's forward map, and its delta.
struct HoverDemand {
  double u1;
  Vec moment;
  double delta;
};
HoverDemand HoverTrimDemand() {
  const model::VehicleParams p;
  const model::TrimResult trim = model::SolveHoverTrim(p);
  EXPECT_TRUE(trim.converged) << trim.message;
  const controller::ControlAllocator<double> alloc(controller::FromVehicle(p));
  controller::AllocationOutput<double> out;
  out.rotor_speed_rad_s = trim.command.rotor_speed_rad_s;
  out.tilt_rad = trim.command.tilt_rad;
  out.elevon_rad = trim.command.elevon_rad;
  const auto w = alloc.CalcProducedWrench(out, 0.0);
  return {w[0], {w[1], w[2], w[3]}, 0.5 * (out.tilt_rad[0] - out.tilt_rad[1])};
}

TEST(AttainableMomentSetTest, HoverTrimNeedsTheDifferentialTilt) {
  // GIVEN the hover trim at collective tilt 0 (rear cant 20 deg in y-z): its rotor wrench is
  // the thrust u1 = m g cos(phi) with zero moment, at delta = +12.6 deg
  const HoverDemand hover = HoverTrimDemand();
  std::printf("hover trim: u1 = %.6f N, moment (%.3e, %.3e, %.3e) N m, delta = %.4f deg\n", hover.u1,
              hover.moment[0], hover.moment[1], hover.moment[2], hover.delta / kDeg);
  EXPECT_TRUE(CompareNear(hover.u1, 9.0 * 9.8 * std::cos(8.15 * kDeg), 0.0, 0.05));
  EXPECT_LT(Norm(hover.moment), 1e-9);
  // WHEN the set is built at the trim's a_c and thrust, delta sampled over its window
  const AllocationConfig c = Flight();
  const AttainableMomentSet set(c, {0.0, hover.u1, 0.0});
  std::printf("hover set: %zu points, %zu facets, volume %.1f (N m)^3, margin of the trim %.4f N m\n",
              set.PointCount(), set.FacetCount(), set.Volume(), set.SignedDistance(hover.moment));
  // THEN the trim's moment is attainable with room to spare (measured 8.3 N m; the nearest
  // facet faces +yaw and -pitch, normal (-0.04, -0.46, 0.89): the cant's yaw takes 12.6 of
  // the 30 deg of delta, so +10 N m of yaw is out of reach where -10 N m is not)
  EXPECT_EQ(set.Dimension(), 3);
  EXPECT_GT(set.SignedDistance(hover.moment), 1.0);
  EXPECT_FALSE(set.Contains({0.0, 0.0, 10.0}));
  EXPECT_TRUE(set.Contains({0.0, 0.0, -10.0}));
  // AND 60 N m of pitch, twice what the rotors give about hover (L2 u1 = 30.6 N m nose up),
  // is outside by more than 25 N m
  EXPECT_FALSE(set.Contains({0.0, 60.0, 0.0}));
  EXPECT_LT(set.SignedDistance({0.0, 60.0, 0.0}), -25.0);
  EXPECT_LT(set.SignedDistance({0.0, -60.0, 0.0}), -25.0);

  // AND without differential tilt (delta fixed at 0) the zero moment is NOT attainable: the
  // slice is flat and the rear cant's yaw cannot be cancelled (margin below -1 N m)
  const AttainableMomentSet no_delta(c, {0.0, hover.u1, 0.0}, FixedDelta(0.0, true));
  EXPECT_EQ(no_delta.Dimension(), 2);
  EXPECT_LT(no_delta.SignedDistance(hover.moment), -1.0);
  // AND at the trim's own delta the (flat) slice holds the trim moment, to rounding
  const AttainableMomentSet at_trim(c, {0.0, hover.u1, 0.0}, FixedDelta(hover.delta, true));
  EXPECT_EQ(at_trim.Dimension(), 2);
  EXPECT_TRUE(at_trim.Contains(hover.moment, at_trim.flat_tolerance_Nm()))
      << at_trim.SignedDistance(hover.moment);
}

TEST(AttainableMomentSetTest, AllocatedMomentsLieInside) {
  // GIVEN random in-limit actuator settings over the whole tilt range (a_c in [-30, 120] deg,
  // delta in its window, thrusts in [0, Tmax], elevons in their limits, Va in [0, 30] m/s),
  // each at its lower limit, its upper limit or uniform inside (a third each, so that many
  // lie on the set's boundary); their wrench as the demand; the allocator
  const AllocationConfig c = Flight();
  const controller::ControlAllocator<double> alloc(c);
  AllocationConfig ce = c;
  ce.front_pair = controller::FrontPairRule::kEqualTilts;
  const controller::ControlAllocator<double> equal(ce);
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  const CounterRng rng(2026, 42);
  constexpr std::uint32_t kShort = controller::kThrustReduced | controller::kThrustRaised |
                                   controller::kYawReduced | controller::kRollPitchReduced;
  // The sampling error of 17 deltas (step 3.75 deg over the 60 deg window): between two
  // samples the attained moments may leave their hull by the sagitta of their path in delta,
  // (step^2 / 8) |d^2 M / d delta^2|. For fixed thrusts d^2 M / d delta^2 is minus the front
  // pair's moment, at most 2 Tmax (sqrt((L1/2)^2 + L2^2) + km/kf) = 94.7 N m, so 0.051 N m;
  // with the thrust constrained the slice also moves, smoothly between the breakpoints that
  // are sampled too (see the .cc). Measured worst: -0.025 N m over the 1,673 of 8,000 such
  // settings that the allocator met (144 of them on the boundary).
  const double h = 0.5 * c.front_rotor_spacing_m, l2 = c.front_rotor_offset_m;
  const double step = 2.0 * c.tilt_diff_max_rad / 16.0;
  const double sagitta = step * step / 8.0 * 2.0 * c.rotor_max_thrust_N *
                         (std::sqrt(h * h + l2 * l2) + c.torque_coeff_Nm_s2 / c.thrust_coeff_N_s2);
  int checked = 0, on_boundary = 0;
  double worst_exact = kInf, worst_sampled = kInf;
  for (std::uint64_t k = 0; k < 2000; ++k) {
    const double ac = (-30.0 + 150.0 * rng.Uniform(k, 0)) * kDeg;
    const double d_lo = std::max({-c.tilt_diff_max_rad, c.tilt_min_rad - ac, ac - c.tilt_max_rad});
    const double d_hi = std::min({c.tilt_diff_max_rad, c.tilt_max_rad - ac, ac - c.tilt_min_rad});
    const auto pick = [&](std::uint64_t j, double lo, double hi) {
      const double u = rng.Uniform(k + 2000, j);
      if (u < 1.0 / 3.0) return lo;
      if (u < 2.0 / 3.0) return hi;
      return lo + (hi - lo) * rng.Uniform(k + 3000, j);
    };
    controller::AllocationOutput<double> setting;
    const double delta = pick(0, d_lo, d_hi);
    for (int i = 0; i < 3; ++i) {
      setting.rotor_speed_rad_s[i] =
          std::sqrt(pick(1 + i, 0.0, c.rotor_max_thrust_N) / c.thrust_coeff_N_s2);
    }
    setting.tilt_rad = {ac + delta, ac - delta};
    setting.elevon_rad = {pick(2, -c.elevon_max_rad, c.elevon_max_rad),
                          pick(3, -c.elevon_max_rad, c.elevon_max_rad)};
    const double va = 30.0 * rng.Uniform(k + 1000, 3);
    const auto demand = alloc.CalcProducedWrench(setting, va);
    // WHEN the allocator meets the demand (no shortfall bit, rotors not switched off)
    const auto out = alloc.Allocate({demand[0], {demand[1], demand[2], demand[3]}, ac, va});
    if (out.status & (kShort | controller::kFixedWingGuard)) continue;
    ++checked;
    const Vec achieved{out.achieved[1], out.achieved[2], out.achieved[3]};
    const OperatingPoint op{ac, out.achieved[0], va};
    // THEN its delta (the solve's equal-offset differential: with the default front_pair =
    // kAlongCollective the tilts are realigned, no longer a_c +- delta) lies in its window,
    // and the equal-offset tilts a_c +- delta with the kEqualTilts allocation of the same
    // demand give the same wrench (the set is spanned by the equal-offset family)
    EXPECT_GE(out.delta_rad, d_lo - 4 * kEps * c.tilt_max_rad) << "k = " << k;
    EXPECT_LE(out.delta_rad, d_hi + 4 * kEps * c.tilt_max_rad) << "k = " << k;
    const auto eq = equal.Allocate({demand[0], {demand[1], demand[2], demand[3]}, ac, va});
    EXPECT_EQ(eq.delta_rad, out.delta_rad) << "k = " << k;
    EXPECT_NEAR(0.5 * (eq.tilt_rad[0] - eq.tilt_rad[1]), out.delta_rad, 4 * kEps * c.tilt_max_rad) << "k = " << k;
    for (int i = 0; i < 4; ++i) {
      // (the two rules' wrenches: 64 epsilons of 225 N, tests/controller/allocation_test.cc)
      EXPECT_NEAR(eq.achieved[i], out.achieved[i], 64 * kEps * 3 * c.rotor_max_thrust_N) << "k = " << k;
    }
    // AND its achieved moment lies in the exact set at its own delta and thrust (the slice
    // plus the elevons' parallelogram), to rounding
    const double out_delta = std::clamp(out.delta_rad, d_lo, d_hi);
    const AttainableMomentSet exact(c, op, FixedDelta(out_delta, true));
    const double m_exact = exact.SignedDistance(achieved);
    worst_exact = std::min(worst_exact, m_exact);
    if (m_exact < 1e-6) ++on_boundary;
    EXPECT_GE(m_exact, -exact.flat_tolerance_Nm()) << "k = " << k;
    // AND in the set sampled at 17 deltas (and the breakpoints) within the sampling error
    const AttainableMomentSet sampled(c, op);
    const double m_sampled = sampled.SignedDistance(achieved);
    worst_sampled = std::min(worst_sampled, m_sampled);
    EXPECT_GE(m_sampled, -sagitta) << "k = " << k << ": a_c " << ac / kDeg << " deg, delta "
                                   << out_delta / kDeg << " deg, u1 " << out.achieved[0] << " N";
  }
  std::printf("%d allocations checked (%d on the boundary); worst margin: exact slice %.3e N m, "
              "17 samples %.3e N m (allowed %.3e)\n",
              checked, on_boundary, worst_exact, worst_sampled, -sagitta);
  EXPECT_GE(checked, 200);
  EXPECT_GE(on_boundary, 20);
}

TEST(AttainableMomentSetTest, FixedDeltaSliceIsFlat) {
  // GIVEN the thrust constrained at 80 N with delta fixed (30 deg collective, 10 deg delta)
  const AllocationConfig c = Flight();
  const double ac = 30 * kDeg, delta = 10 * kDeg;
  const AttainableMomentSet set(c, {ac, 80.0, 0.0}, FixedDelta(delta, true));
  // THEN the set is a flat polygon: volume 0, its edges and the two sides of its plane as
  // facets, no crash
  EXPECT_EQ(set.Dimension(), 2);
  EXPECT_EQ(set.Volume(), 0.0);
  const std::size_t polygon = set.Vertices().size();
  EXPECT_GE(polygon, 3u);
  EXPECT_LE(polygon, 6u);  // a plane cuts a cube in at most a hexagon
  EXPECT_EQ(set.FacetCount(), polygon + 2);
  // AND a moment of a thrust setting on the slice (T_2 from the thrust constraint) is in it,
  // to rounding, while 1 N m off its plane is outside by 1 N m
  const Parallelepiped pp = ExactParallelepiped(c, ac + delta, ac - delta);
  const double t0 = 30.0, t1 = 20.0;
  const double t2 = (80.0 - t0 * std::cos(ac + delta) - t1 * std::cos(ac - delta)) / std::cos(c.rear_cant_rad);
  ASSERT_GT(t2, 0.0);
  ASSERT_LT(t2, c.rotor_max_thrust_N);
  const Vec m = pp.Map({t0, t1, t2});
  EXPECT_TRUE(set.Contains(m, set.flat_tolerance_Nm())) << set.SignedDistance(m);
  // (the plane c . A^-1 m = u1, c the thrust per unit rotor thrust; the rows of A^-1 are
  // col_1 x col_2, col_2 x col_0, col_0 x col_1 over det A)
  const std::array<double, 3> thrust_per_N{std::cos(ac + delta), std::cos(ac - delta),
                                           std::cos(c.rear_cant_rad)};
  Vec n{};
  for (int i = 0; i < 3; ++i) {
    const Vec row = Cross(pp.col[(i + 1) % 3], pp.col[(i + 2) % 3]);
    for (int j = 0; j < 3; ++j) n[j] += thrust_per_N[i] * row[j];
  }
  const double len = Norm(n);
  for (const double side : {1.0, -1.0}) {
    const Vec off{m[0] + side * n[0] / len, m[1] + side * n[1] / len, m[2] + side * n[2] / len};
    EXPECT_TRUE(CompareNear(set.SignedDistance(off), -1.0, 0.0, 1e-9)) << side;
  }
}

TEST(AttainableMomentSetTest, ZeroWidthDeltaWindowIsFlat) {
  // GIVEN no differential tilt allowed, or a_c at the tilt limit (window [0, 0])
  AllocationConfig c = Flight();
  c.tilt_diff_max_rad = 0.0;
  const AttainableMomentSet no_diff(c, {0.0, 88.0, 0.0});
  const AttainableMomentSet at_limit(Flight(), {Flight().tilt_max_rad, -10.0, 0.0});
  // THEN one exact slice: flat, without a crash
  EXPECT_EQ(no_diff.deltas().size(), 1u);
  EXPECT_EQ(no_diff.Dimension(), 2);
  EXPECT_EQ(no_diff.Volume(), 0.0);
  EXPECT_EQ(at_limit.delta_window().first, 0.0);
  EXPECT_EQ(at_limit.delta_window().second, 0.0);
  EXPECT_EQ(at_limit.Dimension(), 2);
}

TEST(AttainableMomentSetTest, UnattainableThrustGivesTheEmptySet) {
  // GIVEN a thrust above what three rotors at Tmax give (225 N), or below 0 at a_c = 0
  const AllocationConfig c = Flight();
  for (const double u1 : {1000.0, 3 * c.rotor_max_thrust_N + 1.0, -1.0}) {
    const AttainableMomentSet set(c, {0.0, u1, 20.0});
    // THEN the set is empty: no facet, every margin -infinity, nothing contained
    EXPECT_TRUE(set.IsEmpty()) << u1;
    EXPECT_EQ(set.Dimension(), -1);
    EXPECT_EQ(set.FacetCount(), 0u);
    EXPECT_EQ(set.Volume(), 0.0);
    EXPECT_EQ(set.SignedDistance({0, 0, 0}), -kInf);
    EXPECT_FALSE(set.Contains({0, 0, 0}, 1e9));
  }
}

TEST(AttainableMomentSetTest, ZeroThrustIsOnePointOrTheElevonsAlone) {
  // GIVEN zero thrust at a_c = 0 (every rotor's thrust points up: all rotors off)
  const AllocationConfig c = Flight();
  const AttainableMomentSet still(c, {0.0, 0.0, 0.0});
  // THEN without airspeed the set is the single point 0
  EXPECT_EQ(still.Dimension(), 0);
  EXPECT_TRUE(still.Contains({0, 0, 0}, still.flat_tolerance_Nm()));
  EXPECT_LT(still.SignedDistance({0.1, 0, 0}), -0.1 + still.flat_tolerance_Nm());
  // AND at 20 m/s it is the elevons' parallelogram (roll and yaw from the aileron, pitch
  // from the elevator): flat, containing the full-aileron moment
  const AttainableMomentSet flying(c, {0.0, 0.0, 20.0});
  EXPECT_EQ(flying.Dimension(), 2);
  EXPECT_EQ(flying.Vertices().size(), 4u);
  const double q = 0.5 * c.air_density_kg_m3 * 400.0;
  const Vec aileron{q * c.wing_area_m2 * c.wing_span_m * c.c_ell_delta_a * c.elevon_max_rad, 0.0,
                    q * c.wing_area_m2 * c.wing_span_m * c.c_n_delta_a * c.elevon_max_rad};
  EXPECT_TRUE(flying.Contains(aileron, flying.flat_tolerance_Nm())) << flying.SignedDistance(aileron);
}

TEST(AttainableMomentSetTest, FacetsContainEveryVertex) {
  // GIVEN sets at hover, at a_c = 60 deg and 15 m/s, and in the tilt-over-90 deg range
  const AllocationConfig c = Flight();
  for (const OperatingPoint op : {OperatingPoint{0.0, 88.0, 0.0}, OperatingPoint{60 * kDeg, 60.0, 15.0},
                                  OperatingPoint{110 * kDeg, 40.0, 25.0}}) {
    const AttainableMomentSet set(c, op);
    ASSERT_EQ(set.Dimension(), 3);
    // THEN every hull vertex satisfies every facet (the H-representation holds the hull),
    // the facets are unit and no more than the 2 V - 4 triangles of the vertices
    const auto vertices = set.Vertices();
    for (const Vec& v : vertices) EXPECT_GE(set.SignedDistance(v), 0.0);
    // AND no facet is missing: each vertex moved 1 mN m further from the centroid, along the
    // ray from it (which leaves the convex hull at the vertex), is outside
    Vec centroid{};
    for (const Vec& v : vertices) {
      for (int j = 0; j < 3; ++j) centroid[j] += v[j] / static_cast<double>(vertices.size());
    }
    for (const Vec& v : vertices) {
      const Vec d = Sub(v, centroid);
      const double len = Norm(d);
      const Vec out{v[0] + 1e-3 * d[0] / len, v[1] + 1e-3 * d[1] / len, v[2] + 1e-3 * d[2] / len};
      EXPECT_LT(set.SignedDistance(out), 0.0);
    }
    for (const Facet& f : set.Facets()) {
      EXPECT_TRUE(CompareNear(Norm(f.normal), 1.0, 0.0, Tolerance<double>::Rel(4)));
    }
    EXPECT_LE(set.FacetCount(), 2 * vertices.size() - 4);
    EXPECT_GT(set.Volume(), 0.0);
  }
}

TEST(AttainableMomentSetTest, MoreSamplesOnlyGrowTheSet) {
  // GIVEN the hover set at 9 and 17 deltas (the 9 are among the 17) and at 65 deltas
  const AllocationConfig c = Flight();
  AttainabilityOptions o9, o17, o65;
  o9.delta_samples = 9;
  o65.delta_samples = 65;
  const OperatingPoint op{45 * kDeg, 70.0, 12.0};
  const AttainableMomentSet s9(c, op, o9), s17(c, op, o17), s65(c, op, o65);
  // THEN the inner approximation grows, and every vertex of the coarser one is inside
  EXPECT_LE(s9.Volume(), s17.Volume());
  EXPECT_LE(s17.Volume(), s65.Volume());
  for (const Vec& v : s9.Vertices()) EXPECT_GE(s17.SignedDistance(v), -s17.flat_tolerance_Nm());
  std::printf("volume at 9 / 17 / 65 deltas: %.2f / %.2f / %.2f (N m)^3\n", s9.Volume(), s17.Volume(),
              s65.Volume());
}

TEST(AttainableMomentSetTest, BadInputsNameTheFieldValueAndRange) {
  const AllocationConfig c = Flight();
  const auto message = [&](const OperatingPoint& op, const AttainabilityOptions& o) -> std::string {
    try {
      const AttainableMomentSet set(c, op, o);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no exception";
  };
  EXPECT_THAT(message({2.5, 88.0, 0.0}, {}),
              HasSubstr("collective_tilt_rad = 2.5: expected a number in [tilt_min_rad, tilt_max_rad] = ["));
  EXPECT_THAT(message({0.0, std::nan(""), 0.0}, {}), HasSubstr("thrust_N = nan: expected a finite number"));
  EXPECT_THAT(message({0.0, 88.0, -1.0}, {}), HasSubstr("airspeed_m_s = -1: expected a number in [0, 340]"));
  AttainabilityOptions one;
  one.delta_samples = 1;
  EXPECT_THAT(message({0.0, 88.0, 0.0}, one), HasSubstr("delta_samples = 1: expected an integer in [2, 10000]"));
  EXPECT_THAT(message({0.0, 88.0, 0.0}, FixedDelta(1.0, true)),
              HasSubstr("fixed_delta_rad = 1: expected a number in the window ["));
  AllocationConfig bad = c;
  bad.rotor_max_thrust_N = -5.0;
  try {
    const AttainableMomentSet set(bad, {0.0, 88.0, 0.0});
    ADD_FAILURE() << "no exception";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("allocation.rotor_max_thrust_N = -5 N: expected a value > 0 N"));
  }
}

// ---- Along a trajectory ----

std::vector<AttainabilityQuery> HoverQueries(double u1, int n) {
  std::vector<AttainabilityQuery> q;
  for (int k = 0; k < n; ++k) q.push_back({0.01 * k, 0.0, u1, 0.0, {0.0, 0.0, 0.0}});
  return q;
}

TEST(TrajectoryAttainabilityTest, ReportsMarginsTimeOutsideAndWorst) {
  // GIVEN 10 hover samples 10 ms apart at one thrust, pitch demands of 0, 10, 20, 40, 60,
  // 50, 20 ... N m
  const AllocationConfig c = Flight();
  auto q = HoverQueries(88.0, 10);
  const std::array<double, 10> pitch{0, 10, 20, 40, 60, 50, 20, 0, 0, 0};
  for (int k = 0; k < 10; ++k) q[k].moment_Nm = {0.0, pitch[k], 0.0};
  // WHEN checked
  const TrajectoryAttainability r = CheckTrajectoryAttainability(c, q);
  // THEN one set serves them all, each margin is that set's, and the three samples beyond the
  // ~31 N m of pitch count 30 ms outside from t = 0.03, the worst at 60 N m (t = 0.04)
  const AttainableMomentSet set(c, {0.0, 88.0, 0.0});
  EXPECT_EQ(r.sets_built, 1u);
  ASSERT_EQ(r.samples.size(), 10u);
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(r.samples[k].margin_Nm, set.SignedDistance(q[k].moment_Nm)) << k;
    EXPECT_EQ(r.samples[k].set_built, k == 0);
    EXPECT_FALSE(r.samples[k].set_empty);
  }
  EXPECT_EQ(r.samples_outside, 3u);
  EXPECT_TRUE(CompareNear(r.time_outside_s, 0.03, 0.0, 1e-15));
  ASSERT_TRUE(r.first_outside_s.has_value());
  EXPECT_EQ(*r.first_outside_s, 0.03);
  EXPECT_EQ(r.worst_margin_t_s, 0.04);
  EXPECT_EQ(r.worst_margin_Nm, set.SignedDistance({0.0, 60.0, 0.0}));
  EXPECT_EQ(r.time_empty_s, 0.0);
}

/// The support function of a set's vertices in direction u.
double Support(const std::vector<Vec>& vertices, const Vec& u) {
  double h = -kInf;
  for (const Vec& v : vertices) h = std::max(h, Dot(u, v));
  return h;
}

/// A random walk of operating points over the flight envelope (tilt in [0, 100] deg, thrust
/// 30-140 N, airspeed 0-25 m/s) with random moment demands of up to 60 N m per axis, one
/// sample every 10 ms; steps of up to `step` times the full range per sample.
std::vector<AttainabilityQuery> RandomTrajectory(std::uint64_t seed, int n, double step) {
  const CounterRng rng(seed, 7);
  std::vector<AttainabilityQuery> q;
  double ac = 0.3, u1 = 88.0, va = 5.0;
  for (int k = 0; k < n; ++k) {
    const auto u = [&](int j) { return 2.0 * rng.Uniform(static_cast<std::uint64_t>(k), j) - 1.0; };
    ac = std::clamp(ac + step * 100 * kDeg * u(0), 0.0, 100 * kDeg);
    u1 = std::clamp(u1 + step * 110.0 * u(1), 30.0, 140.0);
    va = std::clamp(va + step * 25.0 * u(2), 0.0, 25.0);
    q.push_back({0.01 * k, ac, u1, va, {60.0 * u(3), 60.0 * u(4), 60.0 * u(5)}});
  }
  return q;
}

/// Operating points a (uniform over tilt [0, 100] deg, thrust 30-140 N, airspeed 0-25 m/s)
/// and b near it: each moved by up to 10^x of its range, x uniform in [lo, hi] (draw k of rng).
std::pair<OperatingPoint, OperatingPoint> NearbyPair(const CounterRng& rng, std::uint64_t k, double lo, double hi) {
  const double scale = std::pow(10.0, lo + (hi - lo) * rng.Uniform(k, 0));
  const OperatingPoint a{100 * kDeg * rng.Uniform(k, 1), 30.0 + 110.0 * rng.Uniform(k, 2), 25.0 * rng.Uniform(k, 3)};
  const OperatingPoint b{std::clamp(a.collective_tilt_rad + scale * 100 * kDeg * (2 * rng.Uniform(k, 4) - 1), 0.0, 100 * kDeg),
                         a.thrust_N + scale * 110.0 * (2 * rng.Uniform(k, 5) - 1),
                         std::clamp(a.airspeed_m_s + scale * 25.0 * (2 * rng.Uniform(k, 6) - 1), 0.0, 25.0)};
  return {a, b};
}

TEST(AttainableMomentSetTest, HausdorffBoundHoldsTheSupportFunctions) {
  // GIVEN pairs of operating points near each other across the envelope (steps of 0.1 %
  // to 3 % of the range), and the sets built at both
  const AllocationConfig c = Flight();
  const CounterRng rng(2026, 53);
  int compared = 0;
  for (std::uint64_t k = 0; k < 200; ++k) {
    const auto [a, b] = NearbyPair(rng, k, -3.0, -1.5);
    const AttainableMomentSet sa(c, a), sb(c, b);
    // WHEN the bound is computed from the first set to the second operating point
    const double eps = sa.HausdorffBound(b);
    EXPECT_EQ(sa.HausdorffBound(a), 0.0);
    if (!std::isfinite(eps)) continue;  // not comparable: the other set is built instead
    ++compared;
    EXPECT_EQ(sa.IsEmpty(), sb.IsEmpty()) << "k = " << k;
    if (sa.IsEmpty()) {
      EXPECT_EQ(eps, 0.0) << "k = " << k;  // two empty sets
      continue;
    }
    // THEN in 200 random directions the support functions differ by no more than it, and it
    // is not wildly loose (the largest support difference is at least 1 % of it, or it is
    // rounding)
    const auto va = sa.Vertices(), vb = sb.Vertices();
    double largest = 0.0;
    for (std::uint64_t j = 0; j < 200; ++j) {
      Vec u{2 * rng.Uniform(1000 * k + j, 7) - 1, 2 * rng.Uniform(1000 * k + j, 8) - 1, 2 * rng.Uniform(1000 * k + j, 9) - 1};
      const double len = Norm(u);
      u = {u[0] / len, u[1] / len, u[2] / len};
      const double diff = std::abs(Support(va, u) - Support(vb, u));
      largest = std::max(largest, diff);
      EXPECT_LE(diff, eps) << "k = " << k << " j = " << j;
    }
    EXPECT_TRUE(largest >= 0.01 * eps || eps < 1e-9) << "k = " << k << ": " << largest << " vs bound " << eps;
  }
  // AND most nearby pairs are comparable
  EXPECT_GT(compared, 150);
}

TEST(AttainableMomentSetTest, MarginIntervalHoldsTheBuiltSetsMargin) {
  // GIVEN pairs of nearby operating points (0.01 % to 1 % of the range apart) and random
  // moments inside and outside
  const AllocationConfig c = Flight();
  const CounterRng rng(2026, 61);
  int tighter = 0, compared = 0;
  for (std::uint64_t k = 0; k < 150; ++k) {
    const auto [a, b] = NearbyPair(rng, k, -4.0, -2.0);
    const AttainableMomentSet sa(c, a), sb(c, b);
    if (sa.Dimension() != 3 || sb.IsEmpty()) continue;
    const double eps = sa.HausdorffBound(b);
    for (std::uint64_t j = 0; j < 40; ++j) {
      const Vec m{40 * (2 * rng.Uniform(100 * k + j, 7) - 1), 40 * (2 * rng.Uniform(100 * k + j, 8) - 1),
                  40 * (2 * rng.Uniform(100 * k + j, 9) - 1)};
      // WHEN the first set bounds the margin at the second operating point
      const auto iv = sa.MarginInterval(m, b);
      ASSERT_TRUE(iv.has_value()) << "k = " << k;
      // THEN the built set's margin is inside the interval, which is no wider than the
      // Hausdorff bound's where that is finite, and mostly narrower
      const double own = sb.SignedDistance(m);
      EXPECT_LE(iv->first, own + 1e-9) << "k = " << k << " j = " << j;
      EXPECT_GE(iv->second, own - 1e-9) << "k = " << k << " j = " << j;
      if (std::isfinite(eps)) {
        ++compared;
        tighter += iv->second - iv->first < 2 * eps ? 1 : 0;
      }
    }
  }
  EXPECT_GT(tighter, compared / 2) << tighter << " of " << compared;
}

TEST(AttainableMomentSetTest, ATransportedSetIsTheBuiltOne) {
  // GIVEN pairs of operating points near each other across the envelope (as in the test
  // above), and random moments in a box 1.5 times the set's
  const AllocationConfig c = Flight();
  const CounterRng rng(2026, 59);
  int transported = 0;
  for (std::uint64_t k = 0; k < 200; ++k) {
    const auto [a, b] = NearbyPair(rng, k, -4.0, -2.0);
    const AttainableMomentSet sa(c, a), sb(c, b);
    // WHEN the first is transported to the second operating point
    const std::optional<AttainableMomentSet> t = sa.Transport(b);
    if (!t) continue;  // the structure changed: the set is built instead
    ++transported;
    // THEN it is the set built there: its volume, its vertices and the margins of 100 random
    // moments, to rounding (1e-9 N m; margins of ~10 N m)
    EXPECT_NEAR(t->Volume(), sb.Volume(), 1e-9 * sb.Volume()) << "k = " << k;
    EXPECT_EQ(t->Dimension(), 3);
    // (the same polytope: each one's vertices in the other; a transported vertex may now lie
    // on an edge or a facet, where CGAL drops it)
    const auto vt = t->Vertices(), vb = sb.Vertices();
    for (const Vec& v : vt) EXPECT_GE(sb.SignedDistance(v), -1e-9) << "k = " << k;
    for (const Vec& v : vb) EXPECT_GE(t->SignedDistance(v), -1e-9) << "k = " << k;
    Vec lo = vb.front(), hi = vb.front();
    for (const Vec& v : vb) {
      for (int j = 0; j < 3; ++j) lo[j] = std::min(lo[j], v[j]), hi[j] = std::max(hi[j], v[j]);
    }
    for (std::uint64_t j = 0; j < 100; ++j) {
      Vec m{};
      for (int i = 0; i < 3; ++i) {
        m[i] = 0.5 * (lo[i] + hi[i]) + 0.75 * (hi[i] - lo[i]) * (2 * rng.Uniform(1000 * k + j, 7 + static_cast<std::uint64_t>(i)) - 1);
      }
      EXPECT_NEAR(t->SignedDistance(m), sb.SignedDistance(m), 1e-9) << "k = " << k << " j = " << j;
    }
  }
  // AND most nearby pairs keep their structure
  EXPECT_GT(transported, 100);
}

TEST(TrajectoryAttainabilityTest, ReusedMarginsAgreeWithEachSamplesOwnSet) {
  // GIVEN random trajectories over the envelope: slow (0.1 % of the range per sample, as
  // a flight), and fast (2 %), 400 samples each with random demands
  const AllocationConfig c = Flight();
  for (const double step : {1e-3, 2e-2}) {
    const auto q = RandomTrajectory(static_cast<std::uint64_t>(1e6 * step), 400, step);
    // WHEN checked with reuse (the default) and with a CGAL set at every sample
    const TrajectoryAttainability r = CheckTrajectoryAttainability(c, q);
    TrajectoryCheckOptions every;
    every.reuse_fraction = 0.0;
    every.transport = false;  // a CGAL hull at every sample: the reference
    const TrajectoryAttainability e = CheckTrajectoryAttainability(c, q, every);
    EXPECT_EQ(e.sets_built, q.size());
    EXPECT_EQ(e.sets_transported, 0u);
    EXPECT_EQ(e.samples_bounded, 0u);
    ASSERT_EQ(r.samples.size(), q.size());
    std::size_t bounded = 0;
    for (std::size_t k = 0; k < q.size(); ++k) {
      const AttainabilitySample& x = r.samples[k];
      // THEN each margin is within its stated bound of the margin on the sample's own set,
      // the bound at most a quarter of it, and the classification is the same
      const double own = AttainableMomentSet(c, {q[k].collective_tilt_rad, q[k].thrust_N, q[k].airspeed_m_s})
                             .SignedDistance(q[k].moment_Nm);
      // (sets transported from a neighbour's are the built ones to rounding: 1e-9 N m)
      EXPECT_EQ(e.samples[k].margin_Nm, own) << k;
      EXPECT_LE(std::abs(x.margin_Nm - own), x.margin_bound_Nm + 1e-9) << "step " << step << " k = " << k;
      EXPECT_LE(x.margin_bound_Nm, 0.25 * std::abs(x.margin_Nm)) << k;
      EXPECT_EQ(x.margin_Nm < 0.0, own < 0.0) << k;
      if (x.margin_bound_Nm == 0.0) {
        EXPECT_NEAR(x.margin_Nm, own, 1e-9) << k;  // built, or transported (to rounding)
      }
      bounded += x.margin_bound_Nm > 0.0 ? 1 : 0;
    }
    EXPECT_EQ(r.samples_bounded, bounded);
    // AND the totals are the same as with a set at every sample; the worst margin is one
    // on its own set and within the 0.025 N m resolution of the least
    EXPECT_EQ(r.samples_outside, e.samples_outside);
    EXPECT_EQ(r.time_outside_s, e.time_outside_s);
    EXPECT_EQ(r.first_outside_s, e.first_outside_s);
    EXPECT_EQ(r.time_empty_s, e.time_empty_s);
    EXPECT_LE(r.worst_margin_Nm, e.worst_margin_Nm + 0.025);
    EXPECT_GE(r.worst_margin_Nm, e.worst_margin_Nm - 1e-9);
    const std::size_t w = static_cast<std::size_t>(std::llround(r.worst_margin_t_s / 0.01));
    EXPECT_NEAR(r.worst_margin_Nm, e.samples[w].margin_Nm, 1e-9);
    // AND the slow trajectory builds far fewer sets than it has samples
    if (step == 1e-3) {
      EXPECT_LT(r.sets_built, q.size() / 4) << r.sets_built;
    }
  }
}

TEST(TrajectoryAttainabilityTest, ASetIsBuiltWhereTheReusedOneCannotDecide) {
  // GIVEN hover samples whose thrust drifts by 1e-3 N per sample with a 10 N m pitch demand
  // (margin ~20 N m), and one sample demanding a pitch within 1 mN m of the limit
  const AllocationConfig c = Flight();
  auto q = HoverQueries(88.0, 8);
  for (int k = 0; k < 8; ++k) {
    q[k].thrust_N = 88.0 + 1e-3 * k;
    q[k].moment_Nm = {0.0, 10.0, 0.0};
  }
  // (the pitch limit of the first set, by bisection)
  const AttainableMomentSet first(c, {0.0, 88.0, 0.0});
  double lo = 10.0, hi = 100.0;
  for (int i = 0; i < 60; ++i) (first.SignedDistance({0.0, 0.5 * (lo + hi), 0.0}) > 0 ? lo : hi) = 0.5 * (lo + hi);
  q[6].moment_Nm = {0.0, lo - 1e-3, 0.0};
  const TrajectoryAttainability r = CheckTrajectoryAttainability(c, q);
  // THEN the first set serves the drift (bounded margins), and the sample near the limit has a
  // set of its own
  std::vector<bool> built;
  for (const auto& x : r.samples) built.push_back(x.set_built);
  EXPECT_EQ(built, (std::vector<bool>{true, false, false, false, false, false, true, false}));
  EXPECT_EQ(r.samples[0].margin_bound_Nm, 0.0);
  EXPECT_GT(r.samples[3].margin_bound_Nm, 0.0);
  EXPECT_EQ(r.samples[6].margin_bound_Nm, 0.0);
  EXPECT_EQ(r.sets_built, 2u);
  EXPECT_EQ(r.samples_bounded, 6u);
}

TEST(TrajectoryAttainabilityTest, UnattainableThrustCountsAsOutside) {
  // GIVEN a sample whose thrust no rotor setting gives (300 N > 3 Tmax)
  const AllocationConfig c = Flight();
  auto q = HoverQueries(88.0, 4);
  q[2].thrust_N = 300.0;
  const TrajectoryAttainability r = CheckTrajectoryAttainability(c, q);
  // THEN its margin is -infinity, it is the worst and the first outside, and its 10 ms are
  // counted outside and empty
  EXPECT_TRUE(r.samples[2].set_empty);
  EXPECT_EQ(r.samples[2].margin_Nm, -kInf);
  EXPECT_EQ(r.worst_margin_Nm, -kInf);
  EXPECT_EQ(r.worst_margin_t_s, 0.02);
  EXPECT_EQ(*r.first_outside_s, 0.02);
  EXPECT_TRUE(CompareNear(r.time_outside_s, 0.01, 0.0, 1e-15));
  EXPECT_TRUE(CompareNear(r.time_empty_s, 0.01, 0.0, 1e-15));
  // AND the last sample stands for the step before it
  q[2].thrust_N = 88.0;
  q[3].thrust_N = 300.0;
  EXPECT_TRUE(CompareNear(CheckTrajectoryAttainability(c, q).time_outside_s, 0.01, 0.0, 1e-15));
}

TEST(TrajectoryAttainabilityTest, BadInputsAreRefusedWithTheSample) {
  const AllocationConfig c = Flight();
  const auto message = [&](const std::vector<AttainabilityQuery>& q,
                           const TrajectoryCheckOptions& o = {}) -> std::string {
    try {
      CheckTrajectoryAttainability(c, q, o);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no exception";
  };
  EXPECT_THAT(message({}), HasSubstr("expected at least one sample, got 0"));
  auto q = HoverQueries(88.0, 3);
  q[2].t_s = q[1].t_s;
  EXPECT_THAT(message(q), HasSubstr("strictly increasing times, got t[2] = 0.01 after 0.01"));
  q = HoverQueries(88.0, 3);
  q[1].collective_tilt_rad = 3.0;
  EXPECT_THAT(message(q), HasSubstr("sample 1 (t = 0.01 s): AttainableMomentSet: collective_tilt_rad = 3"));
  TrajectoryCheckOptions o;
  o.reuse_fraction = 1.0;
  EXPECT_THAT(message(HoverQueries(88.0, 2), o), HasSubstr("reuse_fraction = 1: expected a number in [0, 1)"));
  o = {};
  o.worst_margin_resolution_Nm = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(message(HoverQueries(88.0, 2), o),
              HasSubstr("worst_margin_resolution_Nm = nan: expected a finite number >= 0"));
}

}  // namespace
}  // namespace tricert::verify
