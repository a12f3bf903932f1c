#pragma once
/// @file
/// certificate.json of `tricert certify` (verify/cascade_certificate.h), in the verdict schema
/// (reports/verdict.h, "tricert.verdict/2"): the requirements CERT-<ch> and CERT-CASCADE, each
/// with its evidence (the channel's certified bounds and every linear gain it used; the
/// loop's hypotheses, couplings, loop gains and assumptions), the run's identity and the
/// provenance. And the console text. Serialisation only.

#include <string>

#include <nlohmann/json.hpp>

#include "sim/scenario.h"
#include "verify/cascade_certificate.h"

namespace tricert::reports {

nlohmann::ordered_json CertificateJson(const sim::Scenario& scenario, const verify::CascadeCertificate& c);

/// The console summary: one line per channel, the loop's verdict and why.
std::string CertificateText(const verify::CascadeCertificate& c);

}  // namespace tricert::reports
