// The controller step allocates nothing (doc 00: no heap in the step). This program replaces
// the global operator new to count allocations, so it is a test program of its own.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "controller/blf_controller.h"

#include "tests/common/allocation_counter.h"
#include "tests/common/scalar_types.h"

using tricert::testing::g_allocations;

namespace tricert::controller {
namespace {

template <typename T>
class NoHeapTest : public ::testing::Test {};
// The flight types: the MPFR type of the extended list allocates by design (host only).
TYPED_TEST_SUITE(NoHeapTest, ::tricert::testing::FlightScalars);

TYPED_TEST(NoHeapTest, StepAndContinuousFormAllocateNothing) {
  using T = TypeParam;
  // GIVEN a controller built on the host (construction may allocate; the step may not)
  ControllerConfig cfg;
  for (auto& c : cfg.channels) c.kb = 0.5;
  const BlfController<T> ctrl(cfg);
  Measurement<T> y{};
  y[0] = T(9.8);
  y[2] = T(0.3);
  y[6] = T(0.05);
  Reference<T> ref;
  ref.pos = {T(10), T(0), T(0)};
  ref.pos_dot = {T(0), T(1), T(0)};
  auto state = ctrl.InitialState(y, ref);
  // WHEN the sampled step and the continuous form run many times
  const long before = g_allocations.load();
  T sink(0);
  for (int k = 0; k < 1000; ++k) {
    y[2] += T(0.0001);
    const auto out = ctrl.Step(T(0.01), y, ref, &state);
    const auto d = ctrl.CalcStateDerivative(ctrl.CalcOutput(y, ref, state), state);
    sink += out.u1_N + d.channel[0].p;
  }
  // THEN not one allocation happened
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_TRUE(sink == sink);  // keeps the loop observable
}

}  // namespace
}  // namespace tricert::controller
