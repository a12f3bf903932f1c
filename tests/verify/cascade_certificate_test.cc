// Tests of verify/cascade_certificate.h (issue 16 part 2): the exact channel coordinates
// against the controller's own closed loop, the rigorous slope bounds against MPFR and
// sampled derivatives, the certificate on the shipped scenarios against their flights, its
// refusals (a planted failing pair of gains, scenarios outside the model) and its document.

#include "verify/cascade_certificate.h"

#include <gtest/gtest.h>

#include <boost/math/constants/constants.hpp>
#include <boost/multiprecision/mpfr.hpp>

#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

#include "common/errors.h"
#include "common/rng.h"
#include "controller/blf_channel.h"
#include "controller/command_filter.h"
#include "model/rotation.h"
#include "reports/certificate_writer.h"
#include "sim/scenario.h"
#include "sim/simulate.h"

namespace tricert::verify {
namespace {

const std::string kDir = TRICERT_SOURCE_DIR;
using Mp = boost::multiprecision::number<boost::multiprecision::mpfr_float_backend<78>, boost::multiprecision::et_off>;

constexpr controller::ChannelGains kAttitude{7.4261, 4.2764, 1.3285, 0.2265};
constexpr controller::ChannelGains kPosition{1.0, 2.0, 10.0, 0.2};

std::vector<double> MatVec(const SquareMatrix& a, const std::vector<double>& x) {
  std::vector<double> y(static_cast<std::size_t>(a.n), 0.0);
  for (int i = 0; i < a.n; ++i) {
    for (int j = 0; j < a.n; ++j) y[static_cast<std::size_t>(i)] += a(i, j) * x[static_cast<std::size_t>(j)];
  }
  return y;
}

/// One RK4 step of x' = f(t, x).
void Rk4(const std::function<std::vector<double>(double, const std::vector<double>&)>& f, double t, double h,
         std::vector<double>* x) {
  const auto add = [](const std::vector<double>& a, const std::vector<double>& b, double s) {
    std::vector<double> c = a;
    for (std::size_t i = 0; i < c.size(); ++i) c[i] += s * b[i];
    return c;
  };
  const auto k1 = f(t, *x);
  const auto k2 = f(t + h / 2, add(*x, k1, h / 2));
  const auto k3 = f(t + h / 2, add(*x, k2, h / 2));
  const auto k4 = f(t + h, add(*x, k3, h));
  for (std::size_t i = 0; i < x->size(); ++i) (*x)[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
}

double Psi(double e, double kb) {
  const double s = std::numbers::pi * e * e / (2 * kb * kb);
  return e * std::tan(s) * std::tan(s);
}

// The coordinates (e1, e2, dtilde, z) are exact: the controller's channel on the plant
// x1'' = a x1' + v_applied + d, with v_applied = v + dv (known to the observer), gives the
// same e1 and v as the linear part driven by d', r'', dv and psi(e1) (header step 1).
TEST(ExactChannelMatrix, IsTheControllersClosedLoop) {
  controller::ChannelConfig cfg;
  cfg.gains = kPosition;
  cfg.kb = 1.0;
  cfg.a = -0.1;
  const controller::BlfChannel<double> ch(cfg);
  const auto d = [](double t) { return 0.3 * std::sin(1.3 * t); };
  const auto dd = [](double t) { return 0.39 * std::cos(1.3 * t); };
  const auto r = [](double t) { return 0.2 * std::sin(0.7 * t); };
  const auto rd = [](double t) { return 0.14 * std::cos(0.7 * t); };
  const auto rdd = [](double t) { return -0.098 * std::sin(0.7 * t); };
  const auto dv = [](double t) { return 0.05 * std::cos(2.0 * t); };
  // Closed loop: (x1, x2, xc, p).
  const auto in = [&](double t, const std::vector<double>& x) {
    return controller::ChannelInput<double>{x[0], x[1], r(t), rd(t)};
  };
  std::vector<double> cl = {0.1, -0.05, 0.0, 0.0};
  const controller::ChannelState<double> s0 = ch.InitialState(in(0.0, cl));
  cl[2] = s0.xc;
  cl[3] = s0.p;
  const auto f_cl = [&](double t, const std::vector<double>& x) {
    const auto i = in(t, x);
    const controller::ChannelState<double> st{x[2], x[3]};
    const auto o = ch.CalcOutput(i, st);
    const double va = o.v + dv(t);
    const auto ds = ch.CalcStateDerivative(i, o, va);
    return std::vector<double>{x[1], cfg.a * x[1] + va + d(t), ds.xc, ds.p};
  };
  // The linear part: e1 = 0.1, alpha = r'(0) - c_a e1, e2 = x2 - alpha, dtilde = d(0) = 0, z = 0.
  const SquareMatrix a = ExactChannelMatrix(kPosition);
  const double e10 = 0.1;
  std::vector<double> lin = {e10, -0.05 - (rd(0.0) - kPosition.c_a * e10), d(0.0), 0.0};
  const auto f_lin = [&](double t, const std::vector<double>& x) {
    std::vector<double> y = MatVec(a, x);
    const double psi = Psi(x[0], cfg.kb);
    y[1] += -rdd(t) - psi + dv(t);
    y[2] += dd(t);
    y[3] += -rdd(t);
    return y;
  };
  const double h = 1e-3;
  double worst_e1 = 0, worst_v = 0;
  for (int k = 0; k < 5000; ++k) {
    const double t = k * h;
    const auto o = ch.CalcOutput(in(t, cl), {cl[2], cl[3]});
    const double v_lin = (cfg.a * kPosition.c_a - 1) * lin[0] - (cfg.a + kPosition.c_b) * lin[1] + lin[2] -
                         lin[3] / kPosition.tau_s - Psi(lin[0], cfg.kb) - cfg.a * rd(t) - d(t);
    worst_e1 = std::max(worst_e1, std::abs(o.e1 - lin[0]));
    worst_v = std::max(worst_v, std::abs(o.v - v_lin));
    Rk4(f_cl, t, h, &cl);
    Rk4(f_lin, t, h, &lin);
  }
  EXPECT_LT(worst_e1, 1e-10);
  EXPECT_LT(worst_v, 1e-9);
}

// The attitude part with the command filter (header step 2): the filter on phi_d(t), the
// channel tracking its output, against the six-state linear part driven by phi_d'.
TEST(AttitudeWithFilterMatrix, IsTheFilteredClosedLoop) {
  controller::ChannelConfig cfg;
  cfg.gains = kAttitude;
  cfg.kb = 0.35;
  cfg.a = -0.05;
  const controller::BlfChannel<double> ch(cfg);
  const controller::CommandFilter<double> filter(20.0, 1.0);
  const auto phid = [](double t) { return 0.1 * std::sin(3.0 * t); };
  const auto phid_dot = [](double t) { return 0.3 * std::cos(3.0 * t); };
  // Closed loop: (phi, phi', xc, p, q, q').
  std::vector<double> cl = {0.02, 0.1, 0.0, 0.0, 0.02, 0.0};
  const auto in = [](const std::vector<double>& x) { return controller::ChannelInput<double>{x[0], x[1], x[4], x[5]}; };
  const controller::ChannelState<double> s0 = ch.InitialState(in(cl));
  cl[2] = s0.xc;
  cl[3] = s0.p;
  const auto f_cl = [&](double t, const std::vector<double>& x) {
    const auto i = in(x);
    const auto o = ch.CalcOutput(i, {x[2], x[3]});
    const auto ds = ch.CalcStateDerivative(i, o, o.v);
    const auto df = filter.CalcDerivative({x[4], x[5]}, phid(t));
    return std::vector<double>{x[1], cfg.a * x[1] + o.v, ds.xc, ds.p, df.q, df.q_dot};
  };
  const SquareMatrix a = AttitudeWithFilterMatrix(kAttitude, 20.0, 1.0);
  std::vector<double> lin = {0.02 - phid(0.0), 0.0, 0.0, 0.1, 0.0, 0.0};
  const auto f_lin = [&](double t, const std::vector<double>& x) {
    std::vector<double> y = MatVec(a, x);
    y[0] -= phid_dot(t);
    y[3] -= Psi(x[2], cfg.kb);
    return y;
  };
  const double h = 5e-4;
  double worst = 0;
  for (int k = 0; k < 8000; ++k) {
    const double t = k * h;
    worst = std::max(worst, std::abs((cl[0] - phid(t)) - (lin[2] + lin[0])));
    Rk4(f_cl, t, h, &cl);
    Rk4(f_lin, t, h, &lin);
  }
  EXPECT_LT(worst, 1e-10);
}

// The stiff attitude part (wn^2 = 400 in A) is certified at the certificate's resolution,
// and its rigorous L1 norm sits just above the plain trapezoid.
// The joint loop's matrix is the cascade's linearisation at hover: a hover_certify flight
// with its roll disturbance scaled down 1000 times (the remainders rho1, rho2 and psi are
// then of second order and below) against the linear part driven by the same d' from rest:
// e1 of y and of roll agree to 1e-4 of their peaks (measured: 6e-6 and 2.4e-5).
TEST(JointLoopMatrix, IsTheCascadesLinearisationAtHover) {
  sim::Scenario s = sim::LoadScenario(kDir + "/scenarios/hover_certify.toml");
  for (auto& t : s.disturbance.terms[3]) t.sin_amp *= 1e-3;
  const double amp = s.disturbance.terms[3].front().sin_amp, w = s.disturbance.terms[3].front().w_rad_s;
  const sim::GainSet& gs = s.Gains("");
  sim::RunOptions o;
  o.mode = sim::Mode::kContinuous;
  const sim::SimulationResult r = sim::Simulate(s, o);
  ASSERT_TRUE(r.integration_ok);
  const controller::ControllerConfig cc = s.ControllerFor(gs);
  const std::array<double, 6> damping = s.ModelDamping();
  const SquareMatrix a = JointLoopMatrix(gs.channel[2], damping[2], gs.channel[3], cc.command_filter_wn_rad_s,
                                         cc.command_filter_zeta, cc.gravity_m_s2, 1.0);
  std::vector<double> x(10, 0.0);
  const auto f = [&](double t, const std::vector<double>& v) {
    std::vector<double> y = MatVec(a, v);
    y[8] += amp * w * std::cos(w * t);  // d' of roll into its dtilde
    return y;
  };
  const double h = 1e-3;
  double peak_y = 0, peak_r = 0, err_y = 0, err_r = 0;
  std::size_t k = 0;
  for (int step = 0; k < r.samples.size(); ++step) {
    const double t = step * h;
    if (std::abs(t - r.samples[k].t) < h / 2) {
      peak_y = std::max(peak_y, std::abs(r.samples[k].e1_true[2]));
      peak_r = std::max(peak_r, std::abs(r.samples[k].e1_true[3]));
      err_y = std::max(err_y, std::abs(r.samples[k].e1_true[2] - x[0]));
      err_r = std::max(err_r, std::abs(r.samples[k].e1_true[3] - x[6]));
      ++k;
    }
    Rk4(f, t, h, &x);
  }
  ASSERT_GT(peak_y, 0.0);
  ASSERT_GT(peak_r, 0.0);
  EXPECT_LT(err_y, 1e-4 * peak_y) << err_y << " of " << peak_y;
  EXPECT_LT(err_r, 1e-4 * peak_r) << err_r << " of " << peak_r;
}

TEST(AttitudeWithFilterMatrix, ItsGainsAreCertified) {
  const SquareMatrix a = AttitudeWithFilterMatrix(kAttitude, 20.0, 1.0);
  const Contraction k = CertifyContraction(a);
  ASSERT_TRUE(k.verified) << k.why;
  const CertifyRequest q;
  const std::vector<double> c = {1, 0, 1, 0, 0, 0}, b = {-1, 0, 0, 0, 0, 0};  // phi_d' -> phi - phi_d
  const ResponseBound r = BoundResponse(a, k, c, b, q.peak_gain);
  ASSERT_TRUE(r.certified) << r.why;
  EXPECT_GE(r.l1_upper, r.l1_estimate);
  EXPECT_LT(r.l1_upper, r.l1_estimate * (1 + 1e-3));
  // The filter's lag alone, int |(1 + wn t) e^(-wn t)| dt = 2 / wn = 0.1 s, is part of it.
  const std::vector<double> lag = {1, 0, 0, 0, 0, 0};
  const ResponseBound rl = BoundResponse(a, k, lag, b, q.peak_gain);
  ASSERT_TRUE(rl.certified) << rl.why;
  EXPECT_GE(rl.l1_upper, 0.1);
  EXPECT_LT(rl.l1_upper, 0.1 * (1 + 1e-3));
}

// psi'(E) against 262-bit MPFR, and above every sampled slope of psi on [0, E].
TEST(SectorSlopeUpper, BoundsTheSlopeAgainstMpfr) {
  for (const double kb : {0.35, 0.5, 1.0}) {
    for (const double frac : {1e-3, 0.1, 0.5, 0.9, 0.99}) {
      const double e = frac * kb;
      const double up = SectorSlopeUpper(e, kb);
      const Mp me(e), mkb(kb);
      const Mp ms = boost::math::constants::pi<Mp>() * me * me / (2 * mkb * mkb);
      const Mp t = tan(ms), c = cos(ms);
      const Mp exact = t * t + 4 * ms * t / (c * c);
      EXPECT_GE(Mp(up), exact) << "kb " << kb << " E " << e;
      EXPECT_LE(Mp(up), exact * Mp(1 + 1e-12)) << "kb " << kb << " E " << e;
      for (int k = 1; k <= 50; ++k) {
        const double x = e * k / 50.0, h = 1e-7 * kb;
        const double fd = std::abs(Psi(x + h, kb) - Psi(x - h, kb)) / (2 * h);
        EXPECT_LE(fd, up * (1 + 1e-5) + 1e-9) << "kb " << kb << " e " << x;
      }
    }
  }
  EXPECT_EQ(SectorSlopeUpper(1.0, 1.0), HUGE_VAL);
}

// The enclosed partial derivatives of ux, uy contain central differences of the one
// rotation (model::ThrustDirection) at random points of the box.
TEST(ThrustDirectionSlopes, ContainSampledDerivatives) {
  const CounterRng rng(7, 0);
  std::uint64_t draw = 0;
  const auto uniform = [&rng, &draw] { return rng.Uniform(draw++); };
  for (int trial = 0; trial < 20; ++trial) {
    const double pm = 0.05 + 0.4 * uniform(), tm = 0.05 + 0.4 * uniform();
    const double plo = -1.0 + 2.0 * uniform(), phi_ = plo + 0.3 * uniform();
    const std::array<double, 6> sl = ThrustDirectionSlopes(pm, tm, plo, phi_);
    for (int k = 0; k < 50; ++k) {
      const double f = pm * (2 * uniform() - 1), t = tm * (2 * uniform() - 1);
      const double y = plo + (phi_ - plo) * uniform();
      const double h = 1e-6;
      std::array<double, 3> x{f, t, y};
      for (int j = 0; j < 3; ++j) {
        std::array<double, 3> a = x, b = x;
        a[static_cast<std::size_t>(j)] += h;
        b[static_cast<std::size_t>(j)] -= h;
        double uxa, uya, uxb, uyb;
        model::ThrustDirection(a[0], a[1], a[2], &uxa, &uya);
        model::ThrustDirection(b[0], b[1], b[2], &uxb, &uyb);
        EXPECT_LE(std::abs(uxa - uxb) / (2 * h), sl[static_cast<std::size_t>(j)] + 1e-8);
        EXPECT_LE(std::abs(uya - uyb) / (2 * h), sl[static_cast<std::size_t>(3 + j)] + 1e-8);
      }
    }
  }
}

/// The certificates of the tests at a coarse step (dt = 0.25 / ||A||_inf instead of 0.05):
/// every bound stays rigorous, only looser by the rectangle rule's share, and a test costs a
/// fifth (under ASan the joint loops at the default step take 3 minutes). The default
/// resolution is the CLI test's and the report's.
CertifyRequest Coarse() {
  CertifyRequest q;
  q.peak_gain.step_scale = 0.25;
  return q;
}

sim::Scenario HoverWith(const controller::ChannelGains& attitude, const controller::ChannelGains& position) {
  sim::Scenario s = sim::LoadScenario(kDir + "/scenarios/hover_certify.toml");
  for (sim::GainSet& g : s.gain_sets) {
    for (int i = 0; i < 6; ++i) g.channel[static_cast<std::size_t>(i)] = i < 3 ? position : attitude;
  }
  return s;
}

/// Every certified bound contains the flown signal (continuous mode, the certificate's
/// setting): |e1|, |phi - phi_d|, |v| and, certified per channel, the x, y input error.
void ExpectContainsTheFlight(const sim::Scenario& s, const CascadeCertificate& c) {
  sim::RunOptions o;
  o.mode = sim::Mode::kContinuous;
  const sim::SimulationResult r = sim::Simulate(s, o);
  ASSERT_TRUE(r.integration_ok);
  for (const ChannelCertificate& ch : c.channels) {
    const auto i = static_cast<std::size_t>(ch.channel);
    double e1 = 0, v = 0, dv = 0, dang = 0;
    for (const sim::Sample& x : r.samples) {
      e1 = std::max(e1, std::abs(x.e1_true[i]));
      v = std::max(v, std::abs(x.v[i]));
      dv = std::max(dv, std::abs(x.input_mismatch[i]));
      if (i >= 3) dang = std::max(dang, std::abs(x.x[6 + 2 * (i - 3)] - x.attitude_cmd[i - 3]));
    }
    const char* name = model::ChannelName(ch.channel);
    EXPECT_LE(e1, ch.e1_bound * (1 + 1e-9) + 1e-12) << name;
    EXPECT_LT(ch.e1_bound, ch.kb) << name;
    EXPECT_LE(v, ch.v_bound * (1 + 1e-9) + 1e-12) << name;
    if ((i == 1 || i == 2) && ch.part == "channel") {
      EXPECT_LE(dv, ch.input_error * (1 + 1e-9) + 1e-12) << name;
    }
    if (i >= 3) {
      EXPECT_LE(dang, ch.attitude_error_bound * (1 + 1e-9) + 1e-12) << name;
    }
  }
}

// A planted pair with time-scale separation (fast attitude, slow position): the per-channel
// small-gain form closes the loop on hover_certify, and its bounds contain the flight.
TEST(CertifyCascade, PerChannelFormClosesWithTimeScaleSeparation) {
  const sim::Scenario s = HoverWith({12.0, 12.0, 3.0, 0.05}, {0.5, 1.0, 2.0, 0.5});
  const CascadeCertificate c = CertifyCascade(s, Coarse());
  ASSERT_TRUE(c.closed) << c.why;
  EXPECT_EQ(c.method, "per-channel small gain");
  EXPECT_EQ(c.verdict, Verdict::kPass);
  ASSERT_EQ(c.requirements.size(), 7u);
  EXPECT_EQ(c.requirements.back().id, "CERT-CASCADE");
  EXPECT_EQ(Decide(c.requirements), Verdict::kPass);
  EXPECT_LT(c.spectral_radius, 1.0);
  ASSERT_EQ(c.loops.size(), 2u);
  for (const LoopGain& l : c.loops) EXPECT_LT(l.gain, 1.0) << l.loop;
  // The roll disturbance drives y through the coupling: a nonzero bound there.
  EXPECT_GT(c.channels[2].e1_bound, 0.0);
  ExpectContainsTheFlight(s, c);
}

// Table 3's attitude gains with this project's position gains (no time-scale separation):
// the per-channel form refuses and names its failing loop gain (>= 1); the joint loops,
// closed exactly in their linear parts, certify, and contain the flight.
TEST(CertifyCascade, PerChannelFormRefusesTable3GainsTheJointLoopsCertifyThem) {
  const sim::Scenario s = HoverWith(kAttitude, kPosition);
  const CascadeCertificate c = CertifyCascade(s, Coarse());
  ASSERT_EQ(c.methods.size(), 2u);
  EXPECT_EQ(c.methods[0].name, "per-channel small gain");
  EXPECT_FALSE(c.methods[0].closed);
  ASSERT_EQ(c.methods[0].loops.size(), 2u);
  EXPECT_GE(c.methods[0].loops[0].gain, 1.0);
  EXPECT_NE(c.methods[0].why.find(">= 1 (by"), std::string::npos) << c.methods[0].why;
  EXPECT_TRUE(c.methods[1].closed) << c.methods[1].why;
  EXPECT_EQ(c.method, "joint loops");
  EXPECT_EQ(c.verdict, Verdict::kPass);
  for (const LoopGain& l : c.loops) EXPECT_LT(l.gain, 0.2) << l.loop;  // second-order remainders at hover
  ExpectContainsTheFlight(s, c);
}

// A slow attitude loop under a fast position loop: the joint loop's linear part is not
// Hurwitz (the cascade is unstable at hover) and the per-channel gain is far above 1: refuted.
TEST(CertifyCascade, RefusesAPlantedUnstablePair) {
  const sim::Scenario s = HoverWith({1.0, 0.6, 1.1, 1.0}, {5.0, 10.0, 20.0, 0.05});
  const CascadeCertificate c = CertifyCascade(s, Coarse());
  EXPECT_FALSE(c.closed);
  EXPECT_EQ(c.verdict, Verdict::kFail);
  EXPECT_EQ(Decide(c.requirements), Verdict::kFail);
  EXPECT_NE(c.why.find("unstable"), std::string::npos) << c.why;
  EXPECT_NE(c.why.find(">= 1 (by"), std::string::npos) << c.why;
  for (const ChannelCertificate& ch : c.channels) EXPECT_EQ(ch.verdict, Verdict::kInconclusive);
}

TEST(CertifyCascade, RefusesWhatIsOutsideTheModel) {
  const sim::Scenario full = sim::LoadScenario(kDir + "/scenarios/paper_case1_full_hover.toml");
  const CascadeCertificate cf = CertifyCascade(full, {});
  EXPECT_EQ(cf.verdict, Verdict::kInconclusive);
  EXPECT_NE(cf.why.find("plant = \"full\""), std::string::npos) << cf.why;
  sim::Scenario noisy = sim::LoadScenario(kDir + "/scenarios/hover_certify.toml");
  noisy.noise.position_std_m = 0.01;
  const CascadeCertificate cn = CertifyCascade(noisy, {});
  EXPECT_EQ(cn.verdict, Verdict::kInconclusive);
  EXPECT_NE(cn.why.find("noise.position_std_m"), std::string::npos) << cn.why;
  for (const Requirement& q : cn.requirements) EXPECT_EQ(q.verdict, Verdict::kInconclusive) << q.id;
}

// paper_case2 (position-only plant, noise bounded at 6 sigma): decided either way, and
// the document carries every requirement with its evidence in the verdict schema.
TEST(CertifyCascade, DecidesCase2AndWritesTheVerdictSchema) {
  const sim::Scenario s = sim::LoadScenario(kDir + "/scenarios/paper_case2.toml");
  const CascadeCertificate c = CertifyCascade(s, {});
  EXPECT_NE(c.verdict, Verdict::kInconclusive) << c.why;
  EXPECT_EQ(c.channels.size(), 3u);
  const auto j = reports::CertificateJson(s, c);
  EXPECT_EQ(j["schema"], "tricert.verdict/2");
  EXPECT_EQ(j["verdict"], VerdictName(Decide(c.requirements)));
  ASSERT_EQ(j["requirements"].size(), 4u);
  EXPECT_EQ(j["requirements"][0]["id"], "CERT-altitude");
  EXPECT_EQ(j["requirements"][3]["id"], "CERT-CASCADE");
  EXPECT_FALSE(j["requirements"][3]["evidence"]["assumptions"].empty());
  EXPECT_FALSE(j["requirements"][1]["evidence"]["linear_gains"].empty());
}

TEST(CertifyCascade, ValidatesItsFlags) {
  const sim::Scenario s = sim::LoadScenario(kDir + "/scenarios/hover_certify.toml");
  CertifyRequest q;
  q.noise_sigmas = 0.5;
  try {
    Validate(q, s);
    FAIL() << "accepted --noise-sigmas 0.5";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--noise-sigmas"), std::string::npos) << e.what();
  }
  q = {};
  q.gains = "PID";
  EXPECT_THROW(Validate(q, s), ConfigError);
  q.gains = "NO_SUCH_SET";
  EXPECT_THROW(Validate(q, s), ConfigError);
}

}  // namespace
}  // namespace tricert::verify
