#include "verify/compare.h"

#include "common/validate.h"

namespace tricert::verify {

void ValidateCompareWindow(const sim::Scenario& scenario, double window_start_s) {
  // User input (tricert compare --from): refused before flying, as bad input, not later as
  // an internal error of the metrics ("no sample in the window").
  Check("compare", "window_start_s", window_start_s, Range::Below(scenario.duration_s), "s",
        "scenario.duration_s");
}

Comparison CompareControllers(const sim::Scenario& scenario, const sim::RunOptions& base,
                              std::vector<std::string> controllers, double window_start_s,
                              const CheckOptions& check) {
  ValidateCompareWindow(scenario, window_start_s);
  Comparison c;
  if (controllers.empty()) {
    controllers = scenario.ControllerNames();
    c.skipped = scenario.SkippedControllers();
  }
  MetricsOptions mo;
  mo.num_channels = scenario.NumChannels();
  mo.window_start_s = window_start_s;
  mo.thrust_limit_N = scenario.controller.thrust_max_N;
  mo.moment_limit_Nm = scenario.controller.moment_limit_Nm;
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
