#include "verify/lyapunov.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tricert::verify {

double TangentBlfArgument(double e1, double kb) { return std::numbers::pi * e1 * e1 / (2.0 * kb * kb); }

double TangentBlfBarrier(double e1, double kb) {
  return kb * kb / std::numbers::pi * std::tan(TangentBlfArgument(e1, kb));
}

double TangentBlfLyapunov(double e1, double e2, double dtilde, double ef, double kb) {
  return TangentBlfBarrier(e1, kb) + 0.5 * (e2 * e2 + dtilde * dtilde + ef * ef);
}

double TangentBlfErrorBound(double B, double kb) {
  const double b = kb * std::sqrt(2.0 / std::numbers::pi * std::atan(std::numbers::pi * B / (kb * kb)));
  // For B above ~5e14 kb^2, atan rounds to pi/2 and the bound to kb itself; the exact bound
  // is strictly below kb, so return the largest double below kb there.
  return std::min(b, std::nextafter(kb, 0.0));
}

double LogBlfErrorBound(double B, double kb) {
  return kb * std::sqrt(-std::expm1(-2.0 * B / (kb * kb)));
}

double LyapunovEnvelope(double v0, double rho, double m, double t) {
  if (rho == 0.0) return v0 + m * t;
  const double x = rho * t;
  // For small rho t the form V0 e^(-x) + M t (1 - e^(-x))/x avoids the cancellation of the
  // large M/rho; elsewhere the direct form keeps B monotone and M/rho a fixed point.
  if (std::abs(x) < 1e-2) return v0 * std::exp(-x) + m * t * (x == 0.0 ? 1.0 : -std::expm1(-x) / x);
  return (v0 - m / rho) * std::exp(-x) + m / rho;
}

}  // namespace tricert::verify
