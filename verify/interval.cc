#include "verify/interval.h"

#include <mpfr.h>

#include <cfenv>

namespace tricert::verify {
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

}  // namespace tricert::verify
