#include "model/control_plant.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tricert::model {

const char* ChannelName(int channel) {
  static constexpr const char* kNames[kNumChannels] = {"altitude", "x",     "y",
                                                        "roll",     "pitch", "yaw"};
  return (channel >= 0 && channel < kNumChannels) ? kNames[channel] : "?";
}

const char* ChannelUnit(int channel) { return channel < kRoll ? "m" : "rad"; }

double TiltSchedule::TiltAt(double t) const {
  if (t <= t_start_s || t_end_s <= t_start_s) return t <= t_start_s ? start_rad : end_rad;
  if (t >= t_end_s) return end_rad;
  return start_rad + (end_rad - start_rad) * (t - t_start_s) / (t_end_s - t_start_s);
}

double TiltSchedule::RateAt(double t) const {
  if (t_end_s <= t_start_s || t <= t_start_s || t >= t_end_s) return 0.0;
  return (end_rad - start_rad) / (t_end_s - t_start_s);
}

bool TiltSchedule::IsBreakpoint(double t, double tol) const {
  if (end_rad == start_rad || t_end_s <= t_start_s) return false;
  return std::abs(t - t_start_s) <= tol || std::abs(t - t_end_s) <= tol;
}

ControlPlant::ControlPlant(const VehicleParams& params, const TiltSchedule& tilt,
                           PlantKind kind)
    : params_(params), tilt_(tilt), kind_(kind) {}

std::array<double, 3> ControlPlant::InertiaAt(double t) const {
  const double f = std::clamp(tilt_.TiltAt(t) / (std::numbers::pi / 2), 0.0, 1.0);
  std::array<double, 3> j{};
  for (int i = 0; i < 3; ++i) {
    j[i] = params_.inertia_rotor_mode_kg_m2[i] +
           f * (params_.inertia_fixed_wing_kg_m2[i] - params_.inertia_rotor_mode_kg_m2[i]);
  }
  return j;
}

std::array<double, 3> ControlPlant::InertiaRateAt(double t) const {
  const double f_dot = tilt_.RateAt(t) / (std::numbers::pi / 2);
  // The fraction is clamped to [0, 1] in InertiaAt; its rate is zero where it saturates.
  const double f = tilt_.TiltAt(t) / (std::numbers::pi / 2);
  std::array<double, 3> j_dot{};
  if (f < 0.0 || f > 1.0) return j_dot;
  for (int i = 0; i < 3; ++i) {
    j_dot[i] = f_dot * (params_.inertia_fixed_wing_kg_m2[i] - params_.inertia_rotor_mode_kg_m2[i]);
  }
  return j_dot;
}

void ControlPlant::CalcDerivative(double t, const PlantState& x, const PlantInput& u,
                                  const std::array<double, 6>& d, PlantState* xdot,
                                  double segment_t) const {
  const double m = params_.mass_kg;
  const auto& g_tr = params_.drag_translational_kg_s;
  double ux = u.ux, uy = u.uy, c = 0.0;
  if (kind_ == PlantKind::kCascade) {
    ThrustDirection(x[6], x[8], x[10], &ux, &uy);
    c = std::cos(x[6]) * std::cos(x[8]);
  } else {
    c = std::sqrt(std::max(0.0, 1.0 - ux * ux - uy * uy));
  }
  PlantState& f = *xdot;
  f[0] = x[1];
  f[1] = -g_tr[2] / m * x[1] + c / m * u.u1_N - params_.gravity_m_s2 + d[kAltitude];
  f[2] = x[3];
  f[3] = -g_tr[0] / m * x[3] + u.u1_N / m * ux + d[kX];
  f[4] = x[5];
  f[5] = -g_tr[1] / m * x[5] + u.u1_N / m * uy + d[kY];
  if (kind_ == PlantKind::kCascade) {
    const auto j = InertiaAt(t);
    const auto j_dot = InertiaRateAt(segment_t < 0.0 ? t : segment_t);
    for (int i = 0; i < 3; ++i) {
      const int k = 6 + 2 * i;
      f[k] = x[k + 1];
      f[k + 1] = (-(params_.damping_rotational_Nms[i] + j_dot[i]) * x[k + 1] + u.moment_Nm[i]) / j[i] +
                 d[kRoll + i];
    }
  } else {
    for (int k = 6; k < kPlantStateSize; ++k) f[k] = 0.0;
  }
}

}  // namespace tricert::model
