#include "firmware/arithmetic_certificate.h"

#include <algorithm>
#include <cmath>

#include "common/errors.h"
#include "common/rng.h"
#include "firmware/fixed_point.h"
#include "firmware/float32_bound.h"
#include "firmware/record_inputs.h"
#include "model/control_plant.h"

namespace tricert::firmware {

namespace {

/// The attitude channel k (3, 4, 5) named by the request.
int AttitudeChannel(const sim::Scenario& s, const verify::ProveRequest& q) {
  for (int k = 3; k < s.NumChannels(); ++k) {
    if (q.channel == model::ChannelName(k)) return k;
  }
  throw ConfigError("--channel " + q.channel + ": expected an attitude channel of this scenario (roll, pitch, yaw): "
                    "the firmware's error enters as the moment's error over J");
}

/// The six input fields of attitude channel k, as indices into a flat StepInput<double>
/// (VisitInput order: dt 0, y 1..12, pos 13..15, pos_dot 16..18, yaw 19, tilt 20,
/// airspeed 21, state 22..39).
struct ChannelFields {
  int x1, x2, q, q_dot, xc, p;
};
ChannelFields FieldsOf(int k) {
  const int i = k - 3;
  return {1 + 6 + 2 * i, 1 + 7 + 2 * i, 22 + 12 + 2 * i, 22 + 13 + 2 * i, 22 + 2 * k, 22 + 2 * k + 1};
}

/// [lo, hi] widened by 10 % of its width plus `margin` on each side.
void Widen(double margin, double* lo, double* hi) {
  const double w = 0.1 * (*hi - *lo) + margin;
  *lo -= w;
  *hi += w;
}

/// The state fields of the channel in the step's output (VisitOutput names).
std::string NextState(int index) { return "next_s" + std::to_string(index); }

/// The flight step's parameters for the proof's setting: no allocation.
FlightParams ProofParams(const sim::Scenario& s, const std::string& gains) {
  FlightParams p = ParamsFor(s, gains);
  p.allocate = 0;
  return p;
}

/// The tightest invariant-set certificate that holds (at the largest closing rho, else at
/// the smallest M, else at the request's rho and M), or null.
const verify::InvariantCertificate* Tightest(const verify::ChannelProof& c) {
  if (c.rho_search.any_proved && c.at_largest_rho.certified) return &c.at_largest_rho;
  if (c.at_smallest_m.certified) return &c.at_smallest_m;
  if (c.at_rho_m.certified) return &c.at_rho_m;
  return nullptr;
}
std::optional<double> BoundOf(const verify::ChannelProof& c) {
  const verify::InvariantCertificate* inv = Tightest(c);
  return inv ? std::optional<double>(inv->e1_bound) : std::nullopt;
}

/// The box of the channel around the exact proof's extents: |e1| <= e1_max and
/// |e2|, |dtilde|, |ef| <= other (the invariant set's, or the proof box's).
/// Slice `slice` of `slices` of the command filter's q range: x1 = q + e1 is taken over the
/// slice's q range widened by e1_max, so that e1 = x1 - q exceeds e1_max by at most the
/// slice's width (a box loses the correlation of x1 and q; the slices keep e1 off the
/// barrier clamp, whose comparison would otherwise be undecided).
void BoxWith(const sim::Scenario& s, const verify::ProveRequest& q, double e1_max, double e2_max, double dtilde_max,
             double ef_max, StepInput<double>* lo_out, StepInput<double>* hi_out, int slice = 0, int slices = 1) {
  const int k = AttitudeChannel(s, q);
  const sim::GainSet& g = s.Gains(q.gains);
  const controller::ChannelGains& cg = g.channel[static_cast<std::size_t>(k)];
  const std::vector<StepInput<double>> rec = RecordInputs(s, g.name);
  if (rec.empty()) throw SimulationError(s.file.string() + ": the flight recorded no controller sample");
  const ChannelFields f = FieldsOf(k);
  // The recorded hulls of q, q', xc and dhat = p + l x2.
  double q_lo = HUGE_VAL, q_hi = -HUGE_VAL, qd_lo = HUGE_VAL, qd_hi = -HUGE_VAL;
  double xc_lo = HUGE_VAL, xc_hi = -HUGE_VAL, dh_lo = HUGE_VAL, dh_hi = -HUGE_VAL;
  for (const auto& in : rec) {
    const auto a = ToArray(in);
    const auto at = [&a](int i) { return a[static_cast<std::size_t>(i)]; };
    q_lo = std::min(q_lo, at(f.q));
    q_hi = std::max(q_hi, at(f.q));
    qd_lo = std::min(qd_lo, at(f.q_dot));
    qd_hi = std::max(qd_hi, at(f.q_dot));
    xc_lo = std::min(xc_lo, at(f.xc));
    xc_hi = std::max(xc_hi, at(f.xc));
    const double dhat = at(f.p) + cg.l * at(f.x2);
    dh_lo = std::min(dh_lo, dhat);
    dh_hi = std::max(dh_hi, dhat);
  }
  Widen(0.01, &q_lo, &q_hi);
  Widen(0.01, &qd_lo, &qd_hi);
  const double al_lo = qd_lo - cg.c_a * e1_max, al_hi = qd_hi + cg.c_a * e1_max;  // alpha = q' - c_a e1
  const double x2_lo = al_lo - e2_max, x2_hi = al_hi + e2_max;
  xc_lo = std::min(xc_lo, al_lo) - cg.tau_s * ef_max - 0.01;
  xc_hi = std::max(xc_hi, al_hi) + cg.tau_s * ef_max + 0.01;
  dh_lo -= dtilde_max;
  dh_hi += dtilde_max;
  auto lo = ToArray(rec.front()), hi = lo;
  const auto set = [&](int i, double a, double b) {
    lo[static_cast<std::size_t>(i)] = a;
    hi[static_cast<std::size_t>(i)] = b;
  };
  const double q_w = (q_hi - q_lo) / slices;
  const double s_lo = q_lo + q_w * slice, s_hi = slice + 1 == slices ? q_hi : q_lo + q_w * (slice + 1);
  set(f.q, s_lo, s_hi);
  set(f.q_dot, qd_lo, qd_hi);
  set(f.x1, s_lo - e1_max, s_hi + e1_max);
  set(f.x2, x2_lo, x2_hi);
  set(f.xc, xc_lo, xc_hi);
  set(f.p, dh_lo - cg.l * x2_hi, dh_hi - cg.l * x2_lo);  // p = dhat - l x2
  *lo_out = FromArray(lo);
  *hi_out = FromArray(hi);
}

/// The bounds from the step's error enclosures or samples of M, p+ and xc+.
/// The number of q slices of the float32 enclosure (BoxWith).
constexpr int kSlices = 16;

ArithmeticErrors ErrorsOver(const sim::Scenario& s, const verify::ProveRequest& q, sim::ControllerArithmetic a,
                            double e1, double e2, double dtilde, double ef) {
  StepInput<double> lo, hi;
  BoxWith(s, q, e1, e2, dtilde, ef, &lo, &hi);
  const int k = AttitudeChannel(s, q);
  const sim::GainSet& g = s.Gains(q.gains);
  const FlightParams params = ProofParams(s, g.name);
  const double j = params.controller.inertia_kg_m2[static_cast<std::size_t>(k - 3)];
  const double dt = lo.dt;
  const double tau = g.channel[static_cast<std::size_t>(k)].tau_s;
  const std::string moment = std::string("M") + "xyz"[k - 3];
  const std::string xc = NextState(2 * k), p = NextState(2 * k + 1);
  ArithmeticErrors e;
  e.arithmetic = a;
  e.box_lo = lo;
  e.box_hi = hi;
  const auto mag = [](const Interval& v) { return boost::numeric::norm(v); };
  if (a == sim::ControllerArithmetic::kFloat32) {
    Float32BoundOptions o;
    o.max_depth = 24;
    o.max_boxes = 2000;
    e.rigorous = true;
    for (int k_slice = 0; k_slice < kSlices; ++k_slice) {
      StepInput<double> slo, shi;
      BoxWith(s, q, e1, e2, dtilde, ef, &slo, &shi, k_slice, kSlices);
      const Float32BoundResult r = Float32Bound(params, slo, shi, o);
      e.input_error = std::max(e.input_error, mag(r.Output(moment).err) / j);
      e.xi_extra = std::max(e.xi_extra, mag(r.Output(p).err) / dt);
      e.r_d_extra = std::max(e.r_d_extra, mag(r.Output(xc).err) / (dt * tau));
      e.undecided_fraction += r.undecided_fraction / kSlices;
      e.hazards |= r.hazards;
      e.evaluations += r.boxes_evaluated;
    }
    return e;
  }
  if (a != sim::ControllerArithmetic::kQ15_16) {
    throw ConfigError(std::string("arithmetic = ") + sim::ArithmeticName(a) + ": expected float32 or q15_16");
  }
  // Q15.16: sampled (no rigorous fixed-point enclosure): uniform points of the box, each
  // input rounded to the format and the same rounded values given to MPFR, so that the
  // difference is the arithmetic's alone.
  const FlightStep<Fixed<16>> fx(params);
  const FlightStep<Mpfr> ref(params);
  const auto flo = ToArray(lo), fhi = ToArray(hi);
  const CounterRng rng(s.seed, 0x41524954);  // "ARIT"
  constexpr int kSamples = 20000;
  double em = 0, ep = 0, ex = 0;
  for (int n = 0; n < kSamples; ++n) {
    auto x = flo;
    for (int i = 0; i < kInputFields; ++i) {
      const auto ui = static_cast<std::uint64_t>(i);
      const double u = rng.Uniform(static_cast<std::uint64_t>(n) * 16 + ui / 4, ui % 4);
      x[static_cast<std::size_t>(i)] += u * (fhi[static_cast<std::size_t>(i)] - flo[static_cast<std::size_t>(i)]);
    }
    const StepInput<Fixed<16>> in = ConvertInput<Fixed<16>>(FromArray(x));
    const StepOutput<Fixed<16>> of = fx(in);
    const StepOutput<Mpfr> om = ref(ConvertInput<Mpfr>(in));
    const auto diff = [](const Fixed<16>& a, const Mpfr& b) { return std::fabs(static_cast<double>(a) - static_cast<double>(b)); };
    const std::array<double, 3> d = {diff(of.moment_Nm[k - 3], om.moment_Nm[k - 3]),
                                     diff(of.state[2 * k + 1], om.state[2 * k + 1]),  // p+
                                     diff(of.state[2 * k], om.state[2 * k])};         // xc+
    em = std::max(em, d[0]);
    ep = std::max(ep, d[1]);
    ex = std::max(ex, d[2]);
  }
  FixedEventCounters().Reset();
  e.rigorous = false;
  e.input_error = em / j;
  e.xi_extra = ep / dt;
  e.r_d_extra = ex / (dt * tau);
  e.evaluations = kSamples;
  return e;
}

}  // namespace

void ChannelBox(const sim::Scenario& s, const verify::ProveRequest& q, StepInput<double>* lo, StepInput<double>* hi) {
  BoxWith(s, q, s.kb[static_cast<std::size_t>(AttitudeChannel(s, q))] * (1.0 - q.eps), q.e2_max, q.dtilde_max,
          q.ef_max, lo, hi);
}

ArithmeticErrors ChannelArithmeticErrors(const sim::Scenario& s, const verify::ProveRequest& q,
                                         sim::ControllerArithmetic a) {
  return ErrorsOver(s, q, a, s.kb[static_cast<std::size_t>(AttitudeChannel(s, q))] * (1.0 - q.eps), q.e2_max,
                    q.dtilde_max, q.ef_max);
}

ArithmeticCertificate CertifyArithmetic(const sim::Scenario& s, const verify::ProveRequest& q,
                                        sim::ControllerArithmetic a) {
  if (q.input_error != 0.0) {
    throw ConfigError("--input-error with --arithmetic: expected no input error (the arithmetic's is computed)");
  }
  const int k = AttitudeChannel(s, q);
  ArithmeticCertificate c;
  c.scenario = s.name;
  c.channel = q.channel;
  c.exact = verify::ProveChannel(s, q);
  c.gains = c.exact.gains;
  c.exact_bound = BoundOf(c.exact);
  // The box: the exact invariant set's extents widened by 5 % (the firmware's trajectory
  // stays in its own set, slightly larger; checked below), or the proof box without one.
  const double kb = s.kb[static_cast<std::size_t>(k)];
  double e1 = kb * (1.0 - q.eps), e2 = q.e2_max, dt = q.dtilde_max, ef = q.ef_max;
  if (const verify::InvariantCertificate* inv = Tightest(c.exact)) {
    e1 = std::min(e1, 1.05 * inv->e1_extent);
    e2 = std::min(e2, 1.05 * inv->other_extent);
    dt = std::min(dt, 1.05 * inv->other_extent);
    ef = std::min(ef, 1.05 * inv->other_extent);
  }
  c.errors = ErrorsOver(s, q, a, e1, e2, dt, ef);
  verify::ProveRequest fq = q;
  fq.input_error = c.errors.input_error;
  fq.xi = q.xi + c.errors.xi_extra;
  fq.r_d = q.r_d + c.errors.r_d_extra;
  c.firmware = verify::ProveChannel(s, fq);
  // The firmware's bound holds only while the inputs stay in the box: its invariant set
  // must lie inside the extents the box was built from, and the whole box be decided.
  const verify::InvariantCertificate* inv = Tightest(c.firmware);
  c.firmware_in_box = inv && inv->e1_extent <= e1 && inv->other_extent <= std::min({e2, dt, ef});
  if (inv && c.firmware_in_box && c.errors.undecided_fraction == 0.0 && c.errors.hazards == 0) {
    c.firmware_bound = inv->e1_bound;
  }
  return c;
}

}  // namespace tricert::firmware
