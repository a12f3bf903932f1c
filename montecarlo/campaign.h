#pragma once
/// @file
/// A Monte-Carlo campaign (doc 04): a base scenario, a number of runs, a seed and the
/// dispersions of scenario fields, loaded from TOML (format: scenarios/README.md,
/// "Campaign files").
///
/// One validation: a run's draws are written into the base scenario's parsed TOML document
/// at the fields' TOML paths and the result goes through the scenario's own loader
/// (sim::LoadScenarioFromString), so every dispersed value passes the scenario's validator
/// and any scenario field is dispersible without new code.
///
/// Determinism: run i draws dispersion d from tricert::CounterRng(seed, i) at counter
/// d + a * kAttemptStride on attempt a (attempt 0: counter d), and its noise seed from
/// counter kNoiseSeedCounter. Run i is a pure function of (seed, i, campaign file, base
/// scenario file), whatever the thread, rank or order that flies it.
///
/// Rejection (doc 04): a draw that puts the initial error outside the barrier
/// (|e1(0)| >= kb) is not clipped: every dispersion of the run is drawn again on the next
/// attempt, at most max_draws attempts; the rejected attempts are counted in the run's row
/// and the summary, and a run whose max_draws attempts were all rejected is recorded as
/// "rejected" (not flown). Any other invalid draw fails its run ("invalid"), with a typed
/// error naming the run, the field and the drawn value; the campaign goes on.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "common/errors.h"
#include "common/rng.h"
#include "sim/scenario.h"
#include "sim/simulate.h"
#include "verify/check_flight.h"

namespace tricert::montecarlo {

enum class DistributionKind { kNormal, kUniform, kTruncatedNormal, kList };
/// "normal", "uniform", "truncated_normal", "list".
const char* DistributionName(DistributionKind k) noexcept;

/// How a fixed list is sampled: one value chosen uniformly per run, or value i mod n.
enum class ListPick { kUniform, kCycle };

/// A value of a fixed list or a drawn value: a number or a string (integration.mode, ...).
using Value = std::variant<double, std::string>;
/// The value as the CSV and messages print it (numbers in shortest round-trip form).
std::string FormatValue(const Value& v);

/// One [[dispersion]] entry.
struct Dispersion {
  std::string field;  ///< TOML path in the scenario: "vehicle.mass_kg", "vehicle.inertia_rotor_mode_kg_m2[1]"
  DistributionKind kind{DistributionKind::kNormal};
  double mean{0}, std{0};  ///< normal, truncated normal (mean defaults to the nominal value)
  double lo{0}, hi{0};     ///< uniform [lo, hi); truncated normal's truncation points
  std::vector<Value> values;  ///< list
  ListPick pick{ListPick::kUniform};
  std::optional<double> nominal;  ///< the base scenario's value of the field, when a number
  std::string where;              ///< "file:line:col: " of the entry, for messages
  /// The search box of `falsify`: [lo, hi] (uniform, truncated normal), mean +- 3 std
  /// (normal), the list's index range [0, n) (list).
  double BoxLo() const;
  double BoxHi() const;
};

/// The stride of the attempts in the counter space (dispersions per campaign < this).
inline constexpr std::uint64_t kAttemptStride = 1u << 16;
/// The counter of a run's noise seed (sim::RunOptions::seed), apart from every draw.
inline constexpr std::uint64_t kNoiseSeedCounter = std::uint64_t{1} << 40;
/// The most runs a campaign's recheck re-flies (montecarlo/recheck.h): the recheck_worst
/// smallest margins and the barrier failures together, worst first.
inline constexpr int kRecheckMax = 200;

struct BaseDocument;  // the base scenario's parsed TOML (toml++ kept out of this header)

struct Campaign {
  std::filesystem::path file;       ///< the campaign file
  std::filesystem::path base_file;  ///< the base scenario (relative paths: to the campaign file)
  std::string name;                 ///< [campaign] name (default: the file's stem)
  std::uint64_t runs{0};            ///< in [1, 10^9]
  std::uint64_t seed{0};            ///< in [0, 2^63 - 1]
  std::string controller;           ///< gain set name ("" = the scenario's default), or "PID"
  std::optional<double> target_p;   ///< for the runs-needed print, in (0, 1)
  /// The integration error budget's reruns in every run (default true: a barrier verdict
  /// stands only with them, doc 02 s3). They cost about 2 extra flights per run, the
  /// tightened one the dearest (measured in scenarios/README.md).
  bool integration_budget{true};
  bool attainability{true};  ///< the ATTAIN check in every run (default true)
  /// When a run check is off (integration_budget or attainability false): after the runs,
  /// re-fly this many smallest-margin runs, and every barrier failure, with every check
  /// (montecarlo/recheck.h); in [0, kRecheckMax], 0 = no recheck.
  int recheck_worst{20};
  int max_draws{100};        ///< attempts per run before it counts as rejected, in [1, 1000]
  verify::RequirementFilter require;  ///< which requirements decide each run's verdict
  std::vector<Dispersion> dispersions;
  sim::Scenario nominal;     ///< the base scenario as loaded
  std::string hash;          ///< FNV-1a 64 of the campaign and base files' bytes, "fnv1a64:..."
  std::shared_ptr<const BaseDocument> base;
};

/// Loads and checks a campaign file and its base scenario (every dispersion's field is
/// tried at its distribution's centre through the scenario loader). Throws ConfigError with
/// file:line:col, the field, the value and what was expected.
Campaign LoadCampaign(const std::filesystem::path& path);
/// The same from text (tests); `file` stands for the file (the base is relative to it).
Campaign LoadCampaignFromString(const std::string& text, const std::filesystem::path& file);

/// A dispersion's draw for run `run` from the counter `counter` of `rng` (exact: the
/// truncated normal by the inverse CDF between its truncation points).
Value Draw(const Dispersion& d, const CounterRng& rng, std::uint64_t counter, std::uint64_t run);

/// A run's drawn values failed the scenario's validation (not the initial barrier).
class InvalidDrawError : public ConfigError {
 public:
  InvalidDrawError(std::uint64_t run, std::string field, std::string value, const ConfigError& cause);
  std::uint64_t run() const { return run_; }
  const std::string& field() const { return field_; }    ///< the dispersed field named, or the scenario's
  const std::string& value() const { return value_; }    ///< the drawn value

 private:
  std::uint64_t run_;
  std::string field_, value_;
};

enum class SetupStatus { kReady, kRejected, kInvalid };

/// What run i flies.
struct RunSetup {
  std::uint64_t index{0};
  SetupStatus status{SetupStatus::kReady};
  int attempts{1};                 ///< draws tried (rejected = attempts - 1 when ready)
  std::vector<Value> values;       ///< the drawn values of the last attempt, per dispersion
  std::optional<sim::Scenario> scenario;  ///< kReady
  sim::RunOptions options;         ///< gains, seed (the run's noise seed), no record of its own
  std::string error;               ///< kInvalid: the InvalidDrawError's message
};

/// Run i: draws, writes them into the base document, loads it. Never throws for a bad draw
/// (the status says so).
RunSetup SetupRun(const Campaign& c, std::uint64_t index);

/// A scenario with the given values of the dispersions (falsify; replay of a point): the
/// noise seed of run `noise_run`. Throws InvalidDrawError (run = noise_run), or ConfigError
/// whose info().field is under "initial." for an initial state outside the barrier.
sim::Scenario ScenarioWithValues(const Campaign& c, const std::vector<Value>& values, std::uint64_t noise_run);

/// The noise seed of run i.
std::uint64_t NoiseSeed(const Campaign& c, std::uint64_t index);

/// True when the scenario validator refused the initial state as outside the barrier
/// (|e1(0)| >= kb): the error of sim::ValidateOrThrow(Scenario) for an "initial.*" field.
bool IsInitialOutsideBarrier(const ConfigError& e);

/// The checks every run of the campaign does (threads = 1: the runs fill the cores).
verify::CheckOptions RunCheckOptions(const Campaign& c);

}  // namespace tricert::montecarlo
