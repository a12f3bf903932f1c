#pragma once
/// @file
/// `tricert certify` (issue 16 part 2): a small-gain certificate of the whole cascade, every
/// channel's bound certified for the composite loop with the disturbances stated at the
/// vehicle level (the scenario's [disturbance], reference, initial state and input noise).
///
/// The model is the control-oriented plant of doc 01 s4 with the continuous-time controller
/// of doc 01 s5 and s7 (BlfController: u1 from the measured attitude, ux = m v_x / u1, the
/// attitude references through the command filter), or the position-only plant (Case 2).
///
/// 1. Each channel exactly, without the per-channel proof's assumption |alpha''| <= r_d
///    (alpha is a function of the channel's own state). With z = xc - alpha (the filter's
///    error; xc' = -z/tau, ef = z'), alpha' = r'' - c_a (e2 - c_a e1) and psi(e1) =
///    e1 tan(s)^2 (doc 01 s5), x = (e1, e2, dtilde, z):
///        e1'     = -c_a e1 + e2
///        e2'     = -(1 + c_a^2) e1 + (c_a - c_b) e2 + dtilde - z/tau - r'' - psi + dv + dn
///        dtilde' = -l dtilde + d' - l dn
///        z'      = -c_a^2 e1 + c_a e2 - z/tau - r''
///    dv: the input term as applied minus the law's v, the observer knowing it (the thrust
///    direction from the measured attitude, ControllerOutput::v_applied); dn: an input error
///    the observer does not know (input noise and bias), which it estimates as disturbance.
///    Measured-position noise n (position-only plant) enters as -(c_a c_b + 1 + c_a/tau) n in
///    e2' and -(c_a/tau) n in z' (the law evaluated at e1 + n, e2 + c_a n, xc' with alpha -
///    c_a n), psi at e1 + n. The law's v = (a c_a - 1) e1 - (a + c_b) e2 + dtilde - z/tau -
///    psi - a r' - d (plus the noise terms).
/// 2. The attitude channels with their command filter (q1 = q - phi_d, q2 = q'; q1' = q2 -
///    phi_d', q2' = -wn^2 q1 - 2 zeta wn q2 = r''): six states (q1, q2, e1, e2, dtilde, z),
///    input phi_d'. Outputs: e1, the attitude error to the raw reference phi - phi_d = e1 +
///    q1, the rate phi' = e2 + q2 - c_a e1, and v.
/// 2b. The joint loops (cascade, psi_d = 0): the position channel, the command filter (q, q')
///    and the attitude channel that steers it as one linear part of 10 states, the coupling's
///    linear part closed inside it: y is steered by roll with phi_d = v_y / g + rho1 and
///    dv_y = g (phi - phi_d) ... exactly, (u1/m) uy(phi, theta, psi) - v_y = g (e1_roll + q) +
///    rho2 - v_y; x by pitch with the signs of theta_d ~ -v_x / g. The remainders rho1 (the
///    asin's and the thrust normalisation's rest) and rho2 ((u1/m - g) uy + g (uy - phi), by
///    the mean-value theorem on the attitude box) are second order at hover: bounded from H
///    like every other input. Altitude and yaw keep their own parts. The per-channel form
///    (1, 2, 4) takes the loop gain of each path (the derivative phi_d' through the filter's
///    lag, 2/wn, times the position law's v' per unit input error, about c_b): at the shipped
///    gains that product is above 1, while the joint loop is well damped.
/// 3. Every linear gain (output row c, input column b) as the rigorous L1 norm of c e^(At) b
///    (verify/peak_gain.h BoundResponse), the initial state's response by its rigorous sup.
/// 4. The couplings on interval arithmetic (MPFR transcendentals): the attitude references'
///    range and rate from (v_h, v_x, v_y, v_x', ...) through asin and u1 = m (v_h + g) /
///    (cos phi cos theta); the position channels' dv = (u1/m)(ux(phi, theta, psi) -
///    ux(phi_d, theta_d, psi_d)) by the mean-value theorem with the partial derivatives of ux
///    enclosed over the attitude box; v' of a position channel exactly from the state
///    derivative (d' cancels: v' = C_v A x + (c_b + 1/tau) r'' - (a + c_b)(dv - psi) - psi' e1').
/// 5. The loop: hypotheses H (bounds on |e1| of every channel, |v|, |v'| and the input
///    errors of the position channels, |phi - phi_d|, the attitude rates, |phi_d|,
///    |theta_d|, their rates) give, through 3 and 4, bounds F(H) that hold on [0, t] whenever
///    H holds on [0, t] (every bound is causal). If F(H) < H in every component, H holds for
///    all t: each signal starts inside (the bounds contain t = 0) and none can reach its
///    hypothesis first. H is found by H_(n+1) = F(H_n) (1 + 1e-6) from H_0 = 0. Every
///    limit of the law is checked inside the certified box (barrier clamp, |phi_d| and
///    |theta_d| below the attitude limit, the tilt guard, the thrust limits and floor, the
///    moment limits): if one may act, the certificate is refused, naming it.
///    The per-channel form is tried first, the joint loops when it does not close; the first
///    that closes certifies (each is sound on its own).
/// 6. The loop gains, for the report: the Jacobian of F at the last H by finite differences,
///    its spectral radius and each attitude error's gain around its own loop (roll through
///    y, pitch through x). An estimate, beside the rigorous decision of 5.
///
/// Not in the model, so the certificate refuses (inconclusive, naming the field): the full
/// vehicle, the transition manager, a tilt schedule (the inertia changes), a controller
/// designed on another vehicle, measurement noise other than the position-only plant's
/// position noise, quantisation, delay, turbulence. The noise is Gaussian: its bound is
/// noise_sigmas standard deviations plus the bias, an assumption the certificate states.
/// The sampled controller (zero-order hold) is not in the model: the certificate is for the
/// continuous-time loop, the theorem's setting.

#include <array>
#include <string>
#include <vector>

#include "controller/gains.h"
#include "sim/scenario.h"
#include "verify/peak_gain.h"
#include "verify/verdict.h"

namespace tricert::verify {

/// What to certify (the CLI's flags).
struct CertifyRequest {
  std::string gains;          ///< a BLF gain set ("" = the scenario's default)
  double noise_sigmas{6.0};   ///< Gaussian noise bound in standard deviations, in [1, 20]
  /// Resolution of the L1 norms. The attitude parts and the joint loops are stiff (the
  /// command filter's wn^2 and the position filters' 1/tau in A): a coarser step than the
  /// per-channel bound's (dt = 0.05 / ||A||_inf, 1e-4 s at wn = 20 rad/s; measured on the
  /// shipped sets, the bounds move by less than 2e-4 relative from 0.02 / ||A||_inf, at a
  /// third of the cost) and a looser stopping rule for the tail (which is added to the
  /// bound either way: it loosens a gain by at most 1e-3).
  PeakGainOptions peak_gain{.step_scale = 5e-2, .taylor_order = 12, .tail_fraction = 1e-3, .max_steps = 20000000};
  int max_iterations{20000};  ///< of H_(n+1) = F(H_n), in [1, 10^6]
};

/// Throws ConfigError naming the flag, its value and the accepted range, or the gain set.
void Validate(const CertifyRequest& request, const sim::Scenario& scenario);

/// One certified linear gain: sup_t |output| per unit sup |input| (the L1 norm of the
/// impulse response, rigorous upper end, and the plain double estimate beside it).
struct LinearGain {
  std::string output;
  std::string input;
  double upper{0};
  double estimate{0};
};

/// One channel's part of the certificate.
struct ChannelCertificate {
  int channel{0};
  controller::ChannelGains gains;
  double kb{0};
  double a{0};               ///< model damping
  double xi{0};              ///< |d'| (from the scenario's [disturbance])
  double d_max{0};           ///< |d|
  double ref_rate{0};        ///< |r'| (position channels: the reference)
  double ref_accel{0};       ///< |r''| (position channels: the reference)
  double measurement_noise{0};  ///< |n| (position-only plant)
  double input_noise{0};     ///< |dn| at the certified H
  double input_error{0};     ///< |dv| at the certified H (x, y: the thrust direction)
  std::array<double, 6> x0{};  ///< initial state (e1, e2, dtilde, z) or (q1, q2, e1, e2, dtilde, z)
  double mu{0};              ///< verified contraction rate of the channel's linear part [1/s]
  double e1_bound{0};        ///< |e1(t)| <= this for all t (certified when the loop closes)
  double delta{0};           ///< sector bound of psi at the certified H
  double v_bound{0};         ///< |v(t)|
  double v_rate_bound{0};    ///< |v'(t)| (position channels of the cascade)
  double attitude_error_bound{0};  ///< |angle - angle_d| (attitude channels)
  double rate_bound{0};      ///< |angle'| (attitude channels)
  double rho1{0};            ///< joint loop: the attitude reference's remainder
  double rho2{0};            ///< joint loop: the thrust direction's remainder
  std::string part;          ///< "channel" or the joint loop it was bounded in
  std::vector<LinearGain> linear_gains;
  Verdict verdict{Verdict::kInconclusive};
  std::string summary;
};

/// One named loop gain of the coupling (an estimate: finite differences of F).
struct LoopGain {
  std::string loop;   ///< "roll -> y -> roll", "pitch -> x -> pitch", or a joint loop's remainders
  double gain{0};     ///< around the loop (per-channel), or the spectral radius of its hypotheses (joint)
};

/// One way of closing the loop (step 5): "per-channel small gain" (steps 1, 2, 4) or
/// "joint loops" (step 2b).
struct CertifyMethod {
  std::string name;
  bool closed{false};
  int iterations{0};
  std::string why;            ///< "closes: ..." or "fails: <the limit or the gain>"
  double spectral_radius{0};  ///< of the finite-difference Jacobian of F at the last H
  std::vector<LoopGain> loops;
};

/// One hypothesis of step 5: its value H_j and the bound F_j(H) it gives (F_j < H_j, or
/// F_j = 0, in every component when the loop closes).
struct Hypothesis {
  std::string name;
  double assumed{0};
  double bound{0};
};

struct CascadeCertificate {
  std::string scenario;
  std::string gains;
  bool position_only{false};
  double noise_sigmas{6.0};
  std::vector<std::string> not_covered;  ///< the scenario's features outside the model
  std::vector<std::string> assumptions;  ///< in words, what the certificate assumes
  std::vector<ChannelCertificate> channels;  ///< the active ones, model::Channel order
  bool closed{false};         ///< F(H) < H in every component, by `method`
  std::string method;         ///< the method that decides (the first that closes, else the last tried)
  std::vector<CertifyMethod> methods;  ///< every method tried
  int iterations{0};
  std::string why;            ///< what closed the loop, or which limit or product failed it
  double spectral_radius{0};  ///< of the finite-difference Jacobian of F at the last H
  std::vector<LoopGain> loops;
  std::vector<Hypothesis> hypotheses;  ///< at the last H (empty when F was never defined)
  /// The coupling's bounds at the last H (cascade): |phi_d|, |theta_d|, their rates, the
  /// thrust range, the tilt product's floor.
  double phi_d_bound{0}, theta_d_bound{0}, phi_d_rate_bound{0}, theta_d_rate_bound{0};
  double u1_min_N{0}, u1_max_N{0}, tilt_cos_min{1};
  Verdict verdict{Verdict::kInconclusive};  ///< CERT-CASCADE's
  std::vector<Requirement> requirements;    ///< CERT-<ch>, then CERT-CASCADE
  double seconds{0};
};

CascadeCertificate CertifyCascade(const sim::Scenario& scenario, const CertifyRequest& request);

/// The channel's linear part in the coordinates of step 1 (rows and columns e1, e2, dtilde, z).
SquareMatrix ExactChannelMatrix(const controller::ChannelGains& gains);

/// The attitude channel with its command filter (header step 2; rows and columns q1, q2, e1,
/// e2, dtilde, z).
SquareMatrix AttitudeWithFilterMatrix(const controller::ChannelGains& gains, double wn_rad_s, double zeta);

/// The joint loop of header step 2b, rows and columns: the position channel's (e1, e2,
/// dtilde, z) (0-3), the command filter's (q, q') (4, 5), the attitude channel's (e1, e2,
/// dtilde, z) (6-9). sigma = +1 for y steered by roll (phi_d ~ v_y / g, dv_y ~ g (phi -
/// phi_d)), -1 for x steered by pitch (theta_d ~ -v_x / g, dv_x ~ -g (theta - theta_d)); g the
/// controller's gravity, ap the position channel's model damping.
SquareMatrix JointLoopMatrix(const controller::ChannelGains& position, double ap, const controller::ChannelGains& attitude,
                             double wn_rad_s, double zeta, double g, double sigma);

/// An upper bound of max |psi'(e)| over |e| <= E, psi(e) = e tan(pi e^2 / (2 kb^2))^2:
/// tan(s)^2 + 2 (pi E^2 / kb^2) tan(s) / cos(s)^2 at s = pi E^2 / (2 kb^2) (increasing in E);
/// +inf when s reaches pi/2. MPFR-rounded Interval.
double SectorSlopeUpper(double e, double kb);

/// Upper bounds of |d ux / d phi|, |d ux / d theta|, |d ux / d psi| and the same for uy over
/// |phi| <= phi_max, |theta| <= theta_max, psi in [psi_lo, psi_hi] (doc 01 s4), enclosed on
/// the MPFR-rounded Interval: {ux's three, uy's three}.
std::array<double, 6> ThrustDirectionSlopes(double phi_max, double theta_max, double psi_lo, double psi_hi);

}  // namespace tricert::verify
