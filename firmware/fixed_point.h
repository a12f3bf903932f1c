#pragma once
/// @file
/// The Q-format scalar of the controller list (doc 05, "Number types"; issue 13): a signed
/// value in one int32_t word with F fraction bits (Q(31-F).F), for boards without an FPU.
///
/// Semantics, for every F in [1, 30]:
///  - Saturating: + - * / negation and the conversions from double and from integers clamp
///    to the int32 range [INT32_MIN, INT32_MAX] (raw) instead of wrapping, and count the
///    event (FixedEventCounters() below).
///  - Explicit rounding of every result that drops bits: FixedRounding::kNearest adds half
///    an LSB and shifts arithmetically (round to nearest, ties toward +inf), kTruncate
///    rounds toward -inf (a bare arithmetic shift). Products and quotients go through int64
///    with the same rounding; the conversion from double rounds the same way.
///  - Division by zero gives INT32_MAX for a positive dividend, INT32_MIN for a negative one
///    and 0 for 0/0, and counts.
///  - The math (sin cos tan atan atan2 asin sqrt exp, found by argument-dependent lookup from
///    controller code) is integer-only: argument reduction in 64-bit integers, Taylor
///    polynomials with Q.62 integer coefficients, CORDIC vectoring for atan2, the digit-by-
///    digit integer square root. Each function's error bound is FixedMathErrorBound<F, R>.
///
/// Header-only, noexcept, no heap, no double inside the arithmetic (double appears only in
/// the conversions to and from double): it compiles freestanding.

#include <bit>
#include <concepts>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "common/scalars.h"

namespace tricert::firmware {

/// How a result that drops bits is rounded.
enum class FixedRounding {
  kNearest,   ///< to nearest, ties toward +inf (add half an LSB, arithmetic shift)
  kTruncate,  ///< toward -inf (arithmetic shift)
};

/// Counted events of the fixed-point arithmetic, like the IEEE exception flags but counted
/// (doc 05: "report overflow and saturation events, not only errors"). An inexact result is
/// not an event (every operation rounds).
struct FixedEvents {
  /// A result (of + - * /, negation, a conversion, exp, tan, atan2) that did not fit and
  /// was saturated.
  std::uint64_t overflow{0};
  /// A division by zero (the result saturates, or is 0 for 0/0).
  std::uint64_t division_by_zero{0};
  /// An argument outside the function's domain: sqrt of a negative (gives 0), asin of
  /// |x| > 1 (clamped to +-1), conversion of a NaN (gives 0).
  std::uint64_t domain{0};

  constexpr std::uint64_t Total() const noexcept { return overflow + division_by_zero + domain; }
  constexpr void Reset() noexcept { *this = FixedEvents{}; }
};

/// This thread's event counters (every Fixed<F, R> shares them). The analysis resets them
/// before a controller step and reads them after it.
inline FixedEvents& FixedEventCounters() noexcept {
  thread_local FixedEvents events;
  return events;
}

namespace fixed_detail {

using I64 = std::int64_t;
using U64 = std::uint64_t;

inline constexpr I64 kRawMax = std::numeric_limits<std::int32_t>::max();
inline constexpr I64 kRawMin = std::numeric_limits<std::int32_t>::min();

// Counting is skipped during constant evaluation (a constexpr constant that saturates is a
// compile-time fact, not a run-time event).
constexpr void CountOverflow() noexcept {
  if (!std::is_constant_evaluated()) ++FixedEventCounters().overflow;
}
constexpr void CountDivisionByZero() noexcept {
  if (!std::is_constant_evaluated()) ++FixedEventCounters().division_by_zero;
}
constexpr void CountDomain() noexcept {
  if (!std::is_constant_evaluated()) ++FixedEventCounters().domain;
}

/// v clamped into the int32 range, counted when it had to be.
constexpr std::int32_t Saturate(I64 v) noexcept {
  if (v > kRawMax) {
    CountOverflow();
    return static_cast<std::int32_t>(kRawMax);
  }
  if (v < kRawMin) {
    CountOverflow();
    return static_cast<std::int32_t>(kRawMin);
  }
  return static_cast<std::int32_t>(v);
}

/// v / 2^s rounded in mode R, for |v| < 1.5 2^62 and s >= 0. A shift beyond 62 is done in
/// two (floor(floor(v / 2^a) / 2^b + 1/2) = floor(v / 2^(a+b) + 1/2)), so that it rounds once.
template <FixedRounding R>
constexpr I64 ShiftRound(I64 v, int s) noexcept {
  if (s <= 0) return v;
  if (s > 62) {
    v = s - 62 >= 63 ? (v < 0 ? I64{-1} : I64{0}) : (v >> (s - 62));
    s = 62;
  }
  if constexpr (R == FixedRounding::kNearest) return (v + (I64{1} << (s - 1))) >> s;
  return v >> s;
}

/// floor(n / d) for d > 0.
constexpr I64 FloorDiv(I64 n, I64 d) noexcept {
  const I64 q = n / d;
  return (n % d != 0 && n < 0) ? q - 1 : q;
}

/// n / d rounded in mode R, for d != 0 and |n| < 2^62, |d| < 2^62.
template <FixedRounding R>
constexpr I64 DivRound(I64 n, I64 d) noexcept {
  if (d < 0) {
    n = -n;
    d = -d;
  }
  // Nearest, ties toward +inf: floor(n/d + 1/2) = floor((2n + d) / 2d).
  if constexpr (R == FixedRounding::kNearest) return FloorDiv(2 * n + d, 2 * d);
  return FloorDiv(n, d);
}

/// round(|a b| / 2^62) with the sign of a b (ties away from zero), for |a b| < 2^124: the
/// product of two Q.62 values through a 128-bit product built from 32-bit halves (the
/// Cortex-M has no __int128).
constexpr I64 MulQ62Portable(I64 a, I64 b) noexcept {
  const bool negative = (a < 0) != (b < 0);
  const U64 ua = a < 0 ? U64(0) - static_cast<U64>(a) : static_cast<U64>(a);
  const U64 ub = b < 0 ? U64(0) - static_cast<U64>(b) : static_cast<U64>(b);
  constexpr U64 kLow = 0xffffffffu;
  const U64 ll = (ua & kLow) * (ub & kLow), lh = (ua & kLow) * (ub >> 32);
  const U64 hl = (ua >> 32) * (ub & kLow), hh = (ua >> 32) * (ub >> 32);
  const U64 mid = (ll >> 32) + (lh & kLow) + (hl & kLow);
  U64 lo = (mid << 32) | (ll & kLow);
  U64 hi = hh + (lh >> 32) + (hl >> 32) + (mid >> 32);
  // + 2^61 (half of the dropped 2^62), then the bits [62, 126).
  const U64 half = U64{1} << 61;
  lo += half;
  if (lo < half) ++hi;
  const U64 m = (hi << 2) | (lo >> 62);
  return negative ? -static_cast<I64>(m) : static_cast<I64>(m);
}

/// MulQ62Portable, through the host's 128-bit multiply where there is one (the same bits:
/// tests/firmware/fixed_point_test.cc compares the two).
constexpr I64 MulQ62(I64 a, I64 b) noexcept {
#if defined(__SIZEOF_INT128__)
  const bool negative = (a < 0) != (b < 0);
  const U64 ua = a < 0 ? U64(0) - static_cast<U64>(a) : static_cast<U64>(a);
  const U64 ub = b < 0 ? U64(0) - static_cast<U64>(b) : static_cast<U64>(b);
  __extension__ typedef unsigned __int128 U128;  // (a GCC/Clang extension: no -Wpedantic note)
  const U128 p = static_cast<U128>(ua) * ub + (static_cast<U128>(1) << 61);
  const U64 r = static_cast<U64>(p >> 62);
  return negative ? -static_cast<I64>(r) : static_cast<I64>(r);
#else
  return MulQ62Portable(a, b);
#endif
}

/// floor(sqrt(n)), digit by digit (two bits of n per result bit).
constexpr U64 IsqrtFloor(U64 n) noexcept {
  U64 root = 0, bit = U64{1} << 62;
  while (bit > n) bit >>= 2;
  while (bit != 0) {
    if (n >= root + bit) {
      n -= root + bit;
      root = (root >> 1) + bit;
    } else {
      root >>= 1;
    }
    bit >>= 2;
  }
  return root;
}

/// sqrt(n) rounded in mode R (to nearest: sqrt(n) is never exactly a half-integer).
template <FixedRounding R>
constexpr U64 IsqrtRound(U64 n) noexcept {
  const U64 r = IsqrtFloor(n);
  if constexpr (R == FixedRounding::kNearest) return (n - r * r > r) ? r + 1 : r;
  return r;
}

// Q.62 coefficients of the Taylor series in f (quarter turns, |f| <= 1/2, i.e. |x| <= pi/4)
// of sin(pi/2 f) (odd powers 1..15) and cos(pi/2 f) (even powers 0..16): round(2^62
// (-1)^n (pi/2)^k / k!), computed with 300-bit arithmetic (mpmath). Truncation error below
// (pi/4)^17/17! < 2^-54 (sin) and (pi/4)^18/18! < 2^-58 (cos).
inline constexpr I64 kSinQ62[8] = {7244019458077122842,  -2978983596875621757, 367517370231208053,
                                   -21590780087563799,   739904368663792,      -16596735030340,
                                   262505142787,         -3084311801};
inline constexpr I64 kCosQ62[9] = {4611686018427387904, -5689439577989151081, 1169844122888618931,
                                   -96215822532083616,  4239339756772701,     -116223906447658,
                                   2172507535204,       -29453008147,         302801603};
// 1/n!, n = 0..12, in Q.62 (exp on |r| <= ln2/2: truncation below 0.35^13/13! < 2^-52).
inline constexpr I64 kExpQ62[13] = {
    4611686018427387904, 4611686018427387904, 2305843009213693952, 768614336404564651,
    192153584101141163,  38430716820228233,   6405119470038039,    915017067148291,
    114377133393536,     12708570377060,      1270857037706,       115532457973,
    9627704831};
// atan(2^-i), i = 0..31, in Q.61 (the CORDIC angle table).
inline constexpr I64 kAtanQ61[32] = {
    1811004864519280711, 1069098597953152948, 564882337777596249, 286743094836456889,
    143927976672616092,  72034151524184357,   36025865417378411,  18014032019027246,
    9007153442175927,    4503593900760542,    2251799097857775,   1125899817364151,
    562949942236502,     281474975312555,     140737488180565,    70368744155819,
    35184372086101,      17592186044075,      8796093022165,      4398046511099,
    2199023255551,       1099511627776,       549755813888,       274877906944,
    137438953472,        68719476736,         34359738368,        17179869184,
    8589934592,          4294967296,          2147483648,         1073741824};
inline constexpr I64 kPiQ61 = 7244019458077122842;            // round(2^61 pi)
inline constexpr U64 kTwoOverPiQ64 = 11743562013128004906ull;  // round(2^64 2/pi)
inline constexpr I64 kLn2Q56 = 49946518145322874;             // round(2^56 ln 2)
inline constexpr I64 kInvLn2Q24 = 24204406;                   // round(2^24 / ln 2)

/// x = (q + f) pi/2 with q in {0, 1, 2, 3} (mod 4) and f in [-1/2, 1/2) in Q.62.
struct Quarter {
  unsigned q;
  I64 f;
};

/// Reduces x = raw 2^-F by quarter turns: t = x 2/pi through a 95-bit product with the
/// 64-bit constant, kept modulo 4 in Q.62 (an unsigned 64-bit word wraps modulo 4 exactly).
/// Error of t: |x| 2^-65 (the constant) + 2^-62 (the truncation) quarter turns.
template <int F>
constexpr Quarter ReduceQuarter(std::int32_t raw) noexcept {
  const U64 ax = raw < 0 ? U64(0) - static_cast<U64>(static_cast<I64>(raw)) : static_cast<U64>(raw);
  const U64 p_hi = ax * (kTwoOverPiQ64 >> 32), p_lo = ax * (kTwoOverPiQ64 & 0xffffffffu);
  const U64 hi = p_hi + (p_lo >> 32), lo32 = p_lo & 0xffffffffu;  // product = hi 2^32 + lo32
  // The product is t in Q(64 + F); t in Q.62 is the product >> (F + 2), modulo 2^64.
  U64 t = (hi << (30 - F)) | (lo32 >> (F + 2));
  if (raw < 0) t = U64(0) - t;
  const U64 s = t + (U64{1} << 61);
  return Quarter{static_cast<unsigned>(s >> 62),
                 static_cast<I64>(s & ((U64{1} << 62) - 1)) - (I64{1} << 61)};
}

/// sin(pi/2 f) and cos(pi/2 f) in Q.62, for f in Q.62 with |f| <= 1/2 (Horner in f^2).
constexpr I64 SinQuarter(I64 f) noexcept {
  const I64 z = MulQ62(f, f);
  I64 p = kSinQ62[7];
  for (int n = 6; n >= 0; --n) p = kSinQ62[n] + MulQ62(p, z);
  return MulQ62(p, f);
}
constexpr I64 CosQuarter(I64 f) noexcept {
  const I64 z = MulQ62(f, f);
  I64 p = kCosQ62[8];
  for (int n = 7; n >= 0; --n) p = kCosQ62[n] + MulQ62(p, z);
  return p;
}

/// atan2(y, x) in Q.61, for |x|, |y| < 2^62 (atan2(0, 0) = 0, atan2(0, x < 0) = +pi): the
/// vector is reflected into x >= 0 (+-pi), normalised to a top bit at 2^59, rotated by 32
/// CORDIC steps (vectoring mode; the gain 1.647 keeps it below 2^62) and the remaining angle
/// (below 2^-31) added as y/x (its cube, below 2^-93, neglected). Error below 2^-52 rad.
constexpr I64 Atan2Q61(I64 y, I64 x) noexcept {
  if (x == 0 && y == 0) return 0;
  I64 offset = 0;
  if (x < 0) {
    offset = y >= 0 ? kPiQ61 : -kPiQ61;
    x = -x;
    y = -y;
  }
  const U64 m = static_cast<U64>(x > (y < 0 ? -y : y) ? x : (y < 0 ? -y : y));
  const int lead = 63 - std::countl_zero(m);
  if (lead < 59) {
    x = static_cast<I64>(static_cast<U64>(x) << (59 - lead));
    y = static_cast<I64>(static_cast<U64>(y) << (59 - lead));
  } else if (lead > 59) {
    x >>= lead - 59;
    y >>= lead - 59;
  }
  I64 z = 0;
  for (int i = 0; i < 32; ++i) {
    const I64 xs = x >> i, ys = y >> i;
    if (y > 0) {
      x += ys;
      y -= xs;
      z += kAtanQ61[i];
    } else {
      x -= ys;
      y += xs;
      z -= kAtanQ61[i];
    }
  }
  return offset + z + (y * (I64{1} << 30)) / (x >> 31);
}

/// exp(r) in Q.62 for r in Q.62, |r| <= 0.35 (Horner).
constexpr I64 ExpSmall(I64 r) noexcept {
  I64 p = kExpQ62[12];
  for (int n = 11; n >= 0; --n) p = kExpQ62[n] + MulQ62(p, r);
  return p;
}

/// Q.62 (or Q.61) value v as raw Q.F, rounded in mode R and saturated.
template <int F, FixedRounding R>
constexpr std::int32_t FromQ(I64 v, int q) noexcept {
  return Saturate(ShiftRound<R>(v, q - F));
}

/// +-num/den (num, den > 0 and < 2^63) as raw Q.F, rounded in mode R and saturated: the
/// integer part by one division, then F quotient bits by restoring long division, so that
/// the quotient is exact before its one rounding.
template <int F, FixedRounding R>
constexpr std::int32_t RatioToRaw(U64 num, U64 den, bool negative) noexcept {
  U64 q = num / den, rem = num % den;
  if (q > (U64{1} << (31 - F))) {
    CountOverflow();
    return static_cast<std::int32_t>(negative ? kRawMin : kRawMax);
  }
  for (int i = 0; i < F; ++i) {
    rem <<= 1;
    q <<= 1;
    if (rem >= den) {
      rem -= den;
      q |= 1;
    }
  }
  I64 v = static_cast<I64>(q);
  if constexpr (R == FixedRounding::kNearest) {
    // |value| = q + rem/den LSB; ties toward +inf.
    if (!negative) return Saturate(v + (2 * rem >= den ? 1 : 0));
    return Saturate(-v - (2 * rem > den ? 1 : 0));
  }
  if (!negative) return Saturate(v);
  return Saturate(-v - (rem != 0 ? 1 : 0));
}

}  // namespace fixed_detail

/// A saturating Q(31-F).F value in one int32_t word (see the file comment for the rules).
/// Trivially copyable, 4 bytes; default-constructed to 0.
template <int F, FixedRounding R = FixedRounding::kNearest>
class Fixed {
  static_assert(F >= 1 && F <= 30, "Fixed<F>: F (fraction bits) must be in [1, 30]");

 public:
  static constexpr int kFractionBits = F;
  static constexpr FixedRounding kRounding = R;

  constexpr Fixed() noexcept = default;

  /// The nearest value (kNearest) or the one below (kTruncate), saturated to the range
  /// (counted); NaN gives 0 (counted as a domain event). Explicit, so that controller code's
  /// T(0.5) and Cast<T>(config) work but no double sneaks into T arithmetic.
  explicit constexpr Fixed(double v) noexcept : raw_(FromDouble(v)) {}

  /// An integer, saturated to the range (counted).
  template <std::integral I>
  explicit constexpr Fixed(I v) noexcept : raw_(FromInteger(v)) {}

  static constexpr Fixed FromRaw(std::int32_t raw) noexcept {
    Fixed x;
    x.raw_ = raw;
    return x;
  }
  constexpr std::int32_t raw() const noexcept { return raw_; }

  /// The largest and smallest values, and one LSB (2^-F).
  static constexpr Fixed Max() noexcept { return FromRaw(std::numeric_limits<std::int32_t>::max()); }
  static constexpr Fixed Lowest() noexcept { return FromRaw(std::numeric_limits<std::int32_t>::min()); }
  static constexpr Fixed Lsb() noexcept { return FromRaw(1); }

  /// The exact value (every Q.F value with F <= 30 is a double).
  explicit constexpr operator double() const noexcept { return static_cast<double>(raw_) * kLsb; }
  /// The value rounded once to float (to nearest).
  explicit constexpr operator float() const noexcept {
    return static_cast<float>(static_cast<double>(*this));
  }

  constexpr Fixed operator+() const noexcept { return *this; }
  constexpr Fixed operator-() const noexcept {
    return FromRaw(fixed_detail::Saturate(-static_cast<fixed_detail::I64>(raw_)));
  }

  friend constexpr Fixed operator+(Fixed a, Fixed b) noexcept {
    return FromRaw(fixed_detail::Saturate(fixed_detail::I64{a.raw_} + b.raw_));
  }
  friend constexpr Fixed operator-(Fixed a, Fixed b) noexcept {
    return FromRaw(fixed_detail::Saturate(fixed_detail::I64{a.raw_} - b.raw_));
  }
  /// The exact product (int64) rounded once to Q.F, saturated.
  friend constexpr Fixed operator*(Fixed a, Fixed b) noexcept {
    return FromRaw(fixed_detail::Saturate(
        fixed_detail::ShiftRound<R>(fixed_detail::I64{a.raw_} * b.raw_, F)));
  }
  /// The exact quotient rounded once to Q.F, saturated; by zero: +-max (0/0: 0), counted.
  friend constexpr Fixed operator/(Fixed a, Fixed b) noexcept {
    if (b.raw_ == 0) {
      fixed_detail::CountDivisionByZero();
      return a.raw_ > 0 ? Max() : (a.raw_ < 0 ? Lowest() : Fixed());
    }
    return FromRaw(fixed_detail::Saturate(
        fixed_detail::DivRound<R>(fixed_detail::I64{a.raw_} * (fixed_detail::I64{1} << F), b.raw_)));
  }
  constexpr Fixed& operator+=(Fixed b) noexcept { return *this = *this + b; }
  constexpr Fixed& operator-=(Fixed b) noexcept { return *this = *this - b; }
  constexpr Fixed& operator*=(Fixed b) noexcept { return *this = *this * b; }
  constexpr Fixed& operator/=(Fixed b) noexcept { return *this = *this / b; }

  friend constexpr bool operator==(Fixed a, Fixed b) noexcept = default;
  friend constexpr auto operator<=>(Fixed a, Fixed b) noexcept = default;

 private:
  static constexpr double kScale = static_cast<double>(fixed_detail::I64{1} << F);
  static constexpr double kLsb = 1.0 / kScale;

  static constexpr std::int32_t FromDouble(double v) noexcept {
    if (!(v <= 0.0) && !(v > 0.0)) {  // NaN (no == on a double: -Wfloat-equal)
      fixed_detail::CountDomain();
      return 0;
    }
    // v 2^F is exact; with kNearest + 1/2 is exact too within the range tested first.
    double s = v * kScale;
    if constexpr (R == FixedRounding::kNearest) {
      if (s >= 2147483647.5) return fixed_detail::Saturate(fixed_detail::kRawMax + 1);
      if (s < -2147483648.5) return fixed_detail::Saturate(fixed_detail::kRawMin - 1);
      s += 0.5;
    } else {
      if (s >= 2147483648.0) return fixed_detail::Saturate(fixed_detail::kRawMax + 1);
      if (s < -2147483648.0) return fixed_detail::Saturate(fixed_detail::kRawMin - 1);
    }
    const fixed_detail::I64 i = static_cast<fixed_detail::I64>(s);  // toward zero
    return static_cast<std::int32_t>(static_cast<double>(i) > s ? i - 1 : i);  // floor
  }

  template <std::integral I>
  static constexpr std::int32_t FromInteger(I v) noexcept {
    constexpr fixed_detail::I64 kLimit = fixed_detail::I64{1} << (31 - F);
    if constexpr (std::is_signed_v<I>) {
      if (static_cast<fixed_detail::I64>(v) >= kLimit) return fixed_detail::Saturate(fixed_detail::kRawMax + 1);
      if (static_cast<fixed_detail::I64>(v) < -kLimit) return fixed_detail::Saturate(fixed_detail::kRawMin - 1);
    } else {
      if (static_cast<std::uint64_t>(v) >= static_cast<std::uint64_t>(kLimit)) {
        return fixed_detail::Saturate(fixed_detail::kRawMax + 1);
      }
    }
    return static_cast<std::int32_t>(static_cast<fixed_detail::I64>(v) * (fixed_detail::I64{1} << F));
  }

  std::int32_t raw_{0};
};

/// One error bound of a function: |computed - exact| <= abs_lsb 2^-F + rel |exact|, for every
/// argument whose exact result lies within the range (beyond it the result saturates, and
/// that is counted, not an error).
struct FixedErrorBound {
  double abs_lsb;
  double rel;
};

/// The error bounds of the Q.F math (one {abs_lsb, rel} per function), for the rigorous error
/// model of the analysis and checked by tests/firmware/fixed_point_test.cc against MPFR.
/// Every function computes its result in Q.62 (Q.61 for the angles) and rounds it once to
/// Q.F: kRoundingLsb (1/2 LSB to nearest, below 1 LSB toward -inf) plus the internal error,
/// derived below, which is below 2^-32 LSB for Q15.16.
template <int F, FixedRounding R = FixedRounding::kNearest>
struct FixedMathErrorBound {
  /// The final rounding to Q.F [LSB].
  static constexpr double kRoundingLsb = R == FixedRounding::kNearest ? 0.5 : 1.0;
  /// sin, cos: argument reduction (2^-65 |x| + 2^-62 quarter turns, x pi/2: below
  /// 2^(-34-F) + 2^-61 rad, |x| < 2^(31-F)), Taylor truncation 2^-54, 11 Q.62 roundings
  /// (2^-59): below 2^(-33-F) + 2^-52 [rad, as a value], stated as 2^-32 + 2^(F-52) LSB.
  static constexpr FixedErrorBound kSin{kRoundingLsb + detail::Pow2(-32) + detail::Pow2(F - 52), 0.0};
  static constexpr FixedErrorBound kCos{kRoundingLsb + detail::Pow2(-32) + detail::Pow2(F - 52), 0.0};
  /// tan: sin/cos of the reduced argument by an exact long division, rounded once. The
  /// relative error of the smaller of the two (below (2^(-33-F) + 2^-52) |tan| / cos(pi/4)
  /// near the pole) is the relative error of the quotient; with |tan| < 2^(31-F) (beyond, it
  /// saturates): rel = 1.5 (2^(-33-F) + 2^-52) 2^(31-F) (Q15.16: 1.4e-10, i.e. up to 0.3 LSB
  /// at the end of the range).
  static constexpr FixedErrorBound kTan{
      kRoundingLsb + detail::Pow2(-32) + detail::Pow2(F - 52),
      1.5 * (detail::Pow2(-33 - F) + detail::Pow2(-52)) * static_cast<double>(std::int64_t{1} << (31 - F))};
  /// atan, atan2: CORDIC in Q.61 (32 steps of truncated shifts on a vector of norm >= 2^59:
  /// 2^-54 rad; the table 2^-56; the last angle as y/x: 2^-57), below 2^-52 rad.
  static constexpr FixedErrorBound kAtan{kRoundingLsb + detail::Pow2(F - 52), 0.0};
  static constexpr FixedErrorBound kAtan2{kRoundingLsb + detail::Pow2(F - 52), 0.0};
  /// asin: atan2(x, sqrt((1 - x)(1 + x))) with the square root rounded to Q.31 (2^-32,
  /// times |d asin / d sqrt| = |x| <= 1) plus the CORDIC: below 2^-31 rad.
  static constexpr FixedErrorBound kAsin{kRoundingLsb + detail::Pow2(F - 31), 0.0};
  /// sqrt: the integer square root of raw 2^F, rounded once: exact before its rounding.
  static constexpr FixedErrorBound kSqrt{kRoundingLsb, 0.0};
  /// exp: 2^k exp(r), r = x - k ln2 with ln2 in Q.56 (|k| <= 65: 2^-50 on r), the Taylor
  /// polynomial 2^-52 and 13 Q.62 roundings, all relative to the result: rel = 2^-48.
  static constexpr FixedErrorBound kExp{kRoundingLsb, detail::Pow2(-48)};
};

// --- math, found by argument-dependent lookup (`using std::sin; sin(x)`) ---

template <int F, FixedRounding R>
constexpr Fixed<F, R> sin(Fixed<F, R> x) noexcept {
  const auto [q, f] = fixed_detail::ReduceQuarter<F>(x.raw());
  const fixed_detail::I64 v = (q & 1u) ? fixed_detail::CosQuarter(f) : fixed_detail::SinQuarter(f);
  return Fixed<F, R>::FromRaw(fixed_detail::FromQ<F, R>(q >= 2 ? -v : v, 62));
}

template <int F, FixedRounding R>
constexpr Fixed<F, R> cos(Fixed<F, R> x) noexcept {
  const auto [q, f] = fixed_detail::ReduceQuarter<F>(x.raw());
  const fixed_detail::I64 v = (q & 1u) ? fixed_detail::SinQuarter(f) : fixed_detail::CosQuarter(f);
  return Fixed<F, R>::FromRaw(fixed_detail::FromQ<F, R>((q == 1 || q == 2) ? -v : v, 62));
}

/// Saturates (counted) beyond the range, i.e. near the poles.
template <int F, FixedRounding R>
constexpr Fixed<F, R> tan(Fixed<F, R> x) noexcept {
  using fixed_detail::U64;
  const auto [q, f] = fixed_detail::ReduceQuarter<F>(x.raw());
  const fixed_detail::I64 s = fixed_detail::SinQuarter(f), c = fixed_detail::CosQuarter(f);
  const U64 abs_s = s < 0 ? U64(0) - static_cast<U64>(s) : static_cast<U64>(s);
  if ((q & 1u) == 0) {
    return Fixed<F, R>::FromRaw(fixed_detail::RatioToRaw<F, R>(abs_s, static_cast<U64>(c), s < 0));
  }
  // tan(x) = -cos(pi/2 f) / sin(pi/2 f); at f = 0 exactly: the pole.
  if (abs_s == 0) {
    fixed_detail::CountOverflow();
    return Fixed<F, R>::Max();
  }
  return Fixed<F, R>::FromRaw(fixed_detail::RatioToRaw<F, R>(static_cast<U64>(c), abs_s, s > 0));
}

template <int F, FixedRounding R>
constexpr Fixed<F, R> atan2(Fixed<F, R> y, Fixed<F, R> x) noexcept {
  return Fixed<F, R>::FromRaw(fixed_detail::FromQ<F, R>(fixed_detail::Atan2Q61(y.raw(), x.raw()), 61));
}

template <int F, FixedRounding R>
constexpr Fixed<F, R> atan(Fixed<F, R> x) noexcept {
  return Fixed<F, R>::FromRaw(
      fixed_detail::FromQ<F, R>(fixed_detail::Atan2Q61(x.raw(), fixed_detail::I64{1} << F), 61));
}

/// |x| > 1 is a domain event; the argument is then clamped to +-1 (asin = +-pi/2).
template <int F, FixedRounding R>
constexpr Fixed<F, R> asin(Fixed<F, R> x) noexcept {
  using fixed_detail::I64;
  using fixed_detail::U64;
  constexpr I64 kOne = I64{1} << F;
  I64 raw = x.raw();
  if (raw > kOne || raw < -kOne) {
    fixed_detail::CountDomain();
    raw = raw > 0 ? kOne : -kOne;
  }
  // sqrt(1 - x^2) in Q.31: (1 - x)(1 + x) is exact in Q.2F, shifted to Q.62.
  const U64 d = static_cast<U64>(kOne - raw) * static_cast<U64>(kOne + raw);
  const I64 c = static_cast<I64>(fixed_detail::IsqrtRound<FixedRounding::kNearest>(d << (62 - 2 * F)));
  return Fixed<F, R>::FromRaw(fixed_detail::FromQ<F, R>(fixed_detail::Atan2Q61(raw << (31 - F), c), 61));
}

/// Correctly rounded in mode R; a negative argument is a domain event and gives 0.
template <int F, FixedRounding R>
constexpr Fixed<F, R> sqrt(Fixed<F, R> x) noexcept {
  if (x.raw() < 0) {
    fixed_detail::CountDomain();
    return Fixed<F, R>();
  }
  const fixed_detail::U64 n = static_cast<fixed_detail::U64>(x.raw()) << F;
  return Fixed<F, R>::FromRaw(static_cast<std::int32_t>(fixed_detail::IsqrtRound<R>(n)));
}

/// Saturates (counted) above ln(2^(31-F)); below -45 the result is 0 (not an event: exp(-45)
/// is below 2^-64, under half an LSB of every format).
template <int F, FixedRounding R>
constexpr Fixed<F, R> exp(Fixed<F, R> x) noexcept {
  using fixed_detail::I64;
  const I64 raw = x.raw();
  if (raw > 22 * (I64{1} << F)) {  // exp(22) > 2^31 > every format's max
    fixed_detail::CountOverflow();
    return Fixed<F, R>::Max();
  }
  if (raw < -45 * (I64{1} << F)) return Fixed<F, R>();
  // k = round(x / ln2), r = x - k ln2 (|r| <= ln2/2 + 2^-20).
  const I64 k = (raw * fixed_detail::kInvLn2Q24 + (I64{1} << (23 + F))) >> (24 + F);
  const I64 r56 = raw * (I64{1} << (56 - F)) - k * fixed_detail::kLn2Q56;
  const I64 e = fixed_detail::ExpSmall(r56 * 64);
  const int shift = 62 - F - static_cast<int>(k);
  if (shift < 1) {
    fixed_detail::CountOverflow();
    return Fixed<F, R>::Max();
  }
  return Fixed<F, R>::FromRaw(fixed_detail::Saturate(fixed_detail::ShiftRound<R>(e, shift)));
}

/// Q15.16, the libfixmath format: the fixed-point type of the controller scalar list.
using Q16 = Fixed<16>;

}  // namespace tricert::firmware

namespace tricert {

/// The guards of a Q format (common/scalars.h), sized to its range and LSB. How the
/// allocation (controller/allocation.cc) uses them:
///  - kInputLimit: an input at or above it counts as not finite and is replaced by 0 (the
///    airspeed, the demand); half the saturation value 2^(31-F), so that a saturated input
///    (the Q format's "inf") is caught and a valid one keeps a factor 2 of headroom.
///  - kTiny: a scan step, a regula-falsi denominator fhi - flo or an LP slope must exceed it
///    before it divides: 4 LSB, so that the quotient of a numerator of its order carries at
///    most 1/8 relative rounding error (a 1-LSB denominator would make the quotient noise).
///  - kGuardFloor: the floor of the determinant, convergence and elevon-authority guards
///    (absolute for the authority |ka|, which then divides a moment): 64 LSB, so that a
///    divisor at the floor is known to 1/128 and the quotient does not become noise.
///  - kEpsilon = 2^-F: one LSB, the spacing of the format (at every magnitude).
template <int F, firmware::FixedRounding R>
struct ScalarTraits<firmware::Fixed<F, R>> : DecidingScalarGuards {
  static constexpr double kEpsilon = detail::Pow2(-F);
  static constexpr double kInputLimit = static_cast<double>(std::int64_t{1} << (30 - F));
  static constexpr double kTiny = 4.0 * detail::Pow2(-F);
  static constexpr double kGuardFloor = 64.0 * detail::Pow2(-F);
};

}  // namespace tricert
