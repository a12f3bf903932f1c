#pragma once
/// @file
/// `tricert report`, the main job (issue 14): runs the stages of a report file
/// (reports/report_config.h) through the existing pipelines (verify::CompareControllers,
/// verify::CheckFlight, controller::AnalyzeGains, verify::ProveChannel, montecarlo::
/// RunCampaign), writes each stage's own evidence under --out, and states the report's
/// requirements, the paper's claims, the plots and the provenance in one document,
/// DIR/result.json (schema tricert.report/1, reports/SCHEMA.md). Everything the reader sees
/// (index.html, junit.xml, the console summary) is then rendered from that document as
/// written (reports/html_report.h), never from the objects here.
///
/// A stage either runs and gives typed results with its requirements, or does not run and
/// says why (its requirements are then not_run with that reason, never a pass).

#include <cstddef>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "reports/report_config.h"
#include "sim/simulate.h"

namespace tricert::cli {

struct ReportJobOptions {
  std::filesystem::path out;
  std::size_t max_memory_bytes{sim::kDefaultMaxMemoryBytes};
  unsigned jobs{0};  ///< stages at once (0: the machine's hardware threads)
};

/// Validates every input (each stage's scenario or campaign, gain set, channel, --require)
/// before anything flies, runs the stages (`jobs` at once) and returns the report document
/// (not yet written). Throws ConfigError for bad input, IoError, InterruptedError.
nlohmann::ordered_json RunReportJob(const reports::ReportConfig& config, const ReportJobOptions& options);

}  // namespace tricert::cli
