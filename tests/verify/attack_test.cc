// Tests of verify/attack.h against verify/peak_gain.h: the attack is a lower bound of the
// worst case, the certificate an upper bound (issue 16 part 1), over random gains inside the
// gain conditions; and tricert prove's pipeline with both on hover_certify.toml.

#include "verify/attack.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

#include "common/errors.h"
#include "common/rng.h"
#include "reports/proof_writer.h"
#include "sim/scenario.h"
#include "tests/common/compare.h"
#include "verify/peak_gain.h"
#include "verify/prove.h"

namespace tricert::verify {
namespace {

using tricert::testing::CompareNear;

DecayProblem Problem(const controller::ChannelGains& g, double kb, double xi, double r_d) {
  DecayProblem p;
  p.gains = g;
  p.kb = kb;
  p.xi = xi;
  p.r_d = r_d;
  return p;
}

/// A coarser resolution for the many random cases (the bound stays rigorous: only its gap
/// to the attack grows, to ~1e-4).
PeakGainOptions Coarse() {
  PeakGainOptions o;
  o.step_scale = 1e-2;
  o.tail_fraction = 1e-5;
  return o;
}

AttackOptions Quick() {
  AttackOptions o;
  o.telegraph_runs = 1;
  return o;
}

TEST(AttackTest, CertifiedBoundIsAboveEveryAttackOverRandomGains) {
  // GIVEN random gains inside the gain conditions (c_a in [0.5, 15], c_b in [0.6, 15], l in
  // [1.05, 15], tau in [0.02, 1.5]), kb in [0.2, 1], xi, r_d in [0, 1], half of them from a
  // random start inside 0.2 kb
  const CounterRng rng(16, 1);
  const auto uniform = [&](std::uint64_t k, std::uint64_t j, double lo, double hi) { return lo + (hi - lo) * rng.Uniform(k, j); };
  int certified = 0, tight = 0;
  constexpr int kCases = 10;
  for (int k = 0; k < kCases; ++k) {
    const auto u = static_cast<std::uint64_t>(2 * k);
    const controller::ChannelGains g{uniform(u, 0, 0.5, 15), uniform(u, 1, 0.6, 15), uniform(u, 2, 1.05, 15),
                                     uniform(u, 3, 0.02, 1.5)};
    const DecayProblem p = Problem(g, uniform(u + 1, 0, 0.2, 1.0), uniform(u + 1, 1, 0, 1), uniform(u + 1, 2, 0, 1));
    DecayPoint x0{};
    if (k % 2 == 1) {
      x0 = {uniform(u + 1, 3, -0.2, 0.2) * p.kb, uniform(u, 0, -0.2, 0.2), uniform(u, 1, -0.2, 0.2), uniform(u, 2, -0.2, 0.2)};
    }
    SCOPED_TRACE("case " + std::to_string(k) + ": c_a " + std::to_string(g.c_a) + ", c_b " + std::to_string(g.c_b) + ", l " +
                 std::to_string(g.l) + ", tau " + std::to_string(g.tau_s) + ", kb " + std::to_string(p.kb) + ", xi " +
                 std::to_string(p.xi) + ", r_d " + std::to_string(p.r_d));
    // WHEN bounded and attacked
    const PeakGainBound b = TightChannelBound(p, x0, Coarse());
    const ChannelAttack a = AttackChannel(p, x0, Quick());
    ASSERT_EQ(a.families.size(), 3u);
    if (!b.certified) {
      // (refused: E reaches kb; the reason says so)
      EXPECT_NE(b.why.find("kb"), std::string::npos) << b.why;
      continue;
    }
    ++certified;
    // THEN no attack family gets above the certified E, none crosses the barrier, and the
    // attack's e2 stays below the e2 bound
    for (const AttackFamily& f : a.families) {
      EXPECT_LE(f.max_abs_e1, b.e1_bound) << f.family << ": " << f.input;
      EXPECT_FALSE(f.crossed_barrier) << f.family;
      EXPECT_LE(f.max_abs_e2, b.e2_bound) << f.family;
    }
    EXPECT_LE(a.linear_peak_estimate, b.linear_bound * (1 + 1e-9));
    // AND where the linear part dominates (the sector term below 1% of E) the attack comes
    // within 3% of the certificate, from rest and from the random starts (bang-bang at the
    // horizon of the joint peak)
    const double sector = b.e1.inputs[2].l1_upper * b.delta;
    if (sector <= 0.01 * b.e1_bound) {
      ++tight;
      EXPECT_GE(a.max_abs_e1, 0.97 * b.e1_bound) << a.families[a.worst].family;
    }
  }
  // (the draw gives both kinds of case)
  EXPECT_GE(certified, kCases / 2);
  EXPECT_GE(tight, kCases / 2);
}

TEST(AttackTest, BangBangAttainsTheL1BoundOnANearlyLinearChannel) {
  // GIVEN the paper's IAOBS_PAPER roll gains (Table 3) with a far barrier (kb = 20: the
  // sector term is ~1e-13 of E)
  const DecayProblem p = Problem({7.4261, 4.2764, 1.3285, 0.2265}, 20.0, 0.5, 0.5);
  const PeakGainBound b = TightChannelBound(p, DecayPoint{});
  ASSERT_TRUE(b.certified) << b.why;
  const ChannelAttack a = AttackChannel(p, DecayPoint{}, Quick());
  // THEN bang-bang is the worst family and reaches the certified bound within 3e-6 (the
  // bound's tail and the attack's horizon), from below
  EXPECT_EQ(a.families[a.worst].family, "bang-bang");
  EXPECT_LE(a.max_abs_e1, b.e1_bound);
  EXPECT_TRUE(CompareNear(a.max_abs_e1, b.e1_bound, 3e-6, 0.0));
  EXPECT_TRUE(CompareNear(a.linear_peak_estimate, b.e1_bound, 3e-6, 0.0));
  // AND its switching times are those of sign(h_i(T_h - t)): none for the roll channel's
  // sign-definite responses
  EXPECT_TRUE(a.families[0].switch_times.empty());
}

TEST(AttackTest, PositionChannelsBangBangSwitchesAndStaysBelow) {
  // GIVEN the paper's IAOBS_PAPER position gains (complex poles: the impulse responses
  // change sign)
  const DecayProblem p = Problem({1.0, 2.0, 10.0, 0.2}, 1.0, 0.5, 0.5);
  const PeakGainBound b = TightChannelBound(p, DecayPoint{});
  ASSERT_TRUE(b.certified) << b.why;
  const ChannelAttack a = AttackChannel(p, DecayPoint{}, Quick());
  EXPECT_FALSE(a.families[0].switch_times.empty());
  EXPECT_LE(a.max_abs_e1, b.e1_bound);
  EXPECT_GE(a.max_abs_e1 / b.e1_bound, 0.9999);
  // AND a smaller RK4 step changes the attacked value by less than the bound's gap
  AttackOptions fine = Quick();
  fine.step_s = a.step_s / 4;
  const ChannelAttack af = AttackChannel(p, DecayPoint{}, fine);
  EXPECT_LT(std::abs(af.max_abs_e1 - a.max_abs_e1), 1e-3 * (b.e1_bound - a.max_abs_e1));
}

TEST(AttackTest, IsDeterministicInItsSeed) {
  const DecayProblem p = Problem({10.0, 5.0, 1.0, 0.5}, 0.35, 0.5, 0.5);
  AttackOptions o = Quick();
  const ChannelAttack a1 = AttackChannel(p, DecayPoint{}, o);
  const ChannelAttack a2 = AttackChannel(p, DecayPoint{}, o);
  EXPECT_EQ(a1.families[1].max_abs_e1, a2.families[1].max_abs_e1);
  EXPECT_EQ(a1.families[1].switch_times, a2.families[1].switch_times);
  o.seed = 2;
  const ChannelAttack a3 = AttackChannel(p, DecayPoint{}, o);
  EXPECT_NE(a1.families[1].switch_times, a3.families[1].switch_times);
}

TEST(AttackTest, InvalidOptionsNameTheField) {
  const DecayProblem p = Problem({10.0, 5.0, 1.0, 0.5}, 0.35, 0.5, 0.5);
  AttackOptions o;
  o.telegraph_runs = -1;
  try {
    (void)AttackChannel(p, DecayPoint{}, o);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("attack.telegraph_runs = -1"), std::string::npos) << e.what();
  }
  o = {};
  o.step_s = 1.0;
  EXPECT_THROW((void)AttackChannel(p, DecayPoint{}, o), ConfigError);
}

TEST(AttackTest, ProveReportsTheTightBoundAndTheAttackForHoverRoll) {
  // GIVEN tricert prove's pipeline on hover_certify.toml roll (a short proof: the searches off),
  // with the tool-tuned IAOBS, the paper's IAOBS_PAPER and BS
  const sim::Scenario s = sim::LoadScenario(std::string(TRICERT_SOURCE_DIR) + "/scenarios/hover_certify.toml");
  for (const char* gains : {"IAOBS", "IAOBS_PAPER", "BS"}) {
    SCOPED_TRACE(gains);
    ProveRequest q;
    q.channel = "roll";
    q.gains = gains;
    q.search_iterations = 0;
    q.attack = true;
    q.attack_options.telegraph_runs = 1;
    const ChannelProof c = ProveChannel(s, q);
    // THEN the tight bound is certified from the flight's initial state (at rest: 0), within
    // 2x of the attack and above it
    ASSERT_TRUE(c.tight.certified) << c.tight.why;
    EXPECT_EQ(c.x0[0], 0.0);
    ASSERT_TRUE(c.attack.has_value());
    EXPECT_LE(c.attack->max_abs_e1, c.tight.e1_bound);
    EXPECT_LE(c.tight.e1_bound, 2.0 * c.attack->max_abs_e1);
    // AND proof.json carries both beside the invariant-set certificates (kept)
    const auto j = reports::ProofJson(c);
    EXPECT_TRUE(j["certificate"].contains("at_rho_m"));
    EXPECT_TRUE(j["tight_bound"]["certified"].get<bool>());
    EXPECT_EQ(j["tight_bound"]["e1_bound"].get<double>(), c.tight.e1_bound);
    EXPECT_EQ(j["tight_bound"]["e1"]["inputs"].size(), 3u);
    EXPECT_EQ(j["attack"]["families"].size(), 3u);
    EXPECT_GE(j["attack"]["certified_over_attacked"].get<double>(), 1.0);
  }
  // AND without --attack there is no attack, and the JSON says null
  ProveRequest q;
  q.search_iterations = 0;
  const ChannelProof c = ProveChannel(s, q);
  EXPECT_FALSE(c.attack.has_value());
  EXPECT_TRUE(reports::ProofJson(c)["attack"].is_null());
}

}  // namespace
}  // namespace tricert::verify
