// Tests of the firmware numerics analysis (firmware/numerics.h) and its recorder
// (firmware/record_inputs.h): float32 against MPFR within a first-order bound derived from
// float's epsilon, the barrier hazard where float's grid puts it, the worst-input search,
// NaN propagation, the float32 closed loop of paper case 1.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "common/errors.h"
#include "common/mpfr_scalar.h"
#include "firmware/numerics.h"
#include "firmware/record_inputs.h"
#include "sim/scenario.h"

namespace {

using namespace tricert;
using namespace tricert::firmware;

const sim::Scenario& Case1() {
  static const sim::Scenario s = sim::LoadScenario("scenarios/paper_case1.toml");
  return s;
}

constexpr double kU = std::numeric_limits<float>::epsilon() / 2;  // float's unit roundoff

TEST(RecordInputs, OneInputPerControllerSampleWithTheFlownState) {
  const auto& s = Case1();
  const auto in = RecordInputs(s, "");
  const double n = s.duration_s / s.integration.sample_period_s;
  ASSERT_EQ(in.size(), static_cast<std::size_t>(std::llround(n)));
  EXPECT_EQ(in[0].dt, s.integration.sample_period_s);
  // The step recomputes the sample's state advance from its input alone: the next
  // record's state is this step's output state (double, bit for bit).
  const FlightStep<double> step(ParamsFor(s, ""));
  for (std::size_t k = 0; k + 1 < 50; ++k) {
    const auto out = step(in[k]);
    for (int i = 0; i < kMaxStates; ++i) EXPECT_EQ(out.state[i], in[k + 1].state[i]) << "sample " << k << " state " << i;
  }
}

TEST(RecordInputs, TransitionScenarioIsRefusedByName) {
  const auto s = sim::LoadScenario("scenarios/transition.toml");
  EXPECT_THROW(ParamsFor(s, ""), ConfigError);
}

// First-order bound of a channel's input term v (doc 01 s5) on float: every value the law
// forms (e1, alpha, e2, xc', dhat, the barrier term, the five-term sum) is rounded once
// with relative error <= u, and every gain is rounded once; an error propagates with the
// coefficient that multiplies it downstream. With S the sum of the magnitudes of the
// intermediate terms weighted by those coefficients, |v_float - v| <= 8 u S (8: the longest
// chain of roundings, e1 -> alpha -> e2 -> c_b e2 -> the four additions), to first order.
// The moment M = J v (J rounded: one more u) is within J 8 u S + 2 u |M|.
TEST(Numerics, FloatMomentsOnRecordedInputsWithinTheFirstOrderBound) {
  const auto& s = Case1();
  const FlightParams p = ParamsFor(s, "");
  const auto rec = RecordInputs(s, "");
  const FlightStep<float> sf(p);
  const FlightStep<Mpfr> sm(p);
  const controller::BlfController<Mpfr> cm(p.controller);
  double worst_ratio = 0;
  for (const auto& in : rec) {
    StepInput<float> f;
    StepInput<Mpfr> m;
    {
      StepInput<double> d = in;
      std::vector<double> flat;
      VisitInput(d, [&](const char*, double& v) { flat.push_back(static_cast<double>(static_cast<float>(v))); });
      std::size_t i = 0, j = 0;
      VisitInput(f, [&](const char*, float& v) { v = static_cast<float>(flat[i++]); });
      VisitInput(m, [&](const char*, Mpfr& v) { v = Mpfr(flat[j++]); });
    }
    const auto of = sf(f);
    const auto om = sm(m);
    controller::ControllerState<Mpfr> st;
    Unflatten(m.state, &st);
    controller::Reference<Mpfr> ref;
    ref.pos = m.pos;
    ref.pos_dot = m.pos_dot;
    ref.yaw = m.yaw;
    const auto out = cm.CalcOutput(m.y, ref, st);
    for (int a = 0; a < 3; ++a) {
      const int k = 3 + a;
      const auto& ch = p.controller.channels[k];
      const auto& c = out.channel[k];
      const auto& ci = out.input[k];
      auto A = [](const Mpfr& v) { return std::fabs(static_cast<double>(v)); };
      const double inv_tau = 1.0 / ch.gains.tau_s;
      const double e1 = A(c.e1), x2 = A(ci.x2), rd = A(ci.r_dot), xc = A(st.channel[k].xc), pp = A(st.channel[k].p);
      const double sarg = std::numbers::pi * e1 * e1 / (2 * ch.kb * ch.kb);
      const double barrier_gain = 1.0 + 4.0 * sarg * std::tan(std::min(sarg, 1.5));
      const double S = (1.0 + inv_tau + ch.gains.c_b) * (rd + ch.gains.c_a * e1 + xc + x2 + A(ci.x1) + A(ci.r)) + pp +
                       ch.gains.l * x2 + std::fabs(ch.a) * x2 + A(c.xc_dot) + A(c.dhat) + ch.gains.c_b * A(c.e2) +
                       A(c.barrier) * barrier_gain;
      const double J = p.controller.inertia_kg_m2[a];
      const double M = static_cast<double>(om.moment_Nm[a]);
      const double bound = J * 8.0 * kU * S + 2.0 * kU * std::fabs(M);
      const double err = std::fabs(static_cast<double>(of.moment_Nm[a]) - M);
      ASSERT_LE(err, bound) << "moment " << a << " at t = " << &in - rec.data();
      worst_ratio = std::max(worst_ratio, err / bound);
    }
  }
  EXPECT_GT(worst_ratio, 0.0);  // float does round: the bound is not vacuous
}

// The barrier term e1 / cos(pi e1^2 / (2 kb^2))^2 in float (doc 05 "Hazards"). Near kb,
// cos(s) ~ pi (1 - r) for r = |e1|/kb, and s carries about 4 roundings (the scale, two
// products, cos's argument), so the term's relative error is about 2 * 4 u s tan(s) ~
// 4 u / (1 - r): it passes 1% from 1 - r ~ 400 u and no bit is left (>= 1/2) from
// 1 - r ~ 8 u, i.e. within a handful of float spacings of kb. It never overflows: the
// smallest |cos| of a float near pi/2 (computed below on float's grid) makes the term at
// most kb / cos_min^2, far below FLT_MAX. At the clamp the bound is (5 + 8 s tan s) u.
TEST(Numerics, BarrierHazardFoundWhereFloatsGridPutsIt) {
  const auto& s = Case1();
  const FlightParams p = ParamsFor(s, "");
  const auto hz = BarrierHazards<float>(s, p);
  ASSERT_EQ(hz.size(), 6u);
  float x = static_cast<float>(std::numbers::pi / 2);
  for (int i = 0; i < 32; ++i) x = std::nextafter(x, 0.0f);
  double cos_min = 1.0;
  for (int i = 0; i < 64; ++i, x = std::nextafter(x, 2.0f)) cos_min = std::min(cos_min, std::fabs(static_cast<double>(std::cos(x))));
  for (const auto& h : hz) {
    SCOPED_TRACE(h.name);
    ASSERT_LT(h.kb / (cos_min * cos_min), static_cast<double>(std::numeric_limits<float>::max()));
    EXPECT_FALSE(h.inf_ratio.has_value());
    ASSERT_TRUE(h.lost_ratio.has_value());
    EXPECT_GE(*h.lost_ratio, 1.0 - 16 * kU);
    EXPECT_LE(*h.lost_ratio, 1.0 + 16 * kU);  // found at kb, where float must lose it
    ASSERT_TRUE(h.percent_ratio.has_value());
    EXPECT_GE(*h.percent_ratio, 1.0 - 800 * kU);
    EXPECT_LT(*h.percent_ratio, *h.lost_ratio);
    const double sc = std::numbers::pi / 2 * h.clamp_fraction * h.clamp_fraction;
    EXPECT_LE(h.rel_at_clamp, (5.0 + 8.0 * sc * std::tan(sc)) * kU);
  }
}

TEST(Numerics, SearchFindsAtLeastTheWorstSampledAndNanIsReported) {
  NumericsOptions o;
  o.samples = 200;
  o.search_starts = 2;
  o.search_evaluations = 60;
  o.closed_loop = false;
  const NumericsReport r = AnalyzeNumerics(Case1(), o);
  ASSERT_EQ(r.types.size(), 2u);  // float32, Q15.16
  EXPECT_EQ(r.types[1].type, "q15_16");
  const TypeReport& t = r.types[0];
  EXPECT_EQ(t.type, "float32");
  EXPECT_EQ(t.sampled.inputs, 200u);
  EXPECT_EQ(t.recorded.inputs, r.recorded_inputs);
  ASSERT_EQ(t.search.size(), 8u);
  for (const auto& sr : t.search) {
    SCOPED_TRACE(GroupName(sr.group));
    EXPECT_GT(sr.best_sampled, 0.0);
    EXPECT_GE(sr.found, sr.best_sampled);
    EXPECT_GT(sr.evaluations, 0u);
  }
  // A NaN in a measurement reaches the thrust and is reported as a hazard.
  bool h_case = false;
  for (const auto& c : t.nan_cases) {
    if (c.field == "h" && !c.infinity) {
      h_case = true;
      EXPECT_NE(std::find(c.nonfinite_outputs.begin(), c.nonfinite_outputs.end(), "u1"), c.nonfinite_outputs.end());
    }
  }
  EXPECT_TRUE(h_case);
  bool nan_hazard = false;
  for (const auto& h : t.hazards) {
    if (h.id == "nan") {
      nan_hazard = true;
      EXPECT_GT(h.nonfinite, 0u);
      EXPECT_NE(h.finding.find(" h,"), std::string::npos) << h.finding;
    }
  }
  EXPECT_TRUE(nan_hazard);
}

TEST(Numerics, NanInTheFullVehiclesMeasurementIsFlaggedByTheAllocation) {
  const auto s = sim::LoadScenario("scenarios/paper_case1_full_hover.toml");
  const FlightParams p = ParamsFor(s, "");
  const auto rec = RecordInputs(s, "");
  ASSERT_FALSE(rec.empty());
  const auto cases = NanCases<float>(p, rec.front());
  for (const auto& c : cases) {
    if (c.field != "h" || c.infinity) continue;
    EXPECT_FALSE(c.nonfinite_outputs.empty());
    EXPECT_TRUE(c.flagged) << "status " << c.status << " allocation " << c.allocation_status;
  }
}

// The float32 controller flies paper case 1 with the barrier kept, and its margin within
// 1200 samples x 2 u of double's: each sample's rounding (relative u of the state and of
// the output) can move the trajectory by at most that much of kb per sample to first order
// in a contracting loop, so a linear accumulation bounds it.
TEST(Numerics, Float32ClosedLoopOfCase1KeepsTheBarrierAndItsMargin) {
  const auto& s = Case1();
  const ClosedLoopFlight f = FlyClosedLoop<float>(s, "");
  EXPECT_EQ(f.barrier_double, verify::Verdict::kPass);
  EXPECT_EQ(f.barrier_t, verify::Verdict::kPass);
  const double samples = s.duration_s / s.integration.sample_period_s;
  for (int i = 0; i < 6; ++i) {
    EXPECT_GT(f.margin_t[i], 0.0) << i;
    EXPECT_NEAR(f.margin_t[i], f.margin_double[i], samples * 2 * kU) << i;
  }
  EXPECT_GT(f.max_position_diff_m, 0.0);  // float does change the flight
  EXPECT_LT(f.max_position_diff_m, 1e-3);
}

}  // namespace
