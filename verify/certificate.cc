#include "verify/certificate.h"

#include <algorithm>
#include <cmath>

#include "common/config_reader.h"
#include "verify/lyapunov.h"

namespace tricert::verify {

InvariantCertificate CertifyInvariantSet(const DecayProblem& p, const ProofResult& proof, double v0) {
  InvariantCertificate c;
  c.v0 = v0;
  c.proved = proof.Proved();
  if (!(p.rho > 0.0)) {
    c.why = "rho = " + FormatNumber(p.rho) + ": no sublevel set is shown invariant without decay (rho > 0 needed)";
    return c;
  }
  if (!std::isfinite(v0)) {
    c.why = "V(0) is not finite (|e1(0)| >= kb)";
    return c;
  }
  c.level = std::max(v0, p.m / p.rho);
  c.e1_extent = TangentBlfErrorBound(c.level, p.kb);
  c.other_extent = std::sqrt(2.0 * c.level);
  const double e1_box = p.kb * (1.0 - p.eps);
  c.contained = c.e1_extent <= e1_box && c.other_extent <= p.e2_max && c.other_extent <= p.dtilde_max &&
                c.other_extent <= p.ef_max;
  c.e1_bound_log_paper = LogBlfErrorBound(c.level, p.kb);
  c.certified = c.proved && c.contained;
  if (c.certified) {
    c.e1_bound = c.e1_extent;
    c.why = "{V <= " + FormatMeasured(c.level, 4) + "} lies in the proved box: |e1(t)| <= " + FormatMeasured(c.e1_bound, 4) +
            " (" + FormatMeasured(c.e1_bound / p.kb, 4) + " kb) for all t, for every |d'| <= " + FormatNumber(p.xi) +
            ", |alpha''| <= " + FormatNumber(p.r_d) +
            (p.input_error > 0.0 ? " and |v_applied - v| <= " + FormatNumber(p.input_error) : std::string());
  } else if (!c.proved) {
    c.why = "the decay inequality was not proved over the box";
  } else {
    c.why = "{V <= " + FormatMeasured(c.level, 4) + "} reaches |e1| = " + FormatMeasured(c.e1_extent, 4) +
            " and |e2|, |dtilde|, |ef| = " + FormatMeasured(c.other_extent, 4) + ", outside the proved box (|e1| <= " +
            FormatMeasured(e1_box, 4) + ", " + FormatNumber(p.e2_max) + ", " + FormatNumber(p.dtilde_max) + ", " +
            FormatNumber(p.ef_max) + ")";
  }
  return c;
}

AssumptionCheck CheckAssumptions(const DecayProblem& p, const EnvelopeReport& flight) {
  AssumptionCheck a;
  a.xi_assumed = p.xi;
  a.r_d_assumed = p.r_d;
  a.xi_observed = flight.xi_observed;
  a.r_d_observed = flight.r_d_observed;
  a.v0_flight = flight.v0;
  a.input_mismatch_assumed = p.input_error;
  a.input_mismatch_observed = flight.input_mismatch_max;
  a.held = flight.xi_observed <= p.xi && flight.r_d_observed <= p.r_d &&
           flight.input_mismatch_max <= std::max(p.input_error, 1e-9);
  return a;
}

}  // namespace tricert::verify
