#include "sim/stiffness.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/validate.h"

namespace tricert::sim {

StiffnessEstimate EstimateStiffness(OdeRhs& rhs, int n, double t, const double* y) {
  StiffnessEstimate e;
  const auto un = static_cast<std::size_t>(n);
  Eigen::MatrixXd jac(n, n);
  std::vector<double> yp(y, y + n), fp(un), fm(un), f0(un);
  rhs(t, y, f0.data());  // f itself: a non-finite f makes the test (and the flight) moot
  e.rhs_evals = 1;
  for (int j = 0; j < n; ++j) {
    const double h = 1e-7 * std::max(1.0, std::abs(y[j]));
    yp[j] = y[j] + h;
    rhs(t, yp.data(), fp.data());
    yp[j] = y[j] - h;
    rhs(t, yp.data(), fm.data());
    yp[j] = y[j];
    e.rhs_evals += 2;
    for (int i = 0; i < n; ++i) jac(i, j) = (fp[i] - fm[i]) / (2 * h);
  }
  for (int i = 0; i < n; ++i) e.finite = e.finite && std::isfinite(f0[i]);
  e.finite = e.finite && jac.allFinite();
  if (!e.finite) {
    e.spectral_radius_1_s = HUGE_VAL;
    return e;
  }
  Eigen::EigenSolver<Eigen::MatrixXd> es(jac, /*computeEigenvectors=*/false);
  if (es.info() != Eigen::Success) {
    // The row-sum norm bounds every eigenvalue: an overestimate at worst (then BDF).
    e.converged = false;
    e.spectral_radius_1_s = jac.cwiseAbs().rowwise().sum().maxCoeff();
    return e;
  }
  double rho = 0.0, slowest = HUGE_VAL;
  const double floor = 1e-9 * std::max(1.0, jac.cwiseAbs().maxCoeff());  // "zero" eigenvalues (integrators)
  for (Eigen::Index k = 0; k < es.eigenvalues().size(); ++k) {
    const double m = std::abs(es.eigenvalues()[k]);
    rho = std::max(rho, m);
    if (m > floor) slowest = std::min(slowest, m);
  }
  e.spectral_radius_1_s = rho;
  e.slowest_1_s = std::isfinite(slowest) ? slowest : 0.0;
  return e;
}

MethodChoice ChooseContinuousMethod(const StiffnessEstimate& estimate, double sample_period_s,
                                    bool restarts_every_sample) {
  MethodChoice c;
  c.estimate = estimate;
  c.sample_period_s = sample_period_s;
  c.restarts_every_sample = restarts_every_sample;
  c.stiffness_index = estimate.spectral_radius_1_s * sample_period_s;
  c.stiff = !estimate.finite || !(c.stiffness_index <= c.threshold);
  c.method = c.stiff ? "bdf" : restarts_every_sample ? "dormand_prince" : "adams";
  const std::string s = "rho(J(t0)) x sample period = " + FormatMeasured(estimate.spectral_radius_1_s, 4) +
                        " 1/s x " + FormatNumber(sample_period_s) + " s = " + FormatMeasured(c.stiffness_index, 4);
  if (!estimate.finite) {
    c.reason = "the Jacobian at t0 is not finite: BDF, the robust choice";
  } else if (c.stiff) {
    c.reason = s + " > " + FormatNumber(c.threshold) + ": stiff, CVODE BDF" +
               (estimate.converged ? "" : " (row-sum bound on rho: the eigenvalues did not converge)");
  } else {
    c.reason = s + " <= " + FormatNumber(c.threshold) + ": not stiff, " +
               (restarts_every_sample ? "ARKODE ERK Dormand-Prince (one-step: the held noise, sensor reading or gust restarts it at every sample)"
                                      : "CVODE Adams (runs through the samples)");
  }
  return c;
}

}  // namespace tricert::sim
