// The full plant's derivative allocates nothing (it is integrated at rtol 1e-8 in the
// closed loop). This program replaces the global operator new to count allocations, so it
// is a test program of its own.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "model/full_plant.h"

#include "tests/common/allocation_counter.h"

using tricert::testing::g_allocations;

namespace tricert::model {
namespace {

TEST(FullPlantNoHeapTest, DerivativeAndForcesAllocateNothing) {
  // GIVEN a plant with every option on (built on the host: construction may allocate)
  FullPlantOptions o;
  o.linear_damping = true;
  const FullPlant plant(VehicleParams{}, o);
  FullState x{};
  x[full_state::kU] = 12.0;
  x[full_state::kTilt0] = 0.4;
  x[full_state::kTilt0 + 1] = 0.3;
  ActuatorCommand u;
  u.rotor_speed_rad_s = {600, 610, 620};
  u.tilt_rad = {1.0, 0.9};
  u.elevon_rad = {0.1, -0.1};
  const ExternalInput ext{{1, 2, 0}, {0.5, 0, 0}, {0, 0.1, 0}};
  FullState f{};
  // WHEN the derivative and the wrench are evaluated many times
  const long before = g_allocations.load();
  double sink = 0.0;
  for (int k = 0; k < 1000; ++k) {
    x[full_state::kP] = 1e-3 * k;
    plant.CalcDerivative(x, u, ext, &f);
    sink += f[full_state::kQ] + plant.CalcForcesAndMoments(x, u, ext).total.force_N[0];
  }
  // THEN nothing was allocated
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace tricert::model
