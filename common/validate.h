#pragma once
/// @file
/// The one validation helper (doc 00 "One Validate() per config struct"): a check names
/// the field path, the value, the accepted range with its open or closed ends, and the
/// unit, and throws tricert::ConfigError, e.g.
///   gains.IAOBS.roll.tau_s = -0.1 s: expected a value > 0 s
///   transition.alpha_min_rad = 0.1 rad: expected a value in (-pi/2, 0) rad
/// Ranges print readably: "> 0", ">= 0", "finite", "[0, pi/4]" (never a 1e308 bound).
/// Every config struct's host-side Validate() is written with these; the TOML reader adds
/// only the file:line:column (ConfigReader::Locate). Host only (the freestanding half, Range
/// and ConfigIssue, is common/range.h).

#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>

#include "common/errors.h"
#include "common/range.h"

namespace tricert {

/// Formats a double the way messages and reports print it (shortest round-trip form).
std::string FormatNumber(double v);
/// Formats a measured value for a sentence: `digits` significant digits ("3.79", "144.7").
std::string FormatMeasured(double v, int digits = 4);

/// The range in words: "(0, 2) s", "> 0 s", ">= 0", "< pi rad", "finite". With unit "rad"
/// an end that is a simple multiple of pi prints as one ("pi/2", "-pi/4").
std::string DescribeRange(const Range& range, std::string_view unit = {});
/// "a value in (0, 2) s", "a value > 0 s", "a finite value"; a bound taken from another
/// field adds " (bound: <bound_by>)".
std::string ExpectedValue(const Range& range, std::string_view unit = {},
                          std::string_view bound_by = {});
/// "where.field" ("field" when where is empty).
std::string JoinPath(std::string_view where, std::string_view field);

/// Throws ConfigError for where.field = value unless range.Contains(value) (NaN and +-inf
/// are never contained).
void Check(std::string_view where, std::string_view field, double value, const Range& range,
           std::string_view unit = {}, std::string_view bound_by = {});
/// An integer in [lo, hi].
void CheckInteger(std::string_view where, std::string_view field, std::int64_t value,
                  std::int64_t lo, std::int64_t hi);
/// A string that must be one of `choices`.
void CheckChoice(std::string_view where, std::string_view field, std::string_view value,
                 std::initializer_list<std::string_view> choices);
/// Throws ConfigError for a condition that is not a range (a cross-field condition in
/// words): "<where.field> = <value_text>: expected <expected>".
[[noreturn]] void FailField(std::string_view where, std::string_view field, std::string value_text,
                            std::string expected);
/// Throws the ConfigError of a freestanding check's issue, its field under `where`.
[[noreturn]] void ThrowIssue(const ConfigIssue& issue, std::string_view where);
inline void ThrowIfIssue(const ConfigIssue& issue, std::string_view where) {
  if (!issue.ok()) ThrowIssue(issue, where);
}

}  // namespace tricert
