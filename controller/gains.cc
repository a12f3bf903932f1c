#include "controller/gains.h"

#include <cmath>

#include "common/config_reader.h"
#include "common/errors.h"

namespace tricert::controller {

namespace {
void Check(double v, const Range& r, std::string_view where, const char* field) {
  if (!r.Contains(v)) {
    throw ConfigError(std::string(where) + "." + field + " = " + FormatNumber(v) +
                      ": expected a number in " + r.ToString());
  }
}
}  // namespace

void ValidateOrThrow(const ChannelGains& g, std::string_view where) {
  Check(g.c_a, Range::Positive(), where, "c_a");
  Check(g.c_b, Range::Positive(), where, "c_b");
  Check(g.l, Range::NonNegative(), where, "l");
  Check(g.tau_s, Range::Positive(), where, "tau_s");
}

GainAnalysis AnalyzeGains(const ChannelGains& g) {
  GainAnalysis a;
  a.term_c_a = g.c_a;
  a.term_c_b = g.c_b - 0.5;
  a.term_l = g.l - 1.0;
  a.term_tau = 1.0 / (2.0 * g.tau_s) - 0.25;
  a.rho = a.term_c_a;
  a.binding = "c_a";
  if (a.term_c_b < a.rho) a.rho = a.term_c_b, a.binding = "c_b - 1/2";
  if (a.term_l < a.rho) a.rho = a.term_l, a.binding = "l - 1";
  if (a.term_tau < a.rho) a.rho = a.term_tau, a.binding = "1/(2 tau) - 1/4";
  return a;
}

}  // namespace tricert::controller
