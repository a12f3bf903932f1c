#pragma once
/// @file
/// Falsification (issue 12 item 5; as S-TaLiRo and Breach do for temporal-logic
/// requirements): instead of sampling, search the dispersion box for the run that comes
/// closest to (or crosses) a barrier. The objective is the robustness margin
///   m(x) = min over channels and time of (1 - |e1_true(t)|/kb)   (< 0: a barrier crossed),
/// minimised by pagmo2's CMA-ES (Hansen) over the box normalised to [0, 1]^D: each
/// dispersion's support, normals over mean +- 3 std, a list over its index range (the value
/// [floor(u n)]). Every evaluation is one flight of sim::Simulate without a record (the
/// cheap path; its noise is run 0's of the campaign), a point the scenario refuses (an
/// initial state outside the barrier, an invalid value) scores kRefusedMargin and counts as
/// an evaluation. The worst point is then flown once more through verify::CheckFlight for its
/// verdict, and written as a campaign of one run (every dispersion a one-value list) that
/// `tricert replay FILE --run 0` re-flies exactly. Deterministic for a seed.

#include <cstdint>
#include <string>
#include <vector>

#include "montecarlo/campaign.h"
#include "verify/check_flight.h"

namespace tricert::montecarlo {

/// The score of a point the scenario refuses (no flight): above every flown margin (<= 1).
inline constexpr double kRefusedMargin = 2.0;

struct FalsifyOptions {
  std::uint64_t budget{100};  ///< flights of the search, >= 2 population sizes
  std::uint64_t seed{1};      ///< CMA-ES seed (default: the campaign's)
  int population{0};          ///< 0: 4 + floor(3 ln D), at least 5 (CMA-ES's default)
  const std::atomic<bool>* cancel{nullptr};
};

struct FalsifyEvaluation {
  std::uint64_t index{0};   ///< evaluation number (from 0)
  double margin{0};
  double best{0};           ///< smallest margin so far
  bool refused{false};
};

struct FalsifyResult {
  std::vector<FalsifyEvaluation> history;
  std::vector<Value> worst_values;  ///< the dispersions' values at the worst point
  double worst_margin{0};
  std::uint64_t flights{0};         ///< flights of the search (refused points excluded)
  std::uint64_t first_violation_at{0};  ///< evaluation number of the first margin < 0 (0 if none, see crossed)
  bool crossed{false};
  int population{0}, generations{0};
  verify::CheckedFlight worst;      ///< the worst point, checked (its samples dropped)
};

FalsifyResult Falsify(const Campaign& c, const FalsifyOptions& options);

/// The campaign file of one run at `values` (base as an absolute path).
std::string PointCampaignText(const Campaign& c, const std::vector<Value>& values);

}  // namespace tricert::montecarlo
