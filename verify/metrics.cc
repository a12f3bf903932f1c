#include "verify/metrics.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "common/config_reader.h"
#include "model/control_plant.h"

namespace tricert::verify {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// |e| with a non-finite sample counted as infinitely large (never a pass by NaN).
double AbsErr(double e) { return std::isfinite(e) ? std::abs(e) : kInf; }

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

std::string Num(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return FormatNumber(v);
}

}  // namespace

ChannelMetrics ComputeChannelMetrics(const std::vector<double>& t, const std::vector<double>& e,
                                     double settling_floor, double settling_fraction) {
  Require(!t.empty(), "ComputeChannelMetrics: expected at least one sample, got 0");
  Require(t.size() == e.size(), "ComputeChannelMetrics: expected as many errors as times, got " +
                                    std::to_string(e.size()) + " and " + std::to_string(t.size()));
  Require(settling_floor >= 0.0, "ComputeChannelMetrics: expected a settling floor >= 0, got " +
                                     Num(settling_floor));
  Require(settling_fraction >= 0.0,
          "ComputeChannelMetrics: expected a settling fraction >= 0, got " + Num(settling_fraction));
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (!std::isfinite(t[k])) {
      throw std::invalid_argument("ComputeChannelMetrics: expected finite times, got t[" +
                                  std::to_string(k) + "] = " + Num(t[k]));
    }
    if (k > 0 && !(t[k] > t[k - 1])) {
      throw std::invalid_argument("ComputeChannelMetrics: expected strictly increasing times, got t[" +
                                  std::to_string(k) + "] = " + Num(t[k]) + " after " + Num(t[k - 1]));
    }
  }

  ChannelMetrics m;
  const double t0 = t.front();
  m.e0 = e.front();
  const double a0 = AbsErr(m.e0);
  m.max_abs = a0;

  // Integrals: trapezoid on the samples; a sign change adds the crossing of e_lin as a node.
  double iae = 0.0, itae = 0.0, ise = 0.0;
  for (std::size_t k = 1; k < t.size(); ++k) {
    const double ta = t[k - 1], tb = t[k], h = tb - ta;
    const double ea = e[k - 1], eb = e[k];
    const double aa = AbsErr(ea), ab = AbsErr(eb);
    m.max_abs = std::max(m.max_abs, ab);
    ise += 0.5 * h * (aa * aa + ab * ab);
    if (std::isfinite(ea) && std::isfinite(eb) && ((ea < 0.0 && eb > 0.0) || (ea > 0.0 && eb < 0.0))) {
      const double tc = ta + h * aa / (aa + ab);
      iae += 0.5 * (aa * (tc - ta) + ab * (tb - tc));
      itae += 0.5 * ((ta - t0) * aa * (tc - ta) + (tb - t0) * ab * (tb - tc));
    } else {
      iae += 0.5 * h * (aa + ab);
      itae += 0.5 * h * ((ta - t0) * aa + (tb - t0) * ab);
    }
  }
  m.iae = iae;
  m.itae = itae;
  const double span = t.back() - t0;
  m.rms = span > 0.0 ? std::sqrt(ise / span) : a0;

  // Overshoot: the largest excursion past zero opposite to e0, relative to |e0|.
  if (std::isfinite(m.e0) && a0 > settling_floor) {
    const double s = m.e0 > 0.0 ? 1.0 : -1.0;
    double os = 0.0;
    for (double ek : e) os = std::max(os, std::isfinite(ek) ? -s * ek : kInf);
    m.overshoot = os / a0;
  }

  // Settling: the last sample outside the band, then e_lin's crossing of the band after it.
  m.settling_band = std::max(settling_fraction * (std::isfinite(a0) ? a0 : 0.0), settling_floor);
  const double b = m.settling_band;
  std::size_t last_out = t.size();  // none
  for (std::size_t k = t.size(); k-- > 0;) {
    if (AbsErr(e[k]) > b) {
      last_out = k;
      break;
    }
  }
  if (last_out == t.size()) {
    m.settling_time_s = 0.0;
  } else if (last_out + 1 < t.size()) {
    const std::size_t k = last_out;
    const double ea = e[k], eb = e[k + 1];
    double ts = t[k + 1];
    if (std::isfinite(ea)) {
      // e_lin goes from |ea| > b to |eb| <= b: it meets sign(ea) b once, and stays inside.
      const double target = ea > 0.0 ? b : -b;
      ts = t[k] + (t[k + 1] - t[k]) * (ea - target) / (ea - eb);
    }
    m.settling_time_s = ts - t0;
  }
  return m;
}

FlightMetrics ComputeMetrics(const std::vector<sim::Sample>& samples, const MetricsOptions& o,
                             std::string controller) {
  Require(o.num_channels >= 1 && o.num_channels <= model::kNumChannels,
          "ComputeMetrics: expected num_channels in [1, 6], got " + std::to_string(o.num_channels));
  if (o.thrust_limit_N) {
    Require(*o.thrust_limit_N > 0.0,
            "ComputeMetrics: expected a thrust limit > 0, got " + Num(*o.thrust_limit_N));
  }
  if (o.moment_limit_Nm) {
    for (int i = 0; i < 3; ++i) {
      Require((*o.moment_limit_Nm)[i] > 0.0, "ComputeMetrics: expected moment_limit_Nm[" +
                                                 std::to_string(i) + "] > 0, got " +
                                                 Num((*o.moment_limit_Nm)[i]));
    }
  }
  FlightMetrics f;
  f.controller = std::move(controller);
  f.num_channels = o.num_channels;
  std::vector<double> t;
  std::array<std::vector<double>, 6> e;
  for (const sim::Sample& s : samples) {
    if (s.t < o.window_start_s) continue;
    t.push_back(s.t);
    for (int i = 0; i < o.num_channels; ++i) e[i].push_back(s.e1_true[i]);
    f.peak_thrust_N = std::max(f.peak_thrust_N, std::isfinite(s.u1_N) ? s.u1_N : kInf);
    for (int i = 0; i < 3; ++i) f.peak_moment_Nm[i] = std::max(f.peak_moment_Nm[i], AbsErr(s.moment_Nm[i]));
  }
  Require(!t.empty(), "ComputeMetrics: expected at least one sample at t >= " + Num(o.window_start_s) +
                          ", got none of " + std::to_string(samples.size()));
  f.t0 = t.front();
  f.t_end = t.back();
  f.num_samples = t.size();
  for (int i = 0; i < o.num_channels; ++i) {
    f.channels[i] = ComputeChannelMetrics(t, e[i], o.settling_floor[i], o.settling_fraction);
  }
  if (o.thrust_limit_N) f.peak_thrust_fraction = f.peak_thrust_N / *o.thrust_limit_N;
  if (o.moment_limit_Nm) {
    std::array<double, 3> fr{};
    for (int i = 0; i < 3; ++i) fr[i] = f.peak_moment_Nm[i] / (*o.moment_limit_Nm)[i];
    f.peak_moment_fraction = fr;
  }
  return f;
}

}  // namespace tricert::verify
