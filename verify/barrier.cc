#include "verify/barrier.h"

#include <cmath>
#include <string>

#include "common/config_reader.h"
#include "model/control_plant.h"
#include "verify/budget.h"

namespace tricert::verify {

bool AnyBarrierCrossed(const sim::SimulationResult& r) {
  for (int i = 0; i < r.num_channels; ++i) {
    if (r.channels[i].first_violation_s) return true;
  }
  return false;
}

std::vector<Requirement> BarrierRequirements(const sim::Scenario& s, const sim::SimulationResult& r,
                                             const IntegrationBudget* budget) {
  std::vector<Requirement> out;
  for (int i = 0; i < r.num_channels; ++i) {
    const sim::ChannelSummary& c = r.channels[i];
    const std::string ch = model::ChannelName(i);
    const std::string unit = model::ChannelUnit(i);
    Requirement q;
    q.id = "BLF-" + ch;
    q.kind = RequirementKind::kBarrier;
    q.channel = i;
    q.requires_ = "the true |e1| of " + ch + " stays below kb = " + FormatNumber(s.kb[i]) + " " + unit +
                  " throughout the flight";
    q.source = "doc 02 s1; paper Theorem 1 (errors stay inside the barrier)";
    const std::string util = "max |e1|/kb " + FormatMeasured(c.max_barrier_ratio, 3);
    if (c.first_violation_s) {
      q.verdict = Verdict::kFail;
      q.summary = "the true |e1| reached kb = " + FormatNumber(s.kb[i]) + " " + unit + " at t = " +
                  FormatMeasured(*c.first_violation_s, 4) + " s (" + util + ")";
    } else if (!r.integration_ok) {
      q.verdict = Verdict::kInconclusive;
      q.summary = "inside the barrier up to t = " + FormatMeasured(r.t_end, 4) + " s (" + util +
                  "), where the integration failed";
    } else {
      q.verdict = Verdict::kPass;
      q.summary = "inside the barrier throughout (" + util + ")";
    }
    if (budget != nullptr && !budget->decisive) {
      q.summary += "; made inconclusive: " + budget->summary;
      q.verdict = Verdict::kInconclusive;
    }
    out.push_back(std::move(q));
  }
  return out;
}

}  // namespace tricert::verify
