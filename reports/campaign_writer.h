#pragma once
/// @file
/// The documents of a Monte-Carlo campaign (montecarlo/): DIR/summary.json (schema
/// tricert.campaign_summary/1) and the falsification report falsify.json (schema
/// tricert.falsify/1). Serialisation only: every value comes from the typed results.
/// Neither holds wall times, thread counts or paths, so a campaign's summary is the same
/// byte for byte however it was run.

#include <nlohmann/json.hpp>

#include "montecarlo/falsify.h"
#include "montecarlo/statistics.h"

namespace tricert::reports {

nlohmann::ordered_json CampaignSummaryJson(const montecarlo::CampaignSummary& s);
/// summary.json's "recheck" block (montecarlo/recheck.h).
nlohmann::ordered_json RecheckJson(const montecarlo::RecheckReport& r);
nlohmann::ordered_json FalsifyJson(const montecarlo::Campaign& c, const montecarlo::FalsifyResult& r);

}  // namespace tricert::reports
