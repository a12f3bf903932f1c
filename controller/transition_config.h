#pragma once
/// @file
/// Host side of the transition manager (controller/transition_manager.h): validation that
/// names the field, its value and the accepted range, and the wing's coefficients taken
/// from the vehicle's parameter file. Not part of the freestanding step.

#include <string_view>

#include "controller/transition_manager.h"
#include "model/vehicle_params.h"

namespace tricert::controller {

/// Throws tricert::ConfigError "<where>.<field> = <value> <unit>: expected a value in
/// <range> <unit>" for the first issue of CheckTransitionConfig (common/validate.h).
void ValidateOrThrow(const TransitionConfig& config, std::string_view where);

/// `config` with the wing (cl0, cl_alpha, cd_p, oswald_e, the stall blend, S, aspect
/// ratio, air density) and the front pair's thrust share taken from the vehicle.
TransitionConfig TransitionAeroFromVehicle(const model::VehicleParams& params, TransitionConfig config = {});

}  // namespace tricert::controller
