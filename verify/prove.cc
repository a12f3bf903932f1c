#include "verify/prove.h"

#include <cmath>

#include "common/config_reader.h"
#include "common/errors.h"
#include "common/validate.h"
#include "model/control_plant.h"
#include "sim/simulate.h"
#include "verify/check_flight.h"

namespace tricert::verify {

namespace {


int ChannelIndex(const sim::Scenario& s, const std::string& name) {
  for (int i = 0; i < s.NumChannels(); ++i) {
    if (name == model::ChannelName(i)) return i;
  }
  return -1;
}

}  // namespace

void Validate(const ProveRequest& q, const sim::Scenario& s) {
  if (ChannelIndex(s, q.channel) < 0) {
    std::string names;
    for (int i = 0; i < s.NumChannels(); ++i) names += std::string(i ? ", " : "") + model::ChannelName(i);
    throw ConfigError("--channel " + q.channel + ": expected one of this scenario's channels (" + names + ")");
  }
  // The flags through the one validator of the scenario fields (common/validate.h).
  Check("", "--eps", q.eps, Range::Open(0, 1));
  Check("", "--e2-max", q.e2_max, Range::Positive());
  Check("", "--dtilde-max", q.dtilde_max, Range::Positive());
  Check("", "--ef-max", q.ef_max, Range::Positive());
  Check("", "--xi", q.xi, Range::NonNegative());
  Check("", "--r-d", q.r_d, Range::NonNegative());
  Check("", "--input-error", q.input_error, Range::NonNegative());
  if (q.rho) Check("", "--rho", *q.rho, Range::NonNegative());
  if (q.m) Check("", "--m", *q.m, Range::NonNegative());
  CheckInteger("", "--max-depth", q.max_depth, 1, 200);
  CheckInteger("", "--max-boxes", static_cast<std::int64_t>(q.max_boxes), 1, 1000000000);
  CheckInteger("", "--search-iterations", q.search_iterations, 0, 60);
  Check("", "search_budget.tolerance", q.search_budget.tolerance, Range::NonNegative());
  Check("", "search_budget.floor", q.search_budget.floor, Range::LeftOpen(0, 1));
  Validate(q.peak_gain, "peak_gain");
  CheckInteger("", "--attack-seed", static_cast<std::int64_t>(q.attack_options.seed), 0, INT64_MAX);
  Validate(q.attack_options, "attack");
}

ChannelProof ProveChannel(const sim::Scenario& s, const ProveRequest& q) {
  Validate(q, s);
  ChannelProof out;
  out.scenario = s.name;
  out.channel = q.channel;
  out.channel_index = ChannelIndex(s, q.channel);
  const int ch = out.channel_index;
  const sim::GainSet& g = s.Gains(q.gains);
  out.gains = g.name;
  DecayProblem& p = out.problem;
  p.gains = g.channel[ch];
  p.kb = s.kb[ch];
  p.eps = q.eps;
  p.e2_max = q.e2_max;
  p.dtilde_max = q.dtilde_max;
  p.ef_max = q.ef_max;
  p.xi = q.xi;
  p.r_d = q.r_d;
  p.input_error = q.input_error;
  out.analysis = controller::AnalyzeGains(p.gains);
  p.rho = q.rho.value_or(out.analysis.rho);
  p.m = q.m.value_or(PaperM(q.xi, q.r_d));
  ProofLimits lim;
  lim.max_depth = q.max_depth;
  lim.max_boxes = q.max_boxes;
  out.proof = ProveDecay(p, lim);  // the main proof keeps the full budget
  out.rho_search = LargestClosingRho(p, 0.0, 2.0 * p.gains.c_a, q.search_iterations, lim, q.search_budget);
  out.m_search = SmallestClosingM(p, 0.0, p.m, q.search_iterations, lim, q.search_budget);
  // The certificate needs V(0) of the scenario's initial state and, to be applicable, the
  // flight's d' and alpha'' within the assumed bounds: fly it once (continuous mode, the
  // theorem's setting) and take both from the envelope monitor.
  sim::RunOptions fo;
  fo.gains = g.name;
  fo.mode = sim::Mode::kContinuous;
  const sim::SimulationResult flight = sim::Simulate(s, fo);
  const std::vector<EnvelopeReport> envelopes = MonitorFlightEnvelopes(s, flight);
  if (static_cast<std::size_t>(ch) >= envelopes.size() || envelopes[ch].v.empty()) {
    throw SimulationError("prove: the " + q.channel + " channel's flight has fewer than 3 samples in charge");
  }
  out.flight = envelopes[ch];
  out.at_rho_m = CertifyInvariantSet(p, out.proof, out.flight.v0);
  DecayProblem pm = p;
  pm.m = out.m_search.value;
  out.at_smallest_m = CertifyInvariantSet(pm, out.m_search.at_value, out.flight.v0);
  DecayProblem pr = p;
  pr.rho = out.rho_search.value;
  if (out.rho_search.any_proved) out.at_largest_rho = CertifyInvariantSet(pr, out.rho_search.at_value, out.flight.v0);
  out.assumptions = CheckAssumptions(p, out.flight);
  // The tight bound from the same initial state as V(0): e1 of the flight's first sample,
  // e2, dtilde and ef as the envelope monitor takes them.
  out.x0 = {flight.samples.front().e1_true[ch], out.flight.e2.front(), out.flight.dtilde.front(), out.flight.ef.front()};
  out.tight = TightChannelBound(p, out.x0, q.peak_gain);
  if (q.attack) out.attack = AttackChannel(p, out.x0, q.attack_options);
  out.verdict = out.proof.Proved() ? Verdict::kPass : out.proof.counterexample ? Verdict::kFail : Verdict::kInconclusive;
  return out;
}

}  // namespace tricert::verify
