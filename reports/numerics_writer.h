#pragma once
/// @file
/// The files of `tricert numerics` (firmware/numerics.h), rendered from the typed report:
/// numerics.json (schema "tricert.numerics/<kNumericsSchemaVersion>"), numerics.md (the
/// human summary, also printed), histograms.csv, worst_inputs.csv, hazards.csv and
/// closed_loop.csv. Serialisation only; a value that is not finite is null in JSON and
/// "inf" / "nan" in CSV.

#include <string>

#include <nlohmann/json.hpp>

#include "firmware/arithmetic_certificate.h"
#include "firmware/numerics.h"

namespace tricert::reports {

nlohmann::ordered_json NumericsJson(const firmware::NumericsReport& report);
std::string NumericsMarkdown(const firmware::NumericsReport& report);
/// type,source,output,bin,upper_edge_ulps,count
std::string NumericsHistogramsCsv(const firmware::NumericsReport& report);
/// type,group,source,controller,regime,channel,output,ulps,rel,value,truth, then every input field
std::string NumericsWorstInputsCsv(const firmware::NumericsReport& report);
/// type,hazard,channel,region,threshold,threshold_unit,max_ulps,nonfinite,finding,action
std::string NumericsHazardsCsv(const firmware::NumericsReport& report);
/// type,scenario,controller,max_position_diff_m,max_attitude_diff_rad, per channel margins, verdicts
std::string NumericsClosedLoopCsv(const firmware::NumericsReport& report);

/// `tricert prove --arithmetic`: the exact and the firmware proof side by side
/// (arithmetic_certificate.json, schema "tricert.arithmetic_certificate/1"; the two full
/// proofs are written beside it by ProofJson) and its console text.
nlohmann::ordered_json ArithmeticCertificateJson(const firmware::ArithmeticCertificate& c);
std::string ArithmeticCertificateText(const firmware::ArithmeticCertificate& c);

}  // namespace tricert::reports
