#pragma once
/// @file
/// The report document, DIR/result.json of `tricert report` (schema tricert.report/1,
/// reports/SCHEMA.md): what the renderers (HTML, JUnit, console, plots) may assume of it.
/// They take the parsed document, never the analysis objects.

#include <string>

#include <nlohmann/json.hpp>

#include "verify/verdict.h"

namespace tricert::reports {

inline constexpr const char* kReportSchema = "tricert.report/1";

/// Throws IoError unless `doc` is a report document of this schema (names the schema found).
void CheckReportDocument(const nlohmann::ordered_json& doc);

/// The verdict of `node[key]` (verify::ParseVerdictName); throws IoError naming the key and
/// the text for anything else.
verify::Verdict VerdictField(const nlohmann::ordered_json& node, const char* key);

/// The console summary: the report's verdict, the tally, each required requirement that did
/// not pass with its reason, each stage and claim in one line.
std::string ReportSummaryText(const nlohmann::ordered_json& doc);

}  // namespace tricert::reports
