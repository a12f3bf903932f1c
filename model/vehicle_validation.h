#pragma once
/// @file
/// Host-side validation of the vehicle's parameter file and the tilt schedule (doc 00
/// "One Validate() per config struct"): each check names the field under `where`, its
/// value, the accepted range and the unit (common/validate.h), and throws
/// tricert::ConfigError. The TOML reader (sim/scenario.h) calls these and adds only the
/// file:line:column; a vehicle built in C++ (a Monte-Carlo dispersion) is checked the same.

#include <string_view>

#include "model/control_plant.h"
#include "model/vehicle_params.h"

namespace tricert::model {

/// The ranges of the field comments of vehicle_params.h, e.g. "vehicle.tilt_min_rad =
/// 0.2 rad: expected a value in [-pi/2, 0] rad" (the tilt range contains hover, 0, and
/// fixed-wing flight, pi/2), and |Jxz| < sqrt(Jx Jz) in both inertia modes.
/// The aerodynamic coefficients (vehicle_params.h `aero`) are not checked here.
void ValidateOrThrow(const VehicleParams& params, std::string_view where);

/// start_rad and end_rad in [0, pi/2], 0 <= t_start_s <= t_end_s.
void ValidateOrThrow(const TiltSchedule& tilt, std::string_view where);

}  // namespace tricert::model
