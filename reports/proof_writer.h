#pragma once
/// @file
/// proof.json (schema "tricert.prove/1") of `tricert prove` (verify/prove.h). Serialisation only.

#include <nlohmann/json.hpp>

#include "verify/prove.h"

namespace tricert::reports {

nlohmann::ordered_json ProofJson(const verify::ChannelProof& proof);

}  // namespace tricert::reports
