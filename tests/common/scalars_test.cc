// Tests of common/scalars.h: the comparison helpers every branch of `T` code goes through.

#include "common/scalars.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace tricert {
namespace {

template <typename T>
class ScalarHelpersTest : public ::testing::Test {};
using HelperScalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(ScalarHelpersTest, HelperScalars);

TYPED_TEST(ScalarHelpersTest, ClampReportsOnlyWhenItClamps) {
  using T = TypeParam;
  // GIVEN [-1, 2] and values below, inside, on the ends of and above it
  bool clamped = false;
  // WHEN clamped THEN the value is kept inside (ends included) and the flag stays false...
  EXPECT_EQ(Clamp(T(0.5), T(-1), T(2), &clamped), T(0.5));
  EXPECT_EQ(Clamp(T(-1), T(-1), T(2), &clamped), T(-1));
  EXPECT_EQ(Clamp(T(2), T(-1), T(2), &clamped), T(2));
  EXPECT_FALSE(clamped);
  // ...and outside the value goes to the nearer end with the flag set
  EXPECT_EQ(Clamp(T(-3), T(-1), T(2), &clamped), T(-1));
  EXPECT_TRUE(clamped);
  clamped = false;
  EXPECT_EQ(Clamp(T(5), T(-1), T(2), &clamped), T(2));
  EXPECT_TRUE(clamped);
  // AND the flag is sticky (several clamps can share it) and optional
  EXPECT_EQ(Clamp(T(0), T(-1), T(2), &clamped), T(0));
  EXPECT_TRUE(clamped);
  EXPECT_EQ(Clamp(T(9), T(-1), T(2)), T(2));
}

TYPED_TEST(ScalarHelpersTest, MinMaxAbs) {
  using T = TypeParam;
  // GIVEN pairs in both orders WHEN Min/Max/Abs THEN the expected member
  EXPECT_EQ(Min(T(1), T(2)), T(1));
  EXPECT_EQ(Min(T(2), T(1)), T(1));
  EXPECT_EQ(Max(T(1), T(2)), T(2));
  EXPECT_EQ(Max(T(2), T(1)), T(2));
  EXPECT_EQ(Abs(T(-3.5)), T(3.5));
  EXPECT_EQ(Abs(T(3.5)), T(3.5));
  EXPECT_TRUE(IsLess(T(1), T(2)));
  EXPECT_FALSE(IsLess(T(2), T(2)));
}

TYPED_TEST(ScalarHelpersTest, CastAndEpsilonMatchTheType) {
  using T = TypeParam;
  // GIVEN a double without an exact representation WHEN cast THEN it rounds to nearest T
  EXPECT_EQ(Cast<T>(0.1), static_cast<T>(0.1));
  // AND Epsilon<T>() is the type's machine epsilon (2^-52 or 2^-23)
  EXPECT_EQ(Epsilon<T>(), std::ldexp(1.0, 1 - std::numeric_limits<T>::digits));
}

}  // namespace
}  // namespace tricert
