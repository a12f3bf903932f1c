// Tests of controller/transition_controller.h over every scalar of the list (double, float,
// interval, MPFR): a sampled step through the transition against the double reference.
// (The transition's behaviour itself is tested in transition_manager_test.cc and, flown,
// in tests/verify/transition_test.cc.)

#include "controller/transition_controller.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "common/rng.h"
#include "controller/status.h"
#include "controller/transition_config.h"
#include "model/vehicle_params.h"
#include "tests/common/compare.h"
#include "tests/common/scalar_types.h"

namespace tricert::controller {
namespace {

using ::tricert::testing::CompareNear;
using ::tricert::testing::FromDouble;
using ::tricert::testing::Tolerance;
using ::tricert::testing::ToDouble;

constexpr double kDeg = std::numbers::pi / 180.0;

ControllerConfig ShippedController() {
  ControllerConfig c;
  for (int i = 0; i < 6; ++i) {
    c.channels[i].gains = i < 3 ? ChannelGains{1.0, 2.0, 10.0, 0.2} : ChannelGains{};
    c.channels[i].kb = i < 3 ? 1.0 : 0.35;
  }
  c.attitude_limit_rad = 23 * kDeg;
  return c;
}

template <typename T>
class TransitionControllerEveryScalarTest : public ::testing::Test {};
TYPED_TEST_SUITE(TransitionControllerEveryScalarTest, ::tricert::testing::ControllerScalars);

TYPED_TEST(TransitionControllerEveryScalarTest, StepMatchesTheDoubleReferenceInEveryPhase) {
  using T = TypeParam;
  // GIVEN the shipped controller and manager, and 200 seeded wing-borne states at 12 to
  // 22 m/s with the transition requested: the manager state (tilt, p2) drawn so that
  // hover-tilt P1, P2 and fixed-wing all occur; attitude errors within 0.6 kb
  const TransitionConfig tc = TransitionAeroFromVehicle(model::VehicleParams{});
  const ControllerConfig cc = ShippedController();
  const TransitionController<T> ctrl_t(cc, tc);
  const TransitionController<double> ctrl_d(cc, tc);
  const CounterRng rng(44, 2);
  std::uint32_t phases = 0;
  for (std::uint64_t k = 0; k < 200; ++k) {
    std::uint64_t n = 0;
    auto uni = [&](double lo, double hi) {
      const double v = lo + (hi - lo) * rng.Uniform(8 * k + n / 4, n % 4);
      ++n;
      return ToDouble(FromDouble<T>(v));  // the number T holds, for both controllers
    };
    Measurement<double> yd{};
    yd[0] = uni(29, 31);
    yd[1] = uni(-1, 1);
    yd[3] = uni(12, 22);
    yd[5] = uni(-1, 1);
    yd[6] = uni(-0.1, 0.1);
    yd[8] = uni(0.0, 0.2);
    yd[10] = uni(-0.1, 0.1);
    for (int i = 7; i < 12; i += 2) yd[i] = uni(-0.2, 0.2);
    Reference<double> rd;
    rd.pos = {30.0, 0.0, 0.0};
    rd.airspeed_m_s = 18.0;
    TransitionControllerState<double> sd = ctrl_d.InitialState(yd, rd);
    const int phase = static_cast<int>(k % 3);
    sd.manager.tilt_rad = phase == 0 ? uni(0.1, 0.6) : phase == 1 ? uni(0.8, 1.3) : tc.fixed_wing_tilt_rad;
    sd.manager.p2 = phase == 0 ? 0.0 : phase == 1 ? uni(0.1, 0.9) : 1.0;
    Measurement<T> yt;
    for (int i = 0; i < 12; ++i) yt[i] = FromDouble<T>(yd[i]);
    Reference<T> rt;
    rt.pos = {T(30), T(0), T(0)};
    rt.airspeed_m_s = T(18);
    TransitionControllerState<T> st = ctrl_t.InitialState(yt, rt);
    st.manager = {FromDouble<T>(sd.manager.tilt_rad), FromDouble<T>(sd.manager.p2)};
    // WHEN both take one sampled step of 10 ms
    const ControllerOutput<T> ot = ctrl_t.Step(T(0.01), yt, rt, &st);
    const ControllerOutput<double> od = ctrl_d.Step(0.01, yd, rd, &sd);
    // THEN they took the same branches (same phase, same limits, nothing undecided)
    ASSERT_EQ(ot.status, od.status) << "k=" << k;
    phases |= od.status & (kTransitionP1 | kTransitionP2 | kFixedWing);
    // AND the commands and the advanced states agree within epsilons of the coarser type,
    // relative to 1 + |value| (the outer loop's terms are up to ~200 N through the wing's
    // C_L and C_D; 4096 epsilons of it)
    const auto near = [&](const auto& a, double b, const char* what) {
      EXPECT_TRUE(CompareNear(a, b, 0.0, Tolerance<T>::VsDouble(4096) * (1 + std::abs(b)))) << "k=" << k << " " << what;
    };
    near(ot.u1_N, od.u1_N, "u1");
    near(ot.transition.forward_thrust_N, od.transition.forward_thrust_N, "forward thrust");
    near(ot.transition.collective_tilt_rad, od.transition.collective_tilt_rad, "tilt");
    near(ot.transition.blend, od.transition.blend, "blend");
    for (int i = 0; i < 3; ++i) {
      near(ot.moment_Nm[i], od.moment_Nm[i], "moment");
      near(ot.attitude_cmd[i], od.attitude_cmd[i], "attitude_cmd");
    }
    for (int i = 0; i < 6; ++i) near(ot.v_applied[i], od.v_applied[i], "v_applied");
    near(st.manager.tilt_rad, sd.manager.tilt_rad, "manager tilt");
    near(st.manager.p2, sd.manager.p2, "manager p2");
    for (int i = 0; i < 6; ++i) near(st.blf.channel[i].p, sd.blf.channel[i].p, "observer p");
  }
  // AND the draws covered P1, P2 and fixed-wing flight
  EXPECT_EQ(phases, std::uint32_t{kTransitionP1} | kTransitionP2 | kFixedWing);
}

}  // namespace
}  // namespace tricert::controller
