#include "verify/peak_gain.h"

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/config_reader.h"
#include "common/validate.h"

namespace tricert::verify {

namespace {

namespace bn = boost::numeric;
using UI = UpwardInterval;

// Upper bounds of nonnegative operations in the upward mode (inside an UpwardRoundingScope):
// the plain operation, the operands made opaque so that GCC evaluates it after the mode
// change (common/interval.h, GCC PR 34678).
inline double AddUp(double x, double y) { return Opaque(x) + Opaque(y); }
inline double MulUp(double x, double y) { return Opaque(x) * Opaque(y); }
inline double Mag(const UI& x) { return std::max(-x.lower(), x.upper()); }

/// An interval matrix of either interval type (n x n, row-major).
template <typename I>
struct IMat {
  int n{0};
  std::vector<I> v;
  explicit IMat(int size) : n(size), v(static_cast<std::size_t>(size * size), I(0.0)) {}
  I& operator()(int i, int j) { return v[static_cast<std::size_t>(i * n + j)]; }
  const I& operator()(int i, int j) const { return v[static_cast<std::size_t>(i * n + j)]; }
};

template <typename I>
struct ExpParts {
  IMat<I> at_step, over_step, integral;
  IMat<I> over_tail;  ///< contains e^(A s) - I - s A for every s in [0, dt]
  double remainder{0}, integral_remainder{0};
  explicit ExpParts(int n) : at_step(n), over_step(n), integral(n), over_tail(n) {}
};

void CheckOrder(int n) {
  if (n < 1 || n > kMaxPeakGainOrder) {
    throw std::invalid_argument("peak gain: matrix order " + std::to_string(n) + ": expected 1 to " +
                                std::to_string(kMaxPeakGainOrder));
  }
}

/// ||A||_inf of the exact double matrix, rounded up (the interval's upper end).
template <typename I>
double InfNormUpper(const SquareMatrix& a) {
  double best = 0.0;
  for (int i = 0; i < a.n; ++i) {
    I row(0.0);
    for (int j = 0; j < a.n; ++j) row += I(std::abs(a(i, j)));
    best = std::max(best, row.upper());
  }
  return best;
}

/// Step 1 of the header: the three Taylor sums to order K with their remainders. For the
/// UpwardInterval, call inside an UpwardRoundingScope.
template <typename I>
ExpParts<I> EncloseExpT(const SquareMatrix& a, double dt, int order) {
  CheckOrder(a.n);
  if (!(dt > 0.0) || !std::isfinite(dt)) throw std::invalid_argument("peak gain: step dt = " + FormatNumber(dt) + ": expected > 0");
  if (order < 2 || order > 40) throw std::invalid_argument("peak gain: Taylor order " + std::to_string(order) + ": expected 2 to 40");
  const int n = a.n;
  const I x = I(InfNormUpper<I>(a)) * I(dt);  // ||A dt||_inf
  if (!(x.upper() < order + 2.0)) {
    throw std::invalid_argument("peak gain: ||A dt|| = " + FormatNumber(x.upper()) + " >= K + 2 = " +
                                std::to_string(order + 2) + ": expected a smaller step");
  }
  ExpParts<I> out(n);
  IMat<I> power(n);  // A^k, from the identity
  for (int i = 0; i < n; ++i) power(i, i) = I(1.0);
  I coef(1.0);  // dt^k / k!
  const I idt(dt);
  for (int k = 0; k <= order; ++k) {
    const I next = coef * idt / I(static_cast<double>(k + 1));  // dt^(k+1) / (k+1)!
    // s^k / k! over s in [0, dt] is [0, dt^k / k!] (exactly 1 for k = 0).
    const I over = k == 0 ? I(1.0) : I(0.0, coef.upper());
    for (std::size_t e = 0; e < power.v.size(); ++e) {
      out.at_step.v[e] += power.v[e] * coef;
      out.over_step.v[e] += power.v[e] * over;
      if (k >= 2) out.over_tail.v[e] += power.v[e] * over;
      out.integral.v[e] += power.v[e] * next;
    }
    if (k == order) break;
    IMat<I> p(n);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        I s(0.0);
        for (int m = 0; m < n; ++m) s += power(i, m) * a(m, j);
        p(i, j) = s;
      }
    }
    power = std::move(p);
    coef = next;
  }
  // Remainders: sum_(k > K) ||A s||^k / k! <= x^(K+1)/(K+1)! / (1 - x/(K+2)), s <= dt, and
  // int_0^dt of it <= dt x^(K+1)/(K+2)! / (1 - x/(K+3)) (successive terms' ratio x/(k+2)).
  I t(1.0);
  for (int k = 1; k <= order + 1; ++k) t = t * x / I(static_cast<double>(k));
  const I r = t / (I(1.0) - x / I(order + 2.0));
  const I ri = idt * (t / I(order + 2.0)) / (I(1.0) - x / I(order + 3.0));
  out.remainder = r.upper();
  out.integral_remainder = ri.upper();
  const I rr(-out.remainder, out.remainder);
  const I rri(-out.integral_remainder, out.integral_remainder);
  for (std::size_t e = 0; e < out.at_step.v.size(); ++e) {
    out.at_step.v[e] += rr;
    out.over_step.v[e] += rr;
    out.over_tail.v[e] += rr;
    out.integral.v[e] += rri;
  }
  return out;
}

template <typename I>
IntervalMatrix ToPublic(const IMat<I>& m) {
  IntervalMatrix out;
  out.n = m.n;
  out.v.reserve(m.v.size());
  for (const I& x : m.v) out.v.emplace_back(x.lower(), x.upper());
  return out;
}

template <typename I>
ExpEnclosure ToPublic(const ExpParts<I>& p) {
  ExpEnclosure e;
  e.at_step = ToPublic(p.at_step);
  e.over_step = ToPublic(p.over_step);
  e.integral = ToPublic(p.integral);
  e.remainder = p.remainder;
  e.integral_remainder = p.integral_remainder;
  return e;
}

/// Interval Cholesky of the symmetric interval matrix m (lower triangle read): true when
/// every pivot's lower end is > 0, so every symmetric matrix in m is positive definite.
/// @pre inside an UpwardRoundingScope.
bool CholeskyPositive(IMat<UI> m) {
  const int n = m.n;
  for (int j = 0; j < n; ++j) {
    UI d = m(j, j);
    for (int k = 0; k < j; ++k) d -= bn::square(m(j, k));
    if (!(d.lower() > 0.0)) return false;
    const UI ljj = bn::sqrt(d);
    m(j, j) = ljj;
    for (int i = j + 1; i < n; ++i) {
      UI s = m(i, j);
      for (int k = 0; k < j; ++k) s -= m(i, k) * m(j, k);
      m(i, j) = s / ljj;
    }
  }
  return true;
}

/// alpha P + beta I (exact doubles, rounded outward). @pre inside an UpwardRoundingScope.
IMat<UI> ScaledPlusIdentity(const SquareMatrix& p, double alpha, double beta) {
  IMat<UI> m(p.n);
  for (int i = 0; i < p.n; ++i) {
    for (int j = 0; j < p.n; ++j) m(i, j) = UI(alpha) * UI(p(i, j)) + (i == j ? UI(beta) : UI(0.0));
  }
  return m;
}

/// -(A^T P + P A) enclosed. @pre inside an UpwardRoundingScope.
IMat<UI> NegLyapunovOperator(const SquareMatrix& a, const SquareMatrix& p) {
  const int n = a.n;
  IMat<UI> s(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      UI v(0.0);
      for (int k = 0; k < n; ++k) v += UI(a(k, i)) * UI(p(k, j)) + UI(p(i, k)) * UI(a(k, j));
      s(i, j) = -v;
    }
  }
  return s;
}

/// sqrt(x^T P x), rounded up. @pre inside an UpwardRoundingScope.
double PNormUpper(const IMat<UI>& p, std::span<const double> x) {
  UI q(0.0);
  for (int i = 0; i < p.n; ++i) {
    UI row(0.0);
    for (int j = 0; j < p.n; ++j) row += p(i, j) * x[static_cast<std::size_t>(j)];
    q += row * x[static_cast<std::size_t>(i)];
  }
  if (q.upper() <= 0.0) return 0.0;
  return bn::sqrt(UI(0.0, q.upper())).upper();
}

}  // namespace

ExpEnclosure EncloseExp(const SquareMatrix& a, double dt, int order) {
  const UpwardRoundingScope upward;
  return ToPublic(EncloseExpT<UI>(a, dt, order));
}

ExpEnclosure EncloseExpMpfr(const SquareMatrix& a, double dt, int order) {
  return ToPublic(EncloseExpT<Interval>(a, dt, order));
}

SquareMatrix ExpDouble(const SquareMatrix& a, double t) {
  CheckOrder(a.n);
  const int n = a.n;
  Eigen::MatrixXd m(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) m(i, j) = a(i, j) * t;
  // Scale so that ||M / 2^s||_inf <= 1/2, Taylor to degree 18 (remainder < 2^-18 / 18! ~ 1e-22
  // relative), square s times.
  const double norm = m.cwiseAbs().rowwise().sum().maxCoeff();
  int s = 0;
  if (norm > 0.5) s = static_cast<int>(std::ceil(std::log2(norm / 0.5)));
  m /= std::ldexp(1.0, s);
  Eigen::MatrixXd sum = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd term = Eigen::MatrixXd::Identity(n, n);
  for (int k = 1; k <= 18; ++k) {
    term = term * m / static_cast<double>(k);
    sum += term;
  }
  for (int k = 0; k < s; ++k) sum = sum * sum;
  SquareMatrix out(n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) out(i, j) = sum(i, j);
  return out;
}

Contraction CertifyContraction(const SquareMatrix& a) {
  CheckOrder(a.n);
  Contraction c;
  const int n = a.n;
  for (double v : a.v) {
    if (!std::isfinite(v)) {
      c.why = "A has a non-finite entry";
      return c;
    }
  }
  // A^T P + P A = -I in Kronecker form on vec(P) (column-major): the coefficient of P_kj in
  // (A^T P)_ij is A_ki, that of P_il in (P A)_ij is A_lj.
  const int n2 = n * n;
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(n2, n2);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n2);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const int row = i + n * j;
      for (int m = 0; m < n; ++m) {
        k(row, m + n * j) += a(m, i);
        k(row, i + n * m) += a(m, j);
      }
      if (i == j) rhs(row) = -1.0;
    }
  }
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(k);
  if (!lu.isInvertible()) {
    c.why = "A^T P + P A = -I has no unique solution (two eigenvalues of A sum to 0): A is not Hurwitz";
    return c;
  }
  const Eigen::VectorXd vec_p = lu.solve(rhs);
  SquareMatrix p(n);
  Eigen::MatrixXd pe(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) pe(i, j) = 0.5 * (vec_p(i + n * j) + vec_p(j + n * i));
  }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) p(i, j) = pe(i, j) = pe(std::min(i, j), std::max(i, j));  // exactly symmetric
  if (!pe.allFinite()) {
    c.why = "the Lyapunov solution P is not finite: A is not Hurwitz";
    return c;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(pe);
  const double lmin = eig.eigenvalues()(0);
  const double lmax = eig.eigenvalues()(n - 1);
  if (!(lmin > 0.0)) {
    c.why = "the solution P of A^T P + P A = -I is not positive definite (lambda_min ~ " + FormatMeasured(lmin, 3) +
            "): A is not Hurwitz";
    return c;
  }
  // The largest mu with S - 2 mu P > 0 is lambda_min(S, P) / 2 (S ~ I, so ~ 1/(2 lambda_max)).
  Eigen::MatrixXd se = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      for (int m = 0; m < n; ++m) se(i, j) -= a(m, i) * p(m, j) + p(i, m) * a(m, j);
    }
  }
  se = 0.5 * (se + se.transpose()).eval();
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> gen(se, pe);
  double mu = 0.4995 * gen.eigenvalues()(0);
  if (!(mu > 0.0)) mu = 0.4995 / lmax;

  // The verification in the upward mode; the sentences after it (printf rounds in the mode).
  bool low_ok = false, high_ok = false;
  {
    const UpwardRoundingScope upward;
    double lo = lmin * (1.0 - 1e-3);
    for (int attempt = 0; attempt < 40 && !low_ok; ++attempt, lo *= 0.5) {
      if (CholeskyPositive(ScaledPlusIdentity(p, 1.0, -lo))) {
        low_ok = true;
        c.lambda_min_lower = lo;
      }
    }
    double hi = lmax * (1.0 + 1e-3);
    for (int attempt = 0; attempt < 40 && !high_ok; ++attempt, hi *= 2.0) {
      if (CholeskyPositive(ScaledPlusIdentity(p, -1.0, hi))) {
        high_ok = true;
        c.lambda_max_upper = hi;
      }
    }
    if (low_ok && high_ok) {
      const IMat<UI> s = NegLyapunovOperator(a, p);
      for (int attempt = 0; attempt < 40 && !c.verified; ++attempt, mu *= 0.5) {
        IMat<UI> q = s;
        for (std::size_t e = 0; e < q.v.size(); ++e) q.v[e] -= UI(2.0 * mu) * UI(p.v[e]);  // 2 mu exact
        if (CholeskyPositive(std::move(q))) {
          c.verified = true;
          c.mu = mu;
        }
      }
    }
  }
  if (!low_ok || !high_ok) {
    c.why = "the eigenvalue bounds of P could not be verified by interval Cholesky (P ill-conditioned)";
    return c;
  }
  if (!c.verified) {
    c.why = "-(A^T P + P A) - 2 mu P > 0 could not be verified for any mu > 0: A is not verified Hurwitz";
    return c;
  }
  c.p = std::move(p);
  c.why = "-(A^T P + P A) - 2 mu P > 0 verified by interval Cholesky: ||e^(At) v||_P <= e^(-mu t) ||v||_P, mu = " +
          FormatMeasured(c.mu, 4) + " /s; lambda(P) in [" + FormatMeasured(c.lambda_min_lower, 4) + ", " +
          FormatMeasured(c.lambda_max_upper, 4) + "]";
  return c;
}

void Validate(const PeakGainOptions& o, std::string_view where) {
  Check(where, "step_scale", o.step_scale, Range::LeftOpen(0, 0.5));
  CheckInteger(where, "taylor_order", o.taylor_order, 4, 40);
  Check(where, "tail_fraction", o.tail_fraction, Range::LeftOpen(0, 1e-2));
  CheckInteger(where, "max_steps", static_cast<std::int64_t>(std::min<std::size_t>(o.max_steps, 2000000000)), 1,
               1000000000);
}

std::vector<ResponseBound> BoundResponses(const SquareMatrix& a, const Contraction& k,
                                          std::span<const std::span<const double>> rows, std::span<const double> x0,
                                          const PeakGainOptions& o, bool record_steps) {
  CheckOrder(a.n);
  Validate(o, "peak_gain");
  const int n = a.n;
  const auto un = static_cast<std::size_t>(n);
  const std::size_t nr = rows.size();
  if (x0.size() != un) throw std::invalid_argument("peak gain: c and x0 must have the order of A");
  for (const auto& c : rows) {
    if (c.size() != un) throw std::invalid_argument("peak gain: c and x0 must have the order of A");
  }
  std::vector<ResponseBound> out(nr);
  if (!k.verified || k.p.n != n) {
    for (ResponseBound& r : out) r.why = "no verified contraction of A: " + k.why;
    return out;
  }
  const bool zero = std::all_of(x0.begin(), x0.end(), [](double v) { return v == 0.0; });
  double norm_a = 0.0;
  for (int i = 0; i < n; ++i) {
    double row = 0.0;
    for (int j = 0; j < n; ++j) row += std::abs(a(i, j));
    norm_a = std::max(norm_a, row);
  }
  const double dt = o.step_scale / norm_a;  // norm_a > 0: a zero A is not Hurwitz
  for (ResponseBound& r : out) r.dt = dt;
  if (zero) {
    for (ResponseBound& r : out) {
      r.certified = true;
      r.why = "x0 = 0: the response is 0";
    }
    return out;
  }

  /// One output row's running sums (the state, its error and the steps are shared).
  struct Row {
    std::array<UI, kMaxPeakGainOrder> ca{}, cr{}, cg{};
    double cn{0}, apriori{0};
    double sum{0}, sup{0}, est{0}, h_prev{0};
    bool done{false};
    std::size_t steps{0};
  };
  std::vector<Row> rs(nr);
  double err = 0.0;
  std::size_t step = 0;
  std::size_t open = nr;
  {
    const UpwardRoundingScope upward;
    const ExpParts<UI> e = EncloseExpT<UI>(a, dt, o.taylor_order);
    // The point step and the entrywise bound W = rad(E) + gamma_n |mid E| of its error.
    std::array<double, kMaxPeakGainOrder * kMaxPeakGainOrder> mid{}, w{};
    const double u = std::ldexp(1.0, -52);  // a directed rounding's relative error is below 2^-52
    const UI nu = UI(static_cast<double>(n)) * UI(u);
    const double gamma = (nu / (UI(1.0) - nu)).upper();
    for (std::size_t q = 0; q < un * un; ++q) {
      const double lo = e.at_step.v[q].lower(), hi = e.at_step.v[q].upper();
      mid[q] = 0.5 * (lo + hi);
      const double rad = std::max(Opaque(hi) - Opaque(mid[q]), Opaque(mid[q]) - Opaque(lo));
      w[q] = AddUp(rad, MulUp(gamma, std::abs(mid[q])));
    }
    const double eta = 2.0 * n * std::numeric_limits<double>::denorm_min();  // exact
    const double smax = bn::sqrt(UI(k.lambda_max_upper)).upper();
    const double decay = MpfrExp(-(UI(k.mu) * UI(dt)).lower(), RoundDir::kUp);
    const double inv_mu = (UI(1.0) / UI(k.mu)).upper();
    IMat<UI> pi(n);
    for (std::size_t q = 0; q < un * un; ++q) pi.v[q] = UI(k.p.v[q]);

    std::array<double, kMaxPeakGainOrder> x{}, xn{};
    std::copy(x0.begin(), x0.end(), x.begin());
    const std::span<const double> xs(x.data(), un);
    const double x0_p = PNormUpper(pi, xs);
    for (std::size_t ri = 0; ri < nr; ++ri) {
      const std::span<const double> c = rows[ri];
      Row& row = rs[ri];
      // Step 3's rows: c e^(A s) x = c x + s (c A x) + c R(s) x with R(s) = e^(A s) - I - s A
      // in over_tail, so the first-order part's range over the step is exact (its two ends)
      // and only the O(dt^2) rest is an interval product with the point.
      UI c2(0.0);
      for (int j = 0; j < n; ++j) {
        UI sa(0.0), sr(0.0), sg(0.0);
        for (int i = 0; i < n; ++i) {
          const double ci = c[static_cast<std::size_t>(i)];
          sa += UI(a(i, j)) * ci;
          sr += e.over_tail(i, j) * ci;
          sg += e.integral(i, j) * ci;
        }
        row.ca[static_cast<std::size_t>(j)] = sa * UI(dt);
        row.cr[static_cast<std::size_t>(j)] = sr;
        row.cg[static_cast<std::size_t>(j)] = sg;
        c2 += bn::square(UI(c[static_cast<std::size_t>(j)]));
      }
      // ||c||_(P^-1) <= ||c||_2 / sqrt(lambda_min), ||v||_P <= sqrt(lambda_max) ||v||_2.
      row.cn = (bn::sqrt(c2) / bn::sqrt(UI(k.lambda_min_lower))).upper();
      // A-priori bounds: the scale below which a tail is negligible whatever the sum.
      row.apriori = MulUp(MulUp(row.cn, x0_p), inv_mu);
      for (int i = 0; i < n; ++i) row.h_prev += c[static_cast<std::size_t>(i)] * x[static_cast<std::size_t>(i)];
      out[ri].sup_estimate = std::abs(row.h_prev);
    }
    constexpr std::size_t kCheckEvery = 64;
    for (; step <= o.max_steps && open > 0; ++step) {
      if (step % kCheckEvery == 0) {
        const double xp = PNormUpper(pi, xs);
        for (std::size_t ri = 0; ri < nr; ++ri) {
          Row& row = rs[ri];
          if (row.done) continue;
          const double tail_sup = MulUp(row.cn, AddUp(xp, err));
          const double tail = MulUp(tail_sup, inv_mu);
          // Stop when the tail is a small part of the sum, or negligible, or when the state has
          // decayed below its own error bound (the tail then stays at cn err / mu however long
          // the propagation runs: a stiff A's small verified mu). The tail is added either way.
          const bool small = tail <= o.tail_fraction * row.sum || tail <= 1e-12 * row.apriori;
          const bool at_floor = xp <= err && row.sum > 0.0;
          if ((small || at_floor) && (tail_sup <= row.sup || tail <= 1e-12 * row.apriori || at_floor)) {
            out[ri].tail = tail;
            out[ri].tail_sup = tail_sup;
            row.sup = std::max(row.sup, tail_sup);
            row.sum = AddUp(row.sum, tail);
            row.done = true;
            row.steps = step;
            out[ri].final_error = err;
            --open;
          }
        }
        if (open == 0) break;
      }
      if (step == o.max_steps) break;
      // Step 3: per open row, the sup over [t_k, t_k + dt] and the step's integral.
      const double cerr = err;
      for (std::size_t ri = 0; ri < nr; ++ri) {
        Row& row = rs[ri];
        if (row.done) continue;
        const std::span<const double> c = rows[ri];
        UI h0(0.0), h1(0.0), y(0.0);
        for (std::size_t j = 0; j < un; ++j) {
          h0 += UI(c[j]) * x[j];
          h1 += row.ca[j] * x[j];
          y += row.cr[j] * x[j];
        }
        const UI h_end = h0 + h1;
        y += UI(std::min(h0.lower(), h_end.lower()), std::max(h0.upper(), h_end.upper()));
        const double extra = MulUp(row.cn, cerr);
        const double ymag = AddUp(Mag(y), extra);
        row.sup = std::max(row.sup, ymag);
        if (y.lower() > 0.0 || y.upper() < 0.0) {
          UI z(0.0);
          for (std::size_t j = 0; j < un; ++j) z += row.cg[j] * x[j];
          row.sum = AddUp(row.sum, AddUp(Mag(z), MulUp(dt, extra)));
        } else {
          row.sum = AddUp(row.sum, MulUp(dt, ymag));
          ++out[ri].sign_change_steps;
        }
        if (record_steps) {
          out[ri].step_sup.push_back(ymag);
          out[ri].partial_l1.push_back(row.sum);
        }
      }
      // Step 2: the point step and the error recursion.
      double v2 = 0.0;
      for (std::size_t i = 0; i < un; ++i) {
        double sacc = 0.0, vi = eta;
        for (std::size_t j = 0; j < un; ++j) {
          sacc += mid[i * un + j] * x[j];
          vi = AddUp(vi, MulUp(w[i * un + j], std::abs(x[j])));
        }
        xn[i] = sacc;
        v2 = AddUp(v2, MulUp(vi, vi));
      }
      err = AddUp(MulUp(decay, err), MulUp(smax, std::sqrt(Opaque(v2))));
      x = xn;
      for (std::size_t ri = 0; ri < nr; ++ri) {
        Row& row = rs[ri];
        if (row.done) continue;
        const std::span<const double> c = rows[ri];
        double h = 0.0;
        for (std::size_t i = 0; i < un; ++i) h += c[i] * x[i];
        row.est += 0.5 * dt * (std::abs(row.h_prev) + std::abs(h));
        out[ri].sup_estimate = std::max(out[ri].sup_estimate, std::abs(h));
        row.h_prev = h;
      }
    }
  }  // the upward mode
  for (std::size_t ri = 0; ri < nr; ++ri) {
    ResponseBound& r = out[ri];
    const Row& row = rs[ri];
    r.steps = row.done ? row.steps : step;
    r.t_final = static_cast<double>(r.steps) * dt;
    if (!row.done) r.final_error = err;
    r.l1_estimate = row.est;
    if (!row.done || !std::isfinite(row.sum) || !std::isfinite(row.sup)) {
      r.why = "the response had not decayed to " + FormatNumber(o.tail_fraction) + " of its integral after " +
              std::to_string(o.max_steps) + " steps (T = " + FormatMeasured(r.t_final, 4) + " s)";
      continue;
    }
    r.l1_upper = row.sum;
    r.sup_upper = row.sup;
    r.certified = true;
    r.why = "int |h| <= " + FormatMeasured(row.sum, 6) + " (double trapezoid " + FormatMeasured(row.est, 6) + "), T = " +
            FormatMeasured(r.t_final, 4) + " s, dt = " + FormatMeasured(dt, 3) + " s";
  }
  return out;
}

ResponseBound BoundResponse(const SquareMatrix& a, const Contraction& k, std::span<const double> c,
                            std::span<const double> x0, const PeakGainOptions& o, bool record_steps) {
  const std::array<std::span<const double>, 1> rows{c};
  return BoundResponses(a, k, rows, x0, o, record_steps).front();
}

SquareMatrix ChannelErrorMatrix(const controller::ChannelGains& g) {
  SquareMatrix a(4);
  a(0, 0) = -g.c_a;
  a(0, 1) = 1.0;
  a(1, 0) = -1.0;
  a(1, 1) = -g.c_b;
  a(1, 2) = 1.0;
  a(1, 3) = 1.0;
  a(2, 2) = -g.l;
  a(3, 3) = -1.0 / g.tau_s;
  return a;
}

std::array<std::array<double, 4>, 3> ChannelInputColumns() {
  return {{{0.0, 0.0, 1.0, 0.0}, {0.0, 0.0, 0.0, -1.0}, {0.0, 1.0, 0.0, 0.0}}};
}

double SectorBoundUpper(double e, double kb) {
  if (!(e < kb)) return HUGE_VAL;
  const Interval pi = bn::interval_lib::pi<Interval>();
  const Interval ie(e);
  const Interval ikb(kb);
  const Interval s = pi * ie * ie / (Interval(2.0) * ikb * ikb);
  if (!(s.upper() < bn::interval_lib::pi_half<Interval>().lower())) return HUGE_VAL;
  const Interval t = bn::tan(s);
  return (ie * bn::square(t)).upper();
}

namespace {

/// The responses of one output row c: the three inputs and the initial state, with their
/// step records when x0 is not 0 (for PeakSum).
OutputPeakBound BoundOutput(const char* name, const SquareMatrix& a, const Contraction& k, const std::array<double, 4>& c,
                            const DecayPoint& x0, const PeakGainOptions& o) {
  OutputPeakBound out;
  out.output = name;
  const bool record = std::any_of(x0.begin(), x0.end(), [](double v) { return v != 0.0; });
  const auto cols = ChannelInputColumns();
  for (std::size_t i = 0; i < cols.size(); ++i) out.inputs[i] = BoundResponse(a, k, c, cols[i], o, record);
  out.initial = BoundResponse(a, k, c, x0, o, record);
  return out;
}

/// sup_t (|z0(t)| + sum_i b_i int_0^t |h_i|), b = (xi, r_d, input_error + delta), rounded up
/// (any mode): the header's sharper form of sup|z0| + sum_i b_i g_i, equal to it when z0 has no
/// steps (x0 = 0). Per step k of z0: its step sup plus each input's partial sum through step k
/// (its whole g_i once it stopped); after z0's T: its tail's sup plus every g_i.
double PeakSum(const OutputPeakBound& o, double xi, double r_d, double input_error, double delta) {
  const UpwardRoundingScope upward;
  const std::array<double, 3> b{xi, r_d, (UI(input_error) + UI(delta)).upper()};
  double total = 0.0;
  for (std::size_t i = 0; i < 3; ++i) total = AddUp(total, MulUp(b[i], o.inputs[i].l1_upper));
  const std::vector<double>& zs = o.initial.step_sup;
  bool same_grid = true;
  for (const ResponseBound& r : o.inputs) same_grid = same_grid && r.dt == o.initial.dt && !r.partial_l1.empty();
  if (zs.empty() || !same_grid) return AddUp(o.initial.sup_upper, total);
  double best = AddUp(o.initial.tail_sup, total);
  for (std::size_t k = 0; k < zs.size(); ++k) {
    double s = zs[k];
    for (std::size_t i = 0; i < 3; ++i) {
      const std::vector<double>& part = o.inputs[i].partial_l1;
      s = AddUp(s, MulUp(b[i], k < part.size() ? part[k] : o.inputs[i].l1_upper));
    }
    best = std::max(best, s);
  }
  return best;
}

/// Drops the step records (they served PeakSum).
void DropRecords(OutputPeakBound* o) {
  for (ResponseBound* r : {&o->inputs[0], &o->inputs[1], &o->inputs[2], &o->initial}) {
    r->step_sup = {};
    r->partial_l1 = {};
  }
}

std::string FirstUncertified(const OutputPeakBound& b) {
  for (std::size_t i = 0; i < b.inputs.size(); ++i) {
    if (!b.inputs[i].certified) return b.output + " response to " + kChannelInputNames[i] + ": " + b.inputs[i].why;
  }
  if (!b.initial.certified) return b.output + " response to x0: " + b.initial.why;
  return {};
}

}  // namespace

PeakGainBound TightChannelBound(const DecayProblem& p, const DecayPoint& x0, const PeakGainOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  Validate(o, "peak_gain");
  Check("peak_gain", "kb", p.kb, Range::Positive());
  Check("peak_gain", "xi", p.xi, Range::NonNegative());
  Check("peak_gain", "r_d", p.r_d, Range::NonNegative());
  Check("peak_gain", "input_error", p.input_error, Range::NonNegative());
  Check("peak_gain", "gains.c_a", p.gains.c_a, Range::Any());
  Check("peak_gain", "gains.c_b", p.gains.c_b, Range::Any());
  Check("peak_gain", "gains.l", p.gains.l, Range::Any());
  Check("peak_gain", "gains.tau_s", p.gains.tau_s, Range::Positive(), "s");
  for (double v : x0) Check("peak_gain", "x0", v, Range::Any());
  PeakGainBound b;
  b.kb = p.kb;
  b.xi = p.xi;
  b.r_d = p.r_d;
  b.input_error = p.input_error;
  b.x0 = x0;
  const auto finish = [&] {
    DropRecords(&b.e1);
    DropRecords(&b.e2);
    b.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return b;
  };
  const SquareMatrix a = ChannelErrorMatrix(p.gains);
  b.contraction = CertifyContraction(a);
  if (!b.contraction.verified) {
    b.why = "the linear part is not verified Hurwitz: " + b.contraction.why;
    return finish();
  }
  b.e1 = BoundOutput("e1", a, b.contraction, {1.0, 0.0, 0.0, 0.0}, x0, o);
  b.e2 = BoundOutput("e2", a, b.contraction, {0.0, 1.0, 0.0, 0.0}, x0, o);
  for (const OutputPeakBound* out : {&b.e1, &b.e2}) {
    for (const ResponseBound* r : {&out->inputs[0], &out->inputs[1], &out->inputs[2], &out->initial}) {
      b.t_final = std::max(b.t_final, r->t_final);
      b.dt = r->dt;
    }
    const std::string missing = FirstUncertified(*out);
    if (!missing.empty()) {
      b.why = "an L1 norm was not bounded: " + missing;
      return finish();
    }
  }
  if (!(std::abs(x0[0]) < p.kb)) {
    b.why = "|e1(0)| = " + FormatNumber(std::abs(x0[0])) + " >= kb = " + FormatNumber(p.kb);
    return finish();
  }
  // A holds fl(-1/tau), within |Delta| of -1/tau. The difference enters the ef row as the
  // input Delta ef, with |ef(t)| <= |ef(0)| + tau r_d (the exact ef' = -ef/tau - alpha''), on
  // the same column as alpha'': so r_d + |Delta| (|ef(0)| + tau r_d) bounds both together.
  double r_d = p.r_d;
  {
    const UpwardRoundingScope upward;
    const UI inv_tau = UI(1.0) / UI(p.gains.tau_s);
    const double delta_a = AddUp(Opaque(inv_tau.upper()) - Opaque(-a(3, 3)), Opaque(-a(3, 3)) - Opaque(inv_tau.lower()));
    const UI ef_bound = UI(std::abs(x0[3])) + UI(p.gains.tau_s) * UI(p.r_d);
    r_d = (UI(p.r_d) + UI(delta_a) * ef_bound).upper();
  }
  b.linear_bound = PeakSum(b.e1, p.xi, r_d, p.input_error, 0.0);
  if (!(b.linear_bound < p.kb)) {
    b.why = "the linear part alone reaches kb: sup_t (|z0(t)| + sum_i bound_i int_0^t |h_i|) = " +
            FormatMeasured(b.linear_bound, 4) + " >= kb = " + FormatNumber(p.kb);
    b.e1_bound = b.linear_bound;
    return finish();
  }
  // The fixed point E_(n+1) = RHS(E_n) (1 + 1e-9) from the linear bound, until RHS(E) < E.
  constexpr double kGrow = 1.0 + 1e-9;
  double e = b.linear_bound > 0.0 ? b.linear_bound : std::numeric_limits<double>::min();
  {
    const UpwardRoundingScope upward;
    e = MulUp(e, kGrow);
  }
  for (b.iterations = 1; b.iterations <= 10000; ++b.iterations) {
    if (!(e < p.kb)) {
      b.e1_bound = e;
      b.why = "the fixed point E = RHS(E) with the sector bound delta(E) = E tan(pi E^2 / (2 kb^2))^2 reaches kb = " +
              FormatNumber(p.kb) + " (linear bound " + FormatMeasured(b.linear_bound, 4) + ")";
      return finish();
    }
    const double d = SectorBoundUpper(e, p.kb);
    const double rhs = PeakSum(b.e1, p.xi, r_d, p.input_error, d);
    if (rhs < e) {
      b.certified = true;
      b.e1_bound = e;
      b.e1_fixed_point = rhs;
      b.delta = d;
      break;
    }
    const UpwardRoundingScope upward;
    e = MulUp(rhs, kGrow);
  }
  if (!b.certified) {
    b.e1_bound = e;
    b.why = "the fixed point iteration E_(n+1) = RHS(E_n) did not settle in 10000 iterations (E = " + FormatMeasured(e, 6) + ")";
    return finish();
  }
  b.e1.bound = b.e1_bound;
  b.e2_bound = PeakSum(b.e2, p.xi, r_d, p.input_error, b.delta);
  b.e2.bound = b.e2_bound;
  b.why = "|e1(t)| < E = " + FormatMeasured(b.e1_bound, 6) + " (" + FormatMeasured(b.e1_bound / p.kb, 4) +
          " kb) for all t, for every |d'| <= " + FormatNumber(p.xi) + ", |alpha''| <= " + FormatNumber(p.r_d) +
          (p.input_error > 0.0 ? ", |v_applied - v| <= " + FormatNumber(p.input_error) : std::string()) +
          ": E* = sup_t (|z0(t)| + g_d(t) xi + g_r(t) r_d + g_e2(t) (input_error + delta(E))) = " +
          FormatMeasured(b.e1_fixed_point, 6) +
          " < E; |e2(t)| <= " + FormatMeasured(b.e2_bound, 4) + ". Needs only A Hurwitz (verified contraction, mu = " +
          FormatMeasured(b.contraction.mu, 4) + " /s), not the paper's rho > 0";
  return finish();
}

}  // namespace tricert::verify
