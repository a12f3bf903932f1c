#pragma once
/// @file
/// Per-channel performance metrics of a recorded flight (std::vector<Sample> of
/// sim/simulate.h) and the comparison table of several controllers (rows controller x
/// channel) as CSV text and as JSON. Host code, double.
///
/// The error of channel i is e(t) = Sample.e1_true[i] (true x1 - r); t = Sample.t; e_lin is
/// the piecewise-linear interpolant of the samples.
///
///   IAE   = int |e| dt                               [m s or rad s]
///   ITAE  = int (t - t0) |e| dt                      [m s^2 or rad s^2]
///   RMS   = sqrt( int e^2 dt / (tN - t0) )           [m or rad]  (|e(t0)| for one sample)
///   max   = max over the samples of |e|              [m or rad]
///
/// Integrals run over [t0, tN], the first and last sample of the window, by the trapezoid
/// rule on the samples. For IAE and ITAE, where e changes sign between two samples, the zero
/// crossing of e_lin is added as a node (|e| = 0 there), so that the kink of |e| is not
/// smeared over the interval (samples e = 1, -1 one second apart give IAE 0.5, not 1). The
/// RMS uses the plain trapezoid rule on e^2 (time-weighted, so uneven sample spacing does not
/// bias it). For a smooth e without sign changes, on a uniform step h, each integral is the
/// trapezoid rule's: rule - exact = (h^2/12) [f'(tN) - f'(t0)] + O(h^4) for the integrand f.
///
/// Overshoot (a fraction, >= 0): with e0 = e(t0),
///   overshoot = max over the samples of max(0, -sign(e0) e(t)) / |e0|,
/// the largest excursion of the error past zero in the direction opposite to the initial
/// error. For a step or constant reference it is the classical overshoot of the response
/// (a step response y = r (1 - e/e0) overshooting by 10 % has e = -0.1 e0 at its peak). For
/// a tracking reference the same formula is reported: it measures how far the error swings
/// through zero after the initial transient, relative to that initial error, and it also
/// counts any later tracking-error swing to that side (read it together with max |e|). It is
/// undefined (std::nullopt) when |e0| <= the channel's settling floor (a flight that starts
/// on its reference, such as the attitude channels behind a command filter).
///
/// Settling time [s, from t0]: with the band b = max(settling_fraction |e0|, floor) (floor
/// per channel, given by the caller), the first time after which |e_lin| stays <= b up to
/// tN. It is found on e_lin: the last sample outside the band, then the crossing of the band
/// by e_lin between it and the next sample (linear interpolation; for a smooth e its error
/// is at most (h^2/8) max|e''| / |e'| at the crossing). 0 if every sample is inside; not
/// settled (std::nullopt) if the last sample is outside.
///
/// Peak actuator use: peak u1 = max Sample.u1_N, peak |M_i| = max |Sample.moment_Nm[i]|
/// over the window, and, when limits are passed, each as a fraction of its limit.
///
/// A non-finite error sample (a diverged flight) counts as |e| = inf: the integrals, the RMS
/// and max |e| become inf, the channel does not settle. Never a pass by NaN.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sim/simulate.h"

namespace tricert::verify {

struct MetricsOptions {
  /// Number of channels evaluated, in channel order (6, or 3 for the position-only plant).
  int num_channels{6};
  /// Absolute floor of each channel's settling band [m or rad], >= 0 (channel order). The
  /// overshoot is undefined when |e0| is at or below it.
  std::array<double, 6> settling_floor{0.01, 0.01, 0.01, 0.005, 0.005, 0.005};
  /// Settling band relative to |e0| [-], >= 0 (the classical 2 %).
  double settling_fraction{0.02};
  /// Only samples with t >= this [s] are used (e.g. the steady state after a transient);
  /// t0 and e0 are those of the first such sample.
  double window_start_s{-1e308};
  /// Thrust limit [N], > 0, for the peak thrust as a fraction; none: no fraction.
  std::optional<double> thrust_limit_N;
  /// Moment limits |Mx|, |My|, |Mz| [N m], > 0 each; none: no fractions.
  std::optional<std::array<double, 3>> moment_limit_Nm;
};

struct ChannelMetrics {
  double e0{0};                        ///< e(t0) [m or rad]
  double iae{0};                       ///< int |e| dt [m s or rad s]
  double itae{0};                      ///< int (t - t0) |e| dt [m s^2 or rad s^2]
  double rms{0};                       ///< sqrt(int e^2 dt / (tN - t0)) [m or rad]
  double max_abs{0};                   ///< max |e| over the samples [m or rad]
  std::optional<double> overshoot;     ///< fraction of |e0|; none if |e0| <= floor
  double settling_band{0};             ///< max(fraction |e0|, floor) [m or rad]
  std::optional<double> settling_time_s;  ///< from t0; none if not settled by tN
};

/// Metrics of one flight of one controller.
struct FlightMetrics {
  std::string controller;              ///< row label in the comparison table
  int num_channels{6};
  double t0{0}, t_end{0};              ///< the window's first and last sample time [s]
  std::size_t num_samples{0};
  std::array<ChannelMetrics, 6> channels{};
  double peak_thrust_N{0};
  std::array<double, 3> peak_moment_Nm{};  ///< peak |Mx|, |My|, |Mz| [N m]
  std::optional<double> peak_thrust_fraction;                 ///< peak u1 / thrust limit
  std::optional<std::array<double, 3>> peak_moment_fraction;  ///< peak |M_i| / limit_i
};

/// The metrics of one channel's error samples e at times t (the rules of the file comment).
/// Throws std::invalid_argument for empty or mismatched inputs, times that are not
/// finite and strictly increasing, or a negative floor or fraction.
ChannelMetrics ComputeChannelMetrics(const std::vector<double>& t, const std::vector<double>& e,
                                     double settling_floor, double settling_fraction);

/// The metrics of a recorded flight (Sample.t, e1_true, u1_N, moment_Nm). Throws
/// std::invalid_argument as above, for no sample in the window, num_channels outside
/// [1, 6], or a limit that is not > 0.
FlightMetrics ComputeMetrics(const std::vector<sim::Sample>& samples, const MetricsOptions& options,
                             std::string controller);

}  // namespace tricert::verify
