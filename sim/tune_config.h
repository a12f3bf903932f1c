#pragma once
/// @file
/// The [tune] table of a scenario (issue 15, doc 03 "Controller tuning objective"): the
/// search box of each channel's gains, the gain set tuning starts from, the objective's
/// weights and penalty sizes and the optimiser's defaults. Read and validated with the
/// scenario (sim/scenario.cc), so that an error names the file, line and column; the tuner
/// itself is optimize/tuning.h. Host only.
///
///     [tune]
///     before = "BS"                 # the gains the search starts from; inside every box
///     effort_weight = 1.0           # w of the objective (dimensionless, see below)
///     penalty = 1000.0              # P, the size of one penalty
///     allowed_saturation_s = 0.0    # actuator saturation time allowed [s]
///     population = 30               # N of the optimiser
///     budget = 3000                 # evaluations per channel (tricert tune --budget overrides)
///     seed = 1                      # (--seed overrides)
///     attitude = { c_a = [1, 20], c_b = [0.6, 15], l = [1, 20], tau_s = [0.02, 1.0] }
///     position = { c_a = [0.2, 5], c_b = [0.6, 10], l = [1, 20], tau_s = [0.02, 1.0] }
///     roll = { l = [1, 10] }        # a channel's own box of single gains
///
/// The objective (optimize/tuning.h) of a candidate g in channel i, the other channels
/// flying the base gains:
///     J = ITAE_i(g) / ITAE_i(base) + w E_i(g) / E_i(base) + penalties,
/// E_i the integral of the channel's input squared (the moment for roll, pitch, yaw; the
/// law's virtual input v for altitude, x, y), so that the base flight scores 1 + w and w is
/// the effort's weight relative to the tracking, both dimensionless.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "controller/gains.h"

namespace tricert {
class ConfigReader;
}  // namespace tricert

namespace tricert::sim {

/// The search box of one channel's gains: lo.<gain> < hi.<gain> for c_a, c_b, l, tau_s.
struct GainBox {
  controller::ChannelGains lo;
  controller::ChannelGains hi;
  /// True when g lies in the box (bounds included).
  bool Contains(const controller::ChannelGains& g) const;
};

struct TuneConfig {
  /// The gain set the search starts from and compares against (its gains must lie in every
  /// box); the channels not being tuned fly it too. A gain set name of the scenario.
  std::string before{"BS"};
  /// Per channel (model::Channel order), the box of c_a, c_b, l, tau_s. The position-only
  /// plant uses the first three.
  std::array<GainBox, 6> box{};
  /// w >= 0: the weight of the normalised control effort against the normalised ITAE.
  double effort_weight{1.0};
  /// P > 0: the size of one penalty. A penalised candidate scores min(flight cost, P) plus
  /// P (1 + severity) per penalty that fires; the severities are in optimize/tuning.h.
  double penalty{1000.0};
  /// Seconds of actuator saturation (thrust or moment at its limit; on the full vehicle
  /// also an allocation shortfall) a flight may have before it is penalised, >= 0.
  double allowed_saturation_s{0.0};
  std::int64_t population{30};  ///< the optimiser's N, in [4, 10000]
  std::int64_t budget{1000};    ///< evaluations per channel, in [1, 10^7]
  std::uint64_t seed{1};        ///< the optimiser's seed, >= 0
  /// Penalise a commanded moment outside the attainable moment set (ATTAIN,
  /// verify/flight_attainability.h), by the time spent outside. Cascade and full plants
  /// (an error on position_only); the file's default is true on plant = "full" (the
  /// full-vehicle objective), false elsewhere.
  bool attainability{false};
  /// Penalise a candidate without the invariant-set certificate (verify/certificate.h):
  /// first the static check (the level set {V <= max(V(0), M/rho)} inside the proof's
  /// box), then the interval proof of the decay inequality at the candidate's rho and M.
  /// The file's default is true on plant = "full", false elsewhere.
  bool certificate{false};
  double certificate_xi{0.5};   ///< the certificate's assumed bound on |d'|, >= 0 (prove --xi)
  double certificate_r_d{0.5};  ///< the certificate's assumed bound on |alpha''|, >= 0 (prove --r-d)
  /// The per-evaluation proof's box budget, in [1, 10^7] (the tuned gains' final proof
  /// has `tricert prove`'s 200000).
  std::int64_t certificate_max_boxes{20000};
};

/// Reads the [tune] table (types, names, unknown keys; ranges are ValidateOrThrow's).
/// `channels`: 3 (position only) or 6 (attainability is refused on 3); `full_vehicle`
/// sets the defaults of attainability and certificate.
TuneConfig ReadTune(ConfigReader& table, int channels, bool full_vehicle);

/// The fields alone (ranges, lo < hi, the law's domain of each gain), under `where`
/// ("tune"), channel boxes as "<where>.<channel>.<gain>". The conditions against the rest
/// of the scenario (the before set, the sample period) are ValidateOrThrow(Scenario)'s.
/// `channels`: how many channels the plant flies (3 or 6).
void ValidateOrThrow(const TuneConfig& tune, std::string_view where, int channels);

}  // namespace tricert::sim
