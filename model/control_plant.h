#pragma once
/// @file
/// The control-oriented plant (doc 01 section 4; the paper's eq. (2) in NED with h = -z):
/// the model the controller is designed on, integrated as a plant of its own.

#include <array>
#include <string>

#include "model/rotation.h"
#include "model/vehicle_params.h"

namespace tricert::model {

/// The six channels, in the order used everywhere (arrays, CSV columns, JSON keys).
enum Channel : int { kAltitude = 0, kX = 1, kY = 2, kRoll = 3, kPitch = 4, kYaw = 5 };
inline constexpr int kNumChannels = 6;
/// "altitude", "x", "y", "roll", "pitch", "yaw".
const char* ChannelName(int channel);
/// Unit of the channel's x1: "m" or "rad".
const char* ChannelUnit(int channel);

/// Plant state: (x1, x2) of each channel in channel order:
/// h, h', x, x', y, y' [m, m/s] (NED position with h = -z), phi, phi', theta, theta', psi,
/// psi' [rad, rad/s] (Z-Y-X Euler angles and their rates).
inline constexpr int kPlantStateSize = 12;
using PlantState = std::array<double, kPlantStateSize>;

/// How the attitude is produced.
enum class PlantKind {
  kCascade,       ///< all six channels integrated; the thrust direction is the attitude's
  kPositionOnly,  ///< Case 2: altitude, x, y only, attitude ideal (the thrust direction is
                  ///< the commanded (ux, uy)); attitude states are not integrated
};

/// Front tilt schedule: linear from start to end angle between two times (doc 01 s7),
/// constant outside. The control-oriented plant uses it only for the inertia.
struct TiltSchedule {
  double start_rad{0.0};   ///< tilt before t_start [rad], in [0, pi/2]
  double end_rad{0.0};     ///< tilt after t_end [rad], in [0, pi/2]
  double t_start_s{0.0};   ///< [s], >= 0
  double t_end_s{0.0};     ///< [s], >= t_start_s

  double TiltAt(double t) const;
  /// d(tilt)/dt [rad/s]: constant inside (t_start, t_end), zero outside.
  double RateAt(double t) const;
  /// True at the schedule's ends, where its rate jumps (integrations restart there).
  bool IsBreakpoint(double t, double tol = 1e-12) const;
};

/// The plant's inputs. Cascade: u1 and the three moments; ux, uy are ignored (the attitude
/// sets them). Position-only: u1, ux, uy; the moments are ignored.
struct PlantInput {
  double u1_N{0.0};                 ///< total thrust [N]
  double ux{0.0};                   ///< thrust direction, NED x component (doc 01 s4)
  double uy{0.0};                   ///< thrust direction, NED y component
  std::array<double, 3> moment_Nm{};///< body moments Mx, My, Mz [N m]
  /// Full vehicle, transition manager: true when the controller commands the collective
  /// tilt (instead of the scenario's [tilt] schedule) and the forward thrust.
  bool tilt_commanded{false};
  double collective_tilt_rad{0.0};  ///< front collective tilt a_c [rad]
  double forward_thrust_N{0.0};     ///< front rotors' force along +x_b in fixed-wing mode [N]
};

// ux, uy of doc 01 s4 from the attitude: ThrustDirection in model/rotation.h.

class ControlPlant {
 public:
  ControlPlant(const VehicleParams& params, const TiltSchedule& tilt, PlantKind kind);

  /// Inertia (Jx, Jy, Jz) at time t, interpolated with the front tilt (doc 01 s3).
  std::array<double, 3> InertiaAt(double t) const;
  /// dJ/dt at time t [kg m^2/s].
  std::array<double, 3> InertiaRateAt(double t) const;

  /// State derivative, doc 01 s4:
  ///   h''   = a4 h' + (cos(phi) cos(theta)/m) u1 - g + d4,   a4 = -G3/m
  ///   x''   = a5 x' + (u1/m) ux + d5,                        a5 = -G1/m
  ///   y''   = a6 y' + (u1/m) uy + d6,                        a6 = -G2/m
  ///   phi'' = a1 phi' + Mx/Jx + d1,                          a1 = -G4/Jx   (and so on)
  /// with J = J(t), and the time-varying inertia's term -J^-1 (dJ/dt) w of doc 01 s3
  /// (d(J w)/dt = M - G w), so phi'' = (-(G4 + dJx/dt) phi' + Mx)/Jx + d1.
  /// Position-only: cos(phi) cos(theta) = sqrt(1 - ux^2 - uy^2).
  /// @param d  the injected disturbances d1..d6 in channel order (altitude first).
  /// @param segment_t  a time inside the current integration segment that selects the piece
  ///        of piecewise schedules (the tilt rate jumps at the schedule's ends): every stage
  ///        of a step must see the same piece, or the error test fails at the jump. The
  ///        integration restarts at those ends (TiltSchedule::IsBreakpoint). < 0: use t.
  void CalcDerivative(double t, const PlantState& x, const PlantInput& u,
                      const std::array<double, 6>& d, PlantState* xdot,
                      double segment_t = -1.0) const;

  PlantKind kind() const { return kind_; }
  const VehicleParams& params() const { return params_; }

 private:
  VehicleParams params_;
  TiltSchedule tilt_;
  PlantKind kind_;
};

}  // namespace tricert::model
