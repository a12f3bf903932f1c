#include "model/trim.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <utility>

namespace tricert::model {

namespace fs = full_state;

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kTolerance = 1e-13;  // scaled residual (|F|/(m g), |M|/(m g 1 m))
constexpr int kMaxIterations = 200;

std::string Format(const char* fmt, double v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

/// A box-constrained square nonlinear system r(x) = 0, solved by Levenberg-Marquardt with
/// Marquardt's diagonal scaling, a central-difference Jacobian and projection onto the box;
/// variables at a bound whose gradient points out of the box are held (active set).
template <int N>
struct BoxSolver {
  using Vec = Eigen::Matrix<double, N, 1>;
  using Mat = Eigen::Matrix<double, N, N>;

  std::function<Vec(const Vec&)> residual;
  Vec lo, hi;
  Vec scale;  ///< typical magnitude of each unknown (finite-difference step, stall test)

  struct Outcome {
    Vec x, r;
    int iterations{0};
    bool converged{false};
    std::array<int, N> binding{};  ///< -1 at the lower bound, +1 at the upper, 0 free
  };

  Vec Clamp(const Vec& x) const { return x.cwiseMax(lo).cwiseMin(hi); }

  Mat Jacobian(const Vec& x) const {
    Mat jac;
    for (int i = 0; i < N; ++i) {
      const double h = 1e-6 * scale[i];
      Vec xp = x, xm = x;
      xp[i] += h;
      xm[i] -= h;
      jac.col(i) = (residual(xp) - residual(xm)) / (2 * h);
    }
    return jac;
  }

  std::array<int, N> Active(const Vec& x, const Vec& g) const {
    std::array<int, N> a{};
    for (int i = 0; i < N; ++i) {
      if (x[i] <= lo[i] && g[i] > 0) a[i] = -1;
      if (x[i] >= hi[i] && g[i] < 0) a[i] = +1;
    }
    return a;
  }

  Outcome Solve(const Vec& x0) const {
    Outcome out;
    out.x = Clamp(x0);
    out.r = residual(out.x);
    double cost = out.r.squaredNorm();
    double lambda = 1e-6;
    for (out.iterations = 0; out.iterations < kMaxIterations; ++out.iterations) {
      if (out.r.cwiseAbs().maxCoeff() < kTolerance) {
        out.converged = true;
        return out;
      }
      const Mat jac = Jacobian(out.x);
      const Vec g = jac.transpose() * out.r;
      const auto active = Active(out.x, g);
      const Mat a = jac.transpose() * jac;
      bool accepted = false, stalled = false;
      while (!accepted && lambda < 1e12) {
        // Held: the active bounds, plus any variable on a bound that the step would push
        // out of the box (re-solved without it, so the others' step is not distorted).
        auto held = active;
        Vec dx = Vec::Zero();
        for (int pass = 0; pass <= N; ++pass) {
          Mat m = a;
          Vec rhs = -g;
          for (int i = 0; i < N; ++i) m(i, i) += lambda * std::max(a(i, i), 1e-12);
          for (int i = 0; i < N; ++i) {
            if (held[i] == 0) continue;
            m.row(i).setZero();
            m.col(i).setZero();
            m(i, i) = 1.0;
            rhs[i] = 0.0;
          }
          dx = m.ldlt().solve(rhs);
          bool changed = false;
          for (int i = 0; i < N; ++i) {
            if (held[i] != 0) continue;
            if ((out.x[i] <= lo[i] && dx[i] < 0) || (out.x[i] >= hi[i] && dx[i] > 0)) {
              held[i] = out.x[i] <= lo[i] ? -1 : +1;
              changed = true;
            }
          }
          if (!changed) break;
        }
        const Vec x_new = Clamp(out.x + dx);
        const Vec r_new = residual(x_new);
        const double cost_new = r_new.squaredNorm();
        if (std::isfinite(cost_new) && cost_new < cost) {
          // Stalled: the step or the decrease is at the rounding level (a minimum of |r|
          // that is not a root, typically with a bound active).
          stalled = ((x_new - out.x).cwiseQuotient(scale)).cwiseAbs().maxCoeff() < 1e-15 ||
                    cost - cost_new <= 1e-14 * cost;
          out.x = x_new;
          out.r = r_new;
          cost = cost_new;
          lambda = std::max(0.2 * lambda, 1e-12);
          accepted = true;
        } else {
          lambda *= 10.0;
        }
      }
      if (!accepted || stalled) break;
    }
    out.converged = out.r.cwiseAbs().maxCoeff() < kTolerance;
    if (!out.converged) {
      // The limits that bind: at a bound, the gradient of |r|^2 pushing outward.
      out.binding = Active(out.x, Jacobian(out.x).transpose() * out.r);
    }
    return out;
  }
};

/// Residual scaling: forces by m g, moments by m g x 1 m.
Eigen::Matrix<double, 6, 1> Scaled(const VehicleParams& p, const Wrench& w) {
  const double mg = p.mass_kg * p.gravity_m_s2;
  Eigen::Matrix<double, 6, 1> r;
  for (int i = 0; i < 3; ++i) {
    r[i] = w.force_N[i] / mg;
    r[3 + i] = w.moment_Nm[i] / mg;
  }
  return r;
}

void Finish(const VehicleParams& p, const FullPlant& plant, TrimResult* t) {
  t->residual = plant.CalcForcesAndMoments(t->state, t->command).total;
  t->residual_scaled = Scaled(p, t->residual).cwiseAbs().maxCoeff();
  if (t->converged) {
    t->message = "converged";
  } else if (!t->binding_limits.empty()) {
    t->message = "no trim within limits:";
    for (std::size_t i = 0; i < t->binding_limits.size(); ++i) {
      t->message += (i ? "; " : " ") + t->binding_limits[i];
    }
  } else {
    t->message = "did not converge: no limit binds, scaled residual " +
                 Format("%.3g", t->residual_scaled);
  }
}

/// Rotor speed of a thrust, sqrt(T / kf), T >= 0.
double ThrustToSpeed(const VehicleParams& p, double thrust_N) {
  return std::sqrt(std::max(thrust_N, 0.0) / p.thrust_coeff_N_s2);
}

/// Actuator states equal to the command (a trim holds the actuators still).
void SetActuatorStates(const ActuatorCommand& c, FullState* x) {
  for (int i = 0; i < 3; ++i) (*x)[fs::kRotor0 + i] = c.rotor_speed_rad_s[i];
  for (int j = 0; j < 2; ++j) {
    (*x)[fs::kTilt0 + j] = c.tilt_rad[j];
    (*x)[fs::kElevonL + j] = c.elevon_rad[j];
  }
}

}  // namespace

TrimResult SolveHoverTrim(const VehicleParams& p, const HoverTrimRequest& req) {
  const FullPlant plant(p);
  const double ac = req.collective_tilt_rad;
  const double w_max = p.RotorMaxSpeed();
  const double t_max = p.rotor_max_thrust_N;
  // Unknowns: thrusts (not speeds: dT/dw = 0 at w = 0 would stall the search there),
  // differential tilt, roll, pitch.
  auto build = [&](const Eigen::Matrix<double, 6, 1>& z, FullState* x, ActuatorCommand* c) {
    x->fill(0.0);
    for (int i = 0; i < 3; ++i) c->rotor_speed_rad_s[i] = ThrustToSpeed(p, z[i]);
    c->tilt_rad = {ac + z[3], ac - z[3]};
    c->elevon_rad = {0.0, 0.0};
    (*x)[fs::kPhi] = z[4];
    (*x)[fs::kTheta] = z[5];
    (*x)[fs::kPsi] = req.yaw_rad;
    SetActuatorStates(*c, x);
  };
  BoxSolver<6> solver;
  solver.residual = [&](const Eigen::Matrix<double, 6, 1>& z) {
    FullState x;
    ActuatorCommand c;
    build(z, &x, &c);
    return Scaled(p, plant.CalcForcesAndMoments(x, c).total);
  };
  const double d_hi = std::min(p.tilt_max_rad - ac, ac - p.tilt_min_rad);
  const double d_lo = std::max(p.tilt_min_rad - ac, ac - p.tilt_max_rad);
  const double att = req.attitude_limit_rad;
  solver.lo << 0, 0, 0, d_lo, -att, -att;
  solver.hi << t_max, t_max, t_max, d_hi, att, att;
  solver.scale << t_max, t_max, t_max, 1, 1, 1;

  // Initial guess: the pitch balance of the vertical thrusts, level attitude.
  const double mg = p.mass_kg * p.gravity_m_s2;
  const double l2 = p.front_rotor_offset_m, l3 = p.rear_rotor_offset_m;
  const double t_rear = mg * l2 / (l2 + l3) / std::cos(p.rear_cant_rad);
  const double t_front = 0.5 * mg * l3 / (l2 + l3) / std::max(std::cos(ac), 0.1);
  Eigen::Matrix<double, 6, 1> z0;
  z0 << t_front, t_front, t_rear, 0, 0, 0;
  const auto sol = solver.Solve(z0);

  TrimResult t;
  build(sol.x, &t.state, &t.command);
  t.converged = sol.converged;
  t.iterations = sol.iterations;
  const char* rotor_names[3] = {"FL", "FR", "rear"};
  for (int i = 0; i < 3; ++i) {
    t.unknowns.emplace_back(std::string("w") + char('0' + i) + "_rad_s", t.command.rotor_speed_rad_s[i]);
    if (sol.binding[i] > 0) t.binding_limits.push_back(std::string("rotor ") + rotor_names[i] + Format(" at max speed (%.1f rad/s)", w_max));
    if (sol.binding[i] < 0) t.binding_limits.push_back(std::string("rotor ") + rotor_names[i] + " off (0 rad/s)");
  }
  t.unknowns.emplace_back("delta_rad", sol.x[3]);
  t.unknowns.emplace_back("phi_rad", sol.x[4]);
  t.unknowns.emplace_back("theta_rad", sol.x[5]);
  if (sol.binding[3] != 0) {
    const double a0 = ac + sol.x[3], a1 = ac - sol.x[3];
    const bool fl = (a0 >= p.tilt_max_rad - 1e-12) || (a0 <= p.tilt_min_rad + 1e-12);
    t.binding_limits.push_back(Format("differential tilt at %+.1f deg", sol.x[3] * kRadToDeg) +
                               (fl ? Format(" (front-left tilt at %+.1f deg)", a0 * kRadToDeg)
                                   : Format(" (front-right tilt at %+.1f deg)", a1 * kRadToDeg)));
  }
  if (sol.binding[4] != 0) t.binding_limits.push_back(Format("roll at the attitude limit (%+.1f deg)", sol.x[4] * kRadToDeg));
  if (sol.binding[5] != 0) t.binding_limits.push_back(Format("pitch at the attitude limit (%+.1f deg)", sol.x[5] * kRadToDeg));
  Finish(p, plant, &t);
  return t;
}

TrimResult SolveLevelTrim(const VehicleParams& p, const LevelTrimRequest& req) {
  const FullPlant plant(p);
  const double va = req.airspeed_m_s;
  const double w_max = p.RotorMaxSpeed();
  const double a_lim = req.alpha_limit_rad < 0.0 ? StallAngle(p.aero) : req.alpha_limit_rad;
  // Unknowns: thrust of one front rotor (see SolveHoverTrim), elevator, pitch = alpha.
  auto build = [&](const Eigen::Vector3d& z, FullState* x, ActuatorCommand* c) {
    x->fill(0.0);
    const double w = ThrustToSpeed(p, z[0]);
    c->rotor_speed_rad_s = {w, w, 0.0};
    c->tilt_rad = {std::numbers::pi / 2, std::numbers::pi / 2};
    c->elevon_rad = {z[1], z[1]};
    (*x)[fs::kU] = va * std::cos(z[2]);  // alpha = theta: the velocity is horizontal
    (*x)[fs::kW] = va * std::sin(z[2]);
    (*x)[fs::kTheta] = z[2];
    (*x)[fs::kPsi] = req.yaw_rad;
    SetActuatorStates(*c, x);
  };
  BoxSolver<3> solver;
  solver.residual = [&](const Eigen::Vector3d& z) {
    FullState x;
    ActuatorCommand c;
    build(z, &x, &c);
    const auto r = Scaled(p, plant.CalcForcesAndMoments(x, c).total);
    return Eigen::Vector3d(r[0], r[2], r[4]);  // Fx, Fz, My
  };
  solver.lo << 0, -p.elevon_max_rad, -a_lim;
  solver.hi << p.rotor_max_thrust_N, p.elevon_max_rad, a_lim;
  solver.scale << p.rotor_max_thrust_N, 1, 1;

  // Initial guess: the lift coefficient of the weight, the drag of that alpha.
  const double qs = 0.5 * p.air_density_kg_m3 * va * va * p.WingArea();
  const double cl = p.mass_kg * p.gravity_m_s2 / qs;
  const double alpha = std::clamp((cl - p.aero.cl0) / p.aero.cl_alpha, -a_lim, a_lim);
  const double drag = qs * DragCoefficient(p.aero, alpha, p.AeroRef().AspectRatio());
  const Eigen::Vector3d z0(0.5 * drag, 0.0, alpha);
  const auto sol = solver.Solve(z0);

  TrimResult t;
  build(sol.x, &t.state, &t.command);
  t.converged = sol.converged;
  t.iterations = sol.iterations;
  t.unknowns = {{"w_front_rad_s", t.command.rotor_speed_rad_s[0]}, {"delta_e_rad", sol.x[1]}, {"theta_rad", sol.x[2]}};
  if (sol.binding[0] > 0) t.binding_limits.push_back(Format("front rotor at max speed (%.1f rad/s)", w_max));
  if (sol.binding[0] < 0) t.binding_limits.push_back("front rotor off (0 rad/s)");
  if (sol.binding[1] != 0) t.binding_limits.push_back(Format("elevon at %+.1f deg", sol.x[1] * kRadToDeg));
  if (sol.binding[2] != 0) {
    t.binding_limits.push_back(Format("angle of attack at %+.1f deg", sol.x[2] * kRadToDeg) +
                               (req.alpha_limit_rad < 0.0 ? " (the stall: maximum lift)" : " (alpha limit)"));
  }
  Finish(p, plant, &t);
  return t;
}

std::string Describe(const TrimResult& t) {
  std::string s = t.message + Format(" (%.0f iterations", t.iterations) +
                  Format(", scaled residual %.2g)\n", t.residual_scaled);
  for (const auto& [name, value] : t.unknowns) {
    const bool angle = name.size() > 4 && name.compare(name.size() - 4, 4, "_rad") == 0;
    s += "  " + name.substr(0, name.rfind(angle ? "_rad" : "_rad_s")) +
         (angle ? Format(" = %+.3f deg\n", value * kRadToDeg) : Format(" = %.2f rad/s\n", value));
  }
  s += Format("  force  (%+.2e", t.residual.force_N[0]) + Format(", %+.2e", t.residual.force_N[1]) +
       Format(", %+.2e) N\n", t.residual.force_N[2]);
  s += Format("  moment (%+.2e", t.residual.moment_Nm[0]) + Format(", %+.2e", t.residual.moment_Nm[1]) +
       Format(", %+.2e) N m\n", t.residual.moment_Nm[2]);
  return s;
}

}  // namespace tricert::model
