#pragma once
/// @file
/// The measured stiffness test behind `continuous_method = "auto"` (IntegrationConfig,
/// doc 02 s3, issue 10): which CVODE/ARKODE method a continuous-mode loop is flown with.
///
/// The test: the Jacobian J = df/dz of the closed loop at (t0, z0) by central differences,
/// its eigenvalues (Eigen's EigenSolver), and the stiffness index S = rho(J) x dt, the
/// spectral radius times the sample period. An explicit or Adams method is held by
/// stability to steps h <~ c / rho (c ~ 3.3 for Dormand-Prince on the negative real axis,
/// ~1 for Adams with fixed-point iteration), while the accuracy these loops ask for (rtol
/// 1e-8) takes steps of about one sample period: ARKODE takes 1.0 step per 10 ms sample in
/// Case 1. So S is the number of stability-limited steps per sample, about what an
/// explicit method must take where BDF takes one or two. Rule:
///
///   S > kStiffnessThreshold (30)       -> "bdf"   (stiff: implicit, dense Newton)
///   else, restarts at every sample     -> "dormand_prince" (ARKODE ERK: a one-step method
///         (held noise jumps)               loses nothing at a restart, a multistep one
///                                          restarts at order 1 every 10 ms)
///   else                               -> "adams" (runs through the samples with dense
///                                          output, orders up to 12)
///
/// The threshold is measured: Case 1 (IAOBS, continuous, rtol 1e-8) with every c_a and c_b
/// scaled by F, best of 3 wall times per flight (the scaled flights stop early once a
/// channel diverges, so compare within a row):
///
///     F      S      BDF ms   Adams ms   ERK DP ms
///     1      0.21    5.6       2.7       10.2
///     10     0.59   67        15.5       23.7
///     100    5.7    55        30         19
///     300   16.9    64        46         29
///     450   25.4    44        48         28
///     600   33.8    44        64         36
///     800   45.1    25.6      42         26
///     1000  56.4    34        69         41
///     3000 169      27       160        100
///
/// With held noise (Case 2, a restart at every sample; S = 0.1): BDF 172 ms (68.6k RHS
/// calls), Adams 24 ms, ERK DP 7.4 ms. Adams loses to BDF from S ~ 25, ERK from S ~ 45; 30 lies between, where the wrong side
/// costs at most ~1.3x. Every shipped loop has S = 0.1-1.0 (rho 10-100 1/s: the rotor lag
/// of 0.0167 s is the fastest mode), 30-300x below. A loop whose Jacobian is not finite at
/// t0 is flown with BDF, the robust choice; if the eigenvalues do not converge, the row-sum
/// norm (a bound on rho) stands in for rho. Limits: J is taken at t0 only; a loop that
/// grows stiff later (a schedule, a diverging flight) is not seen by the test: then the
/// integrator's own failure (mxstep, the wall-clock limit) reports it, as for any fixed
/// method.

#include <string>

#include "sim/integrators.h"

namespace tricert::sim {

/// S above which a continuous-mode loop counts as stiff (see the file comment).
inline constexpr double kStiffnessThreshold = 30.0;

/// The Jacobian's spectrum at one point.
struct StiffnessEstimate {
  double spectral_radius_1_s{0};  ///< max |lambda(J)| [1/s] (or the row-sum bound)
  double slowest_1_s{0};          ///< min |lambda(J)| over the nonzero eigenvalues [1/s]
  bool finite{true};              ///< every Jacobian entry finite
  bool converged{true};           ///< the eigenvalue iteration converged
  int rhs_evals{0};               ///< right-hand-side calls spent (2n + 1)
};

/// J = df/dy at (t, y) by central differences (step 1e-7 max(1, |y_j|)) and its spectrum.
/// Calls rhs 2n + 1 times and leaves nothing changed but what rhs itself changes.
StiffnessEstimate EstimateStiffness(OdeRhs& rhs, int n, double t, const double* y);

/// What continuous_method = "auto" chose, and why (reported in result.json).
struct MethodChoice {
  StiffnessEstimate estimate;
  double sample_period_s{0};
  double stiffness_index{0};  ///< S = rho x sample_period_s
  double threshold{kStiffnessThreshold};
  bool stiff{false};
  bool restarts_every_sample{false};
  std::string method;  ///< "bdf", "adams" or "dormand_prince"
  std::string reason;  ///< one sentence with the numbers and the rule
};

/// Applies the rule of the file comment to a measured estimate.
MethodChoice ChooseContinuousMethod(const StiffnessEstimate& estimate, double sample_period_s,
                                    bool restarts_every_sample);

}  // namespace tricert::sim
