// The barrier certificate for the firmware's arithmetic (firmware/arithmetic_certificate.h).
#include "firmware/arithmetic_certificate.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/errors.h"
#include "common/rng.h"
#include "firmware/record_inputs.h"
#include "sim/scenario.h"

namespace tricert::firmware {
namespace {

sim::Scenario HoverCertify() { return sim::LoadScenario(TRICERT_SOURCE_DIR "/scenarios/hover_certify.toml"); }

TEST(ArithmeticCertificate, Float32MovesTheRollBoundByLittleAndStaysCertified) {
  verify::ProveRequest q;
  q.channel = "roll";
  const ArithmeticCertificate c = CertifyArithmetic(HoverCertify(), q, sim::ControllerArithmetic::kFloat32);
  ASSERT_TRUE(c.errors.rigorous);
  EXPECT_EQ(c.errors.undecided_fraction, 0.0);
  EXPECT_EQ(c.errors.hazards, 0u);
  EXPECT_GT(c.errors.input_error, 0.0);  // the rounding is never nothing
  // float32 over roll inputs of magnitude ~10 rad/s^2: well under 1e-2 rad/s^2.
  EXPECT_LT(c.errors.input_error, 1e-2);
  ASSERT_TRUE(c.exact_bound.has_value());
  ASSERT_TRUE(c.firmware_bound.has_value());
  EXPECT_TRUE(c.firmware_in_box);
  // The disturbances only grow: the bound cannot shrink; it moves by less than 1e-3 rad.
  EXPECT_GE(*c.firmware_bound, *c.exact_bound);
  EXPECT_LT(*c.firmware_bound - *c.exact_bound, 1e-3);
  EXPECT_EQ(c.firmware.problem.input_error, c.errors.input_error);
  EXPECT_EQ(c.firmware.problem.xi, q.xi + c.errors.xi_extra);
}

// The enclosure's nu bounds what float32 computes: sampled points of the box (each input a
// float) never show a larger moment error against MPFR.
TEST(ArithmeticCertificate, Float32InputErrorContainsSampledErrors) {
  const sim::Scenario s = HoverCertify();
  verify::ProveRequest q;
  q.channel = "roll";
  q.eps = 0.1;  // |e1| <= 0.9 kb: off the barrier clamp at 0.95 kb (decided everywhere)
  const ArithmeticErrors e = ChannelArithmeticErrors(s, q, sim::ControllerArithmetic::kFloat32);
  ASSERT_EQ(e.undecided_fraction, 0.0);
  FlightParams p = ParamsFor(s, "");
  p.allocate = 0;
  const double j = p.controller.inertia_kg_m2[0];
  const FlightStep<float> f(p);
  const FlightStep<Mpfr> m(p);
  const auto lo = ToArray(e.box_lo), hi = ToArray(e.box_hi);
  const CounterRng rng(3, 9);
  double worst = 0.0;
  for (int k = 0; k < 2000; ++k) {
    std::array<double, kInputFields> x{};
    for (std::size_t i = 0; i < x.size(); ++i) {
      x[i] = lo[i] + rng.Uniform(static_cast<std::uint64_t>(k) * 16 + i / 4, i % 4) * (hi[i] - lo[i]);
    }
    const StepInput<float> xf = ConvertInput<float>(FromArray(x));
    const double mf = static_cast<double>(f(xf).moment_Nm[0]);
    const double mm = static_cast<double>(m(ConvertInput<Mpfr>(xf)).moment_Nm[0]);
    worst = std::max(worst, std::abs(mf - mm) / j);
  }
  EXPECT_GT(worst, 0.0);
  EXPECT_LE(worst, e.input_error);
  std::printf("float32 roll input error: sampled worst %.3g, enclosure %.3g rad/s^2 (ratio %.1f)\n", worst,
              e.input_error, e.input_error / worst);
}

TEST(ArithmeticCertificate, Q15_16IsSampledAndLabelledSo) {
  verify::ProveRequest q;
  q.channel = "roll";
  const ArithmeticCertificate c = CertifyArithmetic(HoverCertify(), q, sim::ControllerArithmetic::kQ15_16);
  EXPECT_FALSE(c.errors.rigorous);
  // Q15.16's LSB is 1.5e-5: its moment error is far above float32's.
  EXPECT_GT(c.errors.input_error, 1e-4);
  ASSERT_TRUE(c.exact_bound && c.firmware_bound);
  EXPECT_GT(*c.firmware_bound, *c.exact_bound);
}

TEST(ArithmeticCertificate, RefusesPositionChannelsAndAGivenInputError) {
  verify::ProveRequest q;
  q.channel = "altitude";
  EXPECT_THROW(CertifyArithmetic(HoverCertify(), q, sim::ControllerArithmetic::kFloat32), ConfigError);
  q.channel = "roll";
  q.input_error = 0.1;
  EXPECT_THROW(CertifyArithmetic(HoverCertify(), q, sim::ControllerArithmetic::kFloat32), ConfigError);
}

}  // namespace
}  // namespace tricert::firmware
