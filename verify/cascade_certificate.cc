#include "verify/cascade_certificate.h"

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <complex>
#include <functional>
#include <span>
#include <cmath>
#include <numbers>
#include <sstream>

#include "common/config_reader.h"
#include "common/validate.h"
#include "controller/blf_controller.h"
#include "model/control_plant.h"

namespace tricert::verify {

namespace {

namespace bn = boost::numeric;
using I = Interval;

double Up(const I& x) { return x.upper(); }
double Lo(const I& x) { return x.lower(); }
double MagUp(const I& x) { return std::max(-x.lower(), x.upper()); }

std::string Num(double v, int digits = 4) { return FormatMeasured(v, digits); }

// ---------------------------------------------------------------------------------------
// Step 1-3: the linear parts and their certified gains.

/// A linear part x' = A x + sum_j b_j w_j with named output rows c_o: every gain
/// sup|c_o x| / sup|w_j| (L1 norm of c_o e^(At) b_j) and the initial state's response.
struct LinearPart {
  SquareMatrix a;
  Contraction k;
  std::vector<std::string> out, in;
  std::vector<std::vector<double>> rows, cols;
  std::vector<double> x0;
  std::vector<double> extra_x0;  ///< an initial-state uncertainty direction (per unit), or empty
  std::vector<std::vector<double>> gain, estimate;  ///< [output][input]
  std::vector<double> init;        ///< sup_t |c_o e^(At) x0|
  std::vector<double> init_extra;  ///< sup_t |c_o e^(At) extra_x0|

  int Out(std::string_view name) const { return Index(out, name); }
  int In(std::string_view name) const { return Index(in, name); }
  static int Index(const std::vector<std::string>& v, std::string_view name) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (v[i] == name) return static_cast<int>(i);
    }
    return -1;
  }
};

/// Certifies every response; false (with the reason) when one is not certified.
bool BoundAll(const PeakGainOptions& o, LinearPart* p, std::string* why) {
  p->k = CertifyContraction(p->a);
  if (!p->k.verified) {
    *why = "the linear part is not verified Hurwitz: " + p->k.why;
    return false;
  }
  const auto nonzero = [](const std::vector<double>& v) {
    return std::any_of(v.begin(), v.end(), [](double x) { return x != 0.0; });
  };
  p->gain.assign(p->rows.size(), std::vector<double>(p->cols.size(), 0.0));
  p->estimate = p->gain;
  p->init.assign(p->rows.size(), 0.0);
  p->init_extra.assign(p->rows.size(), 0.0);
  std::vector<std::span<const double>> rows;
  for (const std::vector<double>& r : p->rows) rows.emplace_back(r);
  // One propagation per input column (or initial state) for all the output rows.
  const auto respond = [&](const std::vector<double>& x0, const std::string& what,
                           const std::function<void(std::size_t, const ResponseBound&)>& take) {
    const std::vector<ResponseBound> b = BoundResponses(p->a, p->k, rows, x0, o);
    for (std::size_t r = 0; r < b.size(); ++r) {
      if (!b[r].certified) {
        *why = what + " -> " + p->out[r] + " is not certified: " + b[r].why;
        return false;
      }
      take(r, b[r]);
    }
    return true;
  };
  for (std::size_t c = 0; c < p->cols.size(); ++c) {
    if (!respond(p->cols[c], "the gain " + p->in[c], [&](std::size_t r, const ResponseBound& b) {
          p->gain[r][c] = b.l1_upper;
          p->estimate[r][c] = b.l1_estimate;
        })) {
      return false;
    }
  }
  if (nonzero(p->x0) &&
      !respond(p->x0, "the initial state's response", [&](std::size_t r, const ResponseBound& b) { p->init[r] = b.sup_upper; })) {
    return false;
  }
  if (!p->extra_x0.empty() && nonzero(p->extra_x0) &&
      !respond(p->extra_x0, "the initial filter offset's response",
               [&](std::size_t r, const ResponseBound& b) { p->init_extra[r] = b.sup_upper; })) {
    return false;
  }
  return true;
}

/// sup_t |c_o x(t)| <= init + extra_mag init_extra + sum_j gain_j w_j (upward).
double OutputBound(const LinearPart& p, int o, const std::vector<double>& w, double extra_mag) {
  I s = I(p.init[static_cast<std::size_t>(o)]) + I(extra_mag) * I(p.init_extra[static_cast<std::size_t>(o)]);
  for (std::size_t j = 0; j < w.size(); ++j) s += I(p.gain[static_cast<std::size_t>(o)][j]) * I(w[j]);
  return Up(s);
}

// Input names of the position parts and the attitude parts.
constexpr const char* kInDp = "d'";
constexpr const char* kInR2 = "r''";
constexpr const char* kInDv = "dv (known input error)";
constexpr const char* kInDn = "dn (input noise)";
constexpr const char* kInPsi = "psi (barrier term)";
constexpr const char* kInNoise = "n (position noise)";
constexpr const char* kInRate = "angle_d'";
constexpr const char* kOutE1 = "e1";
constexpr const char* kOutE1Dot = "e1'";
constexpr const char* kOutV = "v";
constexpr const char* kOutVDot = "v' (state part)";
constexpr const char* kOutDang = "angle - angle_d";
constexpr const char* kOutRate = "angle'";

/// The law's v as a row of the position state (e1, e2, dtilde, z): header step 1.
std::array<double, 4> LawRow(const controller::ChannelGains& g, double a) {
  return {a * g.c_a - 1.0, -(a + g.c_b), 1.0, -1.0 / g.tau_s};
}

/// The input columns of the position part (header step 1).
std::vector<std::vector<double>> PositionColumns(const controller::ChannelGains& g) {
  const double n_e2 = -(g.c_a * g.c_b + 1.0 + g.c_a / g.tau_s);
  return {{0, 0, 1, 0}, {0, -1, 0, -1}, {0, 1, 0, 0}, {0, 1, -g.l, 0}, {0, -1, 0, 0}, {0, n_e2, 0, -g.c_a / g.tau_s}};
}

LinearPart PositionPart(const controller::ChannelGains& g, double a, const std::array<double, 4>& x0, double noise) {
  LinearPart p;
  p.a = ExactChannelMatrix(g);
  p.in = {kInDp, kInR2, kInDv, kInDn, kInPsi, kInNoise};
  p.cols = PositionColumns(g);
  if (noise == 0.0) {  // no position noise: drop its column
    p.in.pop_back();
    p.cols.pop_back();
  }
  const std::array<double, 4> law = LawRow(g, a);
  std::vector<double> law_a(4, 0.0);  // C_v A
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 4; ++i) law_a[static_cast<std::size_t>(j)] += law[static_cast<std::size_t>(i)] * p.a(i, j);
  }
  p.out = {kOutE1, kOutE1Dot, kOutV, kOutVDot};
  p.rows = {{1, 0, 0, 0}, {-g.c_a, 1, 0, 0}, {law.begin(), law.end()}, law_a};
  p.x0.assign(x0.begin(), x0.end());
  if (noise > 0.0) p.extra_x0 = {0, 0, 0, 1};  // z(0) = -c_a n(0): the filter starts at the measured alpha
  return p;
}

/// The attitude part with its command filter (header step 2), states (q1, q2, e1, e2, dtilde, z).
LinearPart AttitudePart(const controller::ChannelGains& g, double a, double wn, double zeta,
                        const std::array<double, 6>& x0) {
  LinearPart p;
  p.a = AttitudeWithFilterMatrix(g, wn, zeta);
  p.in = {kInRate, kInDp, kInPsi, kInDn};
  p.cols = {{-1, 0, 0, 0, 0, 0}, {0, 0, 0, 0, 1, 0}, {0, 0, 0, -1, 0, 0}, {0, 0, 0, 1, -g.l, 0}};
  const std::array<double, 4> law = LawRow(g, a);
  p.out = {kOutE1, kOutDang, kOutRate, kOutV};
  p.rows = {{0, 0, 1, 0, 0, 0},
            {1, 0, 1, 0, 0, 0},
            {0, 1, -g.c_a, 1, 0, 0},
            {0, -a, law[0], law[1], law[2], law[3]}};
  p.x0.assign(x0.begin(), x0.end());
  return p;
}

// Joint-loop names.
constexpr const char* kInF = "f = -a r' - d (position law's known part)";
constexpr const char* kInRho1 = "rho1 (attitude reference's nonlinear rest)";
constexpr const char* kInRho2 = "rho2 (thrust direction's nonlinear rest)";
constexpr const char* kInDpA = "d' (attitude)";
constexpr const char* kInPsiA = "psi (attitude barrier term)";
constexpr const char* kInDnA = "dn (attitude input noise)";
constexpr const char* kOutE1A = "e1 (attitude)";
constexpr const char* kOutVA = "v (attitude)";

/// The joint loop (header step 2b): the position channel, the command filter (q, q') and
/// the attitude channel that steers it, inputs and outputs as JointLoopMatrix documents.
LinearPart JointPart(const controller::ChannelGains& gp, double ap, const controller::ChannelGains& ga, double aa,
                     double wn, double zeta, double g, double sigma, const std::array<double, 10>& x0) {
  LinearPart p;
  p.a = JointLoopMatrix(gp, ap, ga, wn, zeta, g, sigma);
  const std::array<double, 4> cv = LawRow(gp, ap);
  const double w2 = wn * wn;
  // A column entering the filter's q'' with coefficient c also enters the attitude
  // channel's e2' and z' with -c (r'' = q'').
  const auto via_filter = [](std::vector<double>* col, double c) {
    (*col)[5] += c;
    (*col)[7] -= c;
    (*col)[9] -= c;
  };
  std::vector<double> dp(10, 0.0), r2(10, 0.0), dn(10, 0.0), psi(10, 0.0), f(10, 0.0), rho1(10, 0.0), rho2(10, 0.0),
      dpa(10, 0.0), psia(10, 0.0), dna(10, 0.0);
  dp[2] = 1.0;
  r2[1] = -1.0;
  r2[3] = -1.0;
  dn[1] = 1.0;
  dn[2] = -gp.l;
  // psi_p: -1 in e2' from the law, +1 from dv = ... - v_p; through phi_d = sigma v_p / g.
  via_filter(&psi, -w2 * sigma / g);
  f[1] = -1.0;
  via_filter(&f, w2 * sigma / g);
  rho1[1] = 0.0;
  via_filter(&rho1, w2);
  rho2[1] = 1.0;
  dpa[8] = 1.0;
  psia[7] = -1.0;
  dna[7] = 1.0;
  dna[8] = -ga.l;
  p.in = {kInDp, kInR2, kInDn, kInPsi, kInF, kInRho1, kInRho2, kInDpA, kInPsiA, kInDnA};
  p.cols = {dp, r2, dn, psi, f, rho1, rho2, dpa, psia, dna};
  std::vector<double> e1(10, 0.0), v(10, 0.0), e1a(10, 0.0), dang(10, 0.0), va(10, 0.0);
  e1[0] = 1.0;
  for (int j = 0; j < 4; ++j) {
    v[static_cast<std::size_t>(j)] = cv[static_cast<std::size_t>(j)];
    dang[static_cast<std::size_t>(j)] = -sigma * cv[static_cast<std::size_t>(j)] / g;
  }
  e1a[6] = 1.0;
  dang[4] = 1.0;
  dang[6] = 1.0;
  const std::array<double, 4> la = LawRow(ga, aa);
  va[5] = -aa;  // r' of the attitude channel is q'
  for (int j = 0; j < 4; ++j) va[static_cast<std::size_t>(6 + j)] = la[static_cast<std::size_t>(j)];
  p.out = {kOutE1, kOutV, kOutE1A, kOutDang, kOutVA};
  p.rows = {e1, v, e1a, dang, va};
  p.x0.assign(x0.begin(), x0.end());
  return p;
}

// ---------------------------------------------------------------------------------------
// Steps 4-5: the hypotheses and the map F.

// Layout of H.
constexpr int kE = 0;      // |e1|, 6 channels
constexpr int kV = 6;      // |v| of altitude, x, y
constexpr int kVd = 9;     // |v'| of altitude, x, y (cascade)
constexpr int kDang = 12;  // |phi - phi_d|, |theta - theta_d|, |psi - psi_d| (cascade)
constexpr int kOm = 15;    // |phi'|, |theta'|, |psi'| (cascade)
constexpr int kAngd = 18;  // |phi_d|, |theta_d|
constexpr int kRate = 20;  // |phi_d'|, |theta_d'| (cascade)
constexpr int kH = 22;

const char* HName(int j) {
  static const char* const names[kH] = {
      "|e1| altitude", "|e1| x", "|e1| y", "|e1| roll", "|e1| pitch", "|e1| yaw", "|v| altitude", "|v| x", "|v| y",
      "|v'| altitude", "|v'| x", "|v'| y", "|phi - phi_d|", "|theta - theta_d|", "|psi - psi_d|", "|phi'|",
      "|theta'|", "|psi'|", "|phi_d|", "|theta_d|", "|phi_d'|", "|theta_d'|"};
  return names[j];
}

/// The scenario's bounds that do not depend on H.
struct Exogenous {
  std::array<double, 6> xi{}, d_max{}, ref_rate{}, ref_accel{};
  std::array<double, 3> meas_noise{};   ///< position-only: |n| of h, x, y
  double u1_noise_N{0}, ux_noise{0}, uy_noise{0};
  std::array<double, 3> moment_noise_Nm{};
};

/// What one evaluation of F found besides H' (the derived bounds, for the report).
struct Derived {
  std::array<double, 6> delta{}, dv{}, dn{}, v_att{};
  std::array<double, 2> rho1{}, rho2{};  ///< the joint loops' remainders ((y, roll), (x, pitch))
  double u1_min_N{0}, u1_max_N{0}, tilt_cos_min{1};
};

struct Model {
  bool position_only{false};
  double m{0}, g{0}, sin_limit{0}, tilt_guard{0}, thrust_floor{0}, thrust_min{0}, thrust_max{0};
  double psi_d{0};
  std::array<double, 3> inertia{}, moment_limit{};
  std::array<double, 6> kb{}, clamp{}, a{};
  std::array<controller::ChannelGains, 6> gains{};
  Exogenous x;
  std::array<LinearPart, 6> parts;
  std::array<LinearPart, 2> joint;  ///< (y, roll) and (x, pitch): header step 2b
  int channels{6};
};

struct FResult {
  bool ok{false};
  std::string why;  ///< the limit that may act
  std::array<double, kH> h{};
  Derived d;
};

/// asin of an upper bound of a sine magnitude, upward (s < 1).
double AsinUp(double s) { return Up(bn::asin(I(std::min(s, 1.0)))); }

/// The thrust and the attitude references from H (step 4), shared by both forms: the
/// references' range with their saturation checked, the attitude box, the tilt guard and the
/// thrust limits and floor. False, with r->why, when a limit may act.
struct ThrustBounds {
  I g_lo, ux_b, uy_b, t_b, c_phid, c_min, u1m_lo, u1m_hi;
  double angd_phi{0}, angd_theta{0}, phi_max{0}, theta_max{0};
};

bool Fail(FResult* r, std::string why) {
  r->ok = false;
  r->why = std::move(why);
  return false;
}

/// Why the barrier clamp (doc 01 s5) may act in channel ch at the bound e of |e1|.
std::string ClampWhy(const Model& md, int ch, double e) {
  return std::string("the barrier clamp may act in ") + model::ChannelName(ch) + ": |e1| <= " + Num(e) + " reaches " +
         Num(md.clamp[static_cast<std::size_t>(ch)]) + " kb";
}

/// The same, for a map that returns its result: F refused, with why.
FResult Refused(FResult* r, std::string why) {
  Fail(r, std::move(why));
  return *r;
}

bool BoundThrust(const Model& md, const std::array<double, kH>& h, ThrustBounds* t, FResult* r) {
  const I g(md.g), m(md.m);
  // psi_d is exact data; its sine and cosine enclosed by MPFR:
  const I sy = bn::abs(bn::sin(I(md.psi_d))), cy = bn::abs(bn::cos(I(md.psi_d)));

  // The thrust and the attitude references, from |v_h|, |v_x|, |v_y| (H).
  const I vh(h[kV + 0]), vx(h[kV + 1]), vy(h[kV + 2]);
  const I g_lo = g - vh;  // v_h + g >= g - |v_h|
  if (!(Lo(g_lo) > 0.0)) return Fail(r, "the thrust may reach 0: |v_h| = " + Num(h[kV]) + " m/s^2 reaches g");
  const I ux_b = vx / g_lo, uy_b = vy / g_lo;  // |ux_cmd| = |v_x| c / (v_h + g) <= |v_x| / (g - |v_h|)
  const I s_phi = ux_b * sy + uy_b * cy;
  if (!(Up(s_phi) < md.sin_limit)) {
    return Fail(r, "the roll reference may saturate: |sin(phi_d)| <= " + Num(Up(s_phi)) + " reaches sin(limit) = " +
                Num(md.sin_limit));
  }
  const double angd_phi = AsinUp(Up(s_phi));
  const I c_phid = bn::cos(I(0.0, angd_phi));
  const I t_b = ux_b * cy + uy_b * sy;
  const I s_theta = t_b / I(Lo(c_phid));
  if (!(Up(s_theta) < md.sin_limit)) {
    return Fail(r, "the pitch reference may saturate: |sin(theta_d)| <= " + Num(Up(s_theta)) + " reaches sin(limit) = " +
                Num(md.sin_limit));
  }
  const double angd_theta = AsinUp(Up(s_theta));
  r->h[kAngd + 0] = angd_phi;
  r->h[kAngd + 1] = angd_theta;

  // The attitude box: the references' hypotheses plus the errors (cascade), or the
  // references alone (ideal attitude).
  const double phi_max = md.position_only ? h[kAngd] : Up(I(h[kAngd]) + I(h[kDang]));
  const double theta_max = md.position_only ? h[kAngd + 1] : Up(I(h[kAngd + 1]) + I(h[kDang + 1]));
  if (!(phi_max < 1.5 && theta_max < 1.5)) return Fail(r, "the attitude box reaches pi/2");
  const I c_min = I(Lo(bn::cos(I(0.0, phi_max)))) * I(Lo(bn::cos(I(0.0, theta_max))));
  r->d.tilt_cos_min = Lo(c_min);
  if (!md.position_only && !(Lo(c_min) > md.tilt_guard)) {
    return Fail(r, "the tilt guard may act: cos(phi) cos(theta) >= " + Num(Lo(c_min)) + " is not above " +
                Num(md.tilt_guard));
  }
  const I u1m_lo = g_lo, u1m_hi = (g + vh) / I(Lo(c_min));  // u1/m = (v_h + g) / (cos cos)
  r->d.u1_min_N = Lo(m * u1m_lo);
  r->d.u1_max_N = Up(m * u1m_hi);
  if (!(r->d.u1_min_N > md.thrust_floor && r->d.u1_min_N > md.thrust_min)) {
    return Fail(r, "the thrust floor may act: u1 >= " + Num(r->d.u1_min_N) + " N");
  }
  if (!(r->d.u1_max_N < md.thrust_max)) {
    return Fail(r, "the thrust limit may act: u1 <= " + Num(r->d.u1_max_N) + " N reaches " + Num(md.thrust_max) + " N");
  }
  *t = {g_lo, ux_b, uy_b, t_b, c_phid, c_min, u1m_lo, u1m_hi, angd_phi, angd_theta, phi_max, theta_max};
  return true;
}

FResult F(const Model& md, const std::array<double, kH>& h) {
  FResult r;
  const I g(md.g), m(md.m);
  ThrustBounds tb;
  if (!BoundThrust(md, h, &tb, &r)) return r;
  const I g_lo = tb.g_lo, ux_b = tb.ux_b, uy_b = tb.uy_b, t_b = tb.t_b, c_phid = tb.c_phid, u1m_hi = tb.u1m_hi;
  const double angd_phi = tb.angd_phi, angd_theta = tb.angd_theta, phi_max = tb.phi_max, theta_max = tb.theta_max;
  const I vh(h[kV + 0]), vx(h[kV + 1]), vy(h[kV + 2]);
  // psi_d is exact data; its sine and cosine enclosed by MPFR:
  const I sy = bn::abs(bn::sin(I(md.psi_d))), cy = bn::abs(bn::cos(I(md.psi_d)));
  const I sin_phi_max = bn::sin(I(phi_max)), sin_theta_max = bn::sin(I(theta_max));

  // Input errors of the position channels.
  std::array<I, 3> dv{I(0.0), I(0.0), I(0.0)}, dn{I(0.0), I(0.0), I(0.0)};
  const I n1 = I(md.x.u1_noise_N) / m;  // |u1 noise| / m
  if (!md.position_only) {
    const std::array<double, 6> sl = ThrustDirectionSlopes(phi_max, theta_max, Lo(I(md.psi_d) - I(h[kDang + 2])),
                                                           Up(I(md.psi_d) + I(h[kDang + 2])));
    const I da(h[kDang]), db(h[kDang + 1]), dc(h[kDang + 2]);
    dv[1] = u1m_hi * (I(sl[0]) * da + I(sl[1]) * db + I(sl[2]) * dc);
    dv[2] = u1m_hi * (I(sl[3]) * da + I(sl[4]) * db + I(sl[5]) * dc);
    // u1 noise, unknown to the observers: (n1/m) cos cos in h, (n1/m) ux_meas in x, y.
    const I dir = Min(I(1.0), sin_phi_max + sin_theta_max);
    dn = {n1, n1 * dir, n1 * dir};
  } else {
    // Ideal attitude, noisy (u1, ux, uy) applied, the command known to the observers.
    const I nx(md.x.ux_noise), ny(md.x.uy_noise);
    const I uxa = ux_b + nx, uya = uy_b + ny;
    const I c_app2 = I(1.0) - uxa * uxa - uya * uya;
    if (!(Lo(c_app2) > 0.0)) return Refused(&r, "the noisy thrust direction may reach the horizontal");
    const I c_app = bn::sqrt(c_app2);
    const I dc = (uxa * nx + uya * ny) / I(Lo(c_app));
    dn[0] = n1 + (u1m_hi + n1) * dc;
    dn[1] = n1 * ux_b + (u1m_hi + n1) * nx;
    dn[2] = n1 * uy_b + (u1m_hi + n1) * ny;
  }

  // The position channels (step 1).
  std::array<double, 3> e1dot{};
  for (int i = 0; i < 3; ++i) {
    const LinearPart& p = md.parts[static_cast<std::size_t>(i)];
    const controller::ChannelGains& gc = md.gains[static_cast<std::size_t>(i)];
    const double noise = md.x.meas_noise[static_cast<std::size_t>(i)];
    const double e_in = Up(I(h[kE + i]) + I(noise));
    if (!(e_in < md.clamp[static_cast<std::size_t>(i)] * md.kb[static_cast<std::size_t>(i)])) {
      return Refused(&r, ClampWhy(md, i, e_in));
    }
    const double delta = SectorBoundUpper(e_in, md.kb[static_cast<std::size_t>(i)]);
    r.d.delta[static_cast<std::size_t>(i)] = delta;
    r.d.dv[static_cast<std::size_t>(i)] = MagUp(dv[static_cast<std::size_t>(i)]);
    r.d.dn[static_cast<std::size_t>(i)] = MagUp(dn[static_cast<std::size_t>(i)]);
    std::vector<double> w = {md.x.xi[static_cast<std::size_t>(i)], md.x.ref_accel[static_cast<std::size_t>(i)],
                             r.d.dv[static_cast<std::size_t>(i)], r.d.dn[static_cast<std::size_t>(i)], delta};
    if (noise > 0.0) w.push_back(noise);
    const double extra = Up(I(gc.c_a) * I(noise));
    r.h[kE + i] = OutputBound(p, p.Out(kOutE1), w, extra);
    e1dot[static_cast<std::size_t>(i)] = OutputBound(p, p.Out(kOutE1Dot), w, extra);
    const double a = md.a[static_cast<std::size_t>(i)];
    const I noise_v = bn::abs(I(gc.c_a) * I(gc.c_b) + I(1.0) + I(gc.c_a) / I(gc.tau_s)) * I(noise);
    r.h[kV + i] = Up(I(OutputBound(p, p.Out(kOutV), w, extra)) + I(delta) +
                     I(std::abs(a)) * I(md.x.ref_rate[static_cast<std::size_t>(i)]) +
                     I(md.x.d_max[static_cast<std::size_t>(i)]) + noise_v);
    if (!md.position_only) {
      // v' = C_v A x + sum_j (C_v b_j) w_j - a r'' - d' - psi'(e1) e1'  (no position noise here).
      const std::array<double, 4> law = LawRow(gc, a);
      I feed(0.0);
      for (std::size_t j = 0; j < p.cols.size(); ++j) {
        I cb(0.0);
        for (int k = 0; k < 4; ++k) cb += I(law[static_cast<std::size_t>(k)]) * I(p.cols[j][static_cast<std::size_t>(k)]);
        if (p.in[j] == kInDp) cb -= I(1.0);
        if (p.in[j] == kInR2) cb -= I(a);
        feed += bn::abs(cb) * I(w[j]);
      }
      const I slope(SectorSlopeUpper(e_in, md.kb[static_cast<std::size_t>(i)]));
      r.h[kVd + i] = Up(I(OutputBound(p, p.Out(kOutVDot), w, extra)) + feed + slope * I(e1dot[static_cast<std::size_t>(i)]));
    }
  }
  if (md.position_only) {
    r.ok = true;
    return r;
  }

  // The attitude references' rates (step 4), from |v|, |v'| (H) and the attitude rates (H).
  const I vdh(h[kVd + 0]), vdx(h[kVd + 1]), vdy(h[kVd + 2]);
  const I cdot = sin_phi_max * I(h[kOm + 0]) + sin_theta_max * I(h[kOm + 1]);
  const I uxd = (vdx + vx * cdot) / g_lo + vx * vdh / (g_lo * g_lo);
  const I uyd = (vdy + vy * cdot) / g_lo + vy * vdh / (g_lo * g_lo);
  const I rate_phi = (uxd * sy + uyd * cy) / I(Lo(c_phid));
  const I c_thetad = bn::cos(I(0.0, angd_theta));
  const I s_phid = bn::sin(I(angd_phi));
  const I rate_theta =
      ((uxd * cy + uyd * sy) / I(Lo(c_phid)) + t_b * s_phid * rate_phi / I(Lo(c_phid * c_phid))) / I(Lo(c_thetad));
  r.h[kRate + 0] = Up(rate_phi);
  r.h[kRate + 1] = Up(rate_theta);

  // The attitude channels with their filters (step 2).
  for (int k = 0; k < 3; ++k) {
    const int ch = 3 + k;
    const LinearPart& p = md.parts[static_cast<std::size_t>(ch)];
    const double e_in = h[kE + ch];
    if (!(e_in < md.clamp[static_cast<std::size_t>(ch)] * md.kb[static_cast<std::size_t>(ch)])) {
      return Refused(&r, ClampWhy(md, ch, e_in));
    }
    const double delta = SectorBoundUpper(e_in, md.kb[static_cast<std::size_t>(ch)]);
    const double dnk = Up(I(md.x.moment_noise_Nm[static_cast<std::size_t>(k)]) / I(md.inertia[static_cast<std::size_t>(k)]));
    r.d.delta[static_cast<std::size_t>(ch)] = delta;
    r.d.dn[static_cast<std::size_t>(ch)] = dnk;
    const std::vector<double> w = {k < 2 ? h[kRate + k] : 0.0, md.x.xi[static_cast<std::size_t>(ch)], delta, dnk};
    r.h[kE + ch] = OutputBound(p, p.Out(kOutE1), w, 0.0);
    r.h[kDang + k] = OutputBound(p, p.Out(kOutDang), w, 0.0);
    r.h[kOm + k] = OutputBound(p, p.Out(kOutRate), w, 0.0);
    const double v_att = Up(I(OutputBound(p, p.Out(kOutV), w, 0.0)) + I(delta) + I(md.x.d_max[static_cast<std::size_t>(ch)]));
    r.d.v_att[static_cast<std::size_t>(ch)] = v_att;
    const double moment = Up(I(md.inertia[static_cast<std::size_t>(k)]) * I(v_att));
    if (!(moment < md.moment_limit[static_cast<std::size_t>(k)])) {
      return Refused(&r, std::string("the moment limit may act in ") + model::ChannelName(ch) + ": |M| <= " + Num(moment) +
                  " N m reaches " + Num(md.moment_limit[static_cast<std::size_t>(k)]) + " N m");
    }
  }
  r.ok = true;
  return r;
}

/// F of the joint loops (header step 5 with step 2b; cascade, psi_d = 0): the lateral and
/// longitudinal loops closed in their linear parts, the rest (the nonlinear remainders
/// rho1, rho2 of the attitude references and the thrust direction, the barrier terms, the
/// altitude's u1) bounded from H.
FResult FJoint(const Model& md, const std::array<double, kH>& h) {
  FResult r;
  const I g(md.g), m(md.m);
  ThrustBounds tb;
  if (!BoundThrust(md, h, &tb, &r)) return r;
  const I vh(h[kV + 0]), vx(h[kV + 1]), vy(h[kV + 2]);
  const I g_lo = tb.g_lo, uy_b = tb.uy_b, c_phid = tb.c_phid, c_min = tb.c_min;
  const I s_theta = tb.t_b / I(Lo(c_phid));  // psi_d = 0: sin(theta_d) = -ux_cmd / cos(phi_d)
  const double phi_max = tb.phi_max, theta_max = tb.theta_max, psi_max = h[kDang + 2];
  if (!(psi_max < 1.5)) return Refused(&r, "the attitude box reaches pi/2");
  const I mu(Lo(tb.u1m_lo), Up(tb.u1m_hi));  // u1 / m = (v_h + g) / (cos phi cos theta)
  // The box of the actual attitude and the partial derivatives of h_y = uy - phi and h_x =
  // ux + theta (both 0 at phi = theta = psi = 0), for the mean-value bounds of rho2.
  const I phi(-phi_max, phi_max), theta(-theta_max, theta_max), psi(-psi_max, psi_max);
  const I sf = bn::sin(phi), cf = bn::cos(phi), st = bn::sin(theta), ct = bn::cos(theta), sp = bn::sin(psi),
          cp = bn::cos(psi);
  const I uy_box = -(cf * st * sp - sf * cp), ux_box = -(cf * st * cp + sf * sp);
  const I hy_phi = sf * st * sp + cf * cp - I(1.0), hy_theta = -(cf * ct * sp), hy_psi = -(cf * st * cp + sf * sp);
  const I hx_phi = sf * st * cp - cf * sp, hx_theta = I(1.0) - cf * ct * cp, hx_psi = cf * st * sp - sf * cp;
  const I pm(phi_max), tm(theta_max), ym(psi_max);
  const I dmu = Max(bn::abs(I(mu.upper()) - g), bn::abs(g - I(mu.lower())));
  // rho2 = (u1/m) u - sigma g angle = (u1/m - g) u + g h.
  const I rho2_y = dmu * I(MagUp(uy_box)) + g * (I(MagUp(hy_phi)) * pm + I(MagUp(hy_theta)) * tm + I(MagUp(hy_psi)) * ym);
  const I rho2_x = dmu * I(MagUp(ux_box)) + g * (I(MagUp(hx_phi)) * pm + I(MagUp(hx_theta)) * tm + I(MagUp(hx_psi)) * ym);
  // rho1 = angle_d - sigma v / g: the asin's rest plus v (c / (v_h + g) / cos(phi_d)^k - 1 / g).
  const I cm(Lo(c_min), 1.0), vhg(Lo(g_lo), Up(g + vh));
  const I asin_rest_y = bn::asin(I(Up(uy_b))) - I(Up(uy_b));
  const I rho1_y = I(Up(asin_rest_y)) + vy * I(MagUp(cm / vhg - I(1.0) / g));
  const I asin_rest_x = bn::asin(I(Up(s_theta))) - I(Up(s_theta));
  const I rho1_x = I(Up(asin_rest_x)) + vx * I(MagUp(cm / (vhg * c_phid) - I(1.0) / g));
  const double n1 = Up(I(md.x.u1_noise_N) / m);
  const I dir = Min(I(1.0), bn::sin(I(phi_max)) + bn::sin(I(theta_max)));
  const std::array<double, 3> dn_pos = {n1, Up(I(n1) * dir), Up(I(n1) * dir)};

  const auto clamp_check = [&](int ch, double e) -> bool {
    return e < md.clamp[static_cast<std::size_t>(ch)] * md.kb[static_cast<std::size_t>(ch)];
  };
  for (int ch = 0; ch < 6; ++ch) {
    if (!clamp_check(ch, h[kE + ch])) return Refused(&r, ClampWhy(md, ch, h[kE + ch]));
    r.d.delta[static_cast<std::size_t>(ch)] = SectorBoundUpper(h[kE + ch], md.kb[static_cast<std::size_t>(ch)]);
  }
  const auto dnk = [&](int k) {
    return Up(I(md.x.moment_noise_Nm[static_cast<std::size_t>(k)]) / I(md.inertia[static_cast<std::size_t>(k)]));
  };
  const auto moment_check = [&](int ch, double v_att) -> std::string {
    const int k = ch - 3;
    const double moment = Up(I(md.inertia[static_cast<std::size_t>(k)]) * I(v_att));
    if (moment < md.moment_limit[static_cast<std::size_t>(k)]) return {};
    return std::string("the moment limit may act in ") + model::ChannelName(ch) + ": |M| <= " + Num(moment) +
           " N m reaches " + Num(md.moment_limit[static_cast<std::size_t>(k)]) + " N m";
  };

  // Altitude: its own part, no input error (u1 from the measured attitude).
  {
    const LinearPart& p = md.parts[0];
    const std::vector<double> w = {md.x.xi[0], md.x.ref_accel[0], 0.0, dn_pos[0], r.d.delta[0]};
    r.d.dn[0] = dn_pos[0];
    r.h[kE + 0] = OutputBound(p, p.Out(kOutE1), w, 0.0);
    r.h[kV + 0] = Up(I(OutputBound(p, p.Out(kOutV), w, 0.0)) + I(r.d.delta[0]) +
                     I(std::abs(md.a[0])) * I(md.x.ref_rate[0]) + I(md.x.d_max[0]));
  }
  // The joint loops: (y, roll) and (x, pitch).
  for (int loop = 0; loop < 2; ++loop) {
    const int pc = loop == 0 ? 2 : 1, ac = loop == 0 ? 3 : 4;
    const LinearPart& p = md.joint[static_cast<std::size_t>(loop)];
    const double f = Up(I(std::abs(md.a[static_cast<std::size_t>(pc)])) * I(md.x.ref_rate[static_cast<std::size_t>(pc)]) +
                        I(md.x.d_max[static_cast<std::size_t>(pc)]));
    const double rho1 = Up(loop == 0 ? rho1_y : rho1_x), rho2 = Up(loop == 0 ? rho2_y : rho2_x);
    const double dp = r.d.delta[static_cast<std::size_t>(pc)], da = r.d.delta[static_cast<std::size_t>(ac)];
    const std::vector<double> w = {md.x.xi[static_cast<std::size_t>(pc)], md.x.ref_accel[static_cast<std::size_t>(pc)],
                                   dn_pos[static_cast<std::size_t>(pc)], dp, f, rho1, rho2,
                                   md.x.xi[static_cast<std::size_t>(ac)], da, dnk(ac - 3)};
    r.d.dn[static_cast<std::size_t>(pc)] = dn_pos[static_cast<std::size_t>(pc)];
    r.d.dn[static_cast<std::size_t>(ac)] = dnk(ac - 3);
    r.d.dv[static_cast<std::size_t>(pc)] = rho2;  // the input error's nonlinear rest (its linear part is in the loop)
    r.d.rho1[static_cast<std::size_t>(loop)] = rho1;
    r.d.rho2[static_cast<std::size_t>(loop)] = rho2;
    r.h[kE + pc] = OutputBound(p, p.Out(kOutE1), w, 0.0);
    r.h[kV + pc] = Up(I(OutputBound(p, p.Out(kOutV), w, 0.0)) + I(dp) + I(f));
    r.h[kE + ac] = OutputBound(p, p.Out(kOutE1A), w, 0.0);
    r.h[kDang + ac - 3] = Up(I(OutputBound(p, p.Out(kOutDang), w, 0.0)) + (I(dp) + I(f)) / g + I(rho1));
    const double v_att = Up(I(OutputBound(p, p.Out(kOutVA), w, 0.0)) + I(da) + I(md.x.d_max[static_cast<std::size_t>(ac)]));
    r.d.v_att[static_cast<std::size_t>(ac)] = v_att;
    if (const std::string why = moment_check(ac, v_att); !why.empty()) return Refused(&r, why);
  }
  // Yaw: its own part with the filter (psi_d constant: no input through it).
  {
    const LinearPart& p = md.parts[5];
    const std::vector<double> w = {0.0, md.x.xi[5], r.d.delta[5], dnk(2)};
    r.d.dn[5] = dnk(2);
    r.h[kE + 5] = OutputBound(p, p.Out(kOutE1), w, 0.0);
    r.h[kDang + 2] = OutputBound(p, p.Out(kOutDang), w, 0.0);
    const double v_att = Up(I(OutputBound(p, p.Out(kOutV), w, 0.0)) + I(r.d.delta[5]) + I(md.x.d_max[5]));
    r.d.v_att[5] = v_att;
    if (const std::string why = moment_check(5, v_att); !why.empty()) return Refused(&r, why);
  }
  r.ok = true;
  return r;
}

bool Below(const std::array<double, kH>& fh, const std::array<double, kH>& h) {
  for (int j = 0; j < kH; ++j) {
    if (!(fh[j] < h[j] || fh[j] == 0.0)) return false;
  }
  return true;
}

using FMap = FResult (*)(const Model&, const std::array<double, kH>&);

/// Spectral radius of a nonnegative matrix's principal submatrix on `idx`.
double SpectralRadius(const Eigen::MatrixXd& j, const std::vector<int>& idx) {
  Eigen::MatrixXd s(static_cast<int>(idx.size()), static_cast<int>(idx.size()));
  for (std::size_t a = 0; a < idx.size(); ++a) {
    for (std::size_t b = 0; b < idx.size(); ++b) s(static_cast<int>(a), static_cast<int>(b)) = j(idx[a], idx[b]);
  }
  const Eigen::VectorXcd ev = s.eigenvalues();
  double rho = 0.0;
  for (int i = 0; i < ev.size(); ++i) rho = std::max(rho, std::abs(ev(i)));
  return rho;
}

/// Step 6: the finite-difference Jacobian of F at h, its spectral radius and the loop gains.
void LoopGains(const Model& md, FMap f, bool joint, const std::array<double, kH>& h, CertifyMethod* out) {
  const FResult base = f(md, h);
  if (!base.ok) return;
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(kH, kH);
  for (int c = 0; c < kH; ++c) {
    std::array<double, kH> hp = h;
    const double step = 1e-6 * std::max(h[c], 1e-6);
    hp[c] += step;
    const FResult fp = f(md, hp);
    if (!fp.ok) continue;
    for (int r = 0; r < kH; ++r) j(r, c) = std::max(0.0, (fp.h[r] - base.h[r]) / step);
  }
  std::vector<int> all(kH);
  for (int i = 0; i < kH; ++i) all[static_cast<std::size_t>(i)] = i;
  out->spectral_radius = SpectralRadius(j, all);
  if (md.position_only) return;
  if (joint) {
    // The joint loops' own hypotheses: what is left of each loop once its linear part is closed.
    out->loops.push_back({"lateral (y, roll): remainders", SpectralRadius(j, {kE + 2, kE + 3, kV + 2, kDang + 0, kAngd + 0})});
    out->loops.push_back({"longitudinal (x, pitch): remainders", SpectralRadius(j, {kE + 1, kE + 4, kV + 1, kDang + 1, kAngd + 1})});
    return;
  }
  // Around each attitude loop: Dang_k <- Rate_k (the attitude part), Rate_k <- (two steps:
  // through v, v' of the position channels) <- Dang_k.
  const Eigen::MatrixXd j2 = j * j;
  out->loops.push_back({"roll -> y -> roll", j(kDang + 0, kRate + 0) * j2(kRate + 0, kDang + 0)});
  out->loops.push_back({"pitch -> x -> pitch", j(kDang + 1, kRate + 1) * j2(kRate + 1, kDang + 1)});
}

/// Step 5: H_(n+1) = F(H_n) (1 + 1e-6) from H_0 = 0, until F(H) < H or a limit may act.
struct Iteration {
  CertifyMethod method;
  bool have_ok{false};
  FResult last;                       ///< F at the last H where it was defined
  std::array<double, kH> last_h{};    ///< that H
};

Iteration Iterate(const Model& md, FMap f, bool joint, const char* name, int max_iterations) {
  Iteration it;
  it.method.name = name;
  std::array<double, kH> h{};
  bool failed = false;
  for (int n = 1; n <= max_iterations; ++n) {
    const FResult fh = f(md, h);
    it.method.iterations = n;
    if (!fh.ok) {
      failed = true;
      it.method.why = fh.why;
      break;
    }
    it.last = fh;
    it.last_h = h;
    it.have_ok = true;
    if (n > 1 && Below(fh.h, h)) {
      it.method.closed = true;
      break;
    }
    bool huge = false;
    for (int j = 0; j < kH; ++j) {
      h[j] = Up(I(fh.h[j]) * I(1.0 + 1e-6));
      if (!(h[j] < 1e12)) huge = true;
    }
    if (huge) {
      failed = true;
      it.method.why = "the bounds diverge";
      break;
    }
  }
  if (!it.method.closed && !failed) {
    it.method.why = "the iteration did not close within " + std::to_string(max_iterations) + " steps";
  }
  if (it.have_ok) LoopGains(md, f, joint, it.last_h, &it.method);
  std::string loops;
  for (const LoopGain& l : it.method.loops) loops += "; " + l.loop + " gain " + Num(l.gain);
  const std::string radius = "spectral radius of the Jacobian of F " + Num(it.method.spectral_radius) + loops;
  if (it.method.closed) {
    it.method.why = "closes: F(H) < H in every bound after " + std::to_string(it.method.iterations) + " iterations (" +
                    radius + ")";
  } else {
    std::string worst;
    for (const LoopGain& l : it.method.loops) {
      if (l.gain >= 1.0) worst += "; the loop " + l.loop + " has gain " + Num(l.gain) + " >= 1 (by " + Num(l.gain - 1.0) + ")";
    }
    if (it.method.spectral_radius >= 1.0) {
      worst += "; the Jacobian of F has spectral radius " + Num(it.method.spectral_radius) + " >= 1 (by " +
               Num(it.method.spectral_radius - 1.0) + ")";
    }
    it.method.why = "fails: " + it.method.why + worst + " (" + radius + ")";
  }
  return it;
}

double SinusoidAmp(const sim::SinusoidTerm& t) { return std::hypot(t.cos_amp, t.sin_amp); }

/// The scenario's features outside the certificate's model (header, "Not in the model").
std::vector<std::string> NotCovered(const sim::Scenario& s) {
  std::vector<std::string> out;
  const bool pos_only = s.plant == model::PlantKind::kPositionOnly;
  if (s.full_vehicle) out.push_back("plant = \"full\": the allocation, aerodynamics and actuators are not in the model");
  if (s.transition) out.push_back("[transition]: the transition manager is not in the model");
  if (s.reference.type != "hover" && s.reference.type != "circle") {
    out.push_back("reference.type = \"" + s.reference.type + "\": only hover and circle references are in the model");
  }
  if (s.tilt.start_rad != 0.0 || s.tilt.end_rad != 0.0) {
    out.push_back("[tilt]: a front tilt changes the inertia away from the controller's rotor-mode inertia");
  }
  if (s.design_vehicle) out.push_back("the controller is designed on another vehicle (a dispersed [vehicle])");
  if (s.controller.mass_kg != s.vehicle.mass_kg) out.push_back("the controller's mass differs from the vehicle's");
  if (!pos_only && s.controller.inertia_kg_m2 != s.vehicle.inertia_rotor_mode_kg_m2) {
    out.push_back("the controller's inertia differs from the vehicle's rotor-mode inertia");
  }
  const sim::NoiseConfig& n = s.noise;
  const auto field = [&out](const char* name, double v, const char* why) {
    if (v != 0.0) out.push_back(std::string("noise.") + name + " = " + FormatNumber(v) + ": " + why);
  };
  const char* meas = "measurement noise makes the attitude references jump at every sample (not in the model)";
  if (!pos_only) {
    field("position_std_m", n.position_std_m, meas);
    field("position_bias_m", n.position_bias_m, meas);
  }
  field("velocity_std_m_s", n.velocity_std_m_s, "velocity noise is not in the model");
  field("velocity_bias_m_s", n.velocity_bias_m_s, "velocity bias is not in the model");
  field("attitude_std_rad", n.attitude_std_rad, "attitude noise is not in the model");
  field("attitude_bias_rad", n.attitude_bias_rad, "attitude bias is not in the model");
  field("rate_std_rad_s", n.rate_std_rad_s, "rate noise is not in the model");
  field("rate_bias_rad_s", n.rate_bias_rad_s, "rate bias is not in the model");
  field("position_quantum_m", n.position_quantum_m, "quantisation is not in the model");
  field("velocity_quantum_m_s", n.velocity_quantum_m_s, "quantisation is not in the model");
  field("attitude_quantum_rad", n.attitude_quantum_rad, "quantisation is not in the model");
  field("rate_quantum_rad_s", n.rate_quantum_rad_s, "quantisation is not in the model");
  field("measurement_delay_samples", static_cast<double>(n.measurement_delay_samples), "delay is not in the model");
  return out;
}

}  // namespace

SquareMatrix ExactChannelMatrix(const controller::ChannelGains& g) {
  SquareMatrix a(4);
  const double ca = g.c_a, it = 1.0 / g.tau_s;
  a(0, 0) = -ca;
  a(0, 1) = 1.0;
  a(1, 0) = -(1.0 + ca * ca);
  a(1, 1) = ca - g.c_b;
  a(1, 2) = 1.0;
  a(1, 3) = -it;
  a(2, 2) = -g.l;
  a(3, 0) = -ca * ca;
  a(3, 1) = ca;
  a(3, 3) = -it;
  return a;
}

SquareMatrix AttitudeWithFilterMatrix(const controller::ChannelGains& g, double wn, double zeta) {
  SquareMatrix m(6);
  const SquareMatrix c = ExactChannelMatrix(g);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) m(2 + i, 2 + j) = c(i, j);
  }
  const double w2 = wn * wn, tzw = 2.0 * zeta * wn;
  m(0, 1) = 1.0;
  m(1, 0) = -w2;
  m(1, 1) = -tzw;
  // r'' = q2' enters e2' and z' with the column -(e2 + z).
  m(3, 0) = w2;
  m(3, 1) = tzw;
  m(5, 0) = w2;
  m(5, 1) = tzw;
  return m;
}

SquareMatrix JointLoopMatrix(const controller::ChannelGains& gp, double ap, const controller::ChannelGains& ga,
                             double wn, double zeta, double g, double sigma) {
  SquareMatrix m(10);
  const SquareMatrix p = ExactChannelMatrix(gp), a = ExactChannelMatrix(ga);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      m(i, j) = p(i, j);
      m(6 + i, 6 + j) = a(i, j);
    }
  }
  const std::array<double, 4> cv = LawRow(gp, ap);
  // dv = sigma g (e1_a + q) - v_p (+ rho2, - f, + psi_p: inputs), into the position e2'.
  m(1, 6) += sigma * g;
  m(1, 4) += sigma * g;
  for (int j = 0; j < 4; ++j) m(1, j) -= cv[static_cast<std::size_t>(j)];
  // The filter: q'' = wn^2 (phi_d - q) - 2 zeta wn q', phi_d = sigma v_p / g (+ inputs).
  const double w2 = wn * wn, tzw = 2.0 * zeta * wn;
  m(4, 5) = 1.0;
  m(5, 4) = -w2;
  m(5, 5) = -tzw;
  for (int j = 0; j < 4; ++j) m(5, j) += w2 * sigma * cv[static_cast<std::size_t>(j)] / g;
  // The attitude channel tracks q: r'' = q'' enters its e2' and z' with -1.
  for (int j = 0; j < 10; ++j) {
    m(7, j) -= m(5, j);
    m(9, j) -= m(5, j);
  }
  return m;
}

double SectorSlopeUpper(double e, double kb) {
  if (!(e < kb)) return HUGE_VAL;
  const I pi = bn::interval_lib::pi<I>();
  const I ie(e), ikb(kb);
  const I s = pi * ie * ie / (I(2.0) * ikb * ikb);
  if (!(s.upper() < bn::interval_lib::pi_half<I>().lower())) return HUGE_VAL;
  const I t = bn::tan(s);
  const I c = bn::cos(s);
  return Up(bn::square(t) + I(4.0) * s * t / bn::square(c));  // 2 (pi E^2 / kb^2) = 4 s
}

std::array<double, 6> ThrustDirectionSlopes(double phi_max, double theta_max, double psi_lo, double psi_hi) {
  const I phi(-phi_max, phi_max), theta(-theta_max, theta_max), psi(psi_lo, psi_hi);
  const I sf = bn::sin(phi), cf = bn::cos(phi), st = bn::sin(theta), ct = bn::cos(theta), sp = bn::sin(psi),
          cp = bn::cos(psi);
  return {MagUp(sf * st * cp - cf * sp), MagUp(cf * ct * cp), MagUp(cf * st * sp - sf * cp),
          MagUp(sf * st * sp + cf * cp), MagUp(cf * ct * sp), MagUp(cf * st * cp + sf * sp)};
}

void Validate(const CertifyRequest& q, const sim::Scenario& s) {
  Check("", "--noise-sigmas", q.noise_sigmas, Range::Closed(1, 20));
  CheckInteger("", "--max-iterations", q.max_iterations, 1, 1000000);
  Validate(q.peak_gain, "peak_gain");
  if (s.IsPid(q.gains)) throw ConfigError("--gains PID: the certificate is of the BLF controller; expected a BLF gain set");
  (void)s.Gains(q.gains);
}

CascadeCertificate CertifyCascade(const sim::Scenario& s, const CertifyRequest& q) {
  Validate(q, s);
  const auto t0 = std::chrono::steady_clock::now();
  CascadeCertificate out;
  const sim::GainSet& gs = s.Gains(q.gains);
  out.scenario = s.name;
  out.gains = gs.name;
  out.position_only = s.plant == model::PlantKind::kPositionOnly;
  out.noise_sigmas = q.noise_sigmas;
  out.not_covered = NotCovered(s);
  const int nch = s.NumChannels();

  Model md;
  md.position_only = out.position_only;
  md.channels = nch;
  const controller::ControllerConfig cc = s.ControllerFor(gs);
  md.m = cc.mass_kg;
  md.g = cc.gravity_m_s2;
  md.sin_limit = std::sin(cc.attitude_limit_rad);
  md.tilt_guard = cc.tilt_cos_guard;
  md.thrust_floor = cc.thrust_floor_fraction * cc.mass_kg * cc.gravity_m_s2;
  md.thrust_min = cc.thrust_min_N;
  md.thrust_max = cc.thrust_max_N;
  md.psi_d = s.reference.yaw_rad;
  md.inertia = cc.inertia_kg_m2;
  md.moment_limit = cc.moment_limit_Nm;
  md.a = s.ModelDamping();
  for (int i = 0; i < 6; ++i) {
    md.kb[static_cast<std::size_t>(i)] = cc.channels[static_cast<std::size_t>(i)].kb;
    md.clamp[static_cast<std::size_t>(i)] = cc.channels[static_cast<std::size_t>(i)].barrier_clamp_fraction;
    md.gains[static_cast<std::size_t>(i)] = gs.channel[static_cast<std::size_t>(i)];
  }
  // Exogenous bounds at the vehicle level.
  Exogenous& x = md.x;
  for (int i = 0; i < 6; ++i) {
    for (const sim::SinusoidTerm& t : s.disturbance.terms[static_cast<std::size_t>(i)]) {
      x.d_max[static_cast<std::size_t>(i)] = Up(I(x.d_max[static_cast<std::size_t>(i)]) + I(SinusoidAmp(t)));
      x.xi[static_cast<std::size_t>(i)] = Up(I(x.xi[static_cast<std::size_t>(i)]) + I(SinusoidAmp(t)) * I(std::abs(t.w_rad_s)));
    }
  }
  if (s.reference.type == "circle") {
    const I w = I(2.0) * bn::interval_lib::pi<I>() / I(s.reference.period_s);
    const I r(s.reference.radius_m);
    for (int i = 1; i < 3; ++i) {
      x.ref_rate[static_cast<std::size_t>(i)] = Up(r * w);
      x.ref_accel[static_cast<std::size_t>(i)] = Up(r * w * w);
    }
  }
  const double k = q.noise_sigmas;
  const sim::NoiseConfig& nz = s.noise;
  const auto nb = [k](double std, double bias) { return Up(I(k) * I(std) + I(std::abs(bias))); };
  x.u1_noise_N = nb(nz.u1_std_N, nz.u1_bias_N);
  if (out.position_only) {
    x.ux_noise = nb(nz.ux_std, nz.ux_bias);
    x.uy_noise = nb(nz.uy_std, nz.uy_bias);
    const double pn = nb(nz.position_std_m, nz.position_bias_m);
    x.meas_noise = {pn, pn, pn};
  } else {
    for (int i = 0; i < 3; ++i) x.moment_noise_Nm[static_cast<std::size_t>(i)] = nb(nz.moment_std_Nm[static_cast<std::size_t>(i)], nz.moment_bias_Nm[static_cast<std::size_t>(i)]);
  }

  // The initial states, the controller's own (its InitialState and CalcOutput at t = 0 give
  // the raw attitude references).
  const controller::BlfController<double> ctl(cc);
  controller::Measurement<double> y{};
  for (int i = 0; i < model::kPlantStateSize; ++i) y[static_cast<std::size_t>(i)] = s.initial[static_cast<std::size_t>(i)];
  controller::Reference<double> ref;
  s.reference.At(0.0, &ref.pos, &ref.pos_dot);
  ref.yaw = s.reference.yaw_rad;
  const controller::ControllerOutput<double> out0 = ctl.CalcOutput(y, ref, ctl.InitialState(y, ref));
  const std::array<double, 6> d0 = s.disturbance.At(0.0);

  out.assumptions = {
      "the control-oriented plant of doc 01 s4 and the continuous-time controller (the sampled controller's "
      "zero-order hold is not in the model)",
      "the disturbances of [disturbance]: |d| and |d'| bounded by the sums of the sinusoids' amplitudes",
      "the plant's parameters are the controller's (mass, inertia, damping)"};
  if (nz.Any()) {
    out.assumptions.push_back("Gaussian noise bounded by " + FormatNumber(k) +
                              " standard deviations plus the bias (--noise-sigmas)");
  }

  std::string why;
  bool parts_ok = out.not_covered.empty();  // outside the model: nothing to bound
  for (int i = 0; i < nch && parts_ok; ++i) {
    const controller::ChannelGains& g = md.gains[static_cast<std::size_t>(i)];
    if (i < 3) {
      const double e1 = s.initial[static_cast<std::size_t>(2 * i)] - ref.pos[static_cast<std::size_t>(i)];
      const double alpha = ref.pos_dot[static_cast<std::size_t>(i)] - g.c_a * e1;
      const std::array<double, 4> x0 = {e1, s.initial[static_cast<std::size_t>(2 * i + 1)] - alpha,
                                        d0[static_cast<std::size_t>(i)], 0.0};
      md.parts[static_cast<std::size_t>(i)] = PositionPart(g, md.a[static_cast<std::size_t>(i)], x0, x.meas_noise[static_cast<std::size_t>(i)]);
    } else {
      const int kk = i - 3;
      const double angle0 = s.initial[static_cast<std::size_t>(6 + 2 * kk)];
      const std::array<double, 6> x0 = {angle0 - out0.attitude_cmd[static_cast<std::size_t>(kk)], 0.0, 0.0,
                                        s.initial[static_cast<std::size_t>(7 + 2 * kk)], d0[static_cast<std::size_t>(i)], 0.0};
      md.parts[static_cast<std::size_t>(i)] = AttitudePart(g, md.a[static_cast<std::size_t>(i)], cc.command_filter_wn_rad_s,
                                                           cc.command_filter_zeta, x0);
    }
    std::string w;
    if (!BoundAll(q.peak_gain, &md.parts[static_cast<std::size_t>(i)], &w)) {
      parts_ok = false;
      why = std::string(model::ChannelName(i)) + ": " + w;
    }
  }

  // The joint loops (header step 2b): psi_d = 0 and the cascade plant.
  // Step 5: the loop, by each method that applies; the first that closes decides. The
  // joint loops (header step 2b; cascade, psi_d = 0) are built only when the per-channel
  // form does not close (they cost 10 to 20 times more).
  std::vector<Iteration> runs;
  if (parts_ok) runs.push_back(Iterate(md, F, false, "per-channel small gain", q.max_iterations));
  bool joint_applies = parts_ok && !out.position_only && md.psi_d == 0.0 && !runs.back().method.closed;
  CertifyMethod joint_refused;  // a joint loop whose linear part is not certified
  if (joint_applies) {
    for (int loop = 0; loop < 2 && joint_applies; ++loop) {
      const int pc = loop == 0 ? 2 : 1, ac = loop == 0 ? 3 : 4;
      const LinearPart& pp = md.parts[static_cast<std::size_t>(pc)];
      const int kk = ac - 3;
      const std::array<double, 10> x0 = {pp.x0[0], pp.x0[1], pp.x0[2], pp.x0[3],
                                         s.initial[static_cast<std::size_t>(6 + 2 * kk)], 0.0, 0.0,
                                         s.initial[static_cast<std::size_t>(7 + 2 * kk)], d0[static_cast<std::size_t>(ac)], 0.0};
      LinearPart& jp = md.joint[static_cast<std::size_t>(loop)];
      jp = JointPart(md.gains[static_cast<std::size_t>(pc)], md.a[static_cast<std::size_t>(pc)], md.gains[static_cast<std::size_t>(ac)],
                     md.a[static_cast<std::size_t>(ac)], cc.command_filter_wn_rad_s, cc.command_filter_zeta, md.g,
                     loop == 0 ? 1.0 : -1.0, x0);
      std::string w;
      if (!BoundAll(q.peak_gain, &jp, &w)) {
        joint_applies = false;
        joint_refused.name = "joint loops";
        const std::string which = loop == 0 ? "the lateral (y, roll)" : "the longitudinal (x, pitch)";
        // An eigenvalue in the right half-plane (double estimate) refutes the loop's stability
        // at hover; otherwise the bound merely was not certified.
        Eigen::MatrixXd am(10, 10);
        for (int a = 0; a < 10; ++a) {
          for (int b = 0; b < 10; ++b) am(a, b) = jp.a(a, b);
        }
        const Eigen::VectorXcd ev = am.eigenvalues();
        double re = -HUGE_VAL;
        std::complex<double> worst;
        for (int e = 0; e < ev.size(); ++e) {
          if (ev(e).real() > re) {
            re = ev(e).real();
            worst = ev(e);
          }
        }
        joint_refused.why = "fails: " + which + " loop's linear part: " + w + "; its largest eigenvalue (double) " +
                            Num(worst.real()) + (worst.imag() >= 0 ? " + " : " - ") + Num(std::abs(worst.imag())) + "i" +
                            (re > 0 ? ": the cascade's linearisation at hover is unstable" : "");
      }
    }
  }

  if (joint_applies) runs.push_back(Iterate(md, FJoint, true, "joint loops", q.max_iterations));
  const Iteration* chosen = nullptr;
  for (const Iteration& r : runs) {
    out.methods.push_back(r.method);
    if (r.method.closed && chosen == nullptr) chosen = &r;
  }
  if (!joint_refused.name.empty()) out.methods.push_back(joint_refused);
  if (chosen == nullptr && !runs.empty()) chosen = &runs.back();  // the sharpest one's failure
  out.closed = chosen != nullptr && chosen->method.closed;
  const bool have_ok = chosen != nullptr && chosen->have_ok;
  const bool joint_chosen = chosen != nullptr && chosen->method.name == "joint loops";
  if (chosen != nullptr) {
    out.method = chosen->method.name;
    out.iterations = chosen->method.iterations;
    out.spectral_radius = chosen->method.spectral_radius;
    out.loops = chosen->method.loops;
  }
  const FResult last = have_ok ? chosen->last : FResult{};
  const std::array<double, kH> last_ok_h = have_ok ? chosen->last_h : std::array<double, kH>{};

  // The channels' certificates at the last H (the certified one when closed).
  const bool decided = out.not_covered.empty() && parts_ok;
  for (int i = 0; i < nch; ++i) {
    ChannelCertificate c;
    c.channel = i;
    c.gains = md.gains[static_cast<std::size_t>(i)];
    c.kb = md.kb[static_cast<std::size_t>(i)];
    c.a = md.a[static_cast<std::size_t>(i)];
    c.xi = x.xi[static_cast<std::size_t>(i)];
    c.d_max = x.d_max[static_cast<std::size_t>(i)];
    c.ref_rate = x.ref_rate[static_cast<std::size_t>(i)];
    c.ref_accel = x.ref_accel[static_cast<std::size_t>(i)];
    if (i < 3) c.measurement_noise = x.meas_noise[static_cast<std::size_t>(i)];
    const bool in_joint = joint_chosen && (i == 1 || i == 2 || i == 3 || i == 4);
    const int loop = (i == 2 || i == 3) ? 0 : 1;
    const LinearPart& p = in_joint ? md.joint[static_cast<std::size_t>(loop)] : md.parts[static_cast<std::size_t>(i)];
    c.part = in_joint ? (loop == 0 ? "joint loop (y, filter, roll)" : "joint loop (x, filter, pitch)") : "channel";
    for (std::size_t j = 0; j < p.x0.size() && j < c.x0.size(); ++j) c.x0[j] = p.x0[j];
    c.mu = p.k.mu;
    if (have_ok) {
      c.e1_bound = last.h[kE + i];
      c.delta = last.d.delta[static_cast<std::size_t>(i)];
      c.input_error = last.d.dv[static_cast<std::size_t>(i)];
      c.input_noise = last.d.dn[static_cast<std::size_t>(i)];
      if (i < 3) {
        c.v_bound = last.h[kV + i];
        c.v_rate_bound = out.position_only || joint_chosen ? 0.0 : last.h[kVd + i];
      } else {
        c.v_bound = last.d.v_att[static_cast<std::size_t>(i)];
        c.attitude_error_bound = last.h[kDang + i - 3];
        c.rate_bound = joint_chosen ? 0.0 : last.h[kOm + i - 3];
      }
      if (in_joint) {
        c.rho1 = last.d.rho1[static_cast<std::size_t>(loop)];
        c.rho2 = last.d.rho2[static_cast<std::size_t>(loop)];
      }
      for (std::size_t r = 0; r < p.rows.size(); ++r) {
        for (std::size_t j = 0; j < p.cols.size(); ++j) {
          c.linear_gains.push_back({p.out[r], p.in[j], p.gain[r][j], p.estimate[r][j]});
        }
      }
    }
    const std::string unit = model::ChannelUnit(i);
    if (!decided) {
      c.verdict = Verdict::kInconclusive;
      c.summary = out.not_covered.empty() ? "not certified: " + why : "not certified: the scenario is outside the model";
    } else if (out.closed) {
      c.verdict = c.e1_bound < c.kb ? Verdict::kPass : Verdict::kFail;
      // Below 1e-12 kb a bound is the rounding of a channel no input reaches.
      c.summary = c.e1_bound < 1e-12 * c.kb
                      ? "|e1| <= " + Num(c.e1_bound) + " " + unit + " (below 1e-12 kb: no input reaches it) for all t, in the composite loop (" + out.method + ")"
                      : "|e1| <= " + Num(c.e1_bound) + " " + unit + " (" + Num(c.e1_bound / c.kb, 3) +
                            " kb) for all t, in the composite loop (" + out.method + ")";
    } else {
      c.verdict = Verdict::kInconclusive;
      c.summary = "not certified: the cascade certificate failed";
    }
    out.channels.push_back(std::move(c));
  }
  if (have_ok) {
    out.phi_d_bound = last.h[kAngd];
    out.theta_d_bound = last.h[kAngd + 1];
    out.phi_d_rate_bound = last.h[kRate];
    out.theta_d_rate_bound = last.h[kRate + 1];
    out.u1_min_N = last.d.u1_min_N;
    out.u1_max_N = last.d.u1_max_N;
    out.tilt_cos_min = last.d.tilt_cos_min;
  }

  // CERT-CASCADE.
  if (!out.not_covered.empty()) {
    out.verdict = Verdict::kInconclusive;
    out.why = "outside the model: " + out.not_covered.front();
  } else if (!parts_ok) {
    out.verdict = Verdict::kInconclusive;
    out.why = why;
  } else {
    out.verdict = out.closed ? Verdict::kPass : Verdict::kFail;
    out.why = out.closed ? "certified by the " + out.method + ": " : "refuted by every method: ";
    for (std::size_t k = 0; k < out.methods.size(); ++k) {
      out.why += (k ? "; " : "") + out.methods[k].name + " " + out.methods[k].why;
    }
  }
  for (const ChannelCertificate& c : out.channels) {
    Requirement r;
    r.id = std::string("CERT-") + model::ChannelName(c.channel);
    r.kind = RequirementKind::kCertificate;
    r.channel = c.channel;
    r.requires_ = "a certified bound |e1(t)| < kb for all t in the composite loop, with the disturbances at the vehicle level";
    r.source = "paper Theorem 1 (1); issue 16 (small-gain certificate)";
    r.verdict = c.verdict;
    r.summary = c.summary;
    out.requirements.push_back(std::move(r));
  }
  Requirement r;
  r.id = "CERT-CASCADE";
  r.kind = RequirementKind::kCertificate;
  r.requires_ = "the small-gain condition over every channel and coupling closes the composite loop";
  r.source = "paper Theorem 1 (1); issue 16 (small-gain certificate)";
  r.verdict = out.verdict;
  r.summary = out.why;
  out.requirements.push_back(std::move(r));
  if (have_ok) {
    for (int j = 0; j < kH; ++j) out.hypotheses.push_back({HName(j), last_ok_h[j], last.h[j]});
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace tricert::verify
