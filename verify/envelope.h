#pragma once
/// @file
/// The Lyapunov envelope monitor of one BLF channel along a trajectory (doc 02 s1, doc 01
/// s5; issue 4): V(t) of the channel's tangent BLF from the TRUE errors, rho from the gains
/// (the paper's formula), M = xi^2/2 + r_d^2/4 from the bounds OBSERVED along the flight
/// (xi = sup|d'|, r_d = sup|alpha''|), the envelope B(t) = (V(0) - M/rho) e^(-rho t) + M/rho,
/// whether V(t) <= B(t) held, and the error bounds B implies beside the measured |e1(t)|.
///
/// The channel's quantities (doc 01 s5), at each recorded instant:
///   e1 = x1 - r,  alpha = r' - c_a e1,  e2 = x2 - alpha,  dtilde = d - dhat,
///   ef = xc' - alpha'  (xc' the controller's filter output),
/// where d is the lumped disturbance x2' - a x2 - v_applied. alpha' and alpha'' are not
/// outputs of the loop (they need r'' and r''', which no reference carries), so they are taken
/// by central differences of the recorded alpha (one-sided at the ends), as is d'; at the
/// 100 Hz record a smooth signal's difference is within (w dt)^2/6 of its derivative
/// (w dt = 0.06 for a 1 Hz component). The observed sups are over the recorded instants, so
/// they are estimates from below of the true sups: the envelope is evidence, not a proof
/// (the certificate is the interval proof, verify/interval_proof.h).

#include <optional>
#include <vector>

#include "controller/gains.h"

namespace tricert::verify {

/// One channel's recorded series (all the same length, uniform or not in t).
struct ChannelSeries {
  controller::ChannelGains gains;
  double kb{1.0};
  std::vector<double> t;
  std::vector<double> e1;      ///< true x1 - r
  std::vector<double> x2;      ///< true x2
  std::vector<double> r_dot;   ///< reference derivative r'
  std::vector<double> d;       ///< lumped disturbance x2' - a x2 - v_applied
  std::vector<double> d_hat;   ///< observer estimate
  std::vector<double> xc_dot;  ///< the filter output xc' = (alpha - xc)/tau
  /// v_applied - v per instant (empty: 0). The channel's theory (doc 01 s5) assumes the law's
  /// v is applied; where it is not (a limit, the allocation, or in the cascade the attitude
  /// not yet at its reference, which changes the position channels' input), e2' gains
  /// v_applied - v and dtilde' gains l (v_applied - v): terms no choice of xi or r_d covers.
  std::vector<double> input_mismatch;
};

struct EnvelopeReport {
  controller::GainAnalysis analysis;  ///< rho from the gains and its binding term
  double xi_observed{0};   ///< sup |d'| over the record
  double r_d_observed{0};  ///< sup |alpha''|
  double m{0};             ///< xi^2/2 + r_d^2/4 with the observed bounds
  double input_mismatch_max{0};  ///< sup |v_applied - v| over the record (0: the theory's setting)
  double v0{0};            ///< V at the first instant
  /// V(t) <= B(t) at every instant, with a relative slack 1e-9 and an absolute one of
  /// (1e-6 kb)^2 / 2, the V of a 1e-6 kb error: below it V is round-off and integration
  /// error of a resting state, not a failure of decay.
  bool held{true};
  std::optional<double> first_failure_s;
  double max_v_over_b{0};  ///< max V/B after the first instant (> 1 where it failed)
  /// min over t of (tangent bound(t) - |e1(t)|): >= 0 wherever V <= B held.
  double min_bound_margin{0};
  /// The level c = max(V(0), M/rho) of the sublevel set the envelope stays in (rho > 0),
  /// and the |e1| bounds it implies (tangent; the paper's printed log-BLF one for contrast).
  /// Invariance of {V <= c} is what the interval proof certifies; here it is only the
  /// level the observed bounds would give.
  std::optional<double> level;
  std::optional<double> level_e1_bound;
  std::optional<double> level_e1_bound_log;
  // Per instant, for the trajectory CSV.
  std::vector<double> v, b, e1_bound, e1_bound_log, e2, dtilde, ef;
};

/// Runs the monitor. Throws std::invalid_argument if the series differ in length or have
/// fewer than 3 instants, or kb <= 0. A non-finite value, or |e1| >= kb, makes V infinite
/// there: a failure, never a pass.
EnvelopeReport MonitorEnvelope(const ChannelSeries& s);

}  // namespace tricert::verify
