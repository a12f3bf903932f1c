#pragma once
/// @file
/// The barrier certificate for the firmware's arithmetic (issue 13 item 3): the channel's
/// Lyapunov proof (verify/prove.h, doc 02 s2) redone with the chip's rounding of the
/// controller step entered as bounded disturbances, so that the certified bound on |e1|
/// holds for what a float32 (or Q15.16) controller computes, not only for real numbers.
///
/// The model (continuous time, as the proof; the attitude channels, whose input term v is
/// applied as the moment M = J v):
///  - the input term as applied, M^ / J, differs from the real law's v at the same inputs by
///    at most nu = sup |err(M)| / J: e2' gains dv, |dv| <= nu (DecayProblem::input_error);
///  - each sample's rounding of the observer state p, err(p+), is a derivative error
///    err/dt of p, which enters dtilde' = d' - l dtilde - err/dt: xi grows by sup|err(p+)|/dt;
///  - each sample's rounding of the filter state xc, err(xc+), enters xc' and so
///    ef' = -ef/tau - alpha'' - err/(dt tau): r_d grows by sup|err(xc+)|/(dt tau).
/// The errors are the supremum over the channel's operating box B of the step's inputs
/// (below); inside B they are rigorous for float32 (firmware/float32_bound.h: directed
/// rounding, the libm table) and sampled for Q15.16 (no rigorous fixed-point enclosure is
/// built: its numbers are labelled an estimate). The certificate therefore holds for the
/// firmware while the step's inputs stay in B, which contains every recorded input of the
/// scenario's flight and, for the channel proved, every input the proof box allows.
///
/// The box B: every field of the step's input at one recorded sample (the other channels do
/// not enter this channel's v, M or states), and the channel's own six fields over
///   q, q'  the recorded hull of the command filter's state, widened by 10 % + 0.01;
///   x1 = q + e1 with |e1| <= kb (1 - eps);  alpha = q' - c_a e1;
///   x2 = alpha + e2 with |e2| <= e2_max;
///   p = dhat - l x2 with dhat over the recorded hull widened by dtilde_max;
///   xc over the recorded hull and alpha's range, widened by tau ef_max + 0.01.
/// The step runs without the allocation (the proof's setting: the control-oriented loop,
/// doc 01 s5, whose observers take the moment as commanded).

#include <optional>
#include <string>
#include <vector>

#include "firmware/flight_step.h"
#include "sim/host_controller.h"
#include "sim/scenario.h"
#include "verify/prove.h"

namespace tricert::firmware {

/// The rounding bounds of one channel over its box, and how they were obtained.
struct ArithmeticErrors {
  sim::ControllerArithmetic arithmetic{sim::ControllerArithmetic::kFloat32};
  bool rigorous{false};          ///< true: an enclosure (float32); false: sampled (Q15.16)
  double input_error{0.0};       ///< nu [rad/s^2]
  double xi_extra{0.0};          ///< added to xi [rad/s^3]
  double r_d_extra{0.0};         ///< added to r_d [rad/s^3]
  double undecided_fraction{0.0};  ///< share of B the enclosure left undecided (float32)
  std::uint32_t hazards{0};      ///< Float32Hazard bits seen in B (0: none)
  int evaluations{0};            ///< step evaluations (boxes or samples)
  StepInput<double> box_lo, box_hi;  ///< B
};

/// The proof with real arithmetic and with the firmware's, side by side.
struct ArithmeticCertificate {
  std::string scenario, channel, gains;
  verify::ChannelProof exact;     ///< the request as given (input_error 0)
  ArithmeticErrors errors;
  verify::ChannelProof firmware;  ///< nu, xi + xi_extra, r_d + r_d_extra
  /// The certified |e1| bound (the tightest of ProveChannel's three certificates that
  /// holds), or empty when none does. The firmware's also needs its invariant set inside
  /// the box the errors were bounded over (firmware_in_box) and the whole box decided
  /// without a hazard.
  std::optional<double> exact_bound, firmware_bound;
  bool firmware_in_box{false};
};

/// The operating box B of `channel` (one of roll, pitch, yaw) for `gains` (file comment).
/// Throws ConfigError for a channel that is not an attitude channel of the scenario, a
/// [transition] scenario or a scenario without recorded samples.
void ChannelBox(const sim::Scenario& scenario, const verify::ProveRequest& request, StepInput<double>* lo,
                StepInput<double>* hi);

/// The errors of `arithmetic` (kFloat32 or kQ15_16) over the box.
ArithmeticErrors ChannelArithmeticErrors(const sim::Scenario& scenario, const verify::ProveRequest& request,
                                         sim::ControllerArithmetic arithmetic);

/// Both proofs (request.channel; request.input_error must be 0: it is what this computes).
ArithmeticCertificate CertifyArithmetic(const sim::Scenario& scenario, const verify::ProveRequest& request,
                                        sim::ControllerArithmetic arithmetic);

}  // namespace tricert::firmware
