// Tests of model/rotation.h: the body-to-NED rotation of doc 01 s1 (Z-Y-X Euler angles,
// FRD body, NED world), its transpose, the Euler-angle kinematics of doc 01 s3 and the
// thrust-direction terms of doc 01 s4, in double and in float.

#include "model/rotation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tests/common/compare.h"

namespace tricert::model {
namespace {

using ::tricert::testing::CompareNear;
using ::tricert::testing::Tolerance;

constexpr double kPi = std::numbers::pi;

template <typename T>
class RotationTest : public ::testing::Test {};
using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(RotationTest, Scalars);

/// Attitudes over the flight envelope and beyond (|theta| < pi/2), in rad.
constexpr double kAttitudes[][3] = {{0, 0, 0},        {0.1, -0.1, 0.2},  {-0.7, 0.4, 2.9},
                                    {1.2, -1.3, -2.5}, {3.0, 0.05, -0.4}, {-2.2, 1.1, 1.7}};

template <typename T>
Vector3<T> V3(double a, double b, double c) {
  return {static_cast<T>(a), static_cast<T>(b), static_cast<T>(c)};
}

template <typename T>
::testing::AssertionResult VectorNear(const Vector3<T>& actual, const Vector3<double>& expected, double abs_tol) {
  for (int i = 0; i < 3; ++i) {
    auto r = CompareNear(static_cast<double>(actual[i]), expected[i], 0.0, abs_tol);
    if (!r) return r << " (component " << i << ")";
  }
  return ::testing::AssertionSuccess();
}

TYPED_TEST(RotationTest, RotatesTheBodyAxesAsDoc01Says) {
  using T = TypeParam;
  const double tol = Tolerance<T>::Rel(8);
  // GIVEN roll pi/2 (right wing down) THEN the body y axis (right wing) points down
  EXPECT_TRUE(VectorNear(ToNed(BodyToNed(T(kPi / 2), T(0), T(0)), V3<T>(0, 1, 0)), {0, 0, 1}, tol));
  // GIVEN pitch pi/2 (nose up) THEN the body x axis (nose) points up (-down)
  EXPECT_TRUE(VectorNear(ToNed(BodyToNed(T(0), T(kPi / 2), T(0)), V3<T>(1, 0, 0)), {0, 0, -1}, tol));
  // GIVEN yaw pi/2 (nose right) THEN the nose points east
  EXPECT_TRUE(VectorNear(ToNed(BodyToNed(T(0), T(0), T(kPi / 2)), V3<T>(1, 0, 0)), {0, 1, 0}, tol));
  // GIVEN yaw pi/2 then pitch pi/2 (Z first, then Y) THEN the nose points up, the right
  // wing south (the yawed-then-pitched body's y axis is still the yawed one: -north)
  const Matrix3<T> r = BodyToNed(T(0), T(kPi / 2), T(kPi / 2));
  EXPECT_TRUE(VectorNear(ToNed(r, V3<T>(1, 0, 0)), {0, 0, -1}, tol));
  EXPECT_TRUE(VectorNear(ToNed(r, V3<T>(0, 1, 0)), {-1, 0, 0}, tol));
  // GIVEN level flight heading north THEN body and NED coincide
  const Matrix3<T> id = BodyToNed(T(0), T(0), T(0));
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) EXPECT_EQ(id[i][j], T(i == j ? 1 : 0)) << i << j;
  }
}

TYPED_TEST(RotationTest, IsOrthonormalWithDeterminantOne) {
  using T = TypeParam;
  for (const auto& a : kAttitudes) {
    // GIVEN an attitude WHEN R is formed THEN R R^T = I and det R = +1 (a rotation, no
    // reflection), to a few rounding steps of T
    const Matrix3<T> r = BodyToNed(T(a[0]), T(a[1]), T(a[2]));
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        double dot = 0.0;
        for (int k = 0; k < 3; ++k) dot += static_cast<double>(r[i][k]) * static_cast<double>(r[j][k]);
        EXPECT_TRUE(CompareNear(dot, i == j ? 1.0 : 0.0, 0.0, Tolerance<T>::Rel(16))) << i << j;
      }
    }
    const auto d = [&](int i, int j) { return static_cast<double>(r[i][j]); };
    const double det = d(0, 0) * (d(1, 1) * d(2, 2) - d(1, 2) * d(2, 1)) -
                       d(0, 1) * (d(1, 0) * d(2, 2) - d(1, 2) * d(2, 0)) +
                       d(0, 2) * (d(1, 0) * d(2, 1) - d(1, 1) * d(2, 0));
    EXPECT_TRUE(CompareNear(det, 1.0, 0.0, Tolerance<T>::Rel(16)));
  }
}

TYPED_TEST(RotationTest, TransposeIsTheInverse) {
  using T = TypeParam;
  const Vector3<T> v = V3<T>(1.5, -2.25, 0.75);
  for (const auto& a : kAttitudes) {
    // GIVEN a vector WHEN it is taken to NED and back (and back and forth) THEN it returns
    const Matrix3<T> r = BodyToNed(T(a[0]), T(a[1]), T(a[2]));
    EXPECT_TRUE(VectorNear(ToBody(r, ToNed(r, v)), {1.5, -2.25, 0.75}, Tolerance<T>::Rel(32)));
    EXPECT_TRUE(VectorNear(ToNed(r, ToBody(r, v)), {1.5, -2.25, 0.75}, Tolerance<T>::Rel(32)));
    // ... and ToBody is the product with the transpose, element by element
    const Vector3<T> b = ToBody(r, v);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(b[i], r[0][i] * v[0] + r[1][i] * v[1] + r[2][i] * v[2]);
  }
}

TYPED_TEST(RotationTest, GravityInTheBodyFrame) {
  using T = TypeParam;
  const double g = 9.8, tol = Tolerance<T>::Rel(16) * g;
  const auto gravity_body = [](double phi, double theta, double psi) {
    return ToBody(BodyToNed(T(phi), T(theta), T(psi)), V3<T>(0, 0, 9.8));
  };
  // GIVEN level attitude (any heading) THEN gravity is along +z_b
  EXPECT_TRUE(VectorNear(gravity_body(0, 0, 1.3), {0, 0, g}, tol));
  // GIVEN nose up by 30 deg THEN gravity pulls backwards along -x_b: (-g sin, 0, g cos)
  EXPECT_TRUE(VectorNear(gravity_body(0, kPi / 6, -0.4), {-g / 2, 0, g * std::sqrt(3.0) / 2}, tol));
  // GIVEN right wing down by 30 deg THEN gravity pulls to the right: (0, g sin, g cos)
  EXPECT_TRUE(VectorNear(gravity_body(kPi / 6, 0, 2.0), {0, g / 2, g * std::sqrt(3.0) / 2}, tol));
  // GIVEN inverted (roll pi) THEN gravity is along -z_b
  EXPECT_TRUE(VectorNear(gravity_body(kPi, 0, 0), {0, 0, -g}, tol));
  // GIVEN any attitude THEN it is g (-sin theta, sin phi cos theta, cos phi cos theta), the
  // plant's m g R^T e3 (the third row of R)
  for (const auto& a : kAttitudes) {
    const Vector3<double> expected{-g * std::sin(a[1]), g * std::sin(a[0]) * std::cos(a[1]),
                                   g * std::cos(a[0]) * std::cos(a[1])};
    EXPECT_TRUE(VectorNear(gravity_body(a[0], a[1], a[2]), expected, tol));
  }
}

TYPED_TEST(RotationTest, FloatAgreesWithDouble) {
  using T = TypeParam;
  for (const auto& a : kAttitudes) {
    const Matrix3<double> rd = BodyToNed(a[0], a[1], a[2]);
    const Matrix3<T> rt = BodyToNed(T(a[0]), T(a[1]), T(a[2]));
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        EXPECT_TRUE(CompareNear(static_cast<double>(rt[i][j]), rd[i][j], 0.0, Tolerance<T>::Rel(16))) << i << j;
      }
    }
  }
}

TYPED_TEST(RotationTest, EulerRatesAreTheRotationsDerivative) {
  using T = TypeParam;
  for (const auto& a : kAttitudes) {
    // GIVEN body rates w WHEN the Euler angles move at EulerRatesFromBodyRates(w) THEN R
    // moves as dR/dt = R [w]x (the body-frame angular velocity), checked by a central
    // difference in double
    const Vector3<double> w{0.3, -0.5, 0.8};
    const Vector3<T> e = EulerRatesFromBodyRates(T(a[0]), T(a[1]), V3<T>(w[0], w[1], w[2]));
    const double h = 1e-6;
    const Matrix3<double> rp = BodyToNed(a[0] + h * static_cast<double>(e[0]), a[1] + h * static_cast<double>(e[1]),
                                         a[2] + h * static_cast<double>(e[2]));
    const Matrix3<double> rm = BodyToNed(a[0] - h * static_cast<double>(e[0]), a[1] - h * static_cast<double>(e[1]),
                                         a[2] - h * static_cast<double>(e[2]));
    const Matrix3<double> r = BodyToNed(a[0], a[1], a[2]);
    const double wx[3][3] = {{0, -w[2], w[1]}, {w[2], 0, -w[0]}, {-w[1], w[0], 0}};
    // The difference quotient has an O(h^2) error and 2 eps/h of rounding; T's rounding of
    // the Euler rates scales with their size (1/cos(theta) near theta = 1.3)
    const double tol = 1e-8 + Tolerance<T>::Rel(64) / std::cos(a[1]);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        double expected = 0.0;
        for (int k = 0; k < 3; ++k) expected += r[i][k] * wx[k][j];
        EXPECT_TRUE(CompareNear((rp[i][j] - rm[i][j]) / (2 * h), expected, 0.0, tol)) << i << j;
      }
    }
    // ... and BodyRatesFromEulerRates inverts it
    EXPECT_TRUE(VectorNear(BodyRatesFromEulerRates(T(a[0]), T(a[1]), e), w, Tolerance<T>::Rel(64) / std::cos(a[1])));
  }
}

TYPED_TEST(RotationTest, EulerRatesAtKnownAttitudes) {
  using T = TypeParam;
  const double tol = Tolerance<T>::Rel(8);
  // GIVEN level attitude THEN the Euler rates are the body rates
  EXPECT_TRUE(VectorNear(EulerRatesFromBodyRates(T(0), T(0), V3<T>(0.1, 0.2, 0.3)), {0.1, 0.2, 0.3}, tol));
  // GIVEN roll pi/2 THEN a body pitch rate q turns the heading (psi' = q) and a yaw rate r
  // lowers the nose (theta' = -r)
  EXPECT_TRUE(VectorNear(EulerRatesFromBodyRates(T(kPi / 2), T(0), V3<T>(0, 0.2, 0.3)), {0, -0.3, 0.2}, tol));
  // GIVEN pitch 45 deg THEN a yaw rate r rolls the Euler angles too: phi' = tan(theta) r
  EXPECT_TRUE(VectorNear(EulerRatesFromBodyRates(T(0), T(kPi / 4), V3<T>(0, 0, 0.5)),
                         {0.5, 0, 0.5 * std::sqrt(2.0)}, Tolerance<T>::Rel(16)));
}

TYPED_TEST(RotationTest, ThrustDirectionIsMinusTheBodyZAxis) {
  using T = TypeParam;
  for (const auto& a : kAttitudes) {
    // GIVEN an attitude WHEN ux, uy are taken THEN they are the north and east parts of
    // -z_b in NED (doc 01 s4), as written there
    T ux{}, uy{};
    ThrustDirection(T(a[0]), T(a[1]), T(a[2]), &ux, &uy);
    const Vector3<T> up = ToNed(BodyToNed(T(a[0]), T(a[1]), T(a[2])), V3<T>(0, 0, -1));
    EXPECT_EQ(ux, up[0]);
    EXPECT_EQ(uy, up[1]);
    const double cf = std::cos(a[0]), sf = std::sin(a[0]), st = std::sin(a[1]), cp = std::cos(a[2]),
                 sp = std::sin(a[2]);
    EXPECT_TRUE(CompareNear(static_cast<double>(ux), -(cf * st * cp + sf * sp), 0.0, Tolerance<T>::Rel(16)));
    EXPECT_TRUE(CompareNear(static_cast<double>(uy), -(cf * st * sp - sf * cp), 0.0, Tolerance<T>::Rel(16)));
  }
  // GIVEN hover THEN there is no horizontal thrust; nose down by 10 deg heading north
  // THEN the thrust points forward (north)
  T ux{}, uy{};
  ThrustDirection(T(0), T(0), T(0.7), &ux, &uy);
  EXPECT_EQ(ux, T(0));
  EXPECT_EQ(uy, T(0));
  ThrustDirection(T(0), T(-10 * kPi / 180), T(0), &ux, &uy);
  EXPECT_GT(ux, T(0));
}

}  // namespace
}  // namespace tricert::model
