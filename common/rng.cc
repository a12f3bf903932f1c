#include "common/rng.h"

#include <cmath>
#include <numbers>

namespace tricert {

double CounterRng::Normal(std::uint64_t k) const noexcept {
  const double u1 = Uniform(k, 0);
  const double u2 = Uniform(k, 1);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace tricert
