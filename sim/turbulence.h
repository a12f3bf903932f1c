#pragma once
/// @file
/// Dryden turbulence at low altitude (MIL-F-8785C s3.7.2-3.7.4; MIL-HDBK-1797 appendix A,
/// "low altitude, h < 1000 ft"): the gust velocity as three forming filters driven by unit
/// white noise, discretised exactly at the sample period and drawn from a counter-based
/// stream, so that the gust of sample k is a pure function of (seed, k).
///
/// The model (h the altitude in ft, W20 the wind speed at 20 ft):
///
///   sigma_w = 0.1 W20,   sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4
///   L_w = h,             L_u = L_v = h / (0.177 + 0.000823 h)^1.2     [ft]
///
/// and the one-sided power spectral densities of the gusts seen at airspeed V (per rad/s,
/// integral over [0, inf) = sigma^2; MIL-F-8785C eqs. for the Dryden form in time):
///
///   Phi_u(w) = sigma_u^2 (2 L_u / (pi V)) / (1 + (L_u w / V)^2)
///   Phi_v(w) = sigma_v^2 (L_v / (pi V)) (1 + 3 (L_v w / V)^2) / (1 + (L_v w / V)^2)^2
///   Phi_w(w) = the same with sigma_w, L_w
///
/// i.e. the forming filters H_u(s) = sigma_u sqrt(2 L_u / (pi V)) / (1 + (L_u / V) s) and
/// H_v(s) = sigma_v sqrt(L_v / (pi V)) (1 + sqrt(3) (L_v / V) s) / (1 + (L_v / V) s)^2
/// (H_w likewise), whose autocorrelations are R_u(tau) = sigma_u^2 exp(-V |tau| / L_u) and
/// R_v(tau) = sigma_v^2 exp(-V |tau| / L_v) (1 - V |tau| / (2 L_v)).
///
/// Discretisation (exact): each filter is the state space x' = A x + B n, y = C x with n of
/// unit intensity (E n(t) n(s) = delta(t - s)); over a sample period T the state moves by
/// x_{k+1} = Phi x_k + w_k with Phi = exp(A T) (closed form: one real or a double pole) and
/// w_k ~ N(0, Q_d), Q_d = int_0^T exp(A s) B B^T exp(A^T s) ds (closed form, series for
/// small T/L), drawn as Chol(Q_d) xi_k; x_0 is drawn from the stationary covariance P. The
/// sampled sequence y_k then has exactly the autocorrelation R(k T) of the continuous
/// process (its spectrum is the continuous one aliased at 1/T); no Euler, no bilinear map.
///
/// Frames: at low altitude the gust axes are those of the mean wind (MIL-HDBK-1797): u_g
/// along the horizontal mean wind, v_g horizontal to its right, w_g down. The mean wind's
/// direction is the steady [wind]'s horizontal direction, north when that is calm. The gust
/// in NED is R_z(chi) (u_g, v_g, 0) + (0, 0, w_g), chi the mean wind's heading, and is added
/// to the steady [wind]; the plant holds the sum over each sample interval.
///
/// libm: the white noise is libm-free (common/rng.h), and the recursion is + and x only; the
/// filters' coefficients (exp, expm1, pow for the scales, sqrt) and the heading's cos and sin
/// are computed once per flight with the platform's libm, so across libms the gust may differ
/// in its last bits (glibc's exp, pow, cos and sin are correctly rounded in nearly all cases).

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

#include "common/rng.h"

namespace tricert::sim {

/// [turbulence] (full vehicle only): Dryden turbulence at low altitude.
struct TurbulenceConfig {
  bool enabled{true};                  ///< false: the table is kept but no gust is added
  /// W20, the mean wind speed at 20 ft [m/s], in [0, 30] (MIL-F-8785C: light 15 kt = 7.7,
  /// moderate 30 kt = 15.4, severe 45 kt = 23.2 m/s). 0 gives no gust.
  double wind_speed_20ft_m_s{0.0};
  /// The altitude the scales use is max(reference.altitude_m, min_altitude_m) [m], in
  /// [3.048, 304.8] (the low-altitude model's 10 ft to 1000 ft; L_w = h -> 0 on the ground).
  double min_altitude_m{3.048};
  /// The airspeed V of the forming filters (Taylor's frozen field: the vehicle crosses the
  /// gust field at V) [m/s]: if given, in [min_airspeed_m_s, 100]; else the reference's
  /// cruise airspeed_m_s for a transition, else the steady [wind]'s speed; never below
  /// min_airspeed_m_s.
  std::optional<double> airspeed_m_s;
  /// The least V [m/s], in [1, 100] (default 5): in hover the air passes the vehicle at the
  /// mean wind speed only, and V -> 0 would freeze the field (bandwidths V/L -> 0), outside the
  /// frozen-field assumption the Dryden time model rests on (V well above sigma_u).
  double min_airspeed_m_s{5.0};
  bool operator==(const TurbulenceConfig&) const = default;
};

/// Throws ConfigError naming the field (under `where`), its value, the accepted range and
/// the unit.
void ValidateOrThrow(const TurbulenceConfig& turbulence, std::string_view where);

/// The stream ids reserved for the turbulence's white noise (CounterRng(seed, id)): one per
/// noise input of the filters (u: 1, v: 2, w: 2). The closed loop's own streams are
/// 100..111 (measurement) and 200..203 (input).
inline constexpr std::uint64_t kTurbulenceStream = 300;  // .. 304

/// The intensities, scales and airspeed one flight's filters use (the model of the file
/// comment at the altitude and airspeed of the stated rules).
struct DrydenParameters {
  double altitude_m{0};          ///< h used for the scales (after min_altitude_m)
  double airspeed_m_s{0};        ///< V
  std::array<double, 3> sigma_m_s{};  ///< u, v, w
  std::array<double, 3> length_m{};   ///< L_u, L_v, L_w
  double heading_rad{0};         ///< chi: the gust's u axis, clockwise from north
  /// The one-sided PSD Phi_i(omega) of the file comment [m^2/s^2 per rad/s].
  double Psd(int axis, double omega_rad_s) const;
};

/// The parameters of the low-altitude model.
/// @param reference_altitude_m  h of the reference [m] (max'ed with min_altitude_m)
/// @param nominal_airspeed_m_s  V by the rule of TurbulenceConfig::airspeed_m_s when not given
/// @param heading_rad           the mean wind's heading (clockwise from north)
DrydenParameters MakeDrydenParameters(const TurbulenceConfig& config, double reference_altitude_m,
                                      double nominal_airspeed_m_s, double heading_rad);

/// One forming filter discretised exactly at the sample period: first order (u) or second
/// order with the (1 + sqrt(3) L s / V) numerator (v, w).
class DrydenFilter {
 public:
  /// @param order 1 (H_u) or 2 (H_v, H_w); sigma [m/s], length [m], airspeed [m/s], T [s].
  DrydenFilter(int order, double sigma_m_s, double length_m, double airspeed_m_s, double sample_period_s);
  int order() const { return order_; }
  /// The stationary state from unit normals xi (xi[1] unused for order 1).
  std::array<double, 2> Initial(const std::array<double, 2>& xi) const;
  /// x_{k+1} = Phi x_k + Chol(Q_d) xi.
  std::array<double, 2> Step(const std::array<double, 2>& x, const std::array<double, 2>& xi) const;
  /// The gust y = C x [m/s].
  double Output(const std::array<double, 2>& x) const { return c_[0] * x[0] + c_[1] * x[1]; }

  /// For tests: Phi, Q_d and the stationary covariance P (row-major 2x2; order 1 uses [0]).
  const std::array<double, 4>& phi() const { return phi_; }
  const std::array<double, 4>& q() const { return q_; }
  const std::array<double, 4>& p() const { return p_; }
  const std::array<double, 2>& c() const { return c_; }

 private:
  int order_;
  std::array<double, 4> phi_{}, q_{}, p_{};
  std::array<double, 4> chol_q_{};  // lower triangular
  std::array<double, 2> c_{}, sqrt_p_{};
};

/// The gust of one flight, sample by sample: gust(k) is a pure function of (seed, k).
/// Computed forward from sample 0 (each call for a later k advances the filters; an earlier
/// k recomputes from 0), so an instance is one flight's and not shared between threads.
class DrydenTurbulence {
 public:
  DrydenTurbulence(const DrydenParameters& params, double sample_period_s, std::uint64_t seed);
  /// The gust held over sample interval k, in NED [m/s].
  std::array<double, 3> GustNed(std::int64_t k) const;
  /// The same in the gust axes (u_g, v_g, w_g) [m/s].
  std::array<double, 3> GustAxes(std::int64_t k) const;
  const DrydenParameters& params() const { return params_; }

 private:
  void Reset() const;
  DrydenParameters params_;
  std::array<DrydenFilter, 3> filters_;
  std::array<CounterRng, 5> rng_;
  mutable std::int64_t k_{-1};
  mutable std::array<std::array<double, 2>, 3> x_{};
};

}  // namespace tricert::sim
