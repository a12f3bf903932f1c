#pragma once
/// @file
/// The float32 rounding-error enclosure (issue 13 item 1, doc 05 "Number types"): a scalar
/// of the controller list that carries, for every point of an input box, both the exact
/// real-number value and the error of what the Cortex-M7 computes in IEEE binary32.
///
/// Why not a plain interval of float values: over a box its width is the function's
/// variation over the box, which swamps the rounding error; here the two are separate, so
/// that `err` stays of the size of the rounding error however wide the box.
///
/// A value holds two rigorous intervals (tricert::Interval: directed rounding, MPFR
/// transcendentals):
///   real  an enclosure of the exact real result x over the box;
///   err   an enclosure of x^ - x, where x^ is what IEEE binary32 computes with
///         round-to-nearest and `-ffp-contract=off` (doc 05) from the same inputs.
/// So x^ lies in real + err (Float()), and err bounds the float32 error of the output over
/// the box. The rules below are the standard model of floating-point arithmetic (Higham,
/// Accuracy and Stability of Numerical Algorithms, 2nd ed., s2.2, Theorem 2.2 and eq.
/// (2.4) with the underflow term of s2.1): for a basic operation o on floats a, b
///     fl(a o b) = (a o b)(1 + d) + e,   |d| <= u = 2^-24,  d e = 0,
/// with |e| <= eta = 2^-150 (half the smallest subnormal) for * and /, and e = 0 for + and -
/// (a subnormal sum is exact) and for sqrt (never subnormal unless its argument is). For
/// x^ = x + ex and y^ = y + ey:
///   +   x^ + y^ - (x + y) = ex + ey, then the rounding:  err = Ex + Ey + [-u, u]|X^ + Y^|
///   -   err = Ex - Ey + [-u, u]|X^ - Y^|
///   *   x^ y^ - x y = x ey + y ex + ex ey:
///       err = X Ey + Y Ex + Ex Ey + [-u, u]|X^ Y^| + [-eta, eta]
///       (a square, x * x on the same object, uses X^2 and 2 X Ex + Ex^2, so that a box
///       through 0 keeps x^2 >= 0)
///   /   x^/y^ - x/y = (ex y - x ey)/(y y^) = (ex - z ey)/y^ with z = x/y:
///       err = (Ex - Z Ey)/Y^ + [-u, u]|X^/Y^| + [-eta, eta]
///   -x  exact: real = -X, err = -Ex
///   sqrt  correctly rounded (IEEE 754 s5.4.1): sqrt(x^) - sqrt(x) by the mean value
///       theorem as for the transcendentals below, and the rounding [-u, u]|sqrt(X^)|.
/// Here X^ = X + Ex, and every product of intervals encloses the set of products, so each
/// rule holds for every point of the box. The transcendentals (sin cos tan atan asin exp
/// atan2) are not correctly rounded: for z = f(x),
///   f(x^) - f(x) = f'(xi) ex with xi between x and x^ (mean value theorem), enclosed by
///   f'(X + hull(0, Ex)) Ex and intersected with the naive f(X^) - f(X) (both enclose it);
///   libm's error is at most k ulps of the exact f(x^), with ulp(z) <= 2^-23 |z| + 2^-149
///   (a normal z in [2^q, 2^(q+1)) has ulp 2^(q-23), a subnormal 2^-149):
///   err = f'(X + hull(0, Ex)) Ex + k [-1, 1] (2^-23 |f(X^)| + 2^-149),
/// with k from Float32LibmUlps (measured and checked by tests/firmware/).
///
/// Constants: Float32Enclosure(v) for a double v (the controller's Cast<T>(config) and
/// T(0.5)) is real = [v, v], err = [float(v) - v], exact in double (the difference of a
/// double and its nearest float fits in 53 bits). From an integer likewise.
///
/// Hazards: when the float result may reach FLT_MAX (it may then be inf) the sticky
/// per-thread flag kFloat32Overflow is raised and err becomes the whole line; when the
/// operation may give NaN (0/0, sqrt of a box reaching below 0, asin outside [-1, 1]) the
/// flag kFloat32Invalid likewise. Float32HazardFlags() reads them; the analysis
/// (firmware/float32_bound.h) reports them.
///
/// Comparisons: IsLess(a, b) is decided only when the real comparison (X vs Y) and the
/// float comparison (X^ vs Y^) are both decided and agree: the real controller and the chip
/// take the same branch at every point. Otherwise the sticky undecided flag of
/// ScalarTraits<Float32Enclosure> is raised and the midpoints of the float enclosures
/// decide (a guess, as tricert::Interval does; the controller reports it as
/// kUndecidedComparison). Min, Max, Clamp and Abs are exact hulls (see each).

#include <cfloat>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <ostream>

#include "common/interval.h"
#include "common/scalars.h"

namespace tricert::firmware {

/// The float32 hazards an enclosure operation may raise (sticky bits).
enum Float32Hazard : std::uint32_t {
  kFloat32Overflow = 1u << 0,  ///< the float result may be +-inf (|x^| may reach FLT_MAX)
  kFloat32Invalid = 1u << 1,   ///< the float result may be NaN (0/0, sqrt(<0), asin(>1))
};

/// The sticky hazard bits of this thread (like the IEEE exception flags): set by the
/// operations, cleared only by the caller.
inline std::uint32_t& Float32HazardFlags() noexcept {
  thread_local std::uint32_t flags = 0;
  return flags;
}

/// The sticky undecided-comparison flag of the enclosure type (one per thread).
inline bool& Float32UndecidedFlag() noexcept {
  thread_local bool flag = false;
  return flag;
}

/// libm's error bound, in ulps of the exact result at the float argument, per function:
/// glibc's float functions on the host and newlib's on the Cortex-M7 (doc 05). Measured
/// here against MPFR at 10^6 random points per function (tests/firmware/
/// float32_enclosure_test.cc, Libm.TableHoldsForGlibc, which prints the worst measured
/// value in the model's unit |f^ - f| / (2^-23 |f| + 2^-149), which is at least the error
/// in ulps; glibc 2.36, x86_64, measured on this machine):
///   sinf 0.53, cosf 0.53, tanf 0.60, atanf 0.68, asinf 0.81, expf 0.50, atan2f 1.00;
///   sqrtf 0.50 (= u |f|: correctly rounded, it uses the rounding model, not this table).
/// The Cortex-M7 runs newlib's fdlibm-derived float functions: doc 05 measured sin, cos and
/// exp bit-identical with glibc on the controller's inputs, and tanf, atanf, atan2f 1 ulp
/// apart on a few inputs in a thousand. fdlibm documents its float kernels to < 1 ulp, but
/// the bit-identity was seen on recorded inputs, not proven for all. So k = 2 for sin, cos,
/// exp, asin (glibc's measured <= 1, plus one ulp for newlib on inputs doc 05 did not see),
/// and k = 3 for tan, atan, atan2 (glibc's measured <= 1, plus the measured 1-ulp
/// glibc/newlib difference, plus one of margin for newlib's prebuilt FMA kernels on inputs
/// not sampled). Not measured against newlib itself here (the QEMU harness can).
struct Float32LibmUlps {
  static constexpr double kSin = 2;
  static constexpr double kCos = 2;
  static constexpr double kExp = 2;
  static constexpr double kAsin = 2;
  static constexpr double kTan = 3;
  static constexpr double kAtan = 3;
  static constexpr double kAtan2 = 3;
};

/// An enclosure of the real value and of the float32 error over a box (file comment).
class Float32Enclosure {
 public:
  /// u = 2^-24: the unit roundoff of binary32 round-to-nearest.
  static constexpr double kUnitRoundoff = detail::Pow2(-24);
  /// eta = 2^-150: the underflow error bound of * and / (half the smallest subnormal).
  static constexpr double kUnderflow = detail::Pow2(-75) * detail::Pow2(-75);
  /// The ulp bound's slope and floor: ulp(z) <= 2^-23 |z| + 2^-149.
  static constexpr double kUlpSlope = detail::Pow2(-23);
  static constexpr double kUlpFloor = 2 * kUnderflow;

  /// Zero, exactly (real [0, 0], err [0, 0]).
  Float32Enclosure() noexcept : real_(0.0), err_(0.0), flt_(0.0) {}
  /// The constant v as the chip holds it: real [v, v], err [float(v) - v] (exact in
  /// double). An overflowing float(v) raises kFloat32Overflow.
  explicit Float32Enclosure(double v) noexcept : real_(v), err_(0.0), flt_(0.0) {
    const float f = static_cast<float>(v);
    if (!std::isfinite(f)) {
      Raise(kFloat32Overflow);
      err_ = flt_ = Interval::whole();
    } else {
      err_ = Interval(static_cast<double>(f) - v);
      flt_ = Interval(static_cast<double>(f));
    }
  }
  /// An integer constant: its double (exact below 2^53), then as above.
  template <std::integral I>
  explicit Float32Enclosure(I i) noexcept : Float32Enclosure(static_cast<double>(i)) {}
  /// An input of the analysis: the real value ranges over `real`, the float32 value over
  /// real + err (both supplied by the caller, e.g. err = [0, 0] for inputs that are
  /// already floats). Raises the hazard flags if err is unbounded.
  Float32Enclosure(const Interval& real, const Interval& err) noexcept
      : real_(real), err_(err), flt_(real + err) {
    Check();
  }

  /// The enclosure of the exact real value.
  const Interval& real() const noexcept { return real_; }
  /// The enclosure of the float32 error (float result minus the real value).
  const Interval& err() const noexcept { return err_; }
  /// The enclosure of the float32 value: real + err, intersected with the direct
  /// enclosure of the float value that each rule also carries (so that, e.g., the float
  /// max(x, 0) is known to be >= 0, which real + err alone cannot say over a box).
  Interval Float() const noexcept {
    const Interval f = boost::numeric::intersect(flt_, real_ + err_);
    return boost::numeric::empty(f) ? flt_ : f;
  }

  Float32Enclosure operator-() const noexcept { return Make(-real_, -err_, -flt_); }
  friend Float32Enclosure operator+(const Float32Enclosure& a, const Float32Enclosure& b) noexcept {
    if (!a.Bounded() || !b.Bounded()) return Unbounded(a.real_ + b.real_);
    return Rounded(a.real_ + b.real_, a.err_ + b.err_, a.Float() + b.Float(), 0.0);
  }
  friend Float32Enclosure operator-(const Float32Enclosure& a, const Float32Enclosure& b) noexcept {
    if (!a.Bounded() || !b.Bounded()) return Unbounded(a.real_ - b.real_);
    return Rounded(a.real_ - b.real_, a.err_ - b.err_, a.Float() - b.Float(), 0.0);
  }
  friend Float32Enclosure operator*(const Float32Enclosure& a, const Float32Enclosure& b) noexcept {
    namespace bn = boost::numeric;
    if (&a == &b) {  // x * x: the square keeps x^2 >= 0 over a box through 0
      if (!a.Bounded()) return Unbounded(bn::square(a.real_));
      return Rounded(bn::square(a.real_), Interval(2.0) * a.real_ * a.err_ + bn::square(a.err_),
                     bn::square(a.Float()), kUnderflow);
    }
    if (!a.Bounded() || !b.Bounded()) return Unbounded(a.real_ * b.real_);
    return Rounded(a.real_ * b.real_, a.real_ * b.err_ + b.real_ * a.err_ + a.err_ * b.err_,
                   a.Float() * b.Float(), kUnderflow);
  }
  friend Float32Enclosure operator/(const Float32Enclosure& a, const Float32Enclosure& b) noexcept {
    namespace bn = boost::numeric;
    const Interval af = a.Float(), bf = b.Float();
    if (bn::zero_in(bf) || bn::zero_in(b.real_)) {  // may divide by zero: inf, or NaN for 0/0
      const bool nan = bn::zero_in(af) || bn::zero_in(a.real_);
      Raise(nan ? (kFloat32Invalid | kFloat32Overflow) : kFloat32Overflow);
      return Raw(bn::zero_in(b.real_) ? Interval::whole() : a.real_ / b.real_, Interval::whole());
    }
    const Interval z = a.real_ / b.real_;
    if (!a.Bounded() || !b.Bounded()) return Unbounded(z);
    return Rounded(z, (a.err_ - z * b.err_) / bf, af / bf, kUnderflow);
  }
  Float32Enclosure& operator+=(const Float32Enclosure& b) noexcept { return *this = *this + b; }
  Float32Enclosure& operator-=(const Float32Enclosure& b) noexcept { return *this = *this - b; }
  Float32Enclosure& operator*=(const Float32Enclosure& b) noexcept { return *this = *this * b; }
  Float32Enclosure& operator/=(const Float32Enclosure& b) noexcept { return *this = *this / b; }

  /// Raises hazard bits (sticky).
  static void Raise(std::uint32_t bits) noexcept { Float32HazardFlags() |= bits; }

  // The building blocks of the rules (used by the functions of this header).
  /// The pair as given (no check): exact operations and hazard results.
  static Float32Enclosure Raw(const Interval& real, const Interval& err) noexcept {
    return Float32Enclosure(RawTag{}, real, err, real + err);
  }
  /// The triple (real, err, float value), err tightened to err n (flt - real): for every
  /// point x^ - x lies in both (no check: exact operations).
  static Float32Enclosure Make(const Interval& real, const Interval& err, const Interval& flt) noexcept {
    const Interval e = boost::numeric::intersect(err, flt - real);
    return Float32Enclosure(RawTag{}, real, boost::numeric::empty(e) ? err : e, flt);
  }
  /// A result computed from an operand that had already overflowed: err stays the whole
  /// line (the flag was raised where it happened).
  static Float32Enclosure Unbounded(const Interval& real) noexcept {
    return Float32Enclosure(RawTag{}, real, Interval::whole(), Interval::whole());
  }
  /// True when err is finite (no overflow upstream).
  bool Bounded() const noexcept {
    return std::isfinite(err_.lower()) && std::isfinite(err_.upper());
  }
  /// [-r, r] for r >= 0.
  static Interval Sym(double r) noexcept { return Interval(-r, r); }
  /// The rounding of one basic operation: `prop` encloses the propagated error (x^ o y^
  /// minus x o y), `pre` the unrounded float-argument result x^ o y^; adds
  /// [-u, u]|pre| + [-eta, eta] (eta = tiny: 0 or kUnderflow) and checks the result.
  static Float32Enclosure Rounded(const Interval& real, const Interval& prop, const Interval& pre,
                                  double tiny) noexcept {
    const Interval r = Interval(kUnitRoundoff) * Interval(boost::numeric::norm(pre)) + Interval(tiny);
    const Interval w = Sym(r.upper());
    // Rounding to nearest is monotone with fl(0) = 0: it keeps the sign of the exact result.
    Interval flt = pre + w;
    if (0.0 <= pre.lower()) flt = boost::numeric::intersect(flt, Interval(0.0, flt.upper()));
    if (pre.upper() <= 0.0) flt = boost::numeric::intersect(flt, Interval(flt.lower(), 0.0));
    Float32Enclosure z = Make(real, prop + w, flt);
    z.Check();
    return z;
  }
  /// A transcendental: `prop` encloses f(x^) - f(x), `fx` encloses f(X^); adds libm's
  /// k ulps of f(x^) and checks.
  static Float32Enclosure Libm(const Interval& real, const Interval& prop, const Interval& fx,
                               double k) noexcept {
    const Interval r =
        Interval(k) * (Interval(kUlpSlope) * Interval(boost::numeric::norm(fx)) + Interval(kUlpFloor));
    const Interval w = Sym(r.upper());
    Float32Enclosure z = Make(real, prop + w, fx + w);
    z.Check();
    return z;
  }
  /// The overflow rule: when real or err is unbounded, or |real + err| may reach FLT_MAX,
  /// raise kFloat32Overflow and make err the whole line.
  void Check() noexcept {
    const Interval f = Float();
    const double m = boost::numeric::norm(f);
    if (!(std::isfinite(real_.lower()) && std::isfinite(real_.upper()) && Bounded() &&
          m < static_cast<double>(FLT_MAX))) {
      Raise(kFloat32Overflow);
      err_ = flt_ = Interval::whole();
    }
  }

 private:
  struct RawTag {};
  Float32Enclosure(RawTag, const Interval& real, const Interval& err, const Interval& flt) noexcept
      : real_(real), err_(err), flt_(flt) {}

  Interval real_;
  Interval err_;
  Interval flt_;  // a direct enclosure of the float value (Float())
};

namespace detail_f32 {
namespace bn = boost::numeric;
/// hull(0, e): the segment from x to x^ is X + hull(0, Ex).
inline Interval Segment(const Interval& x, const Interval& e) {
  return x + bn::hull(Interval(0.0), e);
}
/// The MVT enclosure of f(x^) - f(x) intersected with the naive f(X^) - f(X) (both are
/// enclosures, so their intersection is; the intersection is never empty since both hold
/// the true set).
inline Interval Propagated(const Interval& mvt, const Interval& naive) {
  const Interval m = bn::intersect(mvt, naive);
  return bn::empty(m) ? naive : m;
}
}  // namespace detail_f32

/// sqrt: correctly rounded. real = sqrt(X); the propagated error sqrt(x^) - sqrt(x) =
/// ex / (sqrt(x^) + sqrt(x)) (exact identity, no MVT needed), then [-u, u] sqrt(X^).
/// A box whose float or real argument reaches below 0 raises kFloat32Invalid.
inline Float32Enclosure sqrt(const Float32Enclosure& x) noexcept {
  namespace bn = boost::numeric;
  const Interval xf = x.Float();
  if (xf.lower() < 0.0 || x.real().lower() < 0.0) {
    Float32Enclosure::Raise(kFloat32Invalid);
    const Interval r = x.real().upper() < 0.0 ? Interval::whole() : bn::sqrt(x.real());
    return Float32Enclosure::Raw(r, Interval::whole());
  }
  const Interval real = bn::sqrt(x.real());
  if (!x.Bounded()) return Float32Enclosure::Unbounded(real);
  const Interval sf = bn::sqrt(xf);
  const Interval den = sf + real;
  // den contains 0 only when both x and x^ may be 0; then |sqrt(x^) - sqrt(x)| <= sqrt(|ex|)
  // (the square root is 1/2-Hoelder with constant 1 on [0, inf)).
  const Interval prop = bn::zero_in(den) ? Interval(-1.0, 1.0) * bn::sqrt(bn::abs(x.err()))
                                         : detail_f32::Propagated(x.err() / den, sf - real);
  return Float32Enclosure::Rounded(real, prop, sf, 0.0);
}

/// sin: f' = cos.
inline Float32Enclosure sin(const Float32Enclosure& x) noexcept {
  namespace bn = boost::numeric;
  const Interval real = bn::sin(x.real());
  if (!x.Bounded()) return Float32Enclosure::Unbounded(real);
  const Interval xf = x.Float(), fx = bn::sin(xf);
  const Interval mvt = bn::cos(detail_f32::Segment(x.real(), x.err())) * x.err();
  return Float32Enclosure::Libm(real, detail_f32::Propagated(mvt, fx - real), fx,
                                Float32LibmUlps::kSin);
}
/// cos: f' = -sin.
inline Float32Enclosure cos(const Float32Enclosure& x) noexcept {
  namespace bn = boost::numeric;
  const Interval real = bn::cos(x.real());
  if (!x.Bounded()) return Float32Enclosure::Unbounded(real);
  const Interval xf = x.Float(), fx = bn::cos(xf);
  const Interval mvt = -bn::sin(detail_f32::Segment(x.real(), x.err())) * x.err();
  return Float32Enclosure::Libm(real, detail_f32::Propagated(mvt, fx - real), fx,
                                Float32LibmUlps::kCos);
}
/// tan: f' = 1 + tan^2. A box reaching a pole makes real or f(X^) unbounded: overflow.
inline Float32Enclosure tan(const Float32Enclosure& x) noexcept {
  namespace bn = boost::numeric;
  const Interval real = bn::tan(x.real());
  if (!x.Bounded()) return Float32Enclosure::Unbounded(real);
  const Interval xf = x.Float(), fx = bn::tan(xf);
  const Interval ts = bn::tan(detail_f32::Segment(x.real(), x.err()));
  const Interval mvt = (Interval(1.0) + bn::square(ts)) * x.err();
  return Float32Enclosure::Libm(real, detail_f32::Propagated(mvt, fx - real), fx,
                                Float32LibmUlps::kTan);
}
/// atan: f' = 1 / (1 + x^2).
inline Float32Enclosure atan(const Float32Enclosure& x) noexcept {
  namespace bn = boost::numeric;
  const Interval real = bn::atan(x.real());
  if (!x.Bounded()) return Float32Enclosure::Unbounded(real);
  const Interval xf = x.Float(), fx = bn::atan(xf);
  const Interval s = detail_f32::Segment(x.real(), x.err());
  const Interval mvt = x.err() / (Interval(1.0) + bn::square(s));
  return Float32Enclosure::Libm(real, detail_f32::Propagated(mvt, fx - real), fx,
                                Float32LibmUlps::kAtan);
}
/// asin: f' = 1 / sqrt(1 - x^2) on (-1, 1). A float or real argument that may leave
/// [-1, 1] raises kFloat32Invalid; a segment that touches +-1 (where f' is unbounded) uses
/// the naive difference alone.
inline Float32Enclosure asin(const Float32Enclosure& x) noexcept {
  namespace bn = boost::numeric;
  const Interval xf = x.Float();
  const bool real_in = -1.0 <= x.real().lower() && x.real().upper() <= 1.0;
  if (!real_in || !x.Bounded() || xf.lower() < -1.0 || 1.0 < xf.upper()) {
    Float32Enclosure::Raise(kFloat32Invalid);
    const Interval dom(-1.0, 1.0);
    const Interval r = bn::overlap(x.real(), dom) ? bn::asin(bn::intersect(x.real(), dom))
                                                 : Interval::whole();
    return Float32Enclosure::Raw(r, Interval::whole());
  }
  const Interval real = bn::asin(x.real());
  const Interval fx = bn::asin(xf);
  const Interval s = detail_f32::Segment(x.real(), x.err());
  Interval prop = fx - real;
  if (-1.0 < s.lower() && s.upper() < 1.0) {
    const Interval one_minus = Interval(1.0) - bn::square(s);
    if (0.0 < one_minus.lower()) {
      prop = detail_f32::Propagated(x.err() / bn::sqrt(one_minus), prop);
    }
  }
  return Float32Enclosure::Libm(real, prop, fx, Float32LibmUlps::kAsin);
}
/// exp: f' = exp.
inline Float32Enclosure exp(const Float32Enclosure& x) noexcept {
  namespace bn = boost::numeric;
  const Interval real = bn::exp(x.real());
  if (!x.Bounded()) return Float32Enclosure::Unbounded(real);
  const Interval xf = x.Float(), fx = bn::exp(xf);
  const Interval mvt = bn::exp(detail_f32::Segment(x.real(), x.err())) * x.err();
  return Float32Enclosure::Libm(real, detail_f32::Propagated(mvt, fx - real), fx,
                                Float32LibmUlps::kExp);
}
/// atan2(y, x): grad = (x, -y) / (x^2 + y^2) (d/dy, d/dx), by the mean value theorem on the
/// segment from (x, y) to (x^, y^), which lies in the box Xs x Ys; valid when that box
/// avoids the branch cut {x <= 0, y = 0} and the origin. Otherwise the naive difference of
/// tricert::atan2's enclosures (up to 2 pi: the chip and the real controller may be on
/// either side of the cut).
inline Float32Enclosure atan2(const Float32Enclosure& y, const Float32Enclosure& x) noexcept {
  namespace bn = boost::numeric;
  const Interval real = ::tricert::atan2(y.real(), x.real());
  if (!x.Bounded() || !y.Bounded()) return Float32Enclosure::Unbounded(real);
  const Interval xf = x.Float(), yf = y.Float();
  const Interval fx = ::tricert::atan2(yf, xf);
  Interval prop = fx - real;
  const Interval xs = detail_f32::Segment(x.real(), x.err());
  const Interval ys = detail_f32::Segment(y.real(), y.err());
  if (0.0 < xs.lower() || !bn::zero_in(ys)) {
    const Interval r2 = bn::square(xs) + bn::square(ys);
    if (0.0 < r2.lower()) {
      prop = detail_f32::Propagated((xs * y.err() - ys * x.err()) / r2, prop);
    }
  }
  return Float32Enclosure::Libm(real, prop, fx, Float32LibmUlps::kAtan2);
}

/// Certainly a < b at every point, for the real values and for the floats: true; certainly
/// not for both: false. Otherwise (either undecided, or the two disagree: the chip would
/// branch differently from the real controller) the undecided flag is raised and the
/// midpoints of the float enclosures decide (a guess that kUndecidedComparison reports).
inline bool IsLess(const Float32Enclosure& a, const Float32Enclosure& b) noexcept {
  const Interval af = a.Float(), bf = b.Float();
  const bool real_true = a.real().upper() < b.real().lower();
  const bool real_false = b.real().upper() <= a.real().lower();
  const bool float_true = af.upper() < bf.lower();
  const bool float_false = bf.upper() <= af.lower();
  if (real_true && float_true) return true;
  if (real_false && float_false) return false;
  Float32UndecidedFlag() = true;
  return af.lower() + af.upper() < bf.lower() + bf.upper();
}

namespace detail_f32 {
/// [min(ea.lo, eb.lo), max(ea.hi, eb.hi)]: the error of min or max (Min below).
inline Interval ErrHull(const Interval& ea, const Interval& eb) {
  return bn::hull(ea, eb);
}
/// True when a < b is decided the same way for the reals and the floats (no flag).
inline bool CertainlyLess(const Float32Enclosure& a, const Float32Enclosure& b) {
  return a.real().upper() < b.real().lower() && a.Float().upper() < b.Float().lower();
}
}  // namespace detail_f32

/// min(a, b) (the flight Min, IsLess(b, a) ? b : a, is min for non-NaN floats and exact).
/// real = min(A, B) (Boost's exact hull). err: for one point, with a^ = a + ea, b^ = b + eb
/// and emax = max(ea, eb), emin = min(ea, eb), min is monotone in each argument and
/// translation-covariant (min(a + c, b + c) = min(a, b) + c), so
///   min(a^, b^) <= min(a + emax, b + emax) = min(a, b) + emax   and likewise >= min + emin:
/// min(a^, b^) - min(a, b) lies in [emin, emax], inside [min(Ea.lo, Eb.lo), max(Ea.hi,
/// Eb.hi)]. Never undecided; when the order is certain for both, the smaller operand itself.
inline Float32Enclosure Min(const Float32Enclosure& a, const Float32Enclosure& b) noexcept {
  if (detail_f32::CertainlyLess(a, b)) return a;
  if (detail_f32::CertainlyLess(b, a)) return b;
  return Float32Enclosure::Make(boost::numeric::min(a.real(), b.real()),
                                detail_f32::ErrHull(a.err(), b.err()),
                                boost::numeric::min(a.Float(), b.Float()));
}
/// max: the same argument (max is monotone and translation-covariant).
inline Float32Enclosure Max(const Float32Enclosure& a, const Float32Enclosure& b) noexcept {
  if (detail_f32::CertainlyLess(a, b)) return b;
  if (detail_f32::CertainlyLess(b, a)) return a;
  return Float32Enclosure::Make(boost::numeric::max(a.real(), b.real()),
                                detail_f32::ErrHull(a.err(), b.err()),
                                boost::numeric::max(a.Float(), b.Float()));
}
/// |v| (exact in float): | |a^| - |a| | <= |ea|, so err lies in hull(Ea, -Ea); when the
/// sign of both a and a^ is certain, err is Ea (>= 0) or -Ea (<= 0).
inline Float32Enclosure Abs(const Float32Enclosure& v) noexcept {
  namespace bn = boost::numeric;
  const Interval vf = v.Float();
  if (0.0 <= v.real().lower() && 0.0 <= vf.lower()) return v;
  if (v.real().upper() <= 0.0 && vf.upper() <= 0.0) return -v;
  return Float32Enclosure::Make(bn::abs(v.real()), bn::hull(v.err(), -v.err()), bn::abs(vf));
}
/// clamp(v, lo, hi) = min(max(v, lo), hi) (the flight Clamp, for lo <= hi): real by exact
/// hulls; err by Min's rule twice, so it lies in the hull of Ev, Elo and Ehi (each bound
/// carries its own error, e.g. a cast constant's). *clamped as tricert::Interval's: set
/// when some point may be clamped, for the reals or for the floats; the undecided flag is
/// raised too unless every point is clamped for both.
inline Float32Enclosure Clamp(const Float32Enclosure& v, const Float32Enclosure& lo,
                              const Float32Enclosure& hi, bool* clamped = nullptr) noexcept {
  namespace bn = boost::numeric;
  const Interval vf = v.Float(), lf = lo.Float(), hf = hi.Float();
  const bool all_below = v.real().upper() < lo.real().lower() && vf.upper() < lf.lower();
  const bool all_above = hi.real().upper() < v.real().lower() && hf.upper() < vf.lower();
  const bool some_out = v.real().lower() < lo.real().upper() || vf.lower() < lf.upper() ||
                        hi.real().lower() < v.real().upper() || hf.lower() < vf.upper();
  if (clamped && some_out) {
    *clamped = true;
    if (!all_below && !all_above) Float32UndecidedFlag() = true;
  }
  if (all_below) return lo;
  if (all_above) return hi;
  if (!some_out) return v;
  return Float32Enclosure::Make(bn::min(bn::max(v.real(), lo.real()), hi.real()),
                                bn::hull(v.err(), bn::hull(lo.err(), hi.err())),
                                bn::min(bn::max(vf, lf), hf));
}

/// Prints "real [lo, hi] err [lo, hi]" (test messages).
inline std::ostream& operator<<(std::ostream& os, const Float32Enclosure& x) {
  return os << "real [" << x.real().lower() << ", " << x.real().upper() << "] err ["
            << x.err().lower() << ", " << x.err().upper() << "]";
}

}  // namespace tricert::firmware

namespace tricert {

/// The enclosure as a controller scalar (common/scalars.h).
template <>
struct ScalarTraits<firmware::Float32Enclosure> {
  /// float's epsilon, 2^-23: the type stands for the float32 values the chip computes, so
  /// tolerances against the double reference are float's (tests/common/compare.h doubles
  /// them for an enclosure, whose ends lie up to its width from the value).
  static constexpr double kEpsilon = detail::Pow2(-23);
  /// The guards are float's (the chip runs float): DecidingScalarGuards' values.
  static constexpr double kInputLimit = DecidingScalarGuards::kInputLimit;
  static constexpr double kTiny = DecidingScalarGuards::kTiny;
  static constexpr double kGuardFloor = DecidingScalarGuards::kGuardFloor;
  static constexpr bool kCanBeUndecided = true;
  static bool Undecided() noexcept { return firmware::Float32UndecidedFlag(); }
  static void SetUndecided(bool v) noexcept { firmware::Float32UndecidedFlag() = v; }
};

}  // namespace tricert
