#include "verify/compare.h"

#include <cmath>

#include "common/config_reader.h"
#include "common/errors.h"

namespace tricert::verify {

Comparison CompareControllers(const sim::Scenario& scenario, const sim::RunOptions& base,
                              std::vector<std::string> controllers, double window_start_s,
                              const CheckOptions& check) {
  if (controllers.empty()) controllers = scenario.ControllerNames();
  if (std::isnan(window_start_s) || window_start_s >= scenario.duration_s) {
    throw ConfigError("--from = " + FormatNumber(window_start_s) + " s: expected a time before the flight's end (" +
                      FormatNumber(scenario.duration_s) + " s)");
  }
  MetricsOptions mo;
  mo.num_channels = scenario.NumChannels();
  mo.window_start_s = window_start_s;
  mo.thrust_limit_N = scenario.controller.thrust_max_N;
  mo.moment_limit_Nm = scenario.controller.moment_limit_Nm;
  Comparison c;
  for (const auto& name : controllers) {
    sim::RunOptions opt = base;
    opt.gains = name;
    opt.record = true;
    c.flights.push_back(CheckFlight(scenario, opt, check));
    c.metrics.push_back(ComputeMetrics(c.flights.back().result.samples, mo, name));
  }
  return c;
}

}  // namespace tricert::verify
