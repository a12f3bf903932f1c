// Tests of model/full_plant.h: the 19-state vehicle of doc 01 s3. Every sign and frame is
// checked against an independent construction (rotation matrices built here, hand-computed
// rotor wrenches, integrals of motion), and the plant is shown to reduce to the
// control-oriented model of doc 01 s4 at small angles.

#include "model/full_plant.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "common/rng.h"
#include "model/control_plant.h"
#include "tests/common/compare.h"

namespace tricert::model {
namespace {

namespace fs = full_state;
using ::tricert::testing::CompareNear;
using ::tricert::testing::Tolerance;
using Mat3 = std::array<std::array<double, 3>, 3>;

constexpr double kPi = std::numbers::pi;

Mat3 Mul(const Mat3& a, const Mat3& b) {
  Mat3 c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) c[i][j] += a[i][k] * b[k][j];
  return c;
}
Vec3 Mul(const Mat3& a, const Vec3& v) {
  Vec3 r{};
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) r[i] += a[i][k] * v[k];
  return r;
}
Mat3 Transpose(const Mat3& a) {
  Mat3 t{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) t[i][j] = a[j][i];
  return t;
}
/// Elementary rotations (active, right-handed); body to NED is Rz(psi) Ry(theta) Rx(phi).
Mat3 Rx(double a) { return {{{1, 0, 0}, {0, std::cos(a), -std::sin(a)}, {0, std::sin(a), std::cos(a)}}}; }
Mat3 Ry(double a) { return {{{std::cos(a), 0, std::sin(a)}, {0, 1, 0}, {-std::sin(a), 0, std::cos(a)}}}; }
Mat3 Rz(double a) { return {{{std::cos(a), -std::sin(a), 0}, {std::sin(a), std::cos(a), 0}, {0, 0, 1}}}; }
Mat3 IndependentR(double phi, double theta, double psi) { return Mul(Mul(Rz(psi), Ry(theta)), Rx(phi)); }
/// omega = E(phi, theta) (phi', theta', psi'): the body rates of the Euler rates, built by
/// summing each rate about its own axis (x of the last frame, y after the roll is undone,
/// z of the world after both).
Vec3 BodyRatesOfEulerRates(double phi, double theta, const Vec3& e) {
  const Mat3 rx_t = Transpose(Rx(phi));
  const Vec3 y_axis = Mul(rx_t, Vec3{0, 1, 0});
  const Vec3 z_axis = Mul(Mul(rx_t, Transpose(Ry(theta))), Vec3{0, 0, 1});
  return {e[0] + e[1] * y_axis[0] + e[2] * z_axis[0], e[1] * y_axis[1] + e[2] * z_axis[1],
          e[1] * y_axis[2] + e[2] * z_axis[2]};
}
double Norm(const Vec3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

/// The classic fourth-order Runge-Kutta step, written here independently of verify/.
template <typename State, typename Rhs>
State Rk4Step(const Rhs& f, double t, const State& x, double dt) {
  auto axpy = [](const State& a, double s, const State& b) {
    State r;
    for (std::size_t i = 0; i < a.size(); ++i) r[i] = a[i] + s * b[i];
    return r;
  };
  const State k1 = f(t, x);
  const State k2 = f(t + dt / 2, axpy(x, dt / 2, k1));
  const State k3 = f(t + dt / 2, axpy(x, dt / 2, k2));
  const State k4 = f(t + dt, axpy(x, dt, k3));
  State r;
  for (std::size_t i = 0; i < x.size(); ++i) r[i] = x[i] + dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  return r;
}

FullState Derivative(const FullPlant& plant, const FullState& x, const ActuatorCommand& u,
                     const ExternalInput& ext = {}) {
  FullState f;
  f.fill(std::nan(""));  // every entry must be written
  plant.CalcDerivative(x, u, ext, &f);
  return f;
}

FullPlantOptions NoAero(bool ideal) {
  FullPlantOptions o;
  o.aerodynamics = false;
  o.ideal_actuators = ideal;
  return o;
}

/// At rest, level, all three rotors at `w` and both tilts at 0; actuators ideal.
struct Hovering {
  FullState x{};
  ActuatorCommand u{};
  explicit Hovering(double w = 500.0) { u.rotor_speed_rad_s = {w, w, w}; }
};

TEST(FullPlantTest, EveryDerivativeIsWrittenAndFinite) {
  // GIVEN an arbitrary state and command WHEN the derivative is taken THEN all 19 are finite
  const FullPlant plant{VehicleParams{}};
  FullState x{};
  for (int i = 0; i < fs::kSize; ++i) x[i] = 0.05 * (i + 1) * (i % 2 ? -1 : 1);
  x[fs::kRotor0] = 500;
  ActuatorCommand u;
  u.rotor_speed_rad_s = {600, 550, 650};
  u.tilt_rad = {0.3, -0.2};
  u.elevon_rad = {0.1, -0.1};
  const FullState f = Derivative(plant, x, u, {{1, 2, 0.5}, {}, {}});
  for (int i = 0; i < fs::kSize; ++i) EXPECT_TRUE(std::isfinite(f[i])) << i;
}

TEST(FullPlantTest, RotorWrenchMatchesAHandComputation) {
  // GIVEN the front-left rotor alone at 600 rad/s, tilted forward by 0.3 rad
  const VehicleParams p;
  ActuatorCommand a;
  a.rotor_speed_rad_s = {600, 0, 0};
  a.tilt_rad = {0.3, 0.0};
  // WHEN its wrench is computed
  const Wrench w = CalcRotorWrench(p, a);
  // THEN T = kf 600^2 = 28.8612 N along d = (sin 0.3, 0, -cos 0.3) at r = (0.35, -0.5, 0):
  // F = (8.52907, 0, -27.57216); r x F = (ry Fz, -rx Fz, -ry Fx) = (13.78608, 9.65026,
  // 4.26453); reaction -s0 km w^2 d = -0.597816 d = (-0.17667, 0, +0.57112) (s0 = +1)
  const double tol = 1e-5;
  EXPECT_TRUE(CompareNear(w.force_N[0], 8.52907, 0, tol));
  EXPECT_TRUE(CompareNear(w.force_N[1], 0.0, 0, 0));
  EXPECT_TRUE(CompareNear(w.force_N[2], -27.57216, 0, tol));
  EXPECT_TRUE(CompareNear(w.moment_Nm[0], 13.78608 - 0.17667, 0, 2 * tol));
  EXPECT_TRUE(CompareNear(w.moment_Nm[1], 9.65026, 0, tol));
  EXPECT_TRUE(CompareNear(w.moment_Nm[2], 4.26453 + 0.57112, 0, 2 * tol));
  // AND the rear rotor, canted 20 deg in y-z (default), pushes right and yaws the nose left:
  // F = T (0, sin g3, -cos g3), M = (0, -L3 T cos g3, -L3 T sin g3) + km w^2 (0, -sin g3, cos g3)
  ActuatorCommand r;
  r.rotor_speed_rad_s = {0, 0, 600};
  const Wrench wr = CalcRotorWrench(p, r);
  const double t = p.thrust_coeff_N_s2 * 360000, q = p.torque_coeff_Nm_s2 * 360000;
  const double s3 = std::sin(p.rear_cant_rad), c3 = std::cos(p.rear_cant_rad);
  const double e = Tolerance<double>::Rel(8) * 30;
  EXPECT_TRUE(CompareNear(wr.force_N[1], t * s3, 0, e));
  EXPECT_TRUE(CompareNear(wr.force_N[2], -t * c3, 0, e));
  EXPECT_TRUE(CompareNear(wr.moment_Nm[0], 0.0, 0, e));
  EXPECT_TRUE(CompareNear(wr.moment_Nm[1], -p.rear_rotor_offset_m * t * c3 - q * s3, 0, e));
  EXPECT_TRUE(CompareNear(wr.moment_Nm[2], -p.rear_rotor_offset_m * t * s3 + q * c3, 0, e));
  EXPECT_GT(wr.force_N[1], 0.0);
  EXPECT_LT(wr.moment_Nm[2], 0.0);
  // AND in the x-z plane it pushes forward, with no yaw from its arm
  VehicleParams pxz = p;
  pxz.rear_cant_plane = RearCantPlane::kXZ;
  const Wrench wx = CalcRotorWrench(pxz, r);
  EXPECT_TRUE(CompareNear(wx.force_N[0], t * s3, 0, e));
  EXPECT_EQ(wx.force_N[1], 0.0);
  EXPECT_TRUE(CompareNear(wx.moment_Nm[2], q * c3, 0, e));
}

TEST(FullPlantTest, ACgAheadOfTheNominalOnePitchesTheHoveringVehicleNoseDown) {
  // GIVEN the vehicle level at rest with rotor thrusts that carry its weight and balance
  // pitch about the nominal CG: 2 T_f L2 = T_r cos(g3) L3, 2 T_f + T_r cos(g3) = m g
  // (aerodynamics off: at rest they add nothing), and the same vehicle with its true CG
  // dx = 5 cm ahead of the nominal one
  VehicleParams p;
  const double w = p.mass_kg * p.gravity_m_s2;
  const double c3 = std::cos(p.rear_cant_rad);
  const double tf = w / (2.0 * (1.0 + p.front_rotor_offset_m / p.rear_rotor_offset_m));
  const double tr = 2.0 * tf * p.front_rotor_offset_m / (p.rear_rotor_offset_m * c3);
  Hovering h;
  h.u.rotor_speed_rad_s = {std::sqrt(tf / p.thrust_coeff_N_s2), std::sqrt(tf / p.thrust_coeff_N_s2),
                           std::sqrt(tr / p.thrust_coeff_N_s2)};
  for (int i = 0; i < 3; ++i) h.x[full_state::kRotor0 + i] = h.u.rotor_speed_rad_s[i];
  VehicleParams shifted = p;
  constexpr double kDx = 0.05;
  shifted.cg_offset_m = {kDx, 0.0, 0.0};
  // WHEN the rotors' wrench and the pitch acceleration are computed about each CG
  const Wrench nominal = CalcRotorWrench(p, h.u);
  const Wrench moved = CalcRotorWrench(shifted, h.u);
  const FullState f0 = Derivative(FullPlant(p, NoAero(true)), h.x, h.u);
  const FullState f1 = Derivative(FullPlant(shifted, NoAero(true)), h.x, h.u);
  // THEN about the nominal CG the thrusts' pitch moments cancel (the rear rotor's drag torque
  // is left), and the moved CG adds the weight's arm: Delta M_y = -dx m g (nose down: the
  // thrust now acts behind the CG); roll is unchanged and yaw gains -dx F_y (the rear cant's
  // side force acting dx further behind the CG)
  const double tol = Tolerance<double>::Rel(16) * w;
  const double wr2 = h.u.rotor_speed_rad_s[2] * h.u.rotor_speed_rad_s[2];
  const double reaction_y = -p.rotor_spin[2] * p.torque_coeff_Nm_s2 * wr2 * std::sin(p.rear_cant_rad);
  EXPECT_TRUE(CompareNear(nominal.moment_Nm[1], reaction_y, 0, tol));  // the arms balance; the rear drag torque's y part
  EXPECT_TRUE(CompareNear(moved.moment_Nm[1] - nominal.moment_Nm[1], -kDx * w, 0, tol));
  EXPECT_TRUE(CompareNear(moved.moment_Nm[0], nominal.moment_Nm[0], 0, 0));
  EXPECT_TRUE(CompareNear(moved.moment_Nm[2] - nominal.moment_Nm[2], -kDx * nominal.force_N[1], 0, tol));
  EXPECT_LT(moved.moment_Nm[1] - nominal.moment_Nm[1], 0.0);
  // AND the body pitch acceleration changes by -dx m g / J_y, the forces not at all
  const double jy = p.inertia_rotor_mode_kg_m2[1];
  EXPECT_TRUE(CompareNear(f1[full_state::kQ] - f0[full_state::kQ], -kDx * w / jy, 1e-12, 1e-12));
  for (int k : {full_state::kU, full_state::kV, full_state::kW}) EXPECT_EQ(f1[k], f0[k]);
  // AND a zero offset is the nominal vehicle bit for bit
  shifted.cg_offset_m = {};
  const Wrench zero = CalcRotorWrench(shifted, h.u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(zero.moment_Nm[i], nominal.moment_Nm[i]);
}

TEST(FullPlantTest, EachMomentGivesTheRateOfTheRightSign) {
  // GIVEN hover at 500 rad/s per rotor, level, at rest, aero off, ideal actuators
  const FullPlant plant(VehicleParams{}, NoAero(true));
  const Hovering base;
  const FullState f0 = Derivative(plant, base.x, base.u);
  auto delta = [&](const ActuatorCommand& u) {
    const FullState f = Derivative(plant, base.x, u);
    return Vec3{f[fs::kP] - f0[fs::kP], f[fs::kQ] - f0[fs::kQ], f[fs::kR] - f0[fs::kR]};
  };
  // WHEN the left front rotor spins faster than the right (differential front thrust)
  // (w^2 moved by +-10^4 so that the sum of the front thrusts is unchanged)
  ActuatorCommand u = base.u;
  u.rotor_speed_rad_s[0] = std::sqrt(500.0 * 500.0 + 1e4);
  u.rotor_speed_rad_s[1] = std::sqrt(500.0 * 500.0 - 1e4);
  Vec3 d = delta(u);
  // THEN p' > 0: the left side rises, the right wing goes down (positive roll); the yaw
  // change is the reaction torque km (w0^2 - w1^2), 1/24 of the roll moment (1/6.7 in
  // rate, Jz being smaller than Jx)
  EXPECT_GT(d[0], 0.0);
  EXPECT_GT(d[0], 5 * std::abs(d[2]));
  EXPECT_TRUE(CompareNear(d[1], 0.0, 0, 1e-12));
  // WHEN both front rotors speed up (front vs rear)
  u = base.u;
  u.rotor_speed_rad_s[0] += 10;
  u.rotor_speed_rad_s[1] += 10;
  d = delta(u);
  // THEN q' > 0: nose up (the yaw reaction torques of the counter-rotating pair cancel)
  EXPECT_GT(d[1], 0.0);
  EXPECT_TRUE(CompareNear(d[0], 0.0, 0, 1e-12));
  EXPECT_TRUE(CompareNear(d[2], 0.0, 0, 1e-12));
  // WHEN the left rotor tilts forward and the right backward (differential tilt delta > 0)
  u = base.u;
  u.tilt_rad = {+0.1, -0.1};
  d = delta(u);
  // THEN r' > 0: the nose turns right, Mz = (L1/2) T (sin a0 - sin a1)
  EXPECT_GT(d[2], 0.0);
  EXPECT_GT(d[2], 10 * std::abs(d[0]));
  // WHEN the rear rotor speeds up THEN q' < 0 (nose down) and, canted in y-z, r' < 0
  u = base.u;
  u.rotor_speed_rad_s[2] += 10;
  d = delta(u);
  EXPECT_LT(d[1], 0.0);
  EXPECT_LT(d[2], 0.0);
}

TEST(FullPlantTest, ElevonsGiveTheRateOfTheRightSignInCruise) {
  // GIVEN 18 m/s level flight, front tilt 90 deg, aero on, ideal actuators
  FullPlantOptions o;
  o.ideal_actuators = true;
  const FullPlant plant(VehicleParams{}, o);
  FullState x{};
  x[fs::kU] = 18.0;
  ActuatorCommand u;
  u.tilt_rad = {kPi / 2, kPi / 2};
  const FullState f0 = Derivative(plant, x, u);
  // WHEN both elevons go trailing edge down THEN q' < 0 (nose down)
  u.elevon_rad = {0.1, 0.1};
  EXPECT_LT(Derivative(plant, x, u)[fs::kQ], f0[fs::kQ]);
  // WHEN left down, right up (delta_a > 0) THEN p' > 0 (right wing down)
  u.elevon_rad = {0.1, -0.1};
  EXPECT_GT(Derivative(plant, x, u)[fs::kP], f0[fs::kP]);
}

TEST(FullPlantTest, FreeFallMatchesHalfGTSquared) {
  // GIVEN rotors off, aero off, at rest, in an arbitrary attitude with no rotation
  const VehicleParams p;
  const FullPlant plant(p, NoAero(false));
  FullState x{};
  x[fs::kPhi] = 0.3;
  x[fs::kTheta] = 0.2;
  x[fs::kPsi] = 1.0;
  x[fs::kDown] = -100.0;
  const ActuatorCommand off{};
  // WHEN integrated for 2 s with RK4 (exact for this quadratic motion)
  auto rhs = [&](double, const FullState& s) { return Derivative(plant, s, off); };
  const double dt = 0.01;
  for (int k = 0; k < 200; ++k) x = Rk4Step(rhs, k * dt, x, dt);
  // THEN down = -100 + g t^2 / 2, no horizontal motion, NED speed g t down
  const double t = 2.0, g = p.gravity_m_s2;
  const double tol = Tolerance<double>::Rel(400) * 100;
  EXPECT_TRUE(CompareNear(x[fs::kDown], -100.0 + 0.5 * g * t * t, 0, tol));
  EXPECT_TRUE(CompareNear(x[fs::kNorth], 0.0, 0, tol));
  EXPECT_TRUE(CompareNear(x[fs::kEast], 0.0, 0, tol));
  const PlantState c = ToControlState(x);
  EXPECT_TRUE(CompareNear(c[1], -g * t, 0, tol));
  EXPECT_TRUE(CompareNear(x[fs::kPhi], 0.3, 0, 0));
}

TEST(FullPlantTest, RotationAboutAPrincipalAxisStaysConstant) {
  // GIVEN no torque (rotors off, aero off), each principal axis in turn; y is principal
  // even with Jxz != 0
  for (double jxz : {0.0, 0.2}) {
    VehicleParams p;
    p.Jxz_kg_m2 = jxz;
    const FullPlant plant(p, NoAero(false));
    for (int axis = 0; axis < 3; ++axis) {
      if (jxz != 0.0 && axis != 1) continue;
      FullState x{};
      x[fs::kP + axis] = 2.0;
      // WHEN integrated for 1 s
      auto rhs = [&](double, const FullState& s) { return Derivative(plant, s, ActuatorCommand{}); };
      for (int k = 0; k < 100; ++k) x = Rk4Step(rhs, k * 0.01, x, 0.01);
      // THEN the body rates are unchanged (the gyroscopic terms are products of two rates)
      for (int i = 0; i < 3; ++i) {
        EXPECT_TRUE(CompareNear(x[fs::kP + i], i == axis ? 2.0 : 0.0, 0, 0)) << "axis " << axis << " jxz " << jxz;
      }
    }
  }
}

TEST(FullPlantTest, TorqueFreeAsymmetricBodyConservesMomentumAndEnergy) {
  // GIVEN Jxz = 0.3 kg m^2 (the Gamma terms all active), no torque, a tumbling rate
  VehicleParams p;
  p.Jxz_kg_m2 = 0.3;
  const FullPlant plant(p, NoAero(false));
  FullState x{};
  x[fs::kP] = 0.5;
  x[fs::kQ] = 1.0;
  x[fs::kR] = -0.7;
  const Inertia j = plant.InertiaAt(0.0);
  auto omega = [](const FullState& s) { return Vec3{s[fs::kP], s[fs::kQ], s[fs::kR]}; };
  auto energy = [&](const FullState& s) {
    const Vec3 w = omega(s), h = j.Times(w);
    return 0.5 * (w[0] * h[0] + w[1] * h[1] + w[2] * h[2]);
  };
  const double h0 = Norm(j.Times(omega(x))), e0 = energy(x);
  const Vec3 w0 = omega(x);
  // WHEN integrated for 10 s with RK4 at 1 ms
  auto rhs = [&](double, const FullState& s) { return Derivative(plant, s, ActuatorCommand{}); };
  for (int k = 0; k < 10000; ++k) x = Rk4Step(rhs, k * 1e-3, x, 1e-3);
  // THEN |J w| and w.J w/2 are conserved to the integrator's accuracy, while w itself moved
  EXPECT_TRUE(CompareNear(Norm(j.Times(omega(x))), h0, 1e-11, 0.0));
  EXPECT_TRUE(CompareNear(energy(x), e0, 1e-11, 0.0));
  const Vec3 w1 = omega(x);
  EXPECT_GT(Norm({w1[0] - w0[0], w1[1] - w0[1], w1[2] - w0[2]}), 0.1);
}

/// |J w| after 3 s of a torque-free tumble (rotors off, aero off) while the front rotors
/// tilt from 0 to 90 deg through the servo of `p`, and at the start.
std::pair<double, double> MomentumWhileTilting(const VehicleParams& p, bool with_term) {
  FullPlantOptions o = NoAero(false);
  o.inertia_rate_term = with_term;
  const FullPlant plant(p, o);
  ActuatorCommand u;
  u.tilt_rad = {kPi / 2, kPi / 2};
  FullState x{};
  x[fs::kP] = 0.4;
  x[fs::kQ] = 0.8;
  x[fs::kR] = -0.5;
  auto momentum = [&](const FullState& s) {
    const Inertia j = plant.InertiaAt(0.5 * (s[fs::kTilt0] + s[fs::kTilt0 + 1]));
    return Norm(j.Times({s[fs::kP], s[fs::kQ], s[fs::kR]}));
  };
  const double h0 = momentum(x);
  auto rhs = [&](double, const FullState& s) { return Derivative(plant, s, u); };
  for (int k = 0; k < 3000; ++k) x = Rk4Step(rhs, k * 1e-3, x, 1e-3);
  EXPECT_GT(x[fs::kTilt0], kPi / 2 - 1e-3) << "the tilt did not arrive";
  return {momentum(x), h0};
}

TEST(FullPlantTest, AngularMomentumIsConservedWhileTheTiltMovesOnlyWithTheInertiaRateTerm) {
  // GIVEN a tumbling vehicle with no torque whose front rotors tilt from 0 to 90 deg, so
  // that Jx, Jy, Jz grow by 1%, 8%, 5%; Jxz = 0.1. First a smooth servo (lag 0.4 s, rate
  // limit out of reach), then the real one (lag 0.03 s, 10.5 rad/s: its rate-limit corner
  // is a kink in the tilt rate, which costs RK4 its order at that step). Both start with
  // the mean tilt exactly 0, where the inertia fraction is clamped: the term must act
  // there already (the one-sided rate), or |J w| is off by 3e-5 after the first step.
  VehicleParams smooth;
  smooth.Jxz_kg_m2 = 0.1;
  smooth.servo_time_constant_s = 0.4;
  smooth.tilt_rate_limit_rad_s = 100.0;
  VehicleParams real;
  real.Jxz_kg_m2 = 0.1;
  // WHEN integrated for 3 s with RK4 at 1 ms
  // THEN with the -J^-1 (dJ/dt) w term |J w| is conserved (d(J w)/dt = -w x J w)
  const auto [hs, hs0] = MomentumWhileTilting(smooth, true);
  // (measured: 3e-15 smooth, 6e-12 with the real servo's corner)
  EXPECT_TRUE(CompareNear(hs, hs0, 1e-13, 0.0));
  const auto [hr, hr0] = MomentumWhileTilting(real, true);
  EXPECT_TRUE(CompareNear(hr, hr0, 1e-10, 0.0));
  // AND without the term it drifts by the inertia change (measured +7%)
  const auto [ds, ds0] = MomentumWhileTilting(smooth, false);
  const auto [dr, dr0] = MomentumWhileTilting(real, false);
  std::printf("|J w| relative change: smooth servo %.2e with the term, %.2e without; "
              "real servo %.2e with, %.2e without\n",
              hs / hs0 - 1, ds / ds0 - 1, hr / hr0 - 1, dr / dr0 - 1);
  EXPECT_GT(std::abs(ds / ds0 - 1.0), 0.01);
  EXPECT_GT(std::abs(dr / dr0 - 1.0), 0.01);
}

TEST(FullPlantTest, PositionRateIsTheRotatedBodyVelocity) {
  // GIVEN 500 seeded states over the Euler range (|theta| < 85 deg)
  const FullPlant plant(VehicleParams{}, NoAero(true));
  const CounterRng rng(2026, 41);
  for (std::uint64_t k = 0; k < 500; ++k) {
    FullState x{};
    x[fs::kPhi] = kPi * (2 * rng.Uniform(k, 0) - 1);
    x[fs::kTheta] = 1.48 * (2 * rng.Uniform(k, 1) - 1);
    x[fs::kPsi] = kPi * (2 * rng.Uniform(k, 2) - 1);
    x[fs::kU] = 20 * (rng.Uniform(k, 3) - 0.5);
    x[fs::kV] = 20 * (rng.Uniform(k + 7919, 0) - 0.5);
    x[fs::kW] = 20 * (rng.Uniform(k + 7919, 1) - 0.5);
    // WHEN the derivative is taken and R is built here as Rz(psi) Ry(theta) Rx(phi)
    const FullState f = Derivative(plant, x, ActuatorCommand{});
    const Vec3 v = Mul(IndependentR(x[fs::kPhi], x[fs::kTheta], x[fs::kPsi]), Vec3{x[fs::kU], x[fs::kV], x[fs::kW]});
    // THEN (north, east, down)' = R (u, v, w) (sums of a few products of size 10 m/s)
    const double tol = Tolerance<double>::Rel(16) * 30;
    EXPECT_TRUE(CompareNear(f[fs::kNorth], v[0], 0, tol)) << k;
    EXPECT_TRUE(CompareNear(f[fs::kEast], v[1], 0, tol)) << k;
    EXPECT_TRUE(CompareNear(f[fs::kDown], v[2], 0, tol)) << k;
    // AND the library's own BodyToNed is that matrix
    const auto r = BodyToNed(x[fs::kPhi], x[fs::kTheta], x[fs::kPsi]);
    const Mat3 ri = IndependentR(x[fs::kPhi], x[fs::kTheta], x[fs::kPsi]);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) EXPECT_TRUE(CompareNear(r[i][j], ri[i][j], 0, Tolerance<double>::Rel(8)));
  }
}

TEST(FullPlantTest, EulerRatesSatisfyOmegaEqualsETimesEulerRates) {
  // GIVEN 500 seeded attitudes (|theta| < 80 deg) and body rates
  const FullPlant plant(VehicleParams{}, NoAero(true));
  const CounterRng rng(2026, 42);
  for (std::uint64_t k = 0; k < 500; ++k) {
    FullState x{};
    x[fs::kPhi] = kPi * (2 * rng.Uniform(k, 0) - 1);
    x[fs::kTheta] = 1.4 * (2 * rng.Uniform(k, 1) - 1);
    x[fs::kPsi] = kPi * (2 * rng.Uniform(k, 2) - 1);
    for (int i = 0; i < 3; ++i) x[fs::kP + i] = 4 * (rng.Uniform(k + 104729, i) - 0.5);
    // WHEN the plant's Euler rates are mapped back to body rates by E(phi, theta), built
    // here from the axes of the intermediate frames
    const FullState f = Derivative(plant, x, ActuatorCommand{});
    const Vec3 omega = BodyRatesOfEulerRates(x[fs::kPhi], x[fs::kTheta], {f[fs::kPhi], f[fs::kTheta], f[fs::kPsi]});
    // THEN they are the state's body rates (the Euler rates grow like 1/cos(theta) <= 6)
    for (int i = 0; i < 3; ++i) {
      EXPECT_TRUE(CompareNear(omega[i], x[fs::kP + i], 0, Tolerance<double>::Rel(64) * 20)) << k << " " << i;
    }
  }
}

TEST(FullPlantTest, ActuatorsLagAndRespectTheirLimits) {
  // GIVEN the real actuators (not ideal)
  const VehicleParams p;
  const FullPlant plant(p, NoAero(false));
  FullState x{};
  x[fs::kRotor0] = 100;
  x[fs::kTilt0 + 1] = 2.0;
  ActuatorCommand u;
  u.rotor_speed_rad_s = {300, 5000, -5};
  u.tilt_rad = {0.01, 3.0};
  u.elevon_rad = {0.05, 1.0};
  // WHEN the derivative is taken
  const FullState f = Derivative(plant, x, u);
  // THEN rotors: (w_cmd clamped to [0, w_max] - w) / Tmr
  const double tmr = p.rotor_time_constant_s, wmax = p.RotorMaxSpeed();
  EXPECT_TRUE(CompareNear(f[fs::kRotor0], (300 - 100) / tmr, Tolerance<double>::Rel(2), 0));
  EXPECT_TRUE(CompareNear(f[fs::kRotor0 + 1], wmax / tmr, Tolerance<double>::Rel(2), 0));
  EXPECT_EQ(f[fs::kRotor0 + 2], 0.0);
  EXPECT_TRUE(CompareNear(wmax, 967.2, 0, 0.05));
  // AND tilts: a small step follows the lag (0.01 / 0.03); 3 rad is clamped to 120 deg
  // and approached at (2.0944 - 2.0) / 0.03 = 3.1 rad/s, inside the 10.5 rad/s limit
  EXPECT_TRUE(CompareNear(f[fs::kTilt0], 0.01 / p.servo_time_constant_s, Tolerance<double>::Rel(2), 0));
  EXPECT_TRUE(CompareNear(f[fs::kTilt0 + 1], (p.tilt_max_rad - 2.0) / p.servo_time_constant_s, Tolerance<double>::Rel(8), 0));
  // AND elevons: 0.05 / 0.02 = 2.5 rad/s; 1 rad is clamped to 25 deg and rate-limited to 6
  EXPECT_TRUE(CompareNear(f[fs::kElevonL], 0.05 / p.elevon_time_constant_s, Tolerance<double>::Rel(2), 0));
  EXPECT_EQ(f[fs::kElevonR], p.elevon_rate_limit_rad_s);
  // WHEN a large tilt step is commanded THEN the servo moves at its rate limit
  u.tilt_rad = {1.5, -1.5};
  const FullState g = Derivative(plant, FullState{}, u);
  EXPECT_EQ(g[fs::kTilt0], p.tilt_rate_limit_rad_s);
  EXPECT_EQ(g[fs::kTilt0 + 1], -p.tilt_rate_limit_rad_s);
}

TEST(FullPlantTest, IdealActuatorsUseTheClampedCommandAndDoNotMove) {
  // GIVEN ideal actuators and a command beyond the limits, actuator states elsewhere
  const VehicleParams p;
  const FullPlant plant(p, NoAero(true));
  FullState x{};
  x[fs::kRotor0] = 50;
  ActuatorCommand u;
  u.rotor_speed_rad_s = {2000, 400, -3};
  u.tilt_rad = {3.0, -1.0};
  u.elevon_rad = {0.9, -0.9};
  // WHEN derivative and forces are evaluated
  const FullState f = Derivative(plant, x, u);
  const Wrench w = plant.CalcForcesAndMoments(x, u).rotors;
  // THEN the actuator states do not move and the rotors act at the clamped command
  for (int k = fs::kRotor0; k < fs::kSize; ++k) EXPECT_EQ(f[k], 0.0) << k;
  ActuatorCommand c;
  c.rotor_speed_rad_s = {p.RotorMaxSpeed(), 400, 0};
  c.tilt_rad = {p.tilt_max_rad, p.tilt_min_rad};
  const Wrench expected = CalcRotorWrench(p, c);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(w.force_N[i], expected.force_N[i]);
    EXPECT_EQ(w.moment_Nm[i], expected.moment_Nm[i]);
  }
  const ActuatorCommand e = plant.EffectiveActuators(x, u);
  EXPECT_EQ(e.elevon_rad[0], p.elevon_max_rad);
  EXPECT_EQ(e.elevon_rad[1], -p.elevon_max_rad);
}

TEST(FullPlantTest, InertiaFollowsTheMeanActualTilt) {
  // GIVEN the two inertia sets WHEN asked at several mean tilts THEN linear in the clamped
  // fraction abar / (pi/2)
  const VehicleParams p;
  const FullPlant plant(p);
  const auto& jr = p.inertia_rotor_mode_kg_m2;
  const auto& jf = p.inertia_fixed_wing_kg_m2;
  const Inertia a = plant.InertiaAt(-0.3), b = plant.InertiaAt(kPi / 4), c = plant.InertiaAt(2.0);
  EXPECT_EQ(a.jy, jr[1]);
  EXPECT_TRUE(CompareNear(b.jy, 0.5 * (jr[1] + jf[1]), Tolerance<double>::Rel(4), 0));
  EXPECT_EQ(c.jy, jf[1]);
  EXPECT_EQ(c.jxz, p.Jxz_kg_m2);
}

TEST(FullPlantTest, WindIsRelativeMotionOfTheAir) {
  // GIVEN a vehicle moving north at 15 m/s in still air, and one at rest in a 15 m/s wind
  // blowing south (NED wind (-15, 0, 0)), both yawed by 0.4 rad and pitched by 0.1 rad
  const FullPlant plant{VehicleParams{}};
  FullState moving{};
  moving[fs::kPsi] = 0.4;
  moving[fs::kTheta] = 0.1;
  const auto r = BodyToNed(0.0, 0.1, 0.4);
  const Vec3 v_ned{15, 0, 0};
  for (int i = 0; i < 3; ++i) moving[fs::kU + i] = r[0][i] * v_ned[0] + r[1][i] * v_ned[1] + r[2][i] * v_ned[2];
  FullState resting = moving;
  resting[fs::kU] = resting[fs::kV] = resting[fs::kW] = 0.0;
  // WHEN the aerodynamic wrenches are compared THEN they are equal
  const Wrench a = plant.CalcForcesAndMoments(moving, {}, {}).aero;
  const Wrench b = plant.CalcForcesAndMoments(resting, {}, {{-15, 0, 0}, {}, {}}).aero;
  EXPECT_GT(Norm(a.force_N), 1.0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(CompareNear(b.force_N[i], a.force_N[i], 1e-12, 1e-12)) << i;
    EXPECT_TRUE(CompareNear(b.moment_Nm[i], a.moment_Nm[i], 1e-12, 1e-12)) << i;
  }
}

TEST(FullPlantTest, ActuatorWrenchIsTheRotorsPlusTheAerodynamics) {
  // GIVEN a transition state: 12 m/s, climbing through the air at alpha = 0.5 rad, rolling,
  // tilts 60/50 deg, elevons deflected, real actuators
  const VehicleParams p;
  const FullPlant plant(p);
  FullState x{};
  x[fs::kU] = 12 * std::cos(0.5);
  x[fs::kW] = 12 * std::sin(0.5);
  x[fs::kP] = 0.3;
  x[fs::kRotor0] = 500;
  x[fs::kRotor0 + 1] = 520;
  x[fs::kRotor0 + 2] = 300;
  x[fs::kTilt0] = 60 * kPi / 180;
  x[fs::kTilt0 + 1] = 50 * kPi / 180;
  x[fs::kElevonL] = 0.1;
  x[fs::kElevonR] = -0.05;
  // WHEN the plant's breakdown is compared with the allocation's free function
  const WrenchBreakdown b = plant.CalcForcesAndMoments(x, ActuatorCommand{});
  const Wrench w = CalcActuatorWrench(p, plant.EffectiveActuators(x, {}), plant.AirspeedBody(x, {}),
                                      {x[fs::kP], x[fs::kQ], x[fs::kR]});
  // THEN the actuators' wrench is rotors + aero, and the total adds gravity
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(CompareNear(w.force_N[i], b.rotors.force_N[i] + b.aero.force_N[i], 1e-14, 1e-13)) << i;
    EXPECT_TRUE(CompareNear(w.moment_Nm[i], b.rotors.moment_Nm[i] + b.aero.moment_Nm[i], 1e-14, 1e-13)) << i;
    EXPECT_TRUE(CompareNear(b.total.force_N[i], w.force_N[i] + b.gravity.force_N[i], 1e-14, 1e-13)) << i;
  }
  EXPECT_GT(Norm(b.aero.force_N), 10.0);
}

TEST(FullPlantTest, ExternalDisturbanceEntersAdditively) {
  // GIVEN hover and an external body force and moment
  const VehicleParams p;
  const FullPlant plant(p, NoAero(true));
  const Hovering h;
  const FullState f0 = Derivative(plant, h.x, h.u);
  const FullState f1 = Derivative(plant, h.x, h.u, {{}, {9.0, -18.0, 4.5}, {2.1653, 0.0, 0.0}});
  // THEN the accelerations change by F/m and, with Jxz = 0, by M/J
  EXPECT_TRUE(CompareNear(f1[fs::kU] - f0[fs::kU], 1.0, 1e-12, 0));
  EXPECT_TRUE(CompareNear(f1[fs::kV] - f0[fs::kV], -2.0, 1e-12, 0));
  EXPECT_TRUE(CompareNear(f1[fs::kW] - f0[fs::kW], 0.5, 1e-12, 1e-12));
  EXPECT_TRUE(CompareNear(f1[fs::kP] - f0[fs::kP], 1.0, 1e-12, 0));
}

TEST(FullPlantTest, ControlStateIsTheNedPositionVelocityAndEulerRates) {
  // GIVEN a state with velocity and rates
  FullState x{};
  x[fs::kU] = 3;
  x[fs::kV] = -1;
  x[fs::kW] = 0.5;
  x[fs::kP] = 0.1;
  x[fs::kQ] = -0.2;
  x[fs::kR] = 0.3;
  x[fs::kPhi] = 0.2;
  x[fs::kTheta] = -0.1;
  x[fs::kPsi] = 0.7;
  x[fs::kNorth] = 5;
  x[fs::kEast] = -2;
  x[fs::kDown] = -12;
  // WHEN mapped to the control-oriented layout
  const PlantState c = ToControlState(x);
  const FullState f = Derivative(FullPlant(VehicleParams{}, NoAero(true)), x, {});
  // THEN h = -down, h' = -down', x = north, ..., and the Euler rates of the kinematics
  EXPECT_EQ(c[0], 12.0);
  EXPECT_EQ(c[1], -f[fs::kDown]);
  EXPECT_EQ(c[2], 5.0);
  EXPECT_EQ(c[3], f[fs::kNorth]);
  EXPECT_EQ(c[4], -2.0);
  EXPECT_EQ(c[5], f[fs::kEast]);
  EXPECT_EQ(c[6], 0.2);
  EXPECT_EQ(c[7], f[fs::kPhi]);
  EXPECT_EQ(c[8], -0.1);
  EXPECT_EQ(c[9], f[fs::kTheta]);
  EXPECT_EQ(c[10], 0.7);
  EXPECT_EQ(c[11], f[fs::kPsi]);
}

/// The reduction test's inputs at amplitude s: total thrust and body moments (doc01 s4).
PlantInput ReductionInput(double t, double s, const VehicleParams& p) {
  PlantInput u;
  u.u1_N = p.mass_kg * p.gravity_m_s2 + s * 3.0 * std::sin(2 * t);
  u.moment_Nm = {s * 0.04 * std::sin(3 * t), -s * 0.03 * std::sin(2.5 * t + 0.5),
                 s * 0.01 * std::cos(1.7 * t)};
  return u;
}

/// Hover allocation of the three rotors with zero tilt and rear cant 0 (thrusts along
/// -z_b): u1 = T0 + T1 + T2, Mx = (L1/2)(T0 - T1), My = L2 (T0 + T1) - L3 T2.
ActuatorCommand AllocateZeroTilt(const VehicleParams& p, const PlantInput& u) {
  const double l = 0.5 * p.front_rotor_spacing_m, l2 = p.front_rotor_offset_m, l3 = p.rear_rotor_offset_m;
  const double front = (u.moment_Nm[1] + l3 * u.u1_N) / (l2 + l3);
  const double t0 = 0.5 * (front + u.moment_Nm[0] / l), t1 = 0.5 * (front - u.moment_Nm[0] / l);
  const double t2 = u.u1_N - front;
  ActuatorCommand c;
  c.rotor_speed_rad_s = {std::sqrt(t0 / p.thrust_coeff_N_s2), std::sqrt(t1 / p.thrust_coeff_N_s2),
                         std::sqrt(t2 / p.thrust_coeff_N_s2)};
  return c;
}

/// Max over 2 s of |full - control| per control-state component, at amplitude s.
PlantState ReductionError(double s) {
  // The test vehicle: rear cant 0 and Jxz = 0 (the control model has neither), and km = 0:
  // with zero tilt and three rotors the reaction torques tie the yaw moment to the thrusts
  // (a (T0 - T1 + T2) = 0.7 N m at hover, which would spin the vehicle), so the yaw input
  // of both models enters as an external body moment instead.
  VehicleParams p;
  p.rear_cant_rad = 0.0;
  p.Jxz_kg_m2 = 0.0;
  p.torque_coeff_Nm_s2 = 0.0;
  FullPlantOptions o = NoAero(true);
  o.linear_damping = true;
  const FullPlant full(p, o);
  const ControlPlant ctrl(p, TiltSchedule{}, PlantKind::kCascade);

  // Same small-angle initial state in both layouts.
  PlantState xc{};
  xc = {10.0, -0.1, 1.0, 0.3, 2.0, -0.2, 0.01, 0.004, -0.008, -0.006, 0.02, 0.002};
  for (int i = 0; i < kPlantStateSize; ++i) {
    if (i != 0 && i != 2 && i != 4) xc[i] *= s;  // positions are not amplitudes
  }
  FullState xf{};
  xf[fs::kPhi] = xc[6];
  xf[fs::kTheta] = xc[8];
  xf[fs::kPsi] = xc[10];
  xf[fs::kNorth] = xc[2];
  xf[fs::kEast] = xc[4];
  xf[fs::kDown] = -xc[0];
  const Vec3 vb = Mul(Transpose(IndependentR(xc[6], xc[8], xc[10])), Vec3{xc[3], xc[5], -xc[1]});
  const Vec3 wb = BodyRatesOfEulerRates(xc[6], xc[8], {xc[7], xc[9], xc[11]});
  for (int i = 0; i < 3; ++i) {
    xf[fs::kU + i] = vb[i];
    xf[fs::kP + i] = wb[i];
  }

  auto rhs_full = [&](double t, const FullState& x) {
    const PlantInput u = ReductionInput(t, s, p);
    ExternalInput ext;
    ext.moment_body_Nm = {0.0, 0.0, u.moment_Nm[2]};
    return Derivative(full, x, AllocateZeroTilt(p, u), ext);
  };
  auto rhs_ctrl = [&](double t, const PlantState& x) {
    PlantState f;
    ctrl.CalcDerivative(t, x, ReductionInput(t, s, p), {}, &f);
    return f;
  };
  PlantState err{};
  const double dt = 1e-3;
  for (int k = 0; k < 2000; ++k) {
    xf = Rk4Step(rhs_full, k * dt, xf, dt);
    xc = Rk4Step(rhs_ctrl, k * dt, xc, dt);
    const PlantState m = ToControlState(xf);
    for (int i = 0; i < kPlantStateSize; ++i) err[i] = std::max(err[i], std::abs(m[i] - xc[i]));
  }
  return err;
}

TEST(FullPlantTest, ReducesToTheControlOrientedModelAtSmallAngles) {
  // GIVEN the full plant with ideal actuators, aero off and the control model's linear
  // damping, and the control-oriented plant, from the same small-angle state with the same
  // thrust and moments for 2 s (rotor speeds from the zero-tilt hover allocation).
  // Amplitude 1: initial roll 0.6 deg, pitch -0.5 deg, yaw 1.1 deg, Euler rates 0.1-0.3
  // deg/s, NED speeds 0.1-0.3 m/s, moments up to 0.04 N m, thrust m g +- 3 N; over the 2 s
  // the angles reach 1.7-1.9 deg and the rates 0.6-0.9 deg/s, the position moves ~1 m.
  const PlantState e1 = ReductionError(1.0);
  const PlantState e_half = ReductionError(0.5);
  // THEN they agree to second order in the amplitude. Measured max differences over 2 s
  // at full amplitude: altitude 3.7e-6 m (h' 8.3e-6 m/s), x and y 1.5e-3 m (2.7e-3 m/s),
  // roll, pitch, yaw 3.4e-4, 2.9e-4, 2.0e-4 rad (rates 2.8e-4 rad/s and less); the
  // tolerances below are those rounded up by about 1.5x.
  for (int i = 0; i < kPlantStateSize; ++i) {
    std::printf("reduction %-9s %s: max |full - control| = %.3g (amplitude 1), %.3g (1/2)\n",
                ChannelName(i / 2), i % 2 ? "rate " : "value", e1[i], e_half[i]);
  }
  const PlantState tol{6e-6, 1.3e-5, 2.2e-3, 4e-3, 2.2e-3, 4e-3, 5e-4, 4.5e-4, 4.5e-4, 4e-4, 3e-4, 3e-4};
  for (int i = 0; i < kPlantStateSize; ++i) EXPECT_LT(e1[i], tol[i]) << i;
  // AND the difference is second order in the amplitude (Euler-rate vs body-rate
  // kinematics, gyroscopic products, body- vs Euler-rate damping): halving the amplitude
  // divides it by about 4 in every channel (> 3.5 asserted)
  for (int i = 0; i < kPlantStateSize; ++i) EXPECT_GT(e1[i] / e_half[i], 3.5) << i;
}

}  // namespace
}  // namespace tricert::model
