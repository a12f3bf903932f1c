#pragma once
/// @file
/// The one verdict type (doc 00, doc 02 s5) and the requirements it is decided from.
///
/// A flight's verdict is computed once, by Decide() over its requirements (those the user
/// asked for with --require; default all), and everything downstream (the exit code,
/// result.json, verdict.json, the console) reads that one value; nothing rewrites it or
/// re-derives it from JSON. A requirement that could not be decided says so
/// (kInconclusive); a required check that did not run is kNotRun, never a pass.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tricert::verify {

/// Ordered from best to worst, so that Worst() is the maximum.
enum class Verdict { kPass, kNotRun, kInconclusive, kFail };

constexpr Verdict Worst(Verdict a, Verdict b) noexcept { return a < b ? b : a; }

/// "pass", "not_run", "inconclusive", "fail" (the names the JSON documents use).
const char* VerdictName(Verdict v) noexcept;

/// The inverse of VerdictName, for renderers that read a written document (the report's
/// HTML and JUnit are rendered from result.json): nullopt for any other text. The one place
/// a verdict's name becomes the enum again; nothing else compares verdict strings.
std::optional<Verdict> ParseVerdictName(std::string_view name) noexcept;

/// Every verdict, best first (for tallies and legends).
inline constexpr Verdict kAllVerdicts[] = {Verdict::kPass, Verdict::kNotRun, Verdict::kInconclusive, Verdict::kFail};

/// What a requirement is about: selects the evidence reports/ renders for it.
enum class RequirementKind {
  kBarrier,            ///< BLF-<ch>: the true |e1| stayed below kb (doc 02 s1)
  kLyapunov,           ///< LYAP-<ch>: V(t) <= B(t) (doc 02 s1)
  kGain,               ///< GAIN-<ch>: rho > 0 (doc 01 s5, doc 02 s2)
  kIntegrationBudget,  ///< INT-BUDGET (doc 02 s3)
  kActuators,          ///< ALLOC: every commanded input produced (doc 02 s1 "Actuators")
  kAttainability,      ///< ATTAIN: commanded moments inside the attainable set (doc 02 s4)
  kTransition,         ///< TRANS: the transition completed within its stated bounds
  kCertificate,        ///< CERT-<ch>, CERT-CASCADE: the composite loop's certificate (verify/cascade_certificate.h)
};

/// One checked requirement of a flight. Its evidence lives in the typed results of the
/// flight (verify/check_flight.h) and is serialised by reports/ from `kind` and `channel`.
struct Requirement {
  std::string id;             ///< "BLF-roll", "INT-BUDGET", ...
  RequirementKind kind{RequirementKind::kBarrier};
  int channel{-1};            ///< model::Channel for per-channel kinds, else -1
  std::string requires_;      ///< what it requires, in words
  std::string source;         ///< where the requirement comes from ("paper Theorem 1", "doc 02 s3")
  Verdict verdict{Verdict::kNotRun};
  std::string summary;        ///< one line: what was found (the reason, for a non-pass)
  bool required{true};        ///< selected by --require: it decides the flight's verdict
};

/// Which requirements decide a flight (--require). Entries are requirement ids
/// ("BLF-roll", "INT-BUDGET") or families ("BLF" = every BLF-<ch>); empty = all.
class RequirementFilter {
 public:
  /// Every requirement decides.
  RequirementFilter() = default;
  /// Parses a comma-separated list ("BLF,INT-BUDGET"). Throws ConfigError naming `field`,
  /// the bad entry and the accepted ids.
  static RequirementFilter Parse(std::string_view list, std::string_view field = "--require");
  bool Selects(std::string_view id) const;
  bool all() const { return entries_.empty(); }
  const std::vector<std::string>& entries() const { return entries_; }

 private:
  std::vector<std::string> entries_;
};

/// The requirement families and the per-channel ones' names, for messages and docs.
const std::vector<std::string>& RequirementFamilies();

/// Marks each requirement required or not by the filter.
void ApplyFilter(const RequirementFilter& filter, std::vector<Requirement>* requirements);

/// The worst verdict of the required requirements (kPass when none is required).
Verdict Decide(const std::vector<Requirement>& requirements);

/// The worst verdict of the requirements of one kind, required or not (kNotRun if none).
Verdict WorstOfKind(const std::vector<Requirement>& requirements, RequirementKind kind);

}  // namespace tricert::verify
