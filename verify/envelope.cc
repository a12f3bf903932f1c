#include "verify/envelope.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "verify/interval_proof.h"
#include "verify/lyapunov.h"

namespace tricert::verify {

namespace {

/// Derivative of y at every instant: central differences inside (exact for quadratics on a
/// non-uniform grid), one-sided at the ends.
std::vector<double> Differentiate(const std::vector<double>& t, const std::vector<double>& y) {
  const std::size_t n = t.size();
  std::vector<double> dy(n);
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const double h0 = t[k] - t[k - 1], h1 = t[k + 1] - t[k];
    dy[k] = (h0 * h0 * (y[k + 1] - y[k]) + h1 * h1 * (y[k] - y[k - 1])) / (h0 * h1 * (h0 + h1));
  }
  dy[0] = (y[1] - y[0]) / (t[1] - t[0]);
  dy[n - 1] = (y[n - 1] - y[n - 2]) / (t[n - 1] - t[n - 2]);
  return dy;
}

/// Second derivative at the interior instants (three-point, exact for quadratics); the ends
/// are left at 0 and excluded from the sups below.
std::vector<double> SecondDerivative(const std::vector<double>& t, const std::vector<double>& y) {
  const std::size_t n = t.size();
  std::vector<double> d2(n, 0.0);
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const double h0 = t[k] - t[k - 1], h1 = t[k + 1] - t[k];
    d2[k] = 2.0 * ((y[k + 1] - y[k]) / h1 - (y[k] - y[k - 1]) / h0) / (h0 + h1);
  }
  return d2;
}

/// sup |y| over the interior instants (the ends carry the one-sided differences' larger
/// error); a non-finite value makes it infinite.
double InteriorSupAbs(const std::vector<double>& y) {
  double m = 0.0;
  for (std::size_t k = 1; k + 1 < y.size(); ++k) m = std::max(m, std::isfinite(y[k]) ? std::abs(y[k]) : HUGE_VAL);
  return m;
}

}  // namespace

EnvelopeReport MonitorEnvelope(const ChannelSeries& s) {
  const std::size_t n = s.t.size();
  if (!s.input_mismatch.empty() && s.input_mismatch.size() != n) {
    throw std::invalid_argument("MonitorEnvelope: input_mismatch has " + std::to_string(s.input_mismatch.size()) +
                                " values, expected 0 or " + std::to_string(n));
  }
  for (const auto* v : {&s.e1, &s.x2, &s.r_dot, &s.d, &s.d_hat, &s.xc_dot}) {
    if (v->size() != n) {
      throw std::invalid_argument("MonitorEnvelope: series of " + std::to_string(v->size()) +
                                  " values, expected " + std::to_string(n) + " (one per instant)");
    }
  }
  if (n < 3) throw std::invalid_argument("MonitorEnvelope: " + std::to_string(n) + " instants, expected at least 3");
  if (!(s.kb > 0.0)) throw std::invalid_argument("MonitorEnvelope: kb = " + std::to_string(s.kb) + ", expected > 0");

  EnvelopeReport r;
  r.analysis = controller::AnalyzeGains(s.gains);
  const double c_a = s.gains.c_a;
  std::vector<double> alpha(n);
  for (std::size_t k = 0; k < n; ++k) alpha[k] = s.r_dot[k] - c_a * s.e1[k];
  const std::vector<double> alpha_dot = Differentiate(s.t, alpha);
  r.r_d_observed = InteriorSupAbs(SecondDerivative(s.t, alpha));
  r.xi_observed = InteriorSupAbs(Differentiate(s.t, s.d));
  r.m = PaperM(r.xi_observed, r.r_d_observed);
  for (double w : s.input_mismatch) r.input_mismatch_max = std::max(r.input_mismatch_max, std::isfinite(w) ? std::abs(w) : HUGE_VAL);
  const double v_floor = 0.5 * (1e-6 * s.kb) * (1e-6 * s.kb);
  const double rho = r.analysis.rho;

  r.e2.resize(n);
  r.dtilde.resize(n);
  r.ef.resize(n);
  r.v.resize(n);
  r.b.resize(n);
  r.e1_bound.resize(n);
  r.e1_bound_log.resize(n);
  r.min_bound_margin = HUGE_VAL;
  for (std::size_t k = 0; k < n; ++k) {
    r.e2[k] = s.x2[k] - alpha[k];
    r.dtilde[k] = s.d[k] - s.d_hat[k];
    r.ef[k] = s.xc_dot[k] - alpha_dot[k];
    const bool inside = std::isfinite(s.e1[k]) && std::abs(s.e1[k]) < s.kb;
    double v = inside ? TangentBlfLyapunov(s.e1[k], r.e2[k], r.dtilde[k], r.ef[k], s.kb) : HUGE_VAL;
    if (!std::isfinite(v) || v < 0.0) v = HUGE_VAL;  // NaN or tan past pi/2: not a pass
    r.v[k] = v;
  }
  r.v0 = r.v[0];
  for (std::size_t k = 0; k < n; ++k) {
    // An infinite observed bound (a non-finite state somewhere) makes the envelope infinite
    // after the first instant; an infinite V fails whatever B is.
    const double b = k == 0 ? r.v0 : std::isfinite(r.m) ? LyapunovEnvelope(r.v0, rho, r.m, s.t[k] - s.t[0]) : HUGE_VAL;
    r.b[k] = b;
    r.e1_bound[k] = TangentBlfErrorBound(std::max(b, 0.0), s.kb);
    r.e1_bound_log[k] = LogBlfErrorBound(std::max(b, 0.0), s.kb);
    const double ratio = b > 0.0 ? r.v[k] / b : (r.v[k] > 0.0 ? HUGE_VAL : 0.0);
    if (k > 0) r.max_v_over_b = std::max(r.max_v_over_b, ratio);  // V(0) = B(0) says nothing
    const bool ok = std::isfinite(r.v[k]) && r.v[k] <= b * (1.0 + 1e-9) + v_floor;
    if (!ok && !r.first_failure_s) {
      r.held = false;
      r.first_failure_s = s.t[k];
    }
    const double e = std::isfinite(s.e1[k]) ? std::abs(s.e1[k]) : HUGE_VAL;
    r.min_bound_margin = std::min(r.min_bound_margin, r.e1_bound[k] - e);
  }
  if (rho > 0.0 && std::isfinite(r.v0)) {
    const double c = std::max(r.v0, r.m / rho);
    r.level = c;
    r.level_e1_bound = TangentBlfErrorBound(c, s.kb);
    r.level_e1_bound_log = LogBlfErrorBound(c, s.kb);
  }
  return r;
}

}  // namespace tricert::verify
