#pragma once
/// @file
/// Trim of the full plant (model/full_plant.h): hover (doc01 s8: the rear cant makes it
/// asymmetric) and wings-level flight in fixed-wing mode. A bounded Levenberg-Marquardt
/// search on a central-difference Jacobian; the actuator and attitude limits are box
/// constraints, and a trim that needs a value beyond one is reported as "no trim within
/// limits" with the limit that binds. Host code (strings, vectors).

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "model/full_plant.h"
#include "model/vehicle_params.h"

namespace tricert::model {

struct TrimResult {
  bool converged{false};          ///< true: residual below tolerance, within every limit
  /// "converged", or "no trim within limits: <binding limits>", or
  /// "did not converge: ..." when no limit binds but the search stalled.
  std::string message;
  std::vector<std::string> binding_limits;  ///< e.g. "elevon at -25.0 deg"
  FullState state{};              ///< trimmed state, actuator states equal to the command
  ActuatorCommand command{};      ///< the trim command
  /// Total body force [N] and moment [N m] at the result: all six, lateral ones included.
  Wrench residual{};
  /// max over the six of |F_i| / (m g) and |M_i| / (m g x 1 m).
  double residual_scaled{0.0};
  int iterations{0};
  /// The unknowns by name and value (SI units: rad/s, rad), in solver order.
  std::vector<std::pair<std::string, double>> unknowns;
};

/// The unknowns searched are the rotor thrusts (reported as speeds sqrt(T/kf)), since
/// dT/dw = 0 at w = 0 would stall the search at a rotor that is off.
///
/// Hover: zero velocity and rates, given collective tilt a_c and yaw. Unknowns: rotor
/// speeds w0, w1, w2, differential tilt delta (a0 = a_c + delta, a1 = a_c - delta), roll,
/// pitch. Equations: the six body force and moment components.
struct HoverTrimRequest {
  double collective_tilt_rad{0.0};  ///< a_c [rad], within the tilt range
  double yaw_rad{0.0};              ///< psi [rad]
  double attitude_limit_rad{1.0471975511965976};  ///< |phi|, |theta| bound [rad] (60 deg)
};
TrimResult SolveHoverTrim(const VehicleParams& params, const HoverTrimRequest& request = {});

/// Wings-level, straight, horizontal flight in fixed-wing mode (both tilts at pi/2, rear
/// rotor off, no wind), symmetric: unknowns the front rotor speed (both equal), the
/// elevator delta_e (eL = eR) and theta, with alpha = theta (flight path level).
/// Equations: Fx, Fz, My; the lateral residuals Fy, Mx, Mz are reported (zero by symmetry).
struct LevelTrimRequest {
  double airspeed_m_s{18.0};        ///< Va [m/s], > 0
  double yaw_rad{0.0};              ///< psi [rad]
  /// |alpha| bound [rad]; < 0: the stall, StallAngle(params.aero), the angle of maximum
  /// lift (wing-borne flight; far beyond it the "trim" would be a tail-sitter hanging on
  /// its rotors, which this request does not look for).
  double alpha_limit_rad{-1.0};
};
TrimResult SolveLevelTrim(const VehicleParams& params, const LevelTrimRequest& request);

/// One line per unknown and the residual, for logs and the README.
std::string Describe(const TrimResult& trim);

}  // namespace tricert::model
