#pragma once
/// @file
/// The firmware numerics analysis (doc 05 "Analyses", issue 13 deliverables 2 and 3): what
/// the controller step as it flies (firmware/flight_step.h) computes on the chip's scalar,
/// against the 50-digit MPFR step as the ground truth and the double step as the reference.
///
/// Open loop: the step fed with input vectors recorded from the scenario's flights
/// (firmware/record_inputs.h) and sampled over the operating envelope with its boundary
/// regions; per output the error in ulps of the analysed type at the MPFR value and
/// relative, histograms, the worst inputs, and a coordinate-wise pattern search from the
/// worst sampled inputs for larger errors. Hazards: the barrier term near kb, the tilt
/// divisor, the thrust divisor, the attitude asin, NaN and inf in each input field.
/// Closed loop: every controller of the scenario flown with the controller on the analysed
/// type against double (sim::ControllerArithmetic): trajectory difference, barrier margin,
/// verdicts.
///
/// Inputs: the analysed type gets each double input rounded to it (what the chip reads);
/// the MPFR step gets that same rounded value, so the errors measure the arithmetic alone,
/// not the rounding of the inputs; the double step gets it too (its distance from MPFR is
/// the reference's own arithmetic error). Parameters (gains, limits) are cast by each type from the same doubles,
/// as the firmware casts them at start-up.
///
/// Written once over the analysed scalar T: a type joins through NumericsTraits (its name,
/// its spacing for ulps, its saturation/overflow events) and AnalysedScalars (below); the
/// closed loop needs its sim::ControllerArithmetic.

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "firmware/fixed_point.h"
#include "firmware/flight_step.h"
#include "sim/host_controller.h"
#include "sim/scenario.h"
#include "verify/verdict.h"

namespace tricert::firmware {

/// Saturation events of a scalar type over the analysis (a fixed-point type counts them per
/// thread: firmware/fixed_point.h FixedEvents; the IEEE types have none: they overflow to
/// inf, which the error statistics count as non-finite).
struct EventCounts {
  std::uint64_t overflow{0};          ///< results outside the range, saturated to it
  std::uint64_t division_by_zero{0};  ///< divisions by zero (saturated, or 0 for 0/0)
  std::uint64_t domain{0};            ///< sqrt of a negative, asin of |x| > 1, a NaN converted
};

/// THE hook of an analysed scalar type: its name, its spacing for ulps, its events and its
/// closed-loop enumerator. float32 and Q15.16 (firmware::Fixed<16>).
template <class T>
struct NumericsTraits;
template <>
struct NumericsTraits<float> {
  static constexpr const char* kName = "float32";
  static constexpr sim::ControllerArithmetic kArithmetic = sim::ControllerArithmetic::kFloat32;
  /// Spacing of float at magnitude |v|: 2^(floor(log2 |v|) - 23) for normal values, 2^-149
  /// below FLT_MIN; for |v| above FLT_MAX the spacing at FLT_MAX.
  static double Ulp(double v) noexcept {
    const double a = std::fabs(v);
    if (!(a >= static_cast<double>(std::numeric_limits<float>::min()))) return std::ldexp(1.0, -149);
    const double top = static_cast<double>(std::numeric_limits<float>::max());
    int e = 0;
    std::frexp(a < top ? a : top, &e);  // a = f 2^e, f in [0.5, 1)
    return std::ldexp(1.0, e - 1 - 23);
  }
  static EventCounts TakeEvents() noexcept { return {}; }
};
template <>
struct NumericsTraits<Fixed<16>> {
  static constexpr const char* kName = "q15_16";
  static constexpr sim::ControllerArithmetic kArithmetic = sim::ControllerArithmetic::kQ15_16;
  /// One LSB, 2^-16, at every magnitude (the format is absolute: an "ulp" of Q15.16 is its
  /// LSB, so its ulps errors are absolute errors in LSB).
  static double Ulp(double) noexcept { return std::ldexp(1.0, -16); }
  static EventCounts TakeEvents() noexcept {
    FixedEvents& e = FixedEventCounters();
    const EventCounts c{e.overflow, e.division_by_zero, e.domain};
    e.Reset();
    return c;
  }
};
/// The scalar types the analysis runs on.
using AnalysedScalars = std::tuple<float, Fixed<16>>;

/// The output groups the search and the summary report (VisitOutput names in each).
enum class OutputGroup { kU1, kMoments, kVh, kVx, kVy, kVphi, kVtheta, kVpsi };
inline constexpr int kNumGroups = 8;
const char* GroupName(OutputGroup g) noexcept;
/// The group of a VisitOutput name, if it is in one.
std::optional<OutputGroup> GroupOf(const std::string& output);

/// Where an input vector comes from.
enum class InputRegime {
  kRecorded,     ///< a controller sample of a simulated flight
  kInterior,     ///< every |e1| inside 0.9 kb, moderate rates
  kNearBarrier,  ///< one channel with |e1| in [0.9, 0.999999] kb
  kSmallThrust,  ///< the altitude channel's v_h set so that u1 is near or below its floor
  kLargeAngle,   ///< phi, theta up to 80 deg (beyond the attitude limit)
  kLargeRate,    ///< attitude rates up to 6 rad/s, velocities up to 8 m/s
  kSearch,       ///< found by the worst-input search
};
const char* RegimeName(InputRegime r) noexcept;

/// One input vector with where it came from.
struct LabelledInput {
  StepInput<double> input;
  std::string controller;  ///< the controller it is for (a gain set or "PID")
  InputRegime regime{InputRegime::kRecorded};
  int channel{-1};         ///< kNearBarrier: the channel placed near its barrier
};

/// Histogram bins of the ulps error: bin 0 exactly 0 ulps, bin 1 (0, 1], bin k in 2..32
/// (2^(k-2), 2^(k-1)], bin 33 above 2^31 ulps or not finite.
inline constexpr int kHistogramBins = 34;
int HistogramBin(double ulps) noexcept;
/// The bin's upper edge [ulps] (+inf for the last).
double HistogramUpperEdge(int bin) noexcept;

/// The error of one output over one input set.
struct OutputError {
  std::string output;            ///< VisitOutput name
  std::uint64_t count{0};        ///< inputs whose MPFR value is finite
  std::uint64_t nonfinite{0};    ///< of those, the analysed type gave NaN or inf
  double max_ulps{0}, p50_ulps{0}, p99_ulps{0};  ///< |T - MPFR| / ulp_T(MPFR), finite T
  double max_rel{0}, p99_rel{0};                 ///< |T - MPFR| / |MPFR| (MPFR != 0)
  /// |double - MPFR| in ulps of T: the reference's own distance from the truth.
  double max_reference_ulps{0};
  std::array<std::uint64_t, kHistogramBins> histogram{};
  std::size_t worst{0};          ///< index of the input of max_ulps in its set
};

/// The errors over one input set (recorded or sampled).
struct SetErrors {
  std::string source;                      ///< "recorded" | "sampled"
  std::uint64_t inputs{0};
  std::uint64_t status_mismatch{0};        ///< T's status word differs from MPFR's
  std::uint64_t allocation_status_mismatch{0};
  std::vector<OutputError> outputs;        ///< VisitOutput order
  std::array<double, kNumGroups> group_max_ulps{};
};

/// A worst input of a group.
struct WorstInput {
  OutputGroup group{OutputGroup::kU1};
  std::string source;       ///< "recorded" | "sampled" | "search"
  std::string output;       ///< the group's output with the largest error
  double ulps{0}, rel{0};
  double value{0}, truth{0};  ///< T's value and MPFR's
  LabelledInput input;
};

/// The worst-input search of one group (coordinate-wise pattern search in the envelope box,
/// from the top inputs of the sampled and recorded sets).
struct SearchResult {
  OutputGroup group{OutputGroup::kU1};
  /// The objective: ulps at max(|MPFR|, kSearchFloorFraction x the output's full scale), so
  /// that a search is not drawn to the zeros of an output, where every error is infinitely
  /// many ulps.
  double best_sampled{0};
  double found{0};
  std::uint64_t evaluations{0};
  WorstInput worst;         ///< the input found, with its raw ulps
};
inline constexpr double kSearchFloorFraction = 1e-3;

/// "All precision lost": a relative error of 1/2 or more leaves not one correct bit. (A
/// relative error above 1 needs an overestimate; near kb the type underestimates the term,
/// whose true value grows without bound, so its relative error tends to 1 from below.)
inline constexpr double kPrecisionLost = 0.5;

/// Hazard (a) of one channel: the barrier term e1 / cos(pi e1^2 / (2 kb^2))^2 evaluated
/// without its clamp, on the analysed type against MPFR, for |e1| / kb from 0.9 (1 - 10^-x,
/// x in [1, 9]) through the last 64 values of the type below kb to 16 values at and above it.
struct BarrierHazard {
  int channel{0};
  std::string name;
  double kb{0};
  double clamp_fraction{0};
  std::optional<double> inf_ratio;    ///< smallest |e1|/kb where T gave inf or NaN
  /// smallest |e1|/kb where T's relative error >= kPrecisionLost (or not finite)
  std::optional<double> lost_ratio;
  std::optional<double> percent_ratio;  ///< smallest |e1|/kb where it passed 1e-2
  double closest_ratio{0};            ///< the largest |e1|/kb below 1 the type holds
  double rel_at_closest{0};           ///< relative error there
  double barrier_at_closest{0};       ///< T's barrier term there
  double rel_at_clamp{0}, ulps_at_clamp{0};  ///< at the configured clamp fraction of kb
};

/// One hazard with its input region, what was found, and what the firmware should do.
struct Hazard {
  std::string id;           ///< "barrier", "tilt_divisor", "thrust_divisor", "asin", "nan"
  std::string region;       ///< the input region
  std::string finding;      ///< measured, in words
  std::string action;       ///< what the firmware should do
  std::optional<double> threshold;   ///< the measured boundary of the region, unit in threshold_unit
  std::string threshold_unit;
  /// The largest error of the watched outputs in the sweep, in ulps at max(|MPFR|, 1e-3 x
  /// the output's scale: thrust_max for u1, the attitude limit for the angles).
  double max_ulps{0};
  std::uint64_t nonfinite{0};  ///< sweep points where a watched output was not finite
};

/// A NaN or an inf put into one input field.
struct NanCase {
  std::string field;                      ///< VisitInput name
  bool infinity{false};                   ///< +inf (else a quiet NaN)
  std::vector<std::string> nonfinite_outputs;
  std::uint32_t status{0}, allocation_status{0};
  /// A status bit the clean input did not raise (kInputInvalid, ...): the step said so.
  bool flagged{false};
};

/// One flight with the controller on T against double.
struct ClosedLoopFlight {
  std::string scenario, controller, arithmetic;
  int num_channels{6};
  double max_position_diff_m{0};      ///< max over the samples of |(h, x, y)_T - (h, x, y)_double|
  double max_attitude_diff_rad{0};    ///< same for (phi, theta, psi)
  std::uint64_t samples_compared{0};
  /// min over the flight of 1 - |e1_true| / kb, per channel (negative: crossed).
  std::array<double, 6> margin_double{}, margin_t{};
  double max_margin_lost{0};          ///< max over channels of margin_double - margin_t
  verify::Verdict verdict_double{verify::Verdict::kNotRun}, verdict_t{verify::Verdict::kNotRun};
  verify::Verdict barrier_double{verify::Verdict::kNotRun}, barrier_t{verify::Verdict::kNotRun};
  bool verdict_changed{false};        ///< either verdict differs
};

/// The analysis of one scalar type.
struct TypeReport {
  std::string type;                   ///< NumericsTraits<T>::kName
  SetErrors recorded, sampled;
  std::vector<WorstInput> worst;      ///< per group and set: the worst input
  std::vector<SearchResult> search;   ///< per group
  std::vector<BarrierHazard> barrier;  ///< per active channel
  std::vector<Hazard> hazards;
  std::vector<NanCase> nan_cases;
  EventCounts events;                 ///< over every evaluation of the analysed type
  std::vector<ClosedLoopFlight> closed_loop;
};

struct NumericsOptions {
  /// Envelope samples (over all controllers): 60000 take about 13 s on paper_case1 (2 cores
  /// shared), under the 60 s the command is sized for.
  std::uint64_t samples{60000};
  std::uint64_t seed{1};        ///< Philox key of the sampling
  int search_starts{4};         ///< top inputs each group's search starts from
  int search_evaluations{400};  ///< evaluations per start
  bool closed_loop{true};       ///< fly the closed loops
};

/// Schema of numerics.json (reports/numerics_writer: bump on a change of its fields).
inline constexpr int kNumericsSchemaVersion = 1;

struct NumericsReport {
  std::string scenario;
  std::string file;
  NumericsOptions options;
  std::vector<std::string> controllers;     ///< analysed open loop (the step's laws)
  /// Why the open loop did not run (a [transition] scenario), else empty.
  std::string open_loop_skipped;
  std::uint64_t recorded_inputs{0};
  std::vector<TypeReport> types;            ///< one per AnalysedScalars entry
};

/// The analysis. Throws ConfigError for options out of range.
NumericsReport AnalyzeNumerics(const sim::Scenario& scenario, const NumericsOptions& options);

/// Building blocks (exposed for the tests).
/// The envelope samples: `n` inputs drawn from the recorded ones of each controller (its
/// references and states) with the errors, rates and angles placed by regime; stream j of
/// the Philox key `seed` draws sample j (deterministic, independent of n's other draws).
std::vector<LabelledInput> SampleEnvelope(const sim::Scenario& scenario, const std::vector<LabelledInput>& recorded,
                                          std::uint64_t n, std::uint64_t seed);
/// The errors of T against MPFR (and double) over a set.
template <class T>
SetErrors MeasureErrors(const sim::Scenario& scenario, const std::vector<LabelledInput>& set, const std::string& source);
/// Hazard (a) per channel of a controller.
template <class T>
std::vector<BarrierHazard> BarrierHazards(const sim::Scenario& scenario, const FlightParams& params);
/// NaN and inf in each input field of `base`.
template <class T>
std::vector<NanCase> NanCases(const FlightParams& params, const StepInput<double>& base);
/// The closed loop of one controller on T against double.
template <class T>
ClosedLoopFlight FlyClosedLoop(const sim::Scenario& scenario, const std::string& controller);

}  // namespace tricert::firmware
