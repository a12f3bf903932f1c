#include "firmware/numerics.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>

#include "common/errors.h"
#include "common/mpfr_scalar.h"
#include "common/rng.h"
#include "common/validate.h"
#include "controller/blf_channel.h"
#include "firmware/record_inputs.h"
#include "sim/simulate.h"
#include "verify/check_flight.h"

namespace tricert::firmware {

const char* GroupName(OutputGroup g) noexcept {
  switch (g) {
    case OutputGroup::kU1: return "u1";
    case OutputGroup::kMoments: return "moments";
    case OutputGroup::kVh: return "v_h";
    case OutputGroup::kVx: return "v_x";
    case OutputGroup::kVy: return "v_y";
    case OutputGroup::kVphi: return "v_phi";
    case OutputGroup::kVtheta: return "v_theta";
    case OutputGroup::kVpsi: return "v_psi";
  }
  return "?";
}

std::optional<OutputGroup> GroupOf(const std::string& o) {
  if (o == "u1") return OutputGroup::kU1;
  if (o == "Mx" || o == "My" || o == "Mz") return OutputGroup::kMoments;
  static const char* kV[6] = {"v_h", "v_x", "v_y", "v_phi", "v_theta", "v_psi"};
  for (int i = 0; i < 6; ++i) {
    if (o == kV[i]) return static_cast<OutputGroup>(2 + i);
  }
  return std::nullopt;
}

const char* RegimeName(InputRegime r) noexcept {
  switch (r) {
    case InputRegime::kRecorded: return "recorded";
    case InputRegime::kInterior: return "interior";
    case InputRegime::kNearBarrier: return "near_barrier";
    case InputRegime::kSmallThrust: return "small_thrust";
    case InputRegime::kLargeAngle: return "large_angle";
    case InputRegime::kLargeRate: return "large_rate";
    case InputRegime::kSearch: return "search";
  }
  return "?";
}

int HistogramBin(double ulps) noexcept {
  if (!std::isfinite(ulps)) return kHistogramBins - 1;
  if (ulps == 0.0) return 0;
  if (ulps <= 1.0) return 1;
  int e = 0;
  std::frexp(ulps, &e);  // ulps in [2^(e-1), 2^e)
  const bool power = std::ldexp(1.0, e - 1) == ulps;
  const int k = (power ? e - 1 : e) + 1;  // (2^(k-2), 2^(k-1)]
  return std::min(k, kHistogramBins - 1);
}

double HistogramUpperEdge(int bin) noexcept {
  if (bin <= 0) return 0.0;
  if (bin >= kHistogramBins - 1) return HUGE_VAL;
  return std::ldexp(1.0, bin - 1);
}

namespace {

using Flat = std::vector<double>;

Flat FlatInput(const StepInput<double>& in) {
  const auto a = ToArray(in);
  return Flat(a.begin(), a.end());
}
std::vector<std::string> InputNames() {
  StepInput<double> in;
  std::vector<std::string> n;
  VisitInput(in, [&](const char* name, double&) { n.emplace_back(name); });
  return n;
}
std::vector<std::string> OutputNames() {
  StepOutput<double> o;
  std::vector<std::string> n;
  VisitOutput(o, [&](const char* name, double&) { n.emplace_back(name); }, [](const char*, std::uint32_t&) {});
  return n;
}
template <class T>
struct FlatOutput {
  Flat v;
  std::uint32_t status{0}, allocation_status{0};
};
template <class T>
FlatOutput<T> Flatten(StepOutput<T> o) {
  FlatOutput<T> f;
  VisitOutput(o, [&](const char*, T& v) { f.v.push_back(sim::ConvertScalar<double>(v)); },
              [](const char*, std::uint32_t&) {});
  f.status = o.status;
  f.allocation_status = o.allocation_status;
  return f;
}

/// One input through the three steps.
struct Evaluation {
  Flat t, truth, reference;
  std::uint32_t status_t{0}, status_truth{0}, alloc_t{0}, alloc_truth{0};
};

/// The steps of one controller on T, MPFR and double (built once per controller).
template <class T>
class Steps {
 public:
  explicit Steps(const FlightParams& p) : t_(p), mpfr_(p), dbl_(p), params_(p) {}
  Evaluation operator()(const StepInput<double>& in) const {
    const StepInput<T> it = ConvertInput<T>(in);
    Evaluation e;
    const auto ot = Flatten<T>(t_(it));
    const auto om = Flatten<Mpfr>(mpfr_(ConvertInput<Mpfr>(it)));
    const auto od = Flatten<double>(dbl_(ConvertInput<double>(it)));
    e.t = ot.v;
    e.truth = om.v;
    e.reference = od.v;
    e.status_t = ot.status;
    e.status_truth = om.status;
    e.alloc_t = ot.allocation_status;
    e.alloc_truth = om.allocation_status;
    return e;
  }
  StepOutput<T> RunT(const StepInput<double>& in) const { return t_(ConvertInput<T>(in)); }
  StepOutput<double> RunDouble(const StepInput<double>& in) const { return dbl_(in); }
  const FlightParams& params() const { return params_; }

 private:
  FlightStep<T> t_;
  FlightStep<Mpfr> mpfr_;
  FlightStep<double> dbl_;
  FlightParams params_;
};

template <class T>
double Ulps(double value, double truth) {
  if (value == truth) return 0.0;
  if (!std::isfinite(value)) return HUGE_VAL;
  return std::fabs(value - truth) / NumericsTraits<T>::Ulp(truth);
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(std::floor(q * static_cast<double>(v.size() - 1) + 0.5)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

/// The controllers of a scenario the step flies, each with its steps.
template <class T>
class StepCache {
 public:
  explicit StepCache(const sim::Scenario& s) : s_(s) {}
  const Steps<T>& For(const std::string& controller) {
    auto it = steps_.find(controller);
    if (it == steps_.end()) it = steps_.emplace(controller, std::make_unique<Steps<T>>(ParamsFor(s_, controller))).first;
    return *it->second;
  }

 private:
  const sim::Scenario& s_;
  std::map<std::string, std::unique_ptr<Steps<T>>> steps_;
};

template <class T>
std::vector<Evaluation> EvaluateAll(StepCache<T>& cache, const std::vector<LabelledInput>& set) {
  std::vector<Evaluation> e;
  e.reserve(set.size());
  for (const auto& in : set) e.push_back(cache.For(in.controller)(in.input));
  return e;
}

template <class T>
SetErrors Summarise(const std::vector<Evaluation>& ev, const std::string& source) {
  const auto names = OutputNames();
  SetErrors r;
  r.source = source;
  r.inputs = ev.size();
  for (const auto& e : ev) {
    if (e.status_t != e.status_truth) ++r.status_mismatch;
    if (e.alloc_t != e.alloc_truth) ++r.allocation_status_mismatch;
  }
  for (std::size_t o = 0; o < names.size(); ++o) {
    OutputError oe;
    oe.output = names[o];
    std::vector<double> ulps, rel;
    for (std::size_t k = 0; k < ev.size(); ++k) {
      const double m = ev[k].truth[o], t = ev[k].t[o];
      if (!std::isfinite(m)) continue;
      ++oe.count;
      oe.max_reference_ulps = std::max(oe.max_reference_ulps, Ulps<T>(ev[k].reference[o], m));
      const double u = Ulps<T>(t, m);
      oe.histogram[static_cast<std::size_t>(HistogramBin(u))] += 1;
      if (!std::isfinite(t)) {
        ++oe.nonfinite;
        continue;
      }
      ulps.push_back(u);
      if (u > oe.max_ulps) {
        oe.max_ulps = u;
        oe.worst = k;
      }
      if (m != 0.0) {
        const double re = std::fabs(t - m) / std::fabs(m);
        rel.push_back(re);
        oe.max_rel = std::max(oe.max_rel, re);
      }
    }
    oe.p50_ulps = Percentile(ulps, 0.5);
    oe.p99_ulps = Percentile(ulps, 0.99);
    oe.p99_rel = Percentile(rel, 0.99);
    if (auto g = GroupOf(oe.output)) {
      auto& gm = r.group_max_ulps[static_cast<std::size_t>(*g)];
      gm = std::max(gm, oe.nonfinite > 0 ? HUGE_VAL : oe.max_ulps);
    }
    r.outputs.push_back(std::move(oe));
  }
  return r;
}

/// Index of a VisitOutput name.
std::size_t OutputIndex(const std::string& name) {
  const auto names = OutputNames();
  return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
}
std::vector<std::size_t> GroupOutputs(OutputGroup g) {
  std::vector<std::size_t> r;
  const auto names = OutputNames();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (GroupOf(names[i]) == g) r.push_back(i);
  }
  return r;
}

/// The search objective of a group (SearchResult): floored ulps, the largest of its outputs.
template <class T>
double Objective(const Evaluation& e, const std::vector<std::size_t>& outs, const std::vector<double>& full_scale,
                 std::size_t* which) {
  double best = -1.0;
  for (std::size_t o : outs) {
    const double m = e.truth[o], t = e.t[o];
    if (!std::isfinite(m)) continue;
    double u = 0.0;
    if (!std::isfinite(t)) {
      u = HUGE_VAL;
    } else if (t != m) {
      const double floor = kSearchFloorFraction * full_scale[o];
      u = std::fabs(t - m) / NumericsTraits<T>::Ulp(std::max(std::fabs(m), floor));
    }
    if (u > best) {
      best = u;
      if (which) *which = o;
    }
  }
  return std::max(best, 0.0);
}

template <class T>
WorstInput MakeWorst(OutputGroup g, const std::string& source, const LabelledInput& in, const Evaluation& e,
                     std::size_t o) {
  WorstInput w;
  w.group = g;
  w.source = source;
  w.output = OutputNames()[o];
  w.value = e.t[o];
  w.truth = e.truth[o];
  w.ulps = Ulps<T>(e.t[o], e.truth[o]);
  w.rel = e.truth[o] != 0.0 ? std::fabs(e.t[o] - e.truth[o]) / std::fabs(e.truth[o]) : (e.t[o] == 0.0 ? 0.0 : HUGE_VAL);
  w.input = in;
  return w;
}

/// The group's worst input of a set by raw ulps.
template <class T>
WorstInput WorstOf(OutputGroup g, const std::string& source, const std::vector<LabelledInput>& set,
                   const std::vector<Evaluation>& ev) {
  const auto outs = GroupOutputs(g);
  std::size_t bk = 0, bo = outs.front();
  double best = -1.0;
  for (std::size_t k = 0; k < ev.size(); ++k) {
    for (std::size_t o : outs) {
      if (!std::isfinite(ev[k].truth[o])) continue;
      const double u = Ulps<T>(ev[k].t[o], ev[k].truth[o]);
      if (u > best) {
        best = u;
        bk = k;
        bo = o;
      }
    }
  }
  return MakeWorst<T>(g, source, set[bk], ev[bk], bo);
}

/// Coordinate-wise pattern search in the box [lo, hi] for the largest objective.
template <class T>
SearchResult Search(OutputGroup g, StepCache<T>& cache, const std::vector<LabelledInput>& pool,
                    const std::vector<Evaluation>& ev, const std::vector<double>& full_scale,
                    const std::map<std::string, std::pair<Flat, Flat>>& box, const NumericsOptions& opt) {
  const auto outs = GroupOutputs(g);
  SearchResult r;
  r.group = g;
  std::vector<std::pair<double, std::size_t>> ranked;
  for (std::size_t k = 0; k < ev.size(); ++k) ranked.emplace_back(Objective<T>(ev[k], outs, full_scale, nullptr), k);
  std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  if (ranked.empty()) return r;
  r.best_sampled = ranked.front().first;
  r.found = r.best_sampled;
  {
    std::size_t o = outs.front();
    Objective<T>(ev[ranked.front().second], outs, full_scale, &o);
    r.worst = MakeWorst<T>(g, "sampled", pool[ranked.front().second], ev[ranked.front().second], o);
  }
  const int starts = std::min<int>(opt.search_starts, static_cast<int>(ranked.size()));
  for (int s = 0; s < starts; ++s) {
    const LabelledInput& start = pool[ranked[static_cast<std::size_t>(s)].second];
    const auto& [lo, hi] = box.at(start.controller);
    const Steps<T>& steps = cache.For(start.controller);
    Flat x = FlatInput(start.input);
    Flat step(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) step[i] = 0.125 * (hi[i] - lo[i]);
    double fx = ranked[static_cast<std::size_t>(s)].first;
    auto evaluate = [&](const Flat& v, Evaluation* e) {
      StepInput<double> in;
      std::size_t i = 0;
      VisitInput(in, [&](const char*, double& f) { f = v[i++]; });
      *e = steps(in);
      ++r.evaluations;
      return Objective<T>(*e, outs, full_scale, nullptr);
    };
    int used = 0;
    while (used < opt.search_evaluations) {
      bool improved = false;
      for (std::size_t i = 1; i < x.size() && used < opt.search_evaluations; ++i) {  // dt (0) stays
        if (!(step[i] > 0)) continue;
        for (double sign : {1.0, -1.0}) {
          Flat y = x;
          y[i] = std::clamp(x[i] + sign * step[i], lo[i], hi[i]);
          if (y[i] == x[i]) continue;
          Evaluation e;
          const double fy = evaluate(y, &e);
          ++used;
          if (fy > fx) {
            x = y;
            fx = fy;
            improved = true;
            break;
          }
          if (used >= opt.search_evaluations) break;
        }
      }
      if (!improved) {
        bool any = false;
        for (double& st : step) {
          st *= 0.5;
          any = any || st > 0;
        }
        if (!any) break;
      }
    }
    if (fx > r.found) {
      Evaluation e;
      evaluate(x, &e);
      std::size_t o = outs.front();
      r.found = Objective<T>(e, outs, full_scale, &o);
      LabelledInput li;
      VisitInput(li.input, [&, i = std::size_t{0}](const char*, double& f) mutable { f = x[i++]; });
      li.controller = start.controller;
      li.regime = InputRegime::kSearch;
      r.worst = MakeWorst<T>(g, "search", li, e, o);
    }
  }
  return r;
}

// ---- hazards --------------------------------------------------------------------------

const char* kChannelNames[6] = {"altitude", "x", "y", "roll", "pitch", "yaw"};

template <class T>
std::vector<BarrierHazard> BarrierHazardsImpl(const sim::Scenario& s, const FlightParams& p) {
  std::vector<BarrierHazard> out;
  const int n = s.NumChannels();
  for (int c = 0; c < n; ++c) {
    controller::ChannelConfig cfg = p.controller.channels[static_cast<std::size_t>(c)];
    BarrierHazard h;
    h.channel = c;
    h.name = kChannelNames[c];
    h.kb = cfg.kb;
    h.clamp_fraction = cfg.barrier_clamp_fraction;
    cfg.barrier_clamp_fraction = 1.0;  // the term itself, unclamped below kb
    const controller::BlfChannel<T> ct(cfg);
    const controller::BlfChannel<Mpfr> cm(cfg);
    const controller::ChannelState<T> zt{};
    const controller::ChannelState<Mpfr> zm{};
    auto eval = [&](double e1, double* rel, double* ulps, double* value) {
      const T et = sim::ConvertScalar<T>(e1);
      const double b = sim::ConvertScalar<double>(ct.CalcOutput({et, T(0), T(0), T(0)}, zt).barrier);
      const Mpfr em = sim::ConvertScalar<Mpfr>(sim::ConvertScalar<double>(et));
      const double m = sim::ConvertScalar<double>(cm.CalcOutput({em, Mpfr(0), Mpfr(0), Mpfr(0)}, zm).barrier);
      *value = b;
      *ulps = Ulps<T>(b, m);
      *rel = std::isfinite(b) ? std::fabs(b - m) / std::fabs(m) : HUGE_VAL;
      return sim::ConvertScalar<double>(et) / cfg.kb;
    };
    // 1 - 10^-x for x in [1, 9] (0.9 .. 0.999999999), then the last 64 values of T below kb.
    std::vector<double> e1s;
    for (int i = 0; i <= 400; ++i) e1s.push_back(cfg.kb * (1.0 - std::pow(10.0, -(1.0 + 0.02 * i))));
    const double kb_t = sim::ConvertScalar<double>(sim::ConvertScalar<T>(cfg.kb));
    const double u = NumericsTraits<T>::Ulp(kb_t);
    for (int k = 64; k >= -16; --k) e1s.push_back(kb_t - k * u);  // and 16 at and above kb
    std::sort(e1s.begin(), e1s.end());
    for (double e1 : e1s) {
      double rel = 0, ulps = 0, value = 0;
      const double ratio = eval(e1, &rel, &ulps, &value);
      if (!std::isfinite(value) && !h.inf_ratio) h.inf_ratio = ratio;
      if (!(rel < kPrecisionLost) && !h.lost_ratio) h.lost_ratio = ratio;
      if (!(rel <= 1e-2) && !h.percent_ratio) h.percent_ratio = ratio;
      if (ratio < 1.0 && ratio > h.closest_ratio) {
        h.closest_ratio = ratio;
        h.rel_at_closest = rel;
        h.barrier_at_closest = value;
      }
    }
    double value = 0;
    eval(h.clamp_fraction * cfg.kb, &h.rel_at_clamp, &h.ulps_at_clamp, &value);
    out.push_back(h);
  }
  return out;
}

/// A sweep point: the watched outputs' ulps (at max(|MPFR|, kSearchFloorFraction x `scale`):
/// a sweep through an output's zero is not an infinite error), non-finite count, T's status.
struct SweepPoint {
  double ulps{0};
  bool nonfinite{false};
  std::uint32_t status{0};
};
template <class T>
SweepPoint Watch(const Steps<T>& st, const StepInput<double>& in, const std::vector<std::size_t>& outs, double scale) {
  const Evaluation e = st(in);
  SweepPoint p;
  p.status = e.status_t;
  for (std::size_t o : outs) {
    if (!std::isfinite(e.truth[o])) continue;
    if (!std::isfinite(e.t[o])) p.nonfinite = true;
    if (e.t[o] != e.truth[o] && std::isfinite(e.t[o])) {
      const double m = std::max(std::fabs(e.truth[o]), kSearchFloorFraction * scale);
      p.ulps = std::max(p.ulps, std::fabs(e.t[o] - e.truth[o]) / NumericsTraits<T>::Ulp(m));
    }
  }
  return p;
}

std::string Num(double v) { return FormatMeasured(v, 4); }

template <class T>
std::vector<Hazard> SweepHazards(const sim::Scenario& s, const Steps<T>& st, const StepInput<double>& base,
                                 const std::vector<BarrierHazard>& barrier) {
  std::vector<Hazard> hz;
  const auto& c = st.params().controller;
  const bool blf = st.params().law == FlightLaw::kBlf;
  const std::string tname = NumericsTraits<T>::kName;
  {  // (a) the barrier term, from the per-channel sweep
    Hazard h;
    h.id = "barrier";
    h.region = "|e1| / kb from 0.9 to 16 " + tname + " values above kb, each channel, the term unclamped";
    double worst_lost = 1.0;
    std::string per;
    bool any_inf = false;
    for (const auto& b : barrier) {
      if (b.lost_ratio) worst_lost = std::min(worst_lost, *b.lost_ratio);
      any_inf = any_inf || b.inf_ratio.has_value();
      h.max_ulps = std::max(h.max_ulps, b.ulps_at_clamp);
      per += std::string(per.empty() ? "" : "; ") + b.name + ": " +
             (b.lost_ratio ? "all precision lost from " + FormatMeasured(*b.lost_ratio, 9) : std::string("precision kept")) +
             ", 1% error from " + (b.percent_ratio ? FormatMeasured(*b.percent_ratio, 9) : std::string("never")) +
             ", at the clamp " + Num(b.clamp_fraction) + " kb: " + Num(b.ulps_at_clamp) + " ulps";
    }
    if (worst_lost < 1.0) h.threshold = worst_lost;
    h.threshold_unit = "|e1|/kb";
    h.finding = std::string(any_inf ? "the term overflowed to inf in the sweep; " : "no inf in the sweep; ") + per;
    h.action = "keep the clamp of e1 at barrier_clamp_fraction kb (the term's error there is at most " +
               Num(h.max_ulps) + " " + tname + " ulps); a fraction above the 1% threshold trades the barrier's push "
               "for rounding noise";
    hz.push_back(h);
  }
  {  // (b) 1 / (cos(phi) cos(theta))
    Hazard h;
    h.id = "tilt_divisor";
    h.region = "measured phi = theta from 0 to 80 deg (hover input of the first sample)";
    h.threshold_unit = "deg";
    const std::vector<std::size_t> outs = {OutputIndex("u1")};
    double below = 0, above = 0;
    for (int i = 0; i <= 160; ++i) {
      const double a = 0.5 * i * std::numbers::pi / 180.0;
      StepInput<double> in = base;
      in.y[6] = in.y[8] = a;
      if (blf) in.state[12] = in.state[14] = a;  // the filtered references follow
      const SweepPoint p = Watch(st, in, outs, c.thrust_max_N);
      h.nonfinite += p.nonfinite ? 1 : 0;
      h.max_ulps = std::max(h.max_ulps, p.ulps);
      if (p.status & controller::kTiltGuard) {
        if (!h.threshold) h.threshold = 0.5 * i;
        above = std::max(above, p.ulps);
      } else {
        below = std::max(below, p.ulps);
      }
    }
    const double c80 = std::cos(80.0 * std::numbers::pi / 180.0);
    h.finding = "tilt_cos_guard = " + Num(c.tilt_cos_guard) + (h.threshold ? " engages from " + Num(*h.threshold) + " deg" : std::string(" never engaged")) +
                "; u1 error " + Num(below) + " ulps below it, " + Num(above) + " ulps above; without the guard the divisor at 80 deg is " +
                Num(c80 * c80) + " (u1 x" + Num(1.0 / (c80 * c80)) + ", then clamped at thrust_max)";
    h.action = "keep tilt_cos_guard (the divisor never falls below it, and the thrust clamp bounds u1); raise kTiltGuard to the supervisor";
    hz.push_back(h);
  }
  const double mg = c.mass_kg * c.gravity_m_s2;
  if (blf) {  // (c) 1 / u1: v_h placed so that u1 = f m g / c
    Hazard h;
    h.id = "thrust_divisor";
    h.region = "altitude input term v_h with v_h + g = f g, f from -0.2 to 1 (u1 near and below its floor)";
    h.threshold_unit = "u1/(m g)";
    const std::vector<std::size_t> outs = {OutputIndex("phi_d"), OutputIndex("theta_d")};
    const double vh0 = st.RunDouble(base).v[0];
    double worst_f = 0;
    for (int i = 0; i <= 120; ++i) {
      const double f = -0.2 + 0.01 * i;
      StepInput<double> in = base;
      in.state[1] += vh0 - c.gravity_m_s2 * (f - 1.0);  // v_h = ... - dhat, dhat = p + l x2
      const SweepPoint p = Watch(st, in, outs, c.attitude_limit_rad);
      h.nonfinite += p.nonfinite ? 1 : 0;
      if (p.ulps > h.max_ulps) {
        h.max_ulps = p.ulps;
        worst_f = f;
      }
      if (p.status & controller::kThrustFloor) h.threshold = f;
    }
    h.finding = "thrust_floor_fraction = " + Num(c.thrust_floor_fraction) + " (" + Num(c.thrust_floor_fraction * mg) +
                " N): the floor holds the divisor of ux = m v_x / u1" +
                (h.threshold ? " up to f = " + Num(*h.threshold) : std::string(" (never engaged)")) + "; phi_d, theta_d error at most " +
                Num(h.max_ulps) + " ulps (at f = " + Num(worst_f) + "), " + std::to_string(h.nonfinite) + " non-finite";
    h.action = "keep the floor: without it ux grows as 1/u1 and saturates the attitude reference; raise kThrustFloor";
    hz.push_back(h);
  }
  if (blf) {  // (d) asin of the attitude reference's argument
    Hazard h;
    h.id = "asin";
    h.region = "x input term v_x with m v_x / u1 from 0 to 3 (asin's argument sin(theta_d) beyond 1)";
    h.threshold_unit = "m v_x / u1";
    const std::vector<std::size_t> outs = {OutputIndex("phi_d"), OutputIndex("theta_d")};
    const StepOutput<double> d0 = st.RunDouble(base);
    const double u1_dir = std::max(d0.u1_N, c.thrust_floor_fraction * mg);
    double max_theta = 0;
    for (int i = 0; i <= 150; ++i) {
      const double k = 0.02 * i;
      StepInput<double> in = base;
      in.state[3] += d0.v[1] - k * u1_dir / c.mass_kg;
      const SweepPoint p = Watch(st, in, outs, c.attitude_limit_rad);
      h.nonfinite += p.nonfinite ? 1 : 0;
      h.max_ulps = std::max(h.max_ulps, p.ulps);
      if ((p.status & controller::kAttitudeRefSaturated) && !h.threshold) h.threshold = k;
      max_theta = std::max(max_theta, std::fabs(static_cast<double>(st.RunT(in).attitude_cmd[1])));
    }
    h.finding = "the reference clamps asin's argument at sin(attitude_limit) = " + Num(std::sin(c.attitude_limit_rad)) +
                (h.threshold ? " from m v_x / u1 = " + Num(*h.threshold) : std::string(" (never reached)")) +
                ": asin never sees |arg| >= 1 (an unclamped argument would from 1); |theta_d| <= " + Num(max_theta) +
                " rad, " + std::to_string(h.nonfinite) + " non-finite, at most " + Num(h.max_ulps) + " ulps";
    h.action = "keep the clamp before asin (it also bounds the attitude reference); raise kAttitudeRefSaturated";
    hz.push_back(h);
  }
  (void)s;
  return hz;
}

template <class T>
std::vector<NanCase> NanCasesImpl(const FlightParams& p, const StepInput<double>& base) {
  const FlightStep<T> step(p);
  const auto clean = step(ConvertInput<T>(base));
  const auto names = InputNames();
  const auto onames = OutputNames();
  std::vector<NanCase> r;
  for (std::size_t f = 0; f < names.size(); ++f) {
    for (bool inf : {false, true}) {
      StepInput<double> in = base;
      std::size_t i = 0;
      VisitInput(in, [&](const char*, double& v) {
        if (i++ == f) v = inf ? HUGE_VAL : std::numeric_limits<double>::quiet_NaN();
      });
      const auto o = Flatten<T>(step(ConvertInput<T>(in)));
      NanCase c;
      c.field = names[f];
      c.infinity = inf;
      for (std::size_t k = 0; k < o.v.size(); ++k) {
        if (!std::isfinite(o.v[k])) c.nonfinite_outputs.push_back(onames[k]);
      }
      c.status = o.status;
      c.allocation_status = o.allocation_status;
      c.flagged = (o.status & ~clean.status) != 0 || (o.allocation_status & ~clean.allocation_status) != 0;
      r.push_back(std::move(c));
    }
  }
  return r;
}

Hazard NanHazard(const std::vector<NanCase>& cases) {
  Hazard h;
  h.id = "nan";
  h.region = "NaN or +inf in each input field of the first recorded sample";
  std::uint64_t silent = 0, flagged = 0;
  std::string fields;
  for (const auto& c : cases) {
    if (c.nonfinite_outputs.empty()) continue;
    if (c.flagged) {
      ++flagged;
    } else {
      ++silent;
      if (!c.infinity) fields += std::string(fields.empty() ? "" : ", ") + c.field;
    }
  }
  h.nonfinite = silent + flagged;
  h.finding = std::to_string(h.nonfinite) + " of " + std::to_string(cases.size()) + " injections reach an output; " +
              std::to_string(silent) + " without a status bit (NaN in: " + (fields.empty() ? "none" : fields) + ")";
  h.action = "check every input with isfinite before the step and hold the last command (the step's clamps pass NaN "
             "through: a comparison with NaN is false); the allocation's kInputInvalid covers only its own inputs";
  return h;
}

// ---- sampling -------------------------------------------------------------------------

/// Draw d of sample j: stream (seed, kSampleStream + d), counter j.
constexpr std::uint64_t kSampleStream = 5000;
double Draw(std::uint64_t seed, std::uint64_t j, std::uint64_t d) { return CounterRng(seed, kSampleStream + d).Uniform(j); }

}  // namespace

std::vector<LabelledInput> SampleEnvelope(const sim::Scenario& s, const std::vector<LabelledInput>& recorded,
                                          std::uint64_t n, std::uint64_t seed) {
  std::vector<LabelledInput> out;
  if (recorded.empty()) return out;
  std::map<std::string, FlightParams> params;
  std::map<std::string, std::unique_ptr<FlightStep<double>>> steps;
  for (const auto& r : recorded) {
    if (!params.count(r.controller)) {
      params.emplace(r.controller, ParamsFor(s, r.controller));
      steps.emplace(r.controller, std::make_unique<FlightStep<double>>(params.at(r.controller)));
    }
  }
  const int nch = s.NumChannels();
  const double deg80 = 80.0 * std::numbers::pi / 180.0;
  for (std::uint64_t j = 0; j < n; ++j) {
    std::uint64_t d = 0;
    auto u = [&] { return Draw(seed, j, d++); };
    auto sym = [&](double a) { return a * (2.0 * u() - 1.0); };
    const LabelledInput& base = recorded[std::min<std::size_t>(recorded.size() - 1, static_cast<std::size_t>(u() * static_cast<double>(recorded.size())))];
    const FlightParams& p = params.at(base.controller);
    const bool blf = p.law == FlightLaw::kBlf;
    LabelledInput li = base;
    const double pick = u();
    li.regime = pick < 0.3 ? InputRegime::kInterior
                : pick < 0.55 ? InputRegime::kNearBarrier
                : pick < 0.7 ? (blf ? InputRegime::kSmallThrust : InputRegime::kInterior)
                : pick < 0.85 ? InputRegime::kLargeAngle
                             : InputRegime::kLargeRate;
    const bool rate = li.regime == InputRegime::kLargeRate;
    const int near = static_cast<int>(u() * nch);
    const double near_ratio = 1.0 - std::pow(10.0, -(1.0 + 5.0 * u()));  // 0.9 .. 0.999999
    StepInput<double>& in = li.input;
    for (int i = 0; i < 6; ++i) {
      const auto& ch = p.controller.channels[static_cast<std::size_t>(i)];
      const bool attitude = i >= 3;
      double e1 = sym(0.9 * ch.kb);
      if (li.regime == InputRegime::kNearBarrier && i == near) {
        e1 = (u() < 0.5 ? -1.0 : 1.0) * near_ratio * ch.kb;
        li.channel = i;
      }
      const double x2 = attitude ? sym(rate ? 6.0 : 1.0) : sym(rate ? 8.0 : 2.0);
      double r = 0, r_dot = 0;
      if (!attitude) {
        r = in.pos[static_cast<std::size_t>(i)];
        r_dot = in.pos_dot[static_cast<std::size_t>(i)];
        in.y[static_cast<std::size_t>(2 * i)] = r + e1;
      } else {
        const int a = i - 3;
        double angle = 0;
        if (a == 2) {
          angle = sym(std::numbers::pi);
        } else if (li.regime == InputRegime::kLargeAngle) {
          angle = (u() < 0.5 ? -1.0 : 1.0) * (p.controller.attitude_limit_rad + u() * (deg80 - p.controller.attitude_limit_rad));
        } else {
          angle = sym(p.controller.attitude_limit_rad);
        }
        in.y[static_cast<std::size_t>(6 + 2 * a)] = angle;
        r = angle - e1;
        if (blf) {
          in.state[static_cast<std::size_t>(12 + 2 * a)] = r;
          in.state[static_cast<std::size_t>(13 + 2 * a)] = sym(rate ? 4.0 : 0.5);
          r_dot = in.state[static_cast<std::size_t>(13 + 2 * a)];
        }
      }
      in.y[static_cast<std::size_t>(i < 3 ? 2 * i + 1 : 7 + 2 * (i - 3))] = x2;
      if (blf) {
        // The filter near alpha (xc' within +-2 units/s^2), the observer's estimate as recorded.
        const double alpha = r_dot - ch.gains.c_a * e1;
        const double dhat = base.input.state[static_cast<std::size_t>(2 * i + 1)] +
                            ch.gains.l * base.input.y[static_cast<std::size_t>(i < 3 ? 2 * i + 1 : 7 + 2 * (i - 3))];
        in.state[static_cast<std::size_t>(2 * i)] = alpha - ch.gains.tau_s * sym(2.0);
        in.state[static_cast<std::size_t>(2 * i + 1)] = dhat - ch.gains.l * x2;
      }
    }
    if (li.regime == InputRegime::kSmallThrust) {
      // v_h + g = f g with f in [-0.1, 0.3]: u1 near and below the floor (0.1 m g by default).
      const double f = -0.1 + 0.4 * u();
      const double vh = (*steps.at(base.controller))(in).v[0];
      in.state[1] += vh - p.controller.gravity_m_s2 * (f - 1.0);
    }
    out.push_back(std::move(li));
  }
  return out;
}

template <class T>
SetErrors MeasureErrors(const sim::Scenario& s, const std::vector<LabelledInput>& set, const std::string& source) {
  StepCache<T> cache(s);
  return Summarise<T>(EvaluateAll(cache, set), source);
}

template <class T>
std::vector<BarrierHazard> BarrierHazards(const sim::Scenario& s, const FlightParams& p) {
  return BarrierHazardsImpl<T>(s, p);
}

template <class T>
std::vector<NanCase> NanCases(const FlightParams& p, const StepInput<double>& base) {
  return NanCasesImpl<T>(p, base);
}

template <class T>
ClosedLoopFlight FlyClosedLoop(const sim::Scenario& s, const std::string& controller) {
  ClosedLoopFlight f;
  f.scenario = s.name;
  f.controller = controller.empty() ? s.Gains("").name : controller;
  f.arithmetic = NumericsTraits<T>::kName;
  f.num_channels = s.NumChannels();
  sim::RunOptions opt;
  opt.gains = controller;
  verify::CheckOptions check;
  check.threads = 1;
  const verify::CheckedFlight d = verify::CheckFlight(s, opt, check);
  opt.arithmetic = NumericsTraits<T>::kArithmetic;
  const verify::CheckedFlight t = verify::CheckFlight(s, opt, check);
  const auto& sd = d.result.samples;
  const auto& st = t.result.samples;
  const std::size_t n = std::min(sd.size(), st.size());
  f.samples_compared = n;
  for (std::size_t k = 0; k < n; ++k) {
    for (int i = 0; i < 3; ++i) {
      f.max_position_diff_m = std::max(f.max_position_diff_m, std::fabs(st[k].x[static_cast<std::size_t>(2 * i)] - sd[k].x[static_cast<std::size_t>(2 * i)]));
      f.max_attitude_diff_rad = std::max(f.max_attitude_diff_rad, std::fabs(st[k].x[static_cast<std::size_t>(6 + 2 * i)] - sd[k].x[static_cast<std::size_t>(6 + 2 * i)]));
    }
  }
  if (sd.size() != st.size()) {  // one flight stopped early: the difference is unbounded
    f.max_position_diff_m = HUGE_VAL;
    f.max_attitude_diff_rad = HUGE_VAL;
  }
  for (int i = 0; i < f.num_channels; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    f.margin_double[k] = 1.0 - d.result.channels[k].max_barrier_ratio;
    f.margin_t[k] = 1.0 - t.result.channels[k].max_barrier_ratio;
    f.max_margin_lost = std::max(f.max_margin_lost, f.margin_double[k] - f.margin_t[k]);
  }
  f.verdict_double = d.verdict;
  f.verdict_t = t.verdict;
  f.barrier_double = verify::BarrierVerdict(d);
  f.barrier_t = verify::BarrierVerdict(t);
  f.verdict_changed = f.verdict_double != f.verdict_t || f.barrier_double != f.barrier_t;
  return f;
}

namespace {

template <class T>
TypeReport AnalyzeType(const sim::Scenario& s, const NumericsOptions& opt, const std::vector<LabelledInput>& recorded,
                       const std::vector<LabelledInput>& sampled, const std::vector<std::string>& flown) {
  TypeReport r;
  r.type = NumericsTraits<T>::kName;
  NumericsTraits<T>::TakeEvents();  // start from zero
  if (!recorded.empty()) {
    StepCache<T> cache(s);
    const auto ev_rec = EvaluateAll(cache, recorded);
    const auto ev_smp = EvaluateAll(cache, sampled);
    r.recorded = Summarise<T>(ev_rec, "recorded");
    r.sampled = Summarise<T>(ev_smp, "sampled");
    // The pool of the search and the per-output full scale (max |MPFR| over both sets).
    std::vector<LabelledInput> pool = recorded;
    pool.insert(pool.end(), sampled.begin(), sampled.end());
    std::vector<Evaluation> ev = ev_rec;
    ev.insert(ev.end(), ev_smp.begin(), ev_smp.end());
    std::vector<double> full(OutputNames().size(), 0.0);
    for (const auto& e : ev) {
      for (std::size_t o = 0; o < full.size(); ++o) {
        if (std::isfinite(e.truth[o])) full[o] = std::max(full[o], std::fabs(e.truth[o]));
      }
    }
    std::map<std::string, std::pair<Flat, Flat>> box;  // per controller: [lo, hi] of every field
    for (const auto& li : pool) {
      const Flat x = FlatInput(li.input);
      auto it = box.find(li.controller);
      if (it == box.end()) {
        box.emplace(li.controller, std::make_pair(x, x));
        continue;
      }
      for (std::size_t i = 0; i < x.size(); ++i) {
        it->second.first[i] = std::min(it->second.first[i], x[i]);
        it->second.second[i] = std::max(it->second.second[i], x[i]);
      }
    }
    for (int g = 0; g < kNumGroups; ++g) {
      const auto group = static_cast<OutputGroup>(g);
      if (g >= 2 + s.NumChannels()) continue;  // the channels the plant flies
      r.worst.push_back(WorstOf<T>(group, "recorded", recorded, ev_rec));
      if (!sampled.empty()) r.worst.push_back(WorstOf<T>(group, "sampled", sampled, ev_smp));
      r.search.push_back(Search<T>(group, cache, pool, ev, full, box, opt));
    }
    const std::string def = s.Gains("").name;
    const Steps<T>& st = cache.For(def);
    StepInput<double> base = recorded.front().input;
    for (const auto& li : recorded) {
      if (li.controller == def) {
        base = li.input;
        break;
      }
    }
    r.barrier = BarrierHazardsImpl<T>(s, st.params());
    r.hazards = SweepHazards<T>(s, st, base, r.barrier);
    r.nan_cases = NanCasesImpl<T>(st.params(), base);
    r.hazards.push_back(NanHazard(r.nan_cases));
  }
  r.events = NumericsTraits<T>::TakeEvents();
  if (opt.closed_loop) {
    for (const auto& c : flown) r.closed_loop.push_back(FlyClosedLoop<T>(s, c));
  }
  return r;
}

}  // namespace

NumericsReport AnalyzeNumerics(const sim::Scenario& s, const NumericsOptions& opt) {
  CheckInteger("", "--samples", static_cast<std::int64_t>(std::min<std::uint64_t>(opt.samples, INT64_MAX)), 0, 10000000);
  CheckInteger("", "search_starts", opt.search_starts, 0, 1000);
  CheckInteger("", "search_evaluations", opt.search_evaluations, 0, 10000000);
  NumericsReport r;
  r.scenario = s.name;
  r.file = s.file.filename().string();
  r.options = opt;
  std::vector<std::string> flown;
  for (const auto& c : s.ControllerNames()) flown.push_back(c);
  std::vector<LabelledInput> recorded;
  if (s.transition) {
    r.open_loop_skipped = "[transition]: the firmware step flies the BLF or the PID law, not the transition manager";
  } else {
    for (const auto& c : flown) {
      r.controllers.push_back(c);
      for (auto& in : RecordInputs(s, c)) recorded.push_back({in, c, InputRegime::kRecorded, -1});
    }
  }
  r.recorded_inputs = recorded.size();
  const std::vector<LabelledInput> sampled = SampleEnvelope(s, recorded, opt.samples, opt.seed);
  std::apply([&](auto... t) { (r.types.push_back(AnalyzeType<decltype(t)>(s, opt, recorded, sampled, flown)), ...); },
             AnalysedScalars{});
  return r;
}

#define TRICERT_NUMERICS_INSTANTIATE(T)                                                                       \
  template SetErrors MeasureErrors<T>(const sim::Scenario&, const std::vector<LabelledInput>&, const std::string&); \
  template std::vector<BarrierHazard> BarrierHazards<T>(const sim::Scenario&, const FlightParams&);             \
  template std::vector<NanCase> NanCases<T>(const FlightParams&, const StepInput<double>&);                     \
  template ClosedLoopFlight FlyClosedLoop<T>(const sim::Scenario&, const std::string&);
TRICERT_NUMERICS_INSTANTIATE(float)

}  // namespace tricert::firmware
