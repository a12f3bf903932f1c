#pragma once
/// @file
/// The tight per-channel bound of issue 16 (part 1): the peak (L-infinity) gain of the
/// channel's closed-loop error dynamics (doc 01 s5) from the L1 norms of its impulse
/// responses, rigorously bounded, with the barrier term's nonlinearity as a sector bound.
///
/// The channel (doc 01 s5, x = (e1, e2, dtilde, ef)):
///     e1'     = e2 - c_a e1
///     e2'     = dtilde + ef - c_b e2 - e1 / cos(s)^2 + dv,      s = pi e1^2 / (2 kb^2)
///     dtilde' = d' - l dtilde
///     ef'     = -ef / tau - alpha''
/// with |d'| <= xi, |alpha''| <= r_d, |dv| <= input_error (DecayProblem). Writing
/// e1 / cos(s)^2 = e1 + psi(e1), psi(e1) = e1 tan(s)^2, and |psi| <= delta(E) =
/// E tan(pi E^2 / (2 kb^2))^2 for |e1| <= E, the loop is the linear x' = A x + B w,
///     A = [[-c_a, 1, 0, 0], [-1, -c_b, 1, 1], [0, 0, -l, 0], [0, 0, 0, -1/tau]],
/// driven by d' (column e3), alpha'' (column -e4) and w_e2 = dv - psi (column e2). With
/// g_i = int_0^inf |c e^(At) b_i| dt (c the e1 row) and z0(t) = c e^(At) x0,
///     |e1(t)| <= sup|z0| + g_d xi + g_r r_d + g_e2 (input_error + delta(E))
/// as long as |e1| <= E on [0, t]. (A change from the design, named here: from a
/// nonzero start the right-hand side used is the sharper sup_t (|z0(t)| + sum_i bound_i
/// int_0^t |h_i|), which bounds |e1(t)| pointwise, is at most the sum above (sups reached at
/// different times are not added) and equals it from rest; per step of the grid, z0's sup
/// over the step plus the inputs' partial sums through it, and after z0's T its tail's sup plus
/// the whole g_i. Bang-bang at the best T attains it on the linear part.)
/// If that right-hand side E* is < E < kb, then |e1| < E for
/// all t: |e1(0)| <= sup|z0| < E, and e1 cannot reach E first (at the first such instant the
/// bound, valid up to it, gives |e1| <= E* < E). Only A Hurwitz is needed (the paper's rho > 0
/// is not: the BS gains, l = 1, rho = 0, get a bound too).
///
/// The L1 norm of h(t) = c e^(At) b, rigorously (BoundResponse):
///  1. Enclosures of e^(A dt), of {e^(As): s in [0, dt]} and of int_0^dt e^(As) ds: Taylor
///     series to order K in interval arithmetic plus the remainder
///     ||A dt||^(K+1)/(K+1)! / (1 - ||A dt||/(K+2)) (infinity norm) on every entry (EncloseExp).
///  2. The point x_(k+1) = fl(mid(E) x_k) in double from x_0 = b (no interval vector is
///     propagated: its wrapping grows like the spectral radius of |E|), and the true state's
///     distance to it bounded in the P-norm of a verified contraction (CertifyContraction:
///     A^T P + P A = -I solved in double, then Q = -(A^T P + P A) - 2 mu P proved positive
///     definite by interval Cholesky, so ||e^(At) v||_P <= e^(-mu t) ||v||_P):
///        err_(k+1) <= e^(-mu dt) err_k + sqrt(lambda_max(P)) || rad(E)|x_k| + gamma_n |mid E||x_k| + eta ||_2
///     (gamma_n = n u / (1 - n u), u = 2^-52 for the upward mode the loop runs in; eta = 2n
///     times the smallest subnormal, for underflow), all rounded upward.
///  3. Per step [t_k, t_k + dt]: |h| <= |y_k| + ||c||_(P^-1) err_k, with y_k an enclosure of
///     c e^(As) x_k over s in [0, dt] and ||c||_(P^-1) <= ||c||_2 / sqrt(lambda_min(P)). Two
///     changes from the design, named here. (a) y_k is not c F x_k but, with
///     F = I + s A + R(s), the hull of c x_k and c x_k + dt c A x_k (the first-order part is
///     monotone in s: its range is exact) plus (c R) x_k, an interval row times the point x_k
///     (no wrapping): c F x_k overestimates a peak by about ||A|| dt relative (2e-3 at the
///     default step), this by O(dt^2). (b) The step's integral is dt sup |h|, except where
///     y_k excludes 0: there h keeps its sign on the step, so int |c e^(As) x_k| ds =
///     |c G x_k| with G the enclosure of int_0^dt e^(As) ds, and the step adds |c G x_k| +
///     dt ||c||_(P^-1) err_k. The rectangle sum's overestimate (~dt/2 times the total
///     variation of h) is so confined to the steps where h changes sign, a few per response.
///  4. Tail after T: |h(t)| <= ||c||_(P^-1) e^(-mu (t - T)) (||x_T||_P + err_T), so the tail
///     integral is at most ||c||_(P^-1) (||x_T||_P + err_T) / mu (||x_T||_P of the computed
///     point, in interval arithmetic). T is the first check time (every 64 steps) at which the
///     tail is below tail_fraction of the sum (or negligible against the a-priori bound
///     ||c||_(P^-1) ||x_0||_P / mu, for a response that is identically 0), or at which ||x_T||_P
///     has fallen below err_T (the tail cannot fall further: a stiff A's small mu). sup |h| is bounded
///     the same way (max over the steps and the tail's sup).
/// A plain double trapezoid of |c x_k| over the same grid is reported beside each bound, so
/// the rigorous bound's gap is visible.
///
/// Arithmetic: the loop and the enclosures run on the UpwardInterval of
/// common/upward_interval.h inside one UpwardRoundingScope; EncloseExpMpfr is the same series
/// on the MPFR-rounded Interval of common/interval.h (the tests' cross-check); delta(E) uses
/// that Interval's MPFR tan. Compile with -frounding-math.

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "controller/gains.h"
#include "verify/interval.h"
#include "verify/interval_proof.h"

namespace tricert::verify {

/// The largest state dimension of BoundResponse (the joint loops of issue 16 part 2 have 10).
inline constexpr int kMaxPeakGainOrder = 12;

/// A real n x n matrix, row-major.
struct SquareMatrix {
  int n{0};
  std::vector<double> v;

  SquareMatrix() = default;
  explicit SquareMatrix(int size) : n(size), v(static_cast<std::size_t>(size) * static_cast<std::size_t>(size), 0.0) {}
  double& operator()(int i, int j) { return v[static_cast<std::size_t>(i * n + j)]; }
  double operator()(int i, int j) const { return v[static_cast<std::size_t>(i * n + j)]; }
};

/// An n x n interval matrix, row-major (the MPFR-rounded Interval: a public result).
struct IntervalMatrix {
  int n{0};
  std::vector<Interval> v;

  const Interval& operator()(int i, int j) const { return v[static_cast<std::size_t>(i * n + j)]; }
};

/// Enclosures over one step dt (step 1 of the file comment), each entry with the remainder
/// [-r, r] added.
struct ExpEnclosure {
  IntervalMatrix at_step;    ///< contains e^(A dt)
  IntervalMatrix over_step;  ///< contains e^(A s) for every s in [0, dt]
  IntervalMatrix integral;   ///< contains int_0^dt e^(A s) ds
  double remainder{0};       ///< the Taylor remainder bound added to at_step and over_step
  double integral_remainder{0};
};

/// The enclosures for the exact double matrix a and the exact step dt > 0, Taylor order
/// `order` in [2, 40], on the UpwardInterval (one UpwardRoundingScope inside; callable from
/// any mode). Throws std::invalid_argument when ||A dt||_inf >= order + 2 (the remainder's
/// series does not converge: take a smaller step) or n is outside [1, kMaxPeakGainOrder].
ExpEnclosure EncloseExp(const SquareMatrix& a, double dt, int order);

/// The same series on the MPFR-rounded Interval (the mode switched per operation): the
/// cross-check of the tests.
ExpEnclosure EncloseExpMpfr(const SquareMatrix& a, double dt, int order);

/// e^(A t) in plain double (round to nearest): scaling and squaring of a degree-18 Taylor
/// series. For the attack and the estimates, never for a bound.
SquareMatrix ExpDouble(const SquareMatrix& a, double t);

/// A verified quadratic contraction of x' = A x (step 2 of the file comment): for every v
/// and t >= 0, ||e^(At) v||_P <= e^(-mu t) ||v||_P with ||v||_P = sqrt(v^T P v), and
/// lambda_min_lower <= lambda(P) <= lambda_max_upper. A is Hurwitz when this is verified.
struct Contraction {
  bool verified{false};
  std::string why;          ///< in words: what was verified, or what failed
  SquareMatrix p;           ///< P (exactly symmetric doubles; the A^T P + P A = -I solution)
  double mu{0};             ///< the verified rate [1/s], > 0
  double lambda_min_lower{0};
  double lambda_max_upper{0};
};

/// Solves A^T P + P A = -I in double (Kronecker form, Eigen's full-pivot LU), then verifies
/// P - lambda I > 0, lambda I - P > 0 and -(A^T P + P A) - 2 mu P > 0 by interval Cholesky
/// (UpwardInterval; every pivot's lower end > 0), mu first 0.999 of the double estimate
/// lambda_min(S, P) / 2 (S = -(A^T P + P A)), halved on failure. Refuses (verified false,
/// with the reason) a non-Hurwitz A: no such P exists. n in [1, kMaxPeakGainOrder].
Contraction CertifyContraction(const SquareMatrix& a);

/// Resolution of BoundResponse.
struct PeakGainOptions {
  /// dt = step_scale / ||A||_inf: in (0, 0.5]. The overestimate of a response's L1 norm is
  /// about (step_scale)^2 per sign change of the response (step 3): measured on the shipped
  /// channels, relative gap below 1e-5 at the default.
  double step_scale{2e-3};
  int taylor_order{12};         ///< K, in [4, 40]
  double tail_fraction{1e-6};   ///< tail / sum at T, in (0, 1e-2]
  std::size_t max_steps{20000000};  ///< at most this many steps, in [1, 10^9]; beyond: not certified
};

/// Throws ConfigError naming the field (under `where`), its value and the accepted range.
void Validate(const PeakGainOptions& options, std::string_view where);

/// Rigorous bounds of int_0^inf |c e^(At) x0| dt and sup_t |c e^(At) x0| (x0 = b: the impulse
/// response of input b), and plain double estimates on the same grid.
struct ResponseBound {
  bool certified{false};
  std::string why;
  double l1_upper{0};      ///< >= int_0^inf |h|
  double sup_upper{0};     ///< >= sup_(t >= 0) |h|
  double l1_estimate{0};   ///< trapezoid of |c x_k| on [0, T] in double
  double sup_estimate{0};  ///< max_k |c x_k|
  double tail{0};          ///< the tail bound included in l1_upper
  double final_error{0};   ///< the bound on ||x_true(T) - x_T||_P
  double t_final{0};       ///< T [s]
  double dt{0};            ///< [s]
  std::size_t steps{0};
  std::size_t sign_change_steps{0};  ///< steps integrated as dt x sup (c F x_k contains 0)
  double tail_sup{0};      ///< the bound of sup |h| over [T, inf), included in sup_upper
  /// Per step k, when BoundResponse records them: the bound of sup |h| over [t_k, t_k + dt]
  /// and the partial sum bounding int_0^(t_k + dt) |h| (without the tail).
  std::vector<double> step_sup, partial_l1;
};

/// Step 1 to 4 of the file comment. @pre contraction.verified for this a (else not certified,
/// with the reason); c and x0 of length a.n. record_steps fills step_sup and partial_l1.
ResponseBound BoundResponse(const SquareMatrix& a, const Contraction& contraction, std::span<const double> c,
                            std::span<const double> x0, const PeakGainOptions& options = {},
                            bool record_steps = false);

/// The same for several output rows of one response x(t) = e^(At) x0: the state and its
/// error bound are propagated once, each row's sums as BoundResponse's, each row stopping at
/// its own T (the result of row i is BoundResponse(a, contraction, rows[i], x0, ...)'s, bit
/// for bit).
std::vector<ResponseBound> BoundResponses(const SquareMatrix& a, const Contraction& contraction,
                                          std::span<const std::span<const double>> rows, std::span<const double> x0,
                                          const PeakGainOptions& options = {}, bool record_steps = false);

/// The channel's A of the file comment (doc 01 s5).
SquareMatrix ChannelErrorMatrix(const controller::ChannelGains& gains);

/// The input columns of the channel's linear part: d' (e3), alpha'' (-e4), the e2 input
/// that carries dv and -psi (e2), in that order.
std::array<std::array<double, 4>, 3> ChannelInputColumns();

/// The names of those inputs, as the report prints them.
inline constexpr std::array<const char*, 3> kChannelInputNames{"d'", "alpha''", "e2 input (dv - psi)"};

/// An upper bound of delta(E) = E tan(pi E^2 / (2 kb^2))^2 (MPFR-rounded Interval, tan by
/// MPFR; pi enclosed). +inf when E >= kb (s reaches pi/2). @pre E >= 0, kb > 0.
double SectorBoundUpper(double e, double kb);

/// One output's bound: |y(t)| <= sup_t (|z0(t)| + sum_i bound_i int_0^t |h_i|) <= sup|z0| +
/// sum_i bound_i g_i (the e2-input's bound being input_error + delta(E)). The step records
/// of the responses are dropped once the bound is computed.
struct OutputPeakBound {
  std::string output;                   ///< "e1" or "e2"
  std::array<ResponseBound, 3> inputs;  ///< g_i = inputs[i].l1_upper (kChannelInputNames order)
  ResponseBound initial;                ///< z0(t) = c e^(At) x0: sup|z0| = initial.sup_upper
  double bound{0};                      ///< the certified bound (e1: E; e2: at delta(E))
};

/// TightChannelBound's result (issue 16 part 1).
struct PeakGainBound {
  bool certified{false};
  std::string why;  ///< in words: the bound and what it assumes, or what is missing
  double kb{0};
  double xi{0}, r_d{0}, input_error{0};
  DecayPoint x0{};
  double e1_bound{0};         ///< E: |e1(t)| < E for all t (certified)
  double e1_fixed_point{0};   ///< E* = RHS(E) < E
  double linear_bound{0};     ///< RHS at delta = 0 (<= sup|z0| + g_d xi + g_r r_d + g_e2 input_error)
  double delta{0};            ///< delta(E), the sector bound's upper end
  int iterations{0};          ///< of E_(n+1) = RHS(E_n) (1 + 1e-9)
  OutputPeakBound e1;
  OutputPeakBound e2;
  double e2_bound{0};         ///< |e2(t)| <= this for all t (certified with e1)
  Contraction contraction;
  double t_final{0};          ///< the largest T of the responses [s]
  double dt{0};               ///< the step [s]
  double seconds{0};          ///< wall time
};

/// The bound for problem p (its gains, kb, xi, r_d, input_error; rho, M and the box are not
/// used) from the initial state x0, by the fixed point above: E_0 = the linear bound
/// (1 + 1e-9), E_(n+1) = RHS(E_n) (1 + 1e-9), until RHS(E_n) < E_n (upper ends, upward
/// rounding), refused when E reaches kb or after 10000 iterations.
PeakGainBound TightChannelBound(const DecayProblem& p, const DecayPoint& x0, const PeakGainOptions& options = {});

}  // namespace tricert::verify
