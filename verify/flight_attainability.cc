#include "verify/flight_attainability.h"

#include <stdexcept>

#include "controller/allocation.h"

namespace tricert::verify {

TrajectoryAttainability CheckFlightAttainability(const sim::Scenario& scenario, const sim::SimulationResult& r,
                                                 const TrajectoryCheckOptions& options) {
  if (r.samples.empty()) throw std::invalid_argument("CheckFlightAttainability: the flight has no recorded samples");
  std::vector<AttainabilityQuery> q;
  q.reserve(r.samples.size());
  for (const sim::Sample& s : r.samples) {
    // The last sample repeats the time of the one before when a flight stopped exactly on
    // a sample; the check needs strictly increasing times.
    if (!q.empty() && !(s.t > q.back().t_s)) continue;
    q.push_back({s.t, s.collective_tilt_rad, s.u1_N, s.airspeed_m_s, s.moment_Nm});
  }
  return CheckTrajectoryAttainability(controller::FromVehicle(scenario.vehicle), q, options);
}

}  // namespace tricert::verify
