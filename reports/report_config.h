#pragma once
/// @file
/// The configuration of `tricert report` (issue 14): which stages the main job runs and on
/// what, read from a TOML file (scenarios/default_report.toml; format in scenarios/README.md,
/// "Report files"). Every field is read through common/config_reader.h and checked with
/// common/validate.h: an unknown field, or one that does not apply to the stage's kind, is
/// an error with the file's line and column; stage ids are names (they become folders under
/// --out), and scenario and campaign paths are relative to the report file.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tricert::reports {

/// What a stage does. The firmware stages (issue 13: `tricert numerics`, `firmware-check`)
/// are listed so that a report names them; RunStage says they did not run until they are
/// wired in.
enum class StageKind {
  kCompare,        ///< every controller of a scenario (verify::CompareControllers)
  kFlight,         ///< one checked flight (verify::CheckFlight)
  kGains,          ///< the paper's gain conditions of one gain set (controller::AnalyzeGains)
  kProve,          ///< the interval proof of one channel (verify::ProveChannel)
  kMonteCarlo,     ///< a Monte-Carlo campaign (montecarlo::RunCampaign, Summarise, Recheck)
  kNumerics,       ///< the firmware's float32 error analysis (issue 13)
  kFirmwareCheck,  ///< the firmware build's checks (issue 13)
  kCertify,        ///< the small-gain certificate of the whole cascade (verify::CertifyCascade)
};

/// "compare", "flight", "gains", "prove", "montecarlo", "numerics", "firmware_check", "certify".
const char* StageKindName(StageKind k) noexcept;

/// Which of the paper's figures a stage's flights redraw (doc 06: "the paper's own figures
/// ... redrawn from this run as the same kind of plot").
enum class PaperFigures {
  kNone,
  kCase1,  ///< Case 1: trajectories and tracking errors of every controller (compare stages)
  kCase2,  ///< Case 2: trajectory, tracking errors and disturbance estimates (flight stages)
};
const char* PaperFiguresName(PaperFigures f) noexcept;

struct StageConfig {
  std::string id;           ///< a name (common/output_folder.h): the stage's folder under --out
  StageKind kind{StageKind::kFlight};
  std::string title;        ///< for the report ("" = the id)
  std::string where;        ///< "file:line:col: " of the stage's table, for messages
  std::filesystem::path scenario;  ///< compare, flight, gains, prove, certify: the scenario file
  std::filesystem::path campaign;  ///< montecarlo: the campaign file
  std::string gains;        ///< flight, gains, prove, certify: a gain set ("" = the scenario's default)
  /// compare: the controller whose requirements decide ("" = the scenario's default gain
  /// set); the others are the paper's baselines, reported but not deciding.
  std::string candidate;
  std::string mode;         ///< compare, flight: "continuous" | "sampled" ("" = the scenario's)
  std::optional<std::uint64_t> seed;  ///< flight: the noise seed (default: the scenario's)
  std::string require{"all"};  ///< compare, flight: --require of the deciding flights
  std::string channel{"roll"}; ///< prove
  int threads{0};           ///< montecarlo: runs at once (0: the machine's hardware threads)
  /// prove: also certify with the firmware's arithmetic, "float32" | "q15_16" ("" = no;
  /// firmware/arithmetic_certificate.h).
  std::string arithmetic;
  std::uint64_t samples{20000};  ///< numerics: envelope samples, in [0, 10^7]
  /// gains, prove, montecarlo, numerics, firmware_check: whether the stage's requirement decides the report (a
  /// baseline shown for a claim, such as the paper's "before" gains, does not).
  bool required{true};
  PaperFigures paper_figures{PaperFigures::kNone};
};

struct ReportConfig {
  std::string name;
  std::string description;
  std::filesystem::path file;
  std::string hash;         ///< of the file's bytes (FNV-1a 64, as the scenarios' hash)
  std::vector<StageConfig> stages;
};

/// Reads and checks a report file; throws ConfigError with file:line:column, the field, the
/// value and what was expected. Referenced scenario and campaign files are only checked to
/// exist here (each is read and validated by its own loader when the stage runs, before
/// anything flies: see tools/tricert/report_job.h).
ReportConfig LoadReportConfig(const std::filesystem::path& path);
/// The same from text (tests); `file` stands for the file (relative paths resolve beside it).
ReportConfig LoadReportConfigFromString(const std::string& text, const std::filesystem::path& file);

/// FNV-1a 64 of bytes, "fnv1a64:<16 hex digits>" (the provenance hash of every input file).
std::string HashBytes(std::string_view bytes);

}  // namespace tricert::reports
