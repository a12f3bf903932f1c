#pragma once
/// @file
/// index.html of `tricert report`, rendered from the report document (result.json) alone:
/// self-contained (inline CSS, the plots as SVG files beside it under plots/, no network
/// fetch, no external script), readable printed. First screen: the report's verdict, the
/// configuration checked, the tally and every deciding requirement that did not pass with
/// its reason, and the stages. Then the paper's claims one by one with what this run found,
/// the paper's figures redrawn from this run, each flight's plots, the Monte-Carlo
/// histograms, the traceability table (requirement -> check -> evidence -> verdict) and the
/// provenance. A small inline script records, once the page has loaded, each image that did
/// not load and each script error in <body data-...> attributes, so that a headless
/// browser's DOM dump shows them (tests/reports/browser_test.cc).

#include <string>

#include <nlohmann/json.hpp>

namespace tricert::reports {

std::string HtmlReport(const nlohmann::ordered_json& doc);

}  // namespace tricert::reports
