// Tests of verify/certificate.h: the invariant-set certificate a closed decay proof gives.

#include "verify/certificate.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/common/compare.h"
#include "verify/lyapunov.h"

namespace tricert::verify {
namespace {

using tricert::testing::CompareNear;

/// IAOBS_PAPER (Table 3) roll on the stated box (kb 0.35, |e1| <= 0.95 kb, E2 = D = F = 1, xi = r_d = 0.5).
DecayProblem Stated(double rho) {
  DecayProblem p;
  p.gains = {7.4261, 4.2764, 1.3285, 0.2265};
  p.rho = rho;
  p.m = PaperM(p.xi, p.r_d);
  return p;
}

TEST(CertificateTest, ASmallStartInsideAClosedProofIsCertified) {
  // GIVEN a closed proof at rho 1.5 (the exact V' allows up to ~1.73) and V(0) = 0.01
  const DecayProblem p = Stated(1.5);
  const ProofResult proof = ProveDecay(p);
  ASSERT_TRUE(proof.Proved());
  const InvariantCertificate c = CertifyInvariantSet(p, proof, 0.01);
  // THEN the level is M/rho (> V(0)), its sublevel set fits the box, and the bound is the
  // tangent bound of that level, below kb
  EXPECT_EQ(c.level, p.m / p.rho);
  EXPECT_TRUE(c.contained);
  EXPECT_TRUE(c.certified);
  EXPECT_EQ(c.e1_bound, TangentBlfErrorBound(p.m / p.rho, p.kb));
  EXPECT_LT(c.e1_bound, p.kb * (1 - p.eps));
  EXPECT_EQ(c.other_extent, std::sqrt(2 * c.level));
  // the paper's log-BLF bound at the same level is another number (it does not follow
  // from the tangent BLF, doc 01 s5), here the looser one
  EXPECT_TRUE(CompareNear(c.e1_bound_log_paper, LogBlfErrorBound(c.level, p.kb), 0.0, 0.0));
  EXPECT_GT(c.e1_bound_log_paper, c.e1_bound);
}

TEST(CertificateTest, ALargeStartOrAnOpenProofIsNotCertified) {
  const DecayProblem p = Stated(1.5);
  const ProofResult proof = ProveDecay(p);
  // V(0) = 1: sqrt(2) > 1 in e2, dtilde, ef: the set leaves the box
  const InvariantCertificate big = CertifyInvariantSet(p, proof, 1.0);
  EXPECT_EQ(big.level, 1.0);
  EXPECT_FALSE(big.contained);
  EXPECT_FALSE(big.certified);
  EXPECT_NE(big.why.find("outside the proved box"), std::string::npos) << big.why;
  // the paper's rho 0.3285: M/rho = 0.571 reaches |e1| = 0.342 > 0.3325
  const DecayProblem paper = Stated(0.3285);
  const InvariantCertificate at_paper = CertifyInvariantSet(paper, ProveDecay(paper), 1e-9);
  EXPECT_TRUE(at_paper.proved);
  EXPECT_FALSE(at_paper.contained);
  EXPECT_GT(at_paper.e1_extent, paper.kb * (1 - paper.eps));
  // a refuted proof (rho = 3 c_a) certifies nothing
  const DecayProblem bad = Stated(3 * 7.4261);
  const InvariantCertificate refuted = CertifyInvariantSet(bad, ProveDecay(bad), 0.01);
  EXPECT_FALSE(refuted.proved);
  EXPECT_FALSE(refuted.certified);
  // rho = 0 gives no invariant level at all
  const InvariantCertificate zero = CertifyInvariantSet(Stated(0.0), ProofResult{}, 0.01);
  EXPECT_FALSE(zero.certified);
  EXPECT_NE(zero.why.find("rho"), std::string::npos);
}

TEST(CertificateTest, AssumptionsAreComparedWithTheFlight) {
  const DecayProblem p = Stated(1.5);
  EnvelopeReport flight;
  flight.xi_observed = 0.3;
  flight.r_d_observed = 0.2;
  flight.v0 = 1e-6;
  EXPECT_TRUE(CheckAssumptions(p, flight).held);
  flight.input_mismatch_max = 1e-3;  // the law's input not applied as commanded
  EXPECT_FALSE(CheckAssumptions(p, flight).held);
  DecayProblem with_error = p;  // ... unless the problem allows that much input error
  with_error.input_error = 1e-3;
  EXPECT_TRUE(CheckAssumptions(with_error, flight).held);
  EXPECT_EQ(CheckAssumptions(with_error, flight).input_mismatch_assumed, 1e-3);
  with_error.input_error = 0.9e-3;
  EXPECT_FALSE(CheckAssumptions(with_error, flight).held);
  flight.input_mismatch_max = 0.0;
  flight.r_d_observed = 0.51;
  const AssumptionCheck a = CheckAssumptions(p, flight);
  EXPECT_FALSE(a.held);
  EXPECT_EQ(a.r_d_assumed, 0.5);
  EXPECT_EQ(a.v0_flight, 1e-6);
}

}  // namespace
}  // namespace tricert::verify
