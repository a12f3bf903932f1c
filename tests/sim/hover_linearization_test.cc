// The full-vehicle loop linearised at its hover equilibrium (issue 11): the mechanism that
// made the hover circle ride its barriers, as eigenvalues. The continuous closed loop
// (plant 19 states + controller 18) holds the hover reference; Newton on dz/dt = 0 finds its
// equilibrium, a central-difference Jacobian there gives the modes.

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/closed_loop.h"
#include "sim/scenario.h"
#include "tests/common/files.h"

namespace tricert::sim {
namespace {

using testing::kSourceDir;

/// paper_case1_full_hover with the reference held at (0, 0, 10 m), starting at the hover
/// trim's roll (the rear cant's side force needs -8.15 deg).
Scenario HoverHold() {
  Scenario s = LoadScenario(kSourceDir + "/scenarios/paper_case1_full_hover.toml");
  s.reference.type = "hover";
  s.reference.x_m = 0.0;
  s.reference.y_m = 0.0;
  s.initial.fill(0.0);
  s.initial[0] = s.reference.altitude_m;
  s.initial[6] = -8.15 * std::numbers::pi / 180.0;
  return s;
}

/// The largest real part of the closed loop's eigenvalues at its hover equilibrium (zero
/// eigenvalues, of actuator states that do not move, left out).
double RightmostRealPart(const Scenario& s) {
  ClosedLoop loop(s, "IAOBS_PAPER", s.seed);
  const HostPlant& plant = loop.plant();
  const int np = plant.size(), n = loop.continuous_size();
  std::vector<double> z(static_cast<std::size_t>(n));
  const std::vector<double> x0 = plant.InitialState();
  std::copy(x0.begin(), x0.end(), z.begin());
  loop.controller().InitialState(loop.Measure(0, plant.ControlView(x0.data())), loop.ReferenceAt(0.0), z.data() + np);
  loop.set_segment(0);
  const auto f = [&](const std::vector<double>& zz) {
    Eigen::VectorXd v(n);
    loop.ContinuousRhs(0.0, zz.data(), v.data());
    return v;
  };
  const auto jacobian = [&](const std::vector<double>& zz) {
    Eigen::MatrixXd j(n, n);
    std::vector<double> zp = zz;
    for (int k = 0; k < n; ++k) {
      const auto uk = static_cast<std::size_t>(k);
      const double h = 1e-6 * std::max(1.0, std::abs(zz[uk]));
      zp[uk] = zz[uk] + h;
      const Eigen::VectorXd fp = f(zp);
      zp[uk] = zz[uk] - h;
      const Eigen::VectorXd fm = f(zp);
      zp[uk] = zz[uk];
      j.col(k) = (fp - fm) / (2 * h);
    }
    return j;
  };
  // Damped Newton (the Jacobian is singular along actuator states that do not move).
  double norm = f(z).norm();
  for (int it = 0; it < 40 && norm > 1e-11; ++it) {
    const Eigen::VectorXd dz = jacobian(z).completeOrthogonalDecomposition().solve(-f(z));
    double a = 1.0;
    for (int k = 0; k < 30; ++k, a *= 0.5) {
      std::vector<double> zt = z;
      for (int i = 0; i < n; ++i) zt[static_cast<std::size_t>(i)] += a * dz[i];
      const double nt = f(zt).norm();
      if (nt < norm) {
        z = zt;
        norm = nt;
        break;
      }
    }
  }
  EXPECT_LT(norm, 1e-9) << "no hover equilibrium";
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(jacobian(z), false).eigenvalues();
  double rightmost = -HUGE_VAL;
  for (Eigen::Index i = 0; i < ev.size(); ++i) {
    if (std::abs(ev[i]) > 1e-6) rightmost = std::max(rightmost, ev[i].real());
  }
  return rightmost;
}

TEST(HoverLinearizationTest, TheDefaultLoopIsStableAtHover) {
  // GIVEN the full vehicle holding hover with the defaults (front pair's force along the
  // collective, doc 01 s6's observer input) THEN every mode decays (measured: the rightmost
  // pair -0.64 +- 6.78i 1/s, the attitude loop's, lightly damped)
  EXPECT_LT(RightmostRealPart(HoverHold()), -0.3);
}

TEST(HoverLinearizationTest, EqualTiltOffsetsCloseAnUnstableLoopThroughThePositionChannels) {
  // GIVEN the same hover with equal and opposite front tilt offsets: a roll moment then
  // makes a body x force (0.050 m/s^2 per N m at the 12.6 deg trim offset) and the rear
  // cant makes a pitch moment a side force (-0.045 m/s^2 per N m)
  Scenario s = HoverHold();
  s.front_pair = controller::FrontPairRule::kEqualTilts;
  // THEN with the observers estimating those forces (doc 01 s6's input) the loop
  // pitch -> y -> roll -> x -> pitch is unstable (measured: +2.15 +- 9.39i 1/s)
  EXPECT_GT(RightmostRealPart(s), 1.0);
  // AND with the rotors' whole force as the observers' input (the old feed) it is still
  // unstable, slowly (measured: +0.37 +- 7.43i): the hover circle's slow oscillation
  s.observer_feed.force = ObserverForce::kRotorForce;
  EXPECT_GT(RightmostRealPart(s), 0.1);
}

}  // namespace
}  // namespace tricert::sim
