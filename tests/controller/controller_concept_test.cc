// Tests of controller/controller_concept.h: BLF, PID and transition controllers satisfy the
// FlightController concept on every scalar of the list, and one fixture, templated on the
// concept, checks the contract the simulator relies on (sim/host_controller.h's
// ControllerAdapter) for each of them.

#include "controller/controller_concept.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <tuple>
#include <type_traits>

#include "controller/status.h"
#include "controller/transition_config.h"
#include "model/vehicle_params.h"
#include "tests/common/compare.h"
#include "tests/common/scalar_types.h"

namespace tricert::controller {
namespace {

using ::tricert::testing::CompareNear;
using ::tricert::testing::LowerBound;
using ::tricert::testing::Tolerance;
using ::tricert::testing::UpperBound;

#if defined(TRICERT_EXTENDED_SCALARS)
static_assert(ObservingFlightController<BlfController<Interval>>);
static_assert(ObservingFlightController<BlfController<Mpfr>>);
static_assert(FlightController<PidController<Interval>>);
static_assert(FlightController<PidController<Mpfr>>);
static_assert(ObservingFlightController<TransitionController<Interval>>);
static_assert(ObservingFlightController<TransitionController<Mpfr>>);
#endif
// The PID baseline has no observers: it is a FlightController, not an observing one.
static_assert(!ObservingFlightController<PidController<double>>);
// A type with the interface but a throwing step is not a FlightController.
struct ThrowingStep : BlfController<double> {
  using BlfController<double>::BlfController;
  ControllerOutput<double> Step(const double&, const Measurement<double>&, const Reference<double>&,
                                ControllerState<double>*) const;
};
static_assert(!FlightController<ThrowingStep>);
static_assert(!FlightController<ControllerConfig>);

constexpr double kMass = 9.0, kG = 9.8;

ControllerConfig Vehicle() {
  ControllerConfig c;
  for (int i = 0; i < 6; ++i) {
    c.channels[i].gains = i < 3 ? ChannelGains{1.0, 2.0, 10.0, 0.2} : ChannelGains{7.4261, 4.2764, 1.3285, 0.2265};
    c.channels[i].kb = i < 3 ? 1.0 : 0.35;
  }
  c.mass_kg = kMass;
  c.gravity_m_s2 = kG;
  return c;
}

/// How each controller is built from the shipped configuration.
template <class C>
C Make() {
  if constexpr (std::is_same_v<C, PidController<typename C::Scalar>>) {
    return C(PidGains{}, Vehicle());
  } else if constexpr (std::is_same_v<C, TransitionController<typename C::Scalar>>) {
    return C(Vehicle(), TransitionAeroFromVehicle(model::VehicleParams{}));
  } else {
    return C(Vehicle());
  }
}

/// The fixture of every flight controller: constrained on the concept, so a controller
/// that drifts from the simulator's interface fails to compile here.
template <class C>
  requires FlightController<C>
class FlightControllerContractTest : public ::testing::Test {
 protected:
  using T = typename C::Scalar;
  const C ctrl_ = Make<C>();

  static Measurement<T> Hover() {
    Measurement<T> y{};
    y[0] = T(10);
    y[10] = T(0.25);
    return y;
  }
  static Reference<T> HoverRef() {
    Reference<T> r;
    r.pos = {T(10), T(0), T(0)};
    r.yaw = T(0.25);
    return r;
  }
};

/// BLF, PID and transition controller on every scalar of the list.
template <class... Ts>
struct AllControllers;
template <class... Ts>
struct AllControllers<::testing::Types<Ts...>> {
  using type = ::testing::Types<BlfController<Ts>..., PidController<Ts>..., TransitionController<Ts>...>;
};
using ControllerTypes = AllControllers<::tricert::testing::ControllerScalars>::type;
TYPED_TEST_SUITE(FlightControllerContractTest, ControllerTypes);

TYPED_TEST(FlightControllerContractTest, HoverAtTheReferenceHoldsTheWeight) {
  using T = typename TestFixture::T;
  // GIVEN hover exactly at the reference (no airspeed requested), the controller
  // initialised there
  const auto y = TestFixture::Hover();
  const auto ref = TestFixture::HoverRef();
  const auto s = this->ctrl_.InitialState(y, ref);
  // WHEN the output is computed
  const ControllerOutput<T> out = this->ctrl_.CalcOutput(y, ref, s);
  // THEN the thrust is the weight (every error term zero: the rounding of m, g and their
  // product), no moment is asked for, and no limit, guard or undecided comparison fired
  EXPECT_TRUE(CompareNear(out.u1_N, kMass * kG, Tolerance<T>::VsDouble(4), 0.0));
  // (exactly 0 in double, float and MPFR; an interval holds 0 in a width of its rounding
  // through the loop gains, J rate_p att_p ~ 250 N m per rad: 64 epsilons of 100 N m)
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(CompareNear(out.moment_Nm[i], 0.0, 0.0, Tolerance<T>::VsDouble(64) * 100)) << i;
  }
  EXPECT_EQ(out.status, kStatusOk);
}

TYPED_TEST(FlightControllerContractTest, StepIsCalcOutputThenAdvance) {
  using T = typename TestFixture::T;
  // GIVEN a state off the reference
  Measurement<T> y = TestFixture::Hover();
  y[0] = T(9.75);
  y[2] = T(0.25);
  y[5] = T(-0.125);
  y[6] = T(0.0625);
  y[9] = T(0.125);
  const auto ref = TestFixture::HoverRef();
  auto s_step = this->ctrl_.InitialState(y, ref);
  auto s_adv = s_step;
  const T dt = T(0.01);
  // WHEN stepped, and separately output then advanced
  const ControllerOutput<T> o_step = this->ctrl_.Step(dt, y, ref, &s_step);
  const ControllerOutput<T> o_calc = this->ctrl_.CalcOutput(y, ref, s_adv);
  this->ctrl_.Advance(dt, o_calc, &s_adv);
  // THEN the outputs are the same, and so are the outputs the two advanced states give at
  // the next sample (the same operations in the same order: identical values, or for an
  // interval identical ends)
  EXPECT_EQ(o_step.status, o_calc.status);
  const ControllerOutput<T> n_step = this->ctrl_.CalcOutput(y, ref, s_step);
  const ControllerOutput<T> n_adv = this->ctrl_.CalcOutput(y, ref, s_adv);
  const auto same = [](const T& a, const T& b) {
    return LowerBound(a) == LowerBound(b) && UpperBound(a) == UpperBound(b);
  };
  EXPECT_TRUE(same(o_step.u1_N, o_calc.u1_N));
  EXPECT_TRUE(same(n_step.u1_N, n_adv.u1_N));
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(same(o_step.moment_Nm[i], o_calc.moment_Nm[i])) << i;
    EXPECT_TRUE(same(n_step.moment_Nm[i], n_adv.moment_Nm[i])) << i;
  }
  // AND the advance moved the states (the next output differs from this one)
  EXPECT_FALSE(same(n_step.moment_Nm[0], o_step.moment_Nm[0]) && same(n_step.moment_Nm[1], o_step.moment_Nm[1]));
}

}  // namespace
}  // namespace tricert::controller
