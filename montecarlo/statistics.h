#pragma once
/// @file
/// The statistics a reviewer needs of a campaign (doc 04): exact (Clopper-Pearson)
/// confidence intervals of the violation probabilities, what the campaign can show before
/// it starts, quantiles and histograms of the per-run metrics, and the worst runs. The
/// beta quantiles are Boost.Math's (boost::math::ibeta_inv), not hand-written.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "montecarlo/campaign.h"
#include "montecarlo/recheck.h"
#include "montecarlo/run_record.h"

namespace tricert::montecarlo {

/// The exact binomial interval of x successes in n trials at `confidence` (two-sided:
/// lower = B(alpha/2; x, n-x+1), upper = B(1-alpha/2; x+1, n-x), with 0 and 1 at x = 0 and
/// x = n), and the one-sided upper bound B(confidence; x+1, n-x) (1 at x = n).
struct BinomialInterval {
  std::uint64_t x{0}, n{0};
  double estimate{0};  ///< x / n (0 when n = 0)
  double lower{0}, upper{1};
  double upper_one_sided{1};
};
/// Throws std::invalid_argument unless x <= n and confidence in (0, 1). n = 0 gives [0, 1].
BinomialInterval ClopperPearson(std::uint64_t x, std::uint64_t n, double confidence = 0.95);

/// The smallest p that n failure-free runs bound at `confidence` (one-sided): 1 - (1-c)^(1/n).
double SmallestBoundableP(std::uint64_t n, double confidence = 0.95);
/// Runs needed to claim p <= p0 at `confidence` with no failure: ceil(ln(1-c) / ln(1-p0)).
std::uint64_t RunsNeeded(double p0, double confidence = 0.95);
/// Chernoff-Hoeffding: runs for |p_hat - p| <= eps with probability 1 - delta:
/// ceil(ln(2/delta) / (2 eps^2)) (738 at eps = delta = 0.05).
std::uint64_t HoeffdingRuns(double eps, double delta);

/// The lines printed before a campaign starts: what n runs can show.
std::string PlanText(const Campaign& c);

struct MetricDistribution {
  std::string name;                  ///< "max_ratio_altitude", "itae_x", "rms_y", ...
  std::uint64_t count{0};            ///< finite values among the flown runs
  std::uint64_t non_finite{0};
  /// The quantiles at kQuantiles (type 7, linear between order statistics); empty when count = 0.
  std::vector<double> quantiles;
  double mean{0};
  /// kBins equal bins over [min, max] (one bin when min = max); counts.
  double bin_lo{0}, bin_hi{0};
  std::vector<std::uint64_t> bins;
};
inline constexpr std::array<double, 7> kQuantiles{0.0, 0.05, 0.25, 0.5, 0.75, 0.95, 1.0};
inline constexpr int kBins = 20;

struct ChannelStatistics {
  std::string channel;
  BinomialInterval violation;         ///< BLF-CH fail (the true error crossed kb), of the flown runs
  std::uint64_t inconclusive{0};      ///< BLF-CH inconclusive (integration budget not met or failed)
  BinomialInterval measured_crossing; ///< the measured error crossed kb
};

struct WorstRun {
  std::uint64_t index{0};
  double margin{0};                   ///< min over channels of 1 - max|e1|/kb
  std::string channel;                ///< the channel that sets it
  verify::Verdict verdict{verify::Verdict::kNotRun};
  std::vector<std::string> values;    ///< the drawn dispersion values
};

struct CampaignSummary {
  std::string name, hash, base;
  std::uint64_t runs{0}, seed{0};
  std::string controller;
  std::uint64_t flown{0}, rejected_runs{0}, invalid_runs{0};
  std::uint64_t rejected_draws{0};     ///< attempts rejected (initial state outside the barrier)
  std::uint64_t integration_failed{0}, diverged{0};
  std::array<std::uint64_t, 4> verdicts{};  ///< flown runs per flight verdict (Verdict order)
  std::vector<ChannelStatistics> channels;
  BinomialInterval any_violation;      ///< some channel's BLF fail
  BinomialInterval any_measured_crossing;
  std::optional<BinomialInterval> transition_failure;  ///< TRANS fail, with a [transition]
  double smallest_boundable_p{1};      ///< at 95 %, if no failure
  std::optional<double> target_p;
  std::optional<std::uint64_t> runs_needed;
  std::vector<MetricDistribution> metrics;
  std::vector<WorstRun> worst;         ///< the 10 smallest margins, smallest first (index breaks ties)
  std::vector<std::string> dispersion_fields;
  std::vector<std::string> invalid_examples;  ///< the first 5 invalid runs' errors
  /// The recheck of the runs with every check (montecarlo/recheck.h): set by the caller
  /// (Recheck flies; Summarise does not), written when present.
  std::optional<RecheckReport> recheck;
};

/// The summary of every run's record (sorted by index): a pure function of the rows, so the
/// same for any thread count, rank split or resume.
CampaignSummary Summarise(const Campaign& c, const std::vector<RunRecord>& records);

/// A console paragraph of the summary.
std::string SummaryText(const CampaignSummary& s);

}  // namespace tricert::montecarlo
