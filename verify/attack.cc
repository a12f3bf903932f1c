#include "verify/attack.h"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <complex>
#include <numbers>

#include "common/config_reader.h"
#include "common/rng.h"
#include "common/validate.h"
#include "verify/peak_gain.h"

namespace tricert::verify {

namespace {

using State = std::array<double, 4>;
using Input = std::array<double, 3>;  // d', alpha'', dv

/// The exact closed-loop error dynamics of doc 01 s5 with the inputs w.
struct ErrorDynamics {
  double c_a, c_b, l, inv_tau, kb;
  State operator()(const State& x, const Input& w) const {
    const double s = std::numbers::pi * x[0] * x[0] / (2.0 * kb * kb);
    const double c = std::cos(s);
    return {x[1] - c_a * x[0], x[2] + x[3] - c_b * x[1] - x[0] / (c * c) + w[2], w[0] - l * x[2], -x[3] * inv_tau - w[1]};
  }
};

/// An input held on [previous end, end].
struct Segment {
  double end;
  Input w;
};

struct Flight {
  double max_e1{0}, t_max{0}, max_e2{0};
  bool crossed{false};
};

/// Fixed-step RK4 over the segments, each cut into equal steps of at most h (so every step
/// lands on the segment's end, a switching time).
Flight Fly(const ErrorDynamics& f, const State& x0, const std::vector<Segment>& segments, double h) {
  Flight out;
  State x = x0;
  double t = 0.0;
  out.max_e1 = std::abs(x[0]);
  out.max_e2 = std::abs(x[1]);
  const auto axpy = [](const State& a, double s, const State& b) {
    return State{a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2], a[3] + s * b[3]};
  };
  for (const Segment& seg : segments) {
    const double len = seg.end - t;
    if (!(len > 0.0)) continue;
    const auto m = static_cast<long>(std::ceil(len / h));
    const double step = len / static_cast<double>(m);
    const double t0 = t;
    for (long k = 0; k < m; ++k) {
      const State k1 = f(x, seg.w);
      const State k2 = f(axpy(x, 0.5 * step, k1), seg.w);
      const State k3 = f(axpy(x, 0.5 * step, k2), seg.w);
      const State k4 = f(axpy(x, step, k3), seg.w);
      for (int i = 0; i < 4; ++i) x[i] += step / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
      t = k + 1 == m ? seg.end : t0 + static_cast<double>(k + 1) * step;
      if (!std::isfinite(x[0]) || std::abs(x[0]) >= f.kb) {
        out.crossed = true;
        out.max_e1 = std::max(out.max_e1, std::isfinite(x[0]) ? std::abs(x[0]) : f.kb);
        out.t_max = t;
        return out;
      }
      if (std::abs(x[0]) > out.max_e1) {
        out.max_e1 = std::abs(x[0]);
        out.t_max = t;
      }
      out.max_e2 = std::max(out.max_e2, std::abs(x[1]));
    }
  }
  return out;
}

/// A response c e^(At) b on the uniform grid t_k = k dt (double), and its zeros.
struct Response {
  std::vector<double> h;
  std::vector<double> zeros;  ///< sign changes, refined
  int first_sign{1};          ///< sign just after t = 0
  double l1{0};               ///< trapezoid of |h|
};

/// The responses of e1 to the three input columns and to x0 until every state has decayed
/// to 1e-10 of its peak norm (at most 10^7 grid points).
struct Responses {
  double dt{0}, horizon{0};
  std::array<Response, 3> inputs;
  Response initial;
};

Responses ComputeResponses(const SquareMatrix& a, const DecayPoint& x0, double dt) {
  Responses r;
  r.dt = dt;
  const SquareMatrix e = ExpDouble(a, dt);
  const auto cols = ChannelInputColumns();
  std::array<State, 4> x{};
  for (int i = 0; i < 3; ++i) x[static_cast<std::size_t>(i)] = cols[static_cast<std::size_t>(i)];
  x[3] = x0;
  std::array<Response*, 4> out{&r.inputs[0], &r.inputs[1], &r.inputs[2], &r.initial};
  std::array<double, 4> peak{};
  const auto norm = [](const State& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]); };
  for (std::size_t k = 0; k < 10000000; ++k) {
    bool decayed = true;
    for (std::size_t q = 0; q < 4; ++q) {
      out[q]->h.push_back(x[q][0]);
      const double nq = norm(x[q]);
      peak[q] = std::max(peak[q], nq);
      if (nq > 1e-10 * peak[q]) decayed = false;
      State y{};
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) y[static_cast<std::size_t>(i)] += e(i, j) * x[q][static_cast<std::size_t>(j)];
      x[q] = y;
    }
    if (decayed && k > 0) break;
  }
  r.horizon = static_cast<double>(r.initial.h.size() - 1) * dt;
  // Zeros: a sign change between two nonzero grid values, refined by bisection on
  // e^(A s) applied to the grid state (recomputed from the grid start of that interval).
  const auto refine = [&](const State& b, double lo, double hi) {
    // b is the state at t = lo; find s in [0, hi - lo] where e1 changes sign.
    const double h_lo = b[0];
    double s0 = 0.0, s1 = hi - lo;
    for (int it = 0; it < 40; ++it) {
      const double sm = 0.5 * (s0 + s1);
      const SquareMatrix em = ExpDouble(a, sm);
      double v = 0.0;
      for (int j = 0; j < 4; ++j) v += em(0, j) * b[static_cast<std::size_t>(j)];
      if ((v > 0.0) == (h_lo > 0.0)) s0 = sm;
      else s1 = sm;
    }
    return lo + 0.5 * (s0 + s1);
  };
  std::array<State, 4> start{};
  for (int i = 0; i < 3; ++i) start[static_cast<std::size_t>(i)] = cols[static_cast<std::size_t>(i)];
  start[3] = x0;
  for (std::size_t q = 0; q < 4; ++q) {
    Response& rq = *out[q];
    rq.h.resize(r.initial.h.size(), 0.0);
    for (std::size_t k = 0; k + 1 < rq.h.size(); ++k) rq.l1 += 0.5 * dt * (std::abs(rq.h[k]) + std::abs(rq.h[k + 1]));
    // Replay the grid states to refine each sign change (only where one occurs).
    State xs = start[q], prev = start[q];
    std::size_t last_nonzero = rq.h.size();
    bool sign_set = false;
    for (std::size_t k = 0; k < rq.h.size(); ++k) {
      if (rq.h[k] != 0.0) {
        if (!sign_set) {
          rq.first_sign = rq.h[k] > 0.0 ? 1 : -1;
          sign_set = true;
        }
        if (last_nonzero < rq.h.size() && (rq.h[k] > 0.0) != (rq.h[last_nonzero] > 0.0) && rq.zeros.size() < 100000) {
          // prev is the state at grid point k - 1; after exact zeros on the grid the change
          // is put at the first of them.
          if (last_nonzero + 1 == k) rq.zeros.push_back(refine(prev, static_cast<double>(k - 1) * dt, static_cast<double>(k) * dt));
          else rq.zeros.push_back(static_cast<double>(last_nonzero + 1) * dt);
        }
        last_nonzero = k;
      }
      State y{};
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) y[static_cast<std::size_t>(i)] += e(i, j) * xs[static_cast<std::size_t>(j)];
      prev = xs;
      xs = y;
    }
  }
  return r;
}

/// sign(h(tau)) for tau >= 0 from the first sign and the zeros below tau.
int SignAt(const Response& r, double tau) {
  const auto below = std::lower_bound(r.zeros.begin(), r.zeros.end(), tau) - r.zeros.begin();
  return (below % 2 == 0) ? r.first_sign : -r.first_sign;
}

/// Segments from the sorted union of the switching times and a value function of t.
template <typename F>
std::vector<Segment> Segments(std::vector<double> times, double end, F&& value_at) {
  std::sort(times.begin(), times.end());
  times.erase(std::remove_if(times.begin(), times.end(), [end](double t) { return !(t > 0.0 && t < end); }), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  times.push_back(end);
  std::vector<Segment> out;
  double prev = 0.0;
  for (double t : times) {
    if (t > prev) out.push_back({t, value_at(0.5 * (prev + t))});
    prev = t;
  }
  return out;
}

std::vector<double> SwitchTimes(const std::vector<Segment>& segs) {
  std::vector<double> t;
  for (std::size_t k = 0; k + 1 < segs.size(); ++k) t.push_back(segs[k].end);
  return t;
}

/// Keeps the run if it is the family's worst so far.
void Record(AttackFamily* fam, const Flight& f, std::string input, const std::vector<Segment>& segs) {
  ++fam->runs;
  fam->crossed_barrier = fam->crossed_barrier || f.crossed;
  if (fam->runs == 1 || f.max_e1 > fam->max_abs_e1) {
    fam->max_abs_e1 = f.max_e1;
    fam->t_at_max = f.t_max;
    fam->max_abs_e2 = f.max_e2;
    fam->input = std::move(input);
    fam->switch_times = SwitchTimes(segs);
  }
}

std::complex<double> Transfer(const SquareMatrix& a, const std::array<double, 4>& b, double omega) {
  Eigen::Matrix4cd m;
  Eigen::Vector4cd rhs;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) m(i, j) = std::complex<double>(-a(i, j), i == j ? omega : 0.0);
    rhs(i) = b[static_cast<std::size_t>(i)];
  }
  const Eigen::Vector4cd z = m.partialPivLu().solve(rhs);
  return z(0);
}

}  // namespace

void Validate(const AttackOptions& o, std::string_view where) {
  CheckInteger(where, "seed", static_cast<std::int64_t>(o.seed), 0, INT64_MAX);  // above 2^63 - 1: negative
  CheckInteger(where, "telegraph_runs", o.telegraph_runs, 0, 1000);
  if (o.step_s != 0.0) Check(where, "step_s", o.step_s, Range::LeftOpen(0, 0.1), "s");
}

ChannelAttack AttackChannel(const DecayProblem& p, const DecayPoint& x0, const AttackOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  Validate(o, "attack");
  Check("attack", "kb", p.kb, Range::Positive());
  Check("attack", "xi", p.xi, Range::NonNegative());
  Check("attack", "r_d", p.r_d, Range::NonNegative());
  Check("attack", "input_error", p.input_error, Range::NonNegative());
  Check("attack", "gains.tau_s", p.gains.tau_s, Range::Positive(), "s");
  ChannelAttack out;
  const SquareMatrix a = ChannelErrorMatrix(p.gains);
  double norm_a = 0.0;
  for (int i = 0; i < 4; ++i) {
    double row = 0.0;
    for (int j = 0; j < 4; ++j) row += std::abs(a(i, j));
    norm_a = std::max(norm_a, row);
  }
  out.step_s = o.step_s > 0.0 ? o.step_s : std::min(1e-3, 0.01 / norm_a);
  const ErrorDynamics f{p.gains.c_a, p.gains.c_b, p.gains.l, 1.0 / p.gains.tau_s, p.kb};
  const Responses resp = ComputeResponses(a, x0, 0.01 / norm_a);
  const double th = resp.horizon;
  out.horizon_s = th;
  const Input bound{p.xi, p.r_d, p.input_error};
  const bool at_rest = std::all_of(x0.begin(), x0.end(), [](double v) { return v == 0.0; });

  // Bang-bang: w_i(t) = s bound_i sign(h_i(T_h - t)). On the linear part e1(T_h) = z0(T_h) +
  // s sum_i bound_i int_0^T_h |h_i|, so from a nonzero start the best T_h maximises
  // |z0(T)| + sum_i bound_i int_0^T |h_i| (on the grid), with s the sign of z0 there.
  AttackFamily bang;
  bang.family = "bang-bang";
  struct Horizon {
    double t;
    int sign;
  };
  double best = -1.0, cum = 0.0;
  Horizon h_best{th, 1};
  for (std::size_t k = 0; k < resp.initial.h.size(); ++k) {
    if (k > 0) {
      for (std::size_t i = 0; i < 3; ++i) {
        cum += bound[i] * 0.5 * resp.dt * (std::abs(resp.inputs[i].h[k - 1]) + std::abs(resp.inputs[i].h[k]));
      }
    }
    const double z = resp.initial.h[k];
    if (std::abs(z) + cum > best) {
      best = std::abs(z) + cum;
      h_best = {static_cast<double>(k) * resp.dt, z < 0.0 ? -1 : 1};
    }
  }
  out.linear_peak_estimate = best;
  std::vector<Horizon> horizons{{th, 1}};
  if (!at_rest) {
    horizons = {{0.25 * th, 1}, {0.25 * th, -1}, {0.5 * th, 1}, {0.5 * th, -1}, {th, 1}, {th, -1}, h_best};
  }
  for (const Horizon& hz : horizons) {
    const double t_h = hz.t;
    const int sign = hz.sign;
    std::vector<double> times;
    for (const Response& r : resp.inputs) {
      for (double z : r.zeros) times.push_back(t_h - z);
    }
    const auto segs = Segments(times, t_h, [&](double t) {
      Input w{};
      for (std::size_t i = 0; i < 3; ++i) w[i] = sign * bound[i] * SignAt(resp.inputs[i], t_h - t);
      return w;
    });
    const Flight fl = Fly(f, x0, segs, out.step_s);
    Record(&bang, fl,
           "w_i(t) = " + std::string(sign > 0 ? "" : "-") + "bound_i sign(h_i(T_h - t)) on [0, T_h], T_h = " +
               FormatMeasured(t_h, 4) + " s, " + std::to_string(segs.size() - 1) + " switches" +
               (at_rest ? " (from rest; the sign-flipped input gives the mirror image)" : ""),
           segs);
  }
  out.families.push_back(bang);

  // The frequency response of e1: its peak and bandwidth on a log grid.
  const auto cols = ChannelInputColumns();
  const auto gain_at = [&](double w) {
    double s = 0.0;
    for (std::size_t i = 0; i < 3; ++i) s += bound[i] * std::abs(Transfer(a, cols[i], w));
    return s;
  };
  const double w_lo = std::numbers::pi / th, w_hi = 10.0 * norm_a;
  constexpr int kGrid = 240;
  double w_peak = w_lo, g_peak = -1.0;
  std::vector<double> ws(kGrid), gs(kGrid);
  for (int k = 0; k < kGrid; ++k) {
    ws[static_cast<std::size_t>(k)] = w_lo * std::pow(w_hi / w_lo, static_cast<double>(k) / (kGrid - 1));
    gs[static_cast<std::size_t>(k)] = gain_at(ws[static_cast<std::size_t>(k)]);
    if (gs[static_cast<std::size_t>(k)] > g_peak) {
      g_peak = gs[static_cast<std::size_t>(k)];
      w_peak = ws[static_cast<std::size_t>(k)];
    }
  }
  double w_band = w_peak;
  for (int k = 0; k < kGrid; ++k) {
    if (ws[static_cast<std::size_t>(k)] > w_peak && gs[static_cast<std::size_t>(k)] < g_peak / std::numbers::sqrt2) {
      w_band = ws[static_cast<std::size_t>(k)];
      break;
    }
  }
  out.peak_omega_rad_s = w_peak;

  // Random telegraph inputs at three rates around the bandwidth.
  AttackFamily tele;
  tele.family = "random telegraph";
  const std::array<double, 3> rate_factors{0.5, 1.0, 2.0};
  for (std::size_t ri = 0; ri < rate_factors.size(); ++ri) {
    const double rate = rate_factors[ri] * w_band / std::numbers::pi;
    for (int run = 0; run < o.telegraph_runs; ++run) {
      const std::uint64_t stream = (std::uint64_t{0x7e1e} << 32) | (ri << 16) | static_cast<std::uint64_t>(run);
      const CounterRng rng(o.seed, stream);
      std::vector<double> times;
      std::array<std::vector<double>, 3> flips;
      std::array<int, 3> sign0{};
      for (std::size_t i = 0; i < 3; ++i) {
        sign0[i] = rng.Uniform(0, i) < 0.5 ? -1 : 1;
        double t = 0.0;
        for (std::uint64_t k = 1; k < 1000000; ++k) {
          t += -LogIeee(rng.Uniform(k, i)) / rate;
          if (t >= th) break;
          flips[i].push_back(t);
          if (bound[i] > 0.0) times.push_back(t);
        }
      }
      const auto segs = Segments(times, th, [&](double t) {
        Input w{};
        for (std::size_t i = 0; i < 3; ++i) {
          const auto n = std::lower_bound(flips[i].begin(), flips[i].end(), t) - flips[i].begin();
          w[i] = bound[i] * (n % 2 == 0 ? sign0[i] : -sign0[i]);
        }
        return w;
      });
      Record(&tele, Fly(f, x0, segs, out.step_s),
             "rate " + FormatMeasured(rate, 4) + " /s (" + FormatMeasured(rate_factors[ri], 2) +
                 " x bandwidth / pi), seed " + std::to_string(o.seed) + ", stream " + std::to_string(stream) + ", " +
                 std::to_string(segs.size() - 1) + " switches over " + FormatMeasured(th, 4) + " s",
             segs);
    }
  }
  out.families.push_back(tele);

  // Square waves aligned in phase at e1.
  AttackFamily square;
  square.family = "square wave";
  std::vector<double> omegas{w_peak};
  if (w_band > w_peak * 1.01) omegas.push_back(w_band);
  for (double w : omegas) {
    std::array<double, 3> phase{};
    for (std::size_t i = 0; i < 3; ++i) phase[i] = std::arg(Transfer(a, cols[i], w));
    const double t_run = std::min(th + 2.0 * 2.0 * std::numbers::pi / w, 5.0 * th);
    for (int sign : at_rest ? std::vector<int>{1} : std::vector<int>{1, -1}) {
      std::vector<double> times;
      for (std::size_t i = 0; i < 3; ++i) {
        if (bound[i] == 0.0) continue;
        // sin(w t - phase_i) = 0 at t = (m pi + phase_i) / w.
        const auto m0 = static_cast<long>(std::floor(-phase[i] / std::numbers::pi));
        for (long m = m0; ; ++m) {
          const double t = (static_cast<double>(m) * std::numbers::pi + phase[i]) / w;
          if (t >= t_run) break;
          if (t > 0.0) times.push_back(t);
        }
      }
      const auto segs = Segments(times, t_run, [&](double t) {
        Input v{};
        for (std::size_t i = 0; i < 3; ++i) v[i] = sign * bound[i] * (std::sin(w * t - phase[i]) >= 0.0 ? 1.0 : -1.0);
        return v;
      });
      Record(&square, Fly(f, x0, segs, out.step_s),
             std::string(sign > 0 ? "" : "-") + "bound_i sign(sin(omega t - arg H_i(j omega))), omega = " +
                 FormatMeasured(w, 4) + " rad/s (" + (w == w_peak ? "peak" : "bandwidth") +
                 " of sum_i bound_i |H_i(j omega)| = " + FormatMeasured(gain_at(w), 4) + "), over " +
                 FormatMeasured(t_run, 4) + " s",
             segs);
    }
  }
  out.families.push_back(square);

  for (std::size_t k = 0; k < out.families.size(); ++k) {
    if (out.families[k].max_abs_e1 > out.families[out.worst].max_abs_e1) out.worst = k;
  }
  out.max_abs_e1 = out.families[out.worst].max_abs_e1;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace tricert::verify
