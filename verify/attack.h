#pragma once
/// @file
/// `tricert prove --attack` (issue 16 part 1): adversarial exogenous inputs within the bounds
/// of a DecayProblem (|d'| <= xi, |alpha''| <= r_d, |dv| <= input_error), flown on the EXACT
/// nonlinear error dynamics of doc 01 s5 from the given initial state,
///     e1'     = e2 - c_a e1
///     e2'     = dtilde + ef - c_b e2 - e1 / cos(s)^2 + dv,     s = pi e1^2 / (2 kb^2)
///     dtilde' = d' - l dtilde
///     ef'     = -ef / tau - alpha''
/// to find a large |e1|: a lower bound of the worst case, against which the certified bound
/// of verify/peak_gain.h is compared (certified >= attacked, always; their ratio is the
/// certificate's tightness).
///
/// Families (each input switches between +-its bound at known times; the fixed-step RK4 steps
/// exactly onto every switching time, with steps of at most `step_s` in between, so each RK4
/// step sees a constant input):
///  - bang-bang (Pontryagin): w_i(t) = bound_i sign(h_i(T_h - t)) on [0, T_h], h_i the impulse
///    response of input i to e1 of the linear part (verify/peak_gain.h). On the linear part it
///    gives e1(T_h) = z0(T_h) + sum_i bound_i int_0^T_h |h_i|, which tends to the L1 bound as
///    T_h grows; T_h is the time the responses take to decay to 1e-10 of their peak. From a
///    nonzero initial state also T_h/2 and T_h/4 with both signs, and the T that maximises
///    |z0(T)| + sum_i bound_i int_0^T |h_i| (the linear part's best) with the sign of z0(T).
///    (The certificate adds sup|z0| to the inputs' part, sups reached at different times, so
///    from a nonzero start it is not attained.) The zeros of h_i come from a double e^(A dt)
///    grid, refined by bisection.
///  - random telegraph: each input flips sign at the events of a Poisson process (seeded
///    common/rng.h CounterRng streams; exponential dwell times), at three rates around the
///    channel's bandwidth, `telegraph_runs` seeds each, over [0, T_h].
///  - square waves at the peak of sum_i bound_i |H_i(j omega)| (the frequency grid spans
///    [pi / T_h, 10 ||A||_inf]), each input shifted by -arg H_i so that the fundamentals add in
///    phase at e1; also at the bandwidth (where the sum falls to 1/sqrt(2) of its peak) when the
///    peak is at the grid's low end. Over T_h plus two periods (at most 5 T_h).

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "verify/interval_proof.h"

namespace tricert::verify {

struct AttackOptions {
  std::uint64_t seed{1};      ///< telegraph streams' seed, in [0, 2^63 - 1]
  int telegraph_runs{4};      ///< seeds per rate, in [0, 1000]
  /// Largest RK4 step [s]; 0 = min(1e-3 s, 0.01 / ||A||_inf) (global error ~(h lambda)^4 / 120,
  /// below 1e-10 relative). Else in (0, 0.1].
  double step_s{0.0};
};

/// Throws ConfigError naming the field (under `where`), its value and the accepted range.
void Validate(const AttackOptions& options, std::string_view where);

/// The worst run of one family.
struct AttackFamily {
  std::string family;        ///< "bang-bang", "random telegraph", "square wave"
  std::string input;         ///< the worst input in words, with its parameters
  double max_abs_e1{0};      ///< the largest |e1| along the worst run (at the RK4 steps)
  double t_at_max{0};        ///< [s]
  double max_abs_e2{0};      ///< the largest |e2| along the same run
  int runs{0};               ///< runs of the family
  bool crossed_barrier{false};  ///< some run reached |e1| >= kb (the law is undefined there)
  std::vector<double> switch_times;  ///< the worst run's switching times [s] (all inputs, sorted)
};

struct ChannelAttack {
  std::vector<AttackFamily> families;  ///< bang-bang, random telegraph, square wave
  std::size_t worst{0};                ///< index of the family with the largest |e1|
  double max_abs_e1{0};                ///< = families[worst].max_abs_e1
  /// max_T (|z0(T)| + sum_i bound_i int_0^T |h_i|) on the double grid (the linear part, dv at
  /// its bound, psi left out): what bang-bang at that T reaches on the linear part.
  double linear_peak_estimate{0};
  double horizon_s{0};                 ///< T_h
  double step_s{0};                    ///< the RK4 step used
  double peak_omega_rad_s{0};          ///< omega of the peak of sum_i bound_i |H_i(j omega)|
  double seconds{0};
};

/// Runs every family on problem p (its gains, kb, xi, r_d, input_error) from x0.
/// Throws ConfigError for invalid options or problem fields.
ChannelAttack AttackChannel(const DecayProblem& p, const DecayPoint& x0, const AttackOptions& options = {});

}  // namespace tricert::verify
