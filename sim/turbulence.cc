#include "sim/turbulence.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "common/validate.h"

namespace tricert::sim {

namespace {

constexpr double kFt = 0.3048;  // m per ft

/// f_n(x) = int_0^1 u^n exp(-x u) du (n = 0, 1, 2): the series sum_k (-x)^k / (k! (n + k + 1))
/// below x = 0.5 (the closed forms lose digits there: f_2's numerator is ~x^3/3), the closed
/// forms above.
double F(int n, double x) {
  if (x < 0.5) {
    double sum = 0.0, term = 1.0;  // term = (-x)^k / k!
    for (int k = 0; k < 40; ++k) {
      const double add = term / (n + k + 1);
      sum += add;
      if (std::abs(add) < 1e-18 * std::abs(sum)) break;
      term *= -x / (k + 1);
    }
    return sum;
  }
  const double e = std::exp(-x);
  switch (n) {
    case 0: return -std::expm1(-x) / x;
    case 1: return (1.0 - e * (1.0 + x)) / (x * x);
    default: return (2.0 - e * (2.0 + 2.0 * x + x * x)) / (x * x * x);
  }
}

}  // namespace

void ValidateOrThrow(const TurbulenceConfig& c, std::string_view where) {
  Check(where, "wind_speed_20ft_m_s", c.wind_speed_20ft_m_s, Range::Closed(0, 30), "m/s");
  Check(where, "min_altitude_m", c.min_altitude_m, Range::Closed(10 * kFt, 1000 * kFt), "m");
  Check(where, "min_airspeed_m_s", c.min_airspeed_m_s, Range::Closed(1, 100), "m/s");
  if (c.airspeed_m_s) {
    Check(where, "airspeed_m_s", *c.airspeed_m_s, Range::Closed(c.min_airspeed_m_s, 100), "m/s", "min_airspeed_m_s");
  }
}

double DrydenParameters::Psd(int axis, double w) const {
  const double s2 = sigma_m_s[axis] * sigma_m_s[axis];
  const double l = length_m[axis], v = airspeed_m_s;
  const double a = l * w / v;
  if (axis == 0) return s2 * (2.0 * l / (std::numbers::pi * v)) / (1.0 + a * a);
  return s2 * (l / (std::numbers::pi * v)) * (1.0 + 3.0 * a * a) / ((1.0 + a * a) * (1.0 + a * a));
}

DrydenParameters MakeDrydenParameters(const TurbulenceConfig& c, double reference_altitude_m,
                                      double nominal_airspeed_m_s, double heading_rad) {
  DrydenParameters p;
  p.altitude_m = std::max(reference_altitude_m, c.min_altitude_m);
  p.airspeed_m_s = std::max(c.airspeed_m_s.value_or(nominal_airspeed_m_s), c.min_airspeed_m_s);
  p.heading_rad = heading_rad;
  const double h_ft = p.altitude_m / kFt;
  const double d = 0.177 + 0.000823 * h_ft;  // MIL-F-8785C low altitude
  const double sigma_w = 0.1 * c.wind_speed_20ft_m_s;
  const double sigma_uv = sigma_w / std::pow(d, 0.4);
  const double l_uv = h_ft / std::pow(d, 1.2) * kFt;
  p.sigma_m_s = {sigma_uv, sigma_uv, sigma_w};
  p.length_m = {l_uv, l_uv, h_ft * kFt};
  return p;
}

DrydenFilter::DrydenFilter(int order, double sigma, double length, double v, double t) : order_(order) {
  if (!(order == 1 || order == 2) || !(length > 0) || !(v > 0) || !(t > 0) || !(sigma >= 0)) {
    throw std::invalid_argument("DrydenFilter: expected order 1 or 2, L, V, T > 0 and sigma >= 0");
  }
  const double beta = v / length;  // the filter's corner [rad/s]
  const double x = 2.0 * beta * t;
  if (order == 1) {
    // x' = -beta x + n, y = sigma sqrt(2 beta) x: R(tau) = sigma^2 exp(-beta |tau|).
    phi_[0] = std::exp(-beta * t);
    q_[0] = t * F(0, x);                   // int_0^T exp(-2 beta s) ds
    p_[0] = 1.0 / (2.0 * beta);
    chol_q_[0] = std::sqrt(q_[0]);
    sqrt_p_[0] = std::sqrt(p_[0]);
    c_ = {sigma * std::sqrt(2.0 * beta), 0.0};
    return;
  }
  // H(s) = K beta^2 (1 + c s) / (s + beta)^2, K = sigma / sqrt(beta), c = sqrt(3) / beta, in
  // controllable form: A = [0 1; -beta^2 -2 beta], B = [0; 1], C = K beta^2 [1, c].
  const double e = std::exp(-beta * t);
  const double bt = beta * t;
  phi_ = {e * (1.0 + bt), e * t, -e * beta * bt, e * (1.0 - bt)};
  // exp(A s) B = exp(-beta s) (s, 1 - beta s): Q_d's entries are int_0^T of its products.
  const double f0 = F(0, x), f1 = F(1, x), f2 = F(2, x);
  const double q11 = t * t * t * f2;
  const double q12 = t * t * (f1 - 0.5 * x * f2);
  const double q22 = t * (f0 - x * f1 + 0.25 * x * x * f2);
  q_ = {q11, q12, q12, q22};
  // A P + P A^T + B B^T = 0: P = diag(1 / (4 beta^3), 1 / (4 beta)).
  p_ = {1.0 / (4.0 * beta * beta * beta), 0.0, 0.0, 1.0 / (4.0 * beta)};
  const double l11 = std::sqrt(q11);
  const double l21 = q12 / l11;
  chol_q_ = {l11, 0.0, l21, std::sqrt(q22 - l21 * l21)};
  sqrt_p_ = {std::sqrt(p_[0]), std::sqrt(p_[3])};
  const double k = sigma / std::sqrt(beta);
  c_ = {k * beta * beta, k * beta * beta * std::sqrt(3.0) / beta};
}

std::array<double, 2> DrydenFilter::Initial(const std::array<double, 2>& xi) const {
  if (order_ == 1) return {sqrt_p_[0] * xi[0], 0.0};
  return {sqrt_p_[0] * xi[0], sqrt_p_[1] * xi[1]};
}

std::array<double, 2> DrydenFilter::Step(const std::array<double, 2>& x, const std::array<double, 2>& xi) const {
  if (order_ == 1) return {phi_[0] * x[0] + chol_q_[0] * xi[0], 0.0};
  return {phi_[0] * x[0] + phi_[1] * x[1] + chol_q_[0] * xi[0],
          phi_[2] * x[0] + phi_[3] * x[1] + chol_q_[2] * xi[0] + chol_q_[3] * xi[1]};
}

DrydenTurbulence::DrydenTurbulence(const DrydenParameters& p, double t, std::uint64_t seed)
    : params_(p),
      filters_{DrydenFilter(1, p.sigma_m_s[0], p.length_m[0], p.airspeed_m_s, t),
               DrydenFilter(2, p.sigma_m_s[1], p.length_m[1], p.airspeed_m_s, t),
               DrydenFilter(2, p.sigma_m_s[2], p.length_m[2], p.airspeed_m_s, t)},
      rng_{CounterRng(seed, kTurbulenceStream), CounterRng(seed, kTurbulenceStream + 1),
           CounterRng(seed, kTurbulenceStream + 2), CounterRng(seed, kTurbulenceStream + 3),
           CounterRng(seed, kTurbulenceStream + 4)} {}

void DrydenTurbulence::Reset() const {
  // Sample 0: the stationary state from draw 0 of each stream (u: 300; v: 301, 302; w: 303, 304).
  x_[0] = filters_[0].Initial({rng_[0].Normal(0), 0.0});
  x_[1] = filters_[1].Initial({rng_[1].Normal(0), rng_[2].Normal(0)});
  x_[2] = filters_[2].Initial({rng_[3].Normal(0), rng_[4].Normal(0)});
  k_ = 0;
}

std::array<double, 3> DrydenTurbulence::GustAxes(std::int64_t k) const {
  if (k < 0) throw std::invalid_argument("DrydenTurbulence: expected a sample index >= 0");
  if (k_ < 0 || k < k_) Reset();
  while (k_ < k) {  // the step k -> k + 1 takes draw k + 1
    const auto d = static_cast<std::uint64_t>(k_ + 1);
    x_[0] = filters_[0].Step(x_[0], {rng_[0].Normal(d), 0.0});
    x_[1] = filters_[1].Step(x_[1], {rng_[1].Normal(d), rng_[2].Normal(d)});
    x_[2] = filters_[2].Step(x_[2], {rng_[3].Normal(d), rng_[4].Normal(d)});
    ++k_;
  }
  return {filters_[0].Output(x_[0]), filters_[1].Output(x_[1]), filters_[2].Output(x_[2])};
}

std::array<double, 3> DrydenTurbulence::GustNed(std::int64_t k) const {
  const auto g = GustAxes(k);
  const double c = std::cos(params_.heading_rad), s = std::sin(params_.heading_rad);
  return {c * g[0] - s * g[1], s * g[0] + c * g[1], g[2]};
}

}  // namespace tricert::sim
