#pragma once
/// @file
/// Gains of one BLF backstepping channel, their validation and the paper's decay-rate
/// conditions (doc 01 s5; doc 02 s2 "Gain conditions"). Host side.

#include <string_view>

namespace tricert::controller {

/// Gains of one channel; units follow the channel (doc 01 s5).
struct ChannelGains {
  double c_a{7.4261};    ///< virtual-control gain [1/s], > 0 (paper c1, c3, ...)
  double c_b{4.2764};    ///< second-step gain [1/s], > 0; > 1/2 for the paper's rho
  double l{1.3285};      ///< observer gain [1/s], >= 0; > 1 for the paper's rho
  double tau_s{0.2265};  ///< derivative-filter time constant [s], > 0; < 2 for the paper's rho
};

/// Throws tricert::ConfigError naming `where` (e.g. "gains.IAOBS.roll"), the field, its
/// value, the accepted range and the unit ("gains.IAOBS.roll.tau_s = -0.1 s: expected a
/// value > 0 s"; common/validate.h). These are the ranges in which the law is defined; the
/// paper's stricter conditions (c_b > 1/2, l > 1, tau < 2) are reported by AnalyzeGains,
/// not enforced. Host only (gains.cc holds the controller's validations).
void ValidateOrThrow(const ChannelGains& gains, std::string_view where);

/// The paper's decay rate rho = min(c_a, c_b - 1/2, l - 1, 1/(2 tau) - 1/4) (doc 01 s5)
/// and the term that binds.
struct GainAnalysis {
  double rho{0.0};
  double term_c_a{0.0};       ///< c_a
  double term_c_b{0.0};       ///< c_b - 1/2
  double term_l{0.0};         ///< l - 1
  double term_tau{0.0};       ///< 1/(2 tau) - 1/4
  const char* binding{"c_a"};  ///< "c_a", "c_b - 1/2", "l - 1" or "1/(2 tau) - 1/4"
  bool Guaranteed() const { return rho > 0.0; }
};
GainAnalysis AnalyzeGains(const ChannelGains& gains);

}  // namespace tricert::controller
