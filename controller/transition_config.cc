// Host side of the transition manager: validation with named fields and the wing's
// coefficients from the vehicle's parameter file.

#include <cmath>
#include <string>

#include "common/validate.h"
#include "controller/transition_config.h"

namespace tricert::controller {

void ValidateOrThrow(const TransitionConfig& config, std::string_view where) {
  ThrowIfIssue(CheckTransitionConfig(config), where);
}

TransitionConfig TransitionAeroFromVehicle(const model::VehicleParams& p, TransitionConfig c) {
  const auto& a = p.aero;
  c.cl0 = a.cl0;
  c.cl_alpha = a.cl_alpha;
  c.cd_p = a.cd_p;
  c.oswald_e = a.oswald_e;
  c.blend_m_1_rad = a.blend_m_1_rad;
  c.alpha0_rad = a.alpha0_rad;
  c.wing_area_m2 = p.WingArea();
  c.aspect_ratio = p.AeroRef().AspectRatio();
  c.air_density_kg_m3 = p.air_density_kg_m3;
  // Pitch balance of the rotor map (controller/allocation.h): L2 V_f = ly T_2 with
  // ly = L3 cos(g3) + k sin(g3) (y-z cant) or L3 cos(g3) (x-z cant); thrust = V_f + cos(g3) T_2.
  const double g3 = p.rear_cant_rad, k = p.TorqueToThrustRatio();
  const double ly = p.rear_rotor_offset_m * std::cos(g3) +
                    (p.rear_cant_plane == model::RearCantPlane::kYZ ? k * std::sin(g3) : 0.0);
  c.front_thrust_share = 1.0 / (1.0 + std::cos(g3) * p.front_rotor_offset_m / ly);
  return c;
}

}  // namespace tricert::controller
