#pragma once
/// @file
/// The barrier monitor's decision (doc 02 s1): from a flight's statistics
/// (sim::ChannelSummary: max |e1|/kb of the true error over the recorded samples of each
/// checked channel, the first crossing), whether each channel stayed inside its barrier,
/// with the integration error budget (doc 02 s3) deciding whether that verdict stands.

#include <vector>

#include "sim/scenario.h"
#include "sim/simulate.h"
#include "verify/verdict.h"

namespace tricert::verify {

struct IntegrationBudget;

/// True when some checked channel's true |e1| reached kb.
bool AnyBarrierCrossed(const sim::SimulationResult& r);

/// BLF-<ch> for every channel: fail where the true |e1| reached kb, else pass; a pass
/// becomes inconclusive when the integration failed, and any verdict does when the budget
/// (if it ran) is not decisive.
std::vector<Requirement> BarrierRequirements(const sim::Scenario& scenario, const sim::SimulationResult& r,
                                             const IntegrationBudget* budget);

}  // namespace tricert::verify
