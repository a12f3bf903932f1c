#include "montecarlo/statistics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <boost/math/special_functions/beta.hpp>

#include "common/validate.h"
#include "model/control_plant.h"

namespace tricert::montecarlo {

BinomialInterval ClopperPearson(std::uint64_t x, std::uint64_t n, double confidence) {
  if (x > n) throw std::invalid_argument("ClopperPearson: x > n");
  if (!(confidence > 0 && confidence < 1)) throw std::invalid_argument("ClopperPearson: confidence outside (0, 1)");
  BinomialInterval b;
  b.x = x;
  b.n = n;
  if (n == 0) return b;
  const double alpha = 1 - confidence;
  const double xd = static_cast<double>(x), nd = static_cast<double>(n);
  b.estimate = xd / nd;
  b.lower = x == 0 ? 0.0 : boost::math::ibeta_inv(xd, nd - xd + 1, alpha / 2);
  b.upper = x == n ? 1.0 : boost::math::ibeta_inv(xd + 1, nd - xd, 1 - alpha / 2);
  b.upper_one_sided = x == n ? 1.0 : boost::math::ibeta_inv(xd + 1, nd - xd, confidence);
  return b;
}

double SmallestBoundableP(std::uint64_t n, double confidence) {
  if (n == 0) return 1.0;
  return -std::expm1(std::log1p(-confidence) / static_cast<double>(n));
}

std::uint64_t RunsNeeded(double p0, double confidence) {
  return static_cast<std::uint64_t>(std::ceil(std::log1p(-confidence) / std::log1p(-p0)));
}

std::uint64_t HoeffdingRuns(double eps, double delta) {
  return static_cast<std::uint64_t>(std::ceil(std::log(2 / delta) / (2 * eps * eps)));
}

std::string PlanText(const Campaign& c) {
  std::string s = c.name + ": " + std::to_string(c.runs) + " runs of " + c.nominal.name + " (seed " + std::to_string(c.seed) +
                  ", " + std::to_string(c.dispersions.size()) + " dispersions" +
                  (c.integration_budget ? "" : ", integration budget off: INT-BUDGET not run in the runs") +
                  (c.attainability ? "" : ", attainability check off") + ")\n";
  if (!c.integration_budget || !c.attainability) {
    s += c.recheck_worst > 0
             ? "  then re-checked with every check: the " + std::to_string(c.recheck_worst) +
                   " smallest-margin runs and every barrier failure (at most " + std::to_string(kRecheckMax) + ")\n"
             : "  no recheck (recheck_worst = 0): the barrier verdicts are not budgeted\n";
  }
  s += "  with no barrier failure, it bounds p <= " + FormatMeasured(SmallestBoundableP(c.runs), 4) +
       " at 95 % (one-sided; about 3/n)\n";
  if (c.target_p) {
    const std::uint64_t need = RunsNeeded(*c.target_p);
    s += "  to claim p <= " + FormatNumber(*c.target_p) + " at 95 % with no failure: " + std::to_string(need) + " runs (" +
         (c.runs >= need ? "this campaign has enough" : "this campaign has too few") + ")\n";
  }
  s += "  to estimate p within +-0.05 at 95 % (Hoeffding): " + std::to_string(HoeffdingRuns(0.05, 0.05)) + " runs; +-0.01: " +
       std::to_string(HoeffdingRuns(0.01, 0.05)) + "\n";
  return s;
}

namespace {

MetricDistribution Distribute(std::string name, std::vector<double> v) {
  MetricDistribution m;
  m.name = std::move(name);
  std::vector<double> finite;
  for (double x : v) {
    if (std::isfinite(x)) finite.push_back(x);
    else ++m.non_finite;
  }
  m.count = finite.size();
  if (finite.empty()) return m;
  std::sort(finite.begin(), finite.end());
  const std::size_t n = finite.size();
  for (double q : kQuantiles) {
    const double h = (static_cast<double>(n) - 1) * q;
    const std::size_t lo = static_cast<std::size_t>(std::floor(h));
    const std::size_t hi = std::min(n - 1, lo + 1);
    m.quantiles.push_back(finite[lo] + (h - static_cast<double>(lo)) * (finite[hi] - finite[lo]));
  }
  double sum = 0;
  for (double x : finite) sum += x;  // sorted order: the same sum whatever order the runs ended
  m.mean = sum / static_cast<double>(n);
  m.bin_lo = finite.front();
  m.bin_hi = finite.back();
  const int bins = m.bin_hi > m.bin_lo ? kBins : 1;
  m.bins.assign(static_cast<std::size_t>(bins), 0);
  for (double x : finite) {
    int k = bins == 1 ? 0 : static_cast<int>((x - m.bin_lo) / (m.bin_hi - m.bin_lo) * bins);
    m.bins[static_cast<std::size_t>(std::clamp(k, 0, bins - 1))]++;
  }
  return m;
}

}  // namespace

CampaignSummary Summarise(const Campaign& c, const std::vector<RunRecord>& records) {
  CampaignSummary s;
  s.name = c.name;
  s.hash = c.hash;
  s.base = c.nominal.name;
  s.runs = c.runs;
  s.seed = c.seed;
  s.controller = c.controller.empty() ? c.nominal.default_gains : c.controller;
  for (const auto& d : c.dispersions) s.dispersion_fields.push_back(d.field);
  const int nch = c.nominal.NumChannels();
  std::vector<std::uint64_t> viol(nch, 0), inc(nch, 0), meas(nch, 0);
  std::uint64_t any = 0, any_meas = 0, trans_fail = 0;
  std::vector<std::vector<double>> ratio(nch), itae(nch), rms(nch), mratio(nch);
  std::vector<double> thrust, sat;
  for (const RunRecord& r : records) {
    s.rejected_draws += static_cast<std::uint64_t>(r.status == RunStatus::kRejected ? r.attempts : r.attempts - 1);
    if (r.status == RunStatus::kRejected) {
      ++s.rejected_runs;
      continue;
    }
    if (r.status == RunStatus::kInvalid) {
      ++s.invalid_runs;
      if (s.invalid_examples.size() < 5) s.invalid_examples.push_back(r.error);
      continue;
    }
    ++s.flown;
    s.verdicts[static_cast<std::size_t>(r.verdict)]++;
    if (r.integration == IntegrationOutcome::kFailed) ++s.integration_failed;
    if (r.integration == IntegrationOutcome::kDiverged) ++s.diverged;
    bool a = false, am = false;
    for (int i = 0; i < nch; ++i) {
      const ChannelRecord& ch = r.channels[i];
      if (ch.blf == verify::Verdict::kFail) ++viol[i], a = true;
      if (ch.blf == verify::Verdict::kInconclusive) ++inc[i];
      if (ch.first_measured_crossing_s) ++meas[i], am = true;
      ratio[i].push_back(ch.max_ratio);
      mratio[i].push_back(ch.max_measured_ratio);
      itae[i].push_back(ch.itae);
      rms[i].push_back(ch.rms);
    }
    any += a ? 1 : 0;
    any_meas += am ? 1 : 0;
    if (r.transition && *r.transition == verify::Verdict::kFail) ++trans_fail;
    thrust.push_back(r.peak_thrust_N);
    sat.push_back(r.thrust_saturated_s + r.moment_saturated_s);
  }
  for (int i = 0; i < nch; ++i) {
    ChannelStatistics cs;
    cs.channel = model::ChannelName(i);
    cs.violation = ClopperPearson(viol[i], s.flown);
    cs.inconclusive = inc[i];
    cs.measured_crossing = ClopperPearson(meas[i], s.flown);
    s.channels.push_back(cs);
  }
  s.any_violation = ClopperPearson(any, s.flown);
  s.any_measured_crossing = ClopperPearson(any_meas, s.flown);
  if (c.nominal.transition) s.transition_failure = ClopperPearson(trans_fail, s.flown);
  s.smallest_boundable_p = SmallestBoundableP(s.flown);
  s.target_p = c.target_p;
  if (c.target_p) s.runs_needed = RunsNeeded(*c.target_p);
  for (int i = 0; i < nch; ++i) {
    const std::string ch = model::ChannelName(i);
    s.metrics.push_back(Distribute("max_ratio_" + ch, ratio[i]));
    s.metrics.push_back(Distribute("max_measured_ratio_" + ch, mratio[i]));
    s.metrics.push_back(Distribute("itae_" + ch, itae[i]));
    s.metrics.push_back(Distribute("rms_" + ch, rms[i]));
  }
  s.metrics.push_back(Distribute("peak_thrust_N", thrust));
  s.metrics.push_back(Distribute("time_saturated_s", sat));
  std::vector<WorstRun> w;
  for (const RunRecord& r : records) {
    if (r.status != RunStatus::kFlown) continue;
    WorstRun x;
    x.index = r.index;
    x.margin = r.Margin();
    int arg = 0;
    for (int i = 1; i < nch; ++i) {
      if (r.channels[i].max_ratio > r.channels[arg].max_ratio) arg = i;
    }
    x.channel = model::ChannelName(arg);
    x.verdict = r.verdict;
    x.values = r.values;
    w.push_back(std::move(x));
  }
  std::sort(w.begin(), w.end(), [](const WorstRun& a, const WorstRun& b) { return WorseRun(a.margin, a.index, b.margin, b.index); });
  if (w.size() > 10) w.resize(10);
  s.worst = std::move(w);
  return s;
}

std::string SummaryText(const CampaignSummary& s) {
  const auto ci = [](const BinomialInterval& b) {
    return std::to_string(b.x) + "/" + std::to_string(b.n) + " = " + FormatMeasured(b.estimate, 4) + ", 95 % CI [" +
           FormatMeasured(b.lower, 4) + ", " + FormatMeasured(b.upper, 4) + "]";
  };
  std::string t = s.name + ": " + std::to_string(s.flown) + " runs flown of " + std::to_string(s.runs) + " (" +
                  std::to_string(s.rejected_runs) + " rejected, " + std::to_string(s.invalid_runs) + " invalid; " +
                  std::to_string(s.rejected_draws) + " initial-state draws rejected)\n";
  t += "  true-error barrier violation, any channel: " + ci(s.any_violation) + "\n";
  for (const auto& c : s.channels) {
    t += "    " + c.channel + ": " + ci(c.violation) + (c.inconclusive ? ", " + std::to_string(c.inconclusive) + " inconclusive" : "") +
         "; measured crossing " + ci(c.measured_crossing) + "\n";
  }
  t += "  measured-error crossing, any channel: " + ci(s.any_measured_crossing) + "\n";
  if (s.transition_failure) t += "  transition failed: " + ci(*s.transition_failure) + "\n";
  if (s.any_violation.x == 0 && s.flown > 0) {
    t += "  no violation: p <= " + FormatMeasured(s.any_violation.upper_one_sided, 4) + " at 95 % (one-sided)\n";
  }
  if (s.recheck) t += "  recheck: " + s.recheck->statement + "\n";
  if (!s.worst.empty()) {
    t += "  worst run: " + std::to_string(s.worst.front().index) + " (margin " + FormatMeasured(s.worst.front().margin, 4) + ", " +
         s.worst.front().channel + ")\n";
  }
  return t;
}

}  // namespace tricert::montecarlo
