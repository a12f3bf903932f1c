// Tests of verify/lyapunov.h: the tangent BLF, the error bound it implies, the paper's
// printed (logarithmic) bound and the envelope B(t) (doc 01 s5).

#include "verify/lyapunov.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <tuple>
#include <vector>

#include "tests/common/compare.h"

namespace tricert::verify {
namespace {

using tricert::testing::CompareNear;
using Tol = tricert::testing::Tolerance<double>;

TEST(LyapunovTest, TangentBoundIsTightOnTheE1Axis) {
  // GIVEN V = V(e1, 0, 0, 0): all of V is in the barrier term (kb^2/pi) tan(pi e1^2/(2 kb^2))
  for (double kb : {0.5, 0.35, 1.0}) {
    for (double frac : {-0.9, -0.3, 1e-3, 0.1, 0.6, 0.99, 0.999}) {
      const double e1 = frac * kb;
      const double v = TangentBlfLyapunov(e1, 0.0, 0.0, 0.0, kb);
      // WHEN the bound is taken at B = V THEN it returns |e1|: tan and atan invert each
      // other, so the bound is tight there (to a few rounding steps; near kb the tan is
      // ill-conditioned but atan undoes exactly that amplification)
      EXPECT_TRUE(CompareNear(TangentBlfErrorBound(v, kb), std::abs(e1), Tol::Rel(16), 0.0))
          << "kb " << kb << ", e1 " << e1;
    }
  }
  EXPECT_EQ(TangentBlfErrorBound(TangentBlfLyapunov(0.0, 0.0, 0.0, 0.0, 0.5), 0.5), 0.0);
}

TEST(LyapunovTest, OtherStatesAddToVButNotToTheBarrierTerm) {
  // GIVEN e1 with nonzero e2, dtilde, ef WHEN V is evaluated THEN they add their squares / 2
  const double kb = 0.5, e1 = 0.2;
  const double v0 = TangentBlfLyapunov(e1, 0.0, 0.0, 0.0, kb);
  EXPECT_TRUE(CompareNear(v0, kb * kb / std::numbers::pi * std::tan(std::numbers::pi * e1 * e1 / (2 * kb * kb)),
                          Tol::Rel(8), 0.0));
  EXPECT_TRUE(CompareNear(TangentBlfLyapunov(e1, 0.3, -0.4, 1.2, kb), v0 + 0.5 * (0.09 + 0.16 + 1.44),
                          Tol::Rel(8), 0.0));
  // ... so the bound from that V is looser than |e1| (V bounds the whole state).
  EXPECT_GT(TangentBlfErrorBound(TangentBlfLyapunov(e1, 0.3, -0.4, 1.2, kb), kb), e1);
}

TEST(LyapunovTest, TangentBoundStaysBelowKbAndGrowsWithB) {
  // GIVEN B from 0 to 1e12 kb^2
  for (double kb : {0.35, 0.5, 1.0}) {
    std::vector<double> bs{0.0};
    for (double b = 1e-12; b <= 1e12 * kb * kb; b *= 1.7) bs.push_back(b);
    double previous = -1.0;
    for (double b : bs) {
      // WHEN the bound is taken THEN it is below kb and strictly increasing in B
      const double bound = TangentBlfErrorBound(b, kb);
      EXPECT_LT(bound, kb) << "B " << b << ", kb " << kb;
      EXPECT_GT(bound, previous) << "B " << b << ", kb " << kb;
      previous = bound;
    }
    EXPECT_EQ(TangentBlfErrorBound(0.0, kb), 0.0);
    // Non-decreasing over a fine grid, into the region where the bound rounds to kb.
    previous = 0.0;
    for (double b = 1e-6; b < 1e300; b *= 1.01) {
      const double bound = TangentBlfErrorBound(b, kb);
      ASSERT_GE(bound, previous) << "B " << b;
      ASSERT_LE(bound, kb) << "B " << b;
      previous = bound;
    }
    // Never above kb and never NaN, even for B = inf.
    EXPECT_LE(TangentBlfErrorBound(std::numeric_limits<double>::infinity(), kb), kb);
    EXPECT_FALSE(std::isnan(TangentBlfErrorBound(1e308, kb)));
  }
}

TEST(LyapunovTest, TangentBoundIsStrictlyBelowKbForHugeB) {
  // GIVEN a huge envelope B, e.g. from an initial error within 1e-15 kb of kb: from
  // B ~ 5e14 kb^2 on, 1 - (2/pi) atan(pi B / kb^2) is below 2^-53 and kb sqrt(...) rounds
  // to kb itself (the bug fixed in 779c342: the bound returned exactly kb, contradicting the
  // documented strict "< kb", so a caller certifying with bound < kb got false)
  for (double kb : {0.5, 0.35, 1.0, 1e-3}) {
    for (double b : {1e15, 1e20, 1e300, std::numeric_limits<double>::infinity()}) {
      // WHEN the bound is taken THEN it is strictly below kb; where the exact bound is
      // within rounding of kb (B >= 1e20 kb^2: 1 - bound/kb ~ 1e-21), the largest double below
      const double bound = TangentBlfErrorBound(b * kb * kb, kb);
      EXPECT_LT(bound, kb) << "B " << b << " kb^2, kb " << kb;
      if (b >= 1e20) {
        EXPECT_EQ(bound, std::nextafter(kb, 0.0)) << "B " << b << " kb^2, kb " << kb;
      }
    }
    // ... and just below the rounding threshold it is still the exact (smaller) bound
    EXPECT_LT(TangentBlfErrorBound(1e12 * kb * kb, kb), std::nextafter(kb, 0.0)) << "kb " << kb;
  }
}

TEST(LyapunovTest, VAndItsPiecesAgainstHandValues) {
  // GIVEN kb = 0.5 and e1 at the points where tan(s) is known in closed form:
  // s = pi e1^2 / (2 kb^2) = pi/8, pi/4, pi/3 for e1^2 = kb^2/4, kb^2/2, 2 kb^2/3
  const double kb = 0.5, pi = std::numbers::pi;
  const double kb2_pi = kb * kb / pi;  // 0.0795774715459476...
  struct Case {
    double e1, s, barrier;
  };
  const Case cases[] = {
      {kb / 2, pi / 8, kb2_pi * (std::sqrt(2.0) - 1.0)},    // tan(pi/8) = sqrt(2) - 1
      {kb / std::sqrt(2.0), pi / 4, kb2_pi},                // tan(pi/4) = 1
      {kb * std::sqrt(2.0 / 3.0), pi / 3, kb2_pi * std::sqrt(3.0)},  // tan(pi/3) = sqrt(3)
  };
  for (const Case& c : cases) {
    // WHEN the argument, the barrier term and V are evaluated
    // THEN they are the hand values, V adding (e2^2 + dtilde^2 + ef^2)/2 = 0.845 for
    // (0.3, -0.4, 1.2), and the barrier term alone at e2 = dtilde = ef = 0; V is even in e1
    EXPECT_TRUE(CompareNear(TangentBlfArgument(c.e1, kb), c.s, Tol::Rel(8), 0.0)) << c.e1;
    EXPECT_TRUE(CompareNear(TangentBlfBarrier(c.e1, kb), c.barrier, Tol::Rel(16), 0.0)) << c.e1;
    EXPECT_EQ(TangentBlfLyapunov(c.e1, 0.0, 0.0, 0.0, kb), TangentBlfBarrier(c.e1, kb)) << c.e1;
    EXPECT_TRUE(CompareNear(TangentBlfLyapunov(c.e1, 0.3, -0.4, 1.2, kb), c.barrier + 0.845, Tol::Rel(16), 0.0))
        << c.e1;
    EXPECT_EQ(TangentBlfLyapunov(-c.e1, 0.3, -0.4, 1.2, kb), TangentBlfLyapunov(c.e1, 0.3, -0.4, 1.2, kb));
  }
  // ... 0 at the origin, and for small e1 the quadratic e1^2/2 (tan s ~ s)
  EXPECT_EQ(TangentBlfLyapunov(0.0, 0.0, 0.0, 0.0, kb), 0.0);
  EXPECT_TRUE(CompareNear(TangentBlfBarrier(1e-4, kb), 0.5e-8, 1e-6, 0.0));
}

TEST(LyapunovTest, PapersLogarithmicBoundDiffersFromTheTangentOne) {
  // GIVEN kb = 0.5, B = 0.1 (values from mpmath at 30 digits):
  //   tangent kb sqrt((2/pi) atan(pi B/kb^2)) = 0.378183203494878
  //   log     kb sqrt(1 - exp(-2 B/kb^2))     = 0.371036061550215
  // so the paper's printed bound is 0.00715 (1.9 %) tighter than what its BLF implies: it
  // claims more than the tangent BLF proves.
  const double kb = 0.5, b = 0.1;
  const double tangent = TangentBlfErrorBound(b, kb);
  const double log_bound = LogBlfErrorBound(b, kb);
  EXPECT_TRUE(CompareNear(tangent, 0.378183203494878125, Tol::Rel(16), 0.0));
  EXPECT_TRUE(CompareNear(log_bound, 0.371036061550214553, Tol::Rel(16), 0.0));
  EXPECT_TRUE(CompareNear(tangent - log_bound, 0.00714714194466357, 1e-12, 0.0));
  // Both vanish at B = 0 and stay below kb. For small B both are sqrt(2 B) to first order;
  // their relative difference is B / (2 kb^2) to second order (log: 1 - B/(2 kb^2), tangent:
  // 1 - (pi B/kb^2)^2 / 6).
  EXPECT_EQ(LogBlfErrorBound(0.0, kb), 0.0);
  const double small = 1e-4;
  const double rel_diff = (TangentBlfErrorBound(small, kb) - LogBlfErrorBound(small, kb)) /
                          TangentBlfErrorBound(small, kb);
  EXPECT_TRUE(CompareNear(rel_diff, small / (2 * kb * kb), 0.01, 0.0));
  // Below B ~ 0.5 kb^2 (0.13 here) the log bound is the smaller one, i.e. it claims more than
  // the tangent BLF proves; above it the larger (it tends to kb like exp(-2 B/kb^2), the
  // tangent one like 1/B): at B = 4 kb^2, 0.4999 vs 0.4872.
  for (double bb : {1e-3, 0.01, 0.1}) {
    EXPECT_GT(TangentBlfErrorBound(bb, kb), LogBlfErrorBound(bb, kb)) << "B " << bb;
  }
  EXPECT_LT(TangentBlfErrorBound(1.0, kb), LogBlfErrorBound(1.0, kb));
  EXPECT_LT(LogBlfErrorBound(1.0, kb), kb);
}

TEST(LyapunovTest, EnvelopeStartsAtV0AndTendsToMOverRho) {
  // GIVEN V0, rho, M (paper: V' <= -rho V + M)
  for (const auto& [v0, rho, m] : {std::tuple{2.0, 1.0, 0.5}, std::tuple{0.1, 0.3285, 0.2},
                                   std::tuple{1.5, 2.0, 3.0}}) {
    const double ss = m / rho;
    // WHEN evaluated THEN B(0) = V0 and B(t) -> M/rho, monotonically from V0's side
    EXPECT_TRUE(CompareNear(LyapunovEnvelope(v0, rho, m, 0.0), v0, Tol::Rel(4), 0.0));
    EXPECT_TRUE(CompareNear(LyapunovEnvelope(v0, rho, m, 50.0 / rho), ss, Tol::Rel(4), 0.0));
    EXPECT_TRUE(CompareNear(LyapunovEnvelope(v0, rho, m, 1.0 / rho), ss + (v0 - ss) * std::exp(-1.0),
                            Tol::Rel(8), 0.0));
    double previous = LyapunovEnvelope(v0, rho, m, 0.0);
    for (double t = 0.1; t < 20.0; t += 0.1) {
      const double b = LyapunovEnvelope(v0, rho, m, t);
      if (v0 > ss) {
        EXPECT_LE(b, previous);
        EXPECT_GE(b, ss);
      } else {
        EXPECT_GE(b, previous);
        EXPECT_LE(b, ss);
      }
      previous = b;
    }
  }
  // V0 = M/rho is a fixed point.
  EXPECT_TRUE(CompareNear(LyapunovEnvelope(0.5, 1.0, 0.5, 3.0), 0.5, Tol::Rel(4), 0.0));
}

}  // namespace
}  // namespace tricert::verify
