#include "common/interval.h"

#include <mpfr.h>

#include <cfenv>

namespace tricert {
namespace {

using MpfrFn = int (*)(mpfr_ptr, mpfr_srcptr, mpfr_rnd_t);

/// f(x) rounded in `dir` to double: x converts exactly (53 bits), MPFR rounds f correctly
/// in the same direction, and mpfr_get_d is then exact (or rounds the same way for
/// subnormals). The hardware mode is set to nearest meanwhile and restored.
double Directed(MpfrFn f, double x, RoundDir dir) {
  const int saved = std::fegetround();
  std::fesetround(FE_TONEAREST);
  const mpfr_rnd_t rnd = dir == RoundDir::kDown ? MPFR_RNDD : MPFR_RNDU;
  mpfr_t arg;
  mpfr_t res;
  mpfr_init2(arg, 53);
  mpfr_init2(res, 53);
  mpfr_set_d(arg, x, MPFR_RNDN);  // exact: a double has 53 bits
  f(res, arg, rnd);
  const double y = mpfr_get_d(res, rnd);
  mpfr_clear(arg);
  mpfr_clear(res);
  std::fesetround(saved);
  return y;
}

}  // namespace

double MpfrCos(double x, RoundDir dir) { return Directed(mpfr_cos, x, dir); }
double MpfrSin(double x, RoundDir dir) { return Directed(mpfr_sin, x, dir); }
double MpfrTan(double x, RoundDir dir) { return Directed(mpfr_tan, x, dir); }
double MpfrAtan(double x, RoundDir dir) { return Directed(mpfr_atan, x, dir); }
double MpfrAsin(double x, RoundDir dir) { return Directed(mpfr_asin, x, dir); }
double MpfrExp(double x, RoundDir dir) { return Directed(mpfr_exp, x, dir); }

Interval atan2(const Interval& y, const Interval& x) {
  namespace bn = boost::numeric;
  const Interval pi = bn::interval_lib::pi<Interval>();
  const Interval half_pi = bn::interval_lib::pi_half<Interval>();
  const Interval whole = bn::hull(-pi, pi);
  if (bn::empty(y) || bn::empty(x)) return Interval::empty();
  if (0.0 < x.lower()) return bn::atan(y / x);  // right half-plane: atan of the quotient
  if (0.0 < y.lower()) return half_pi - bn::atan(x / y);    // upper half-plane
  if (y.upper() < 0.0) return -half_pi - bn::atan(x / y);   // lower half-plane
  return whole;  // y contains 0 and x reaches 0 or below: the branch cut (where -0 and +0
                // give -pi and pi) or the origin
}

bool& IntervalUndecidedFlag() noexcept {
  thread_local bool flag = false;
  return flag;
}

}  // namespace tricert
