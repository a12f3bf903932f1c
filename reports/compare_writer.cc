#include "reports/compare_writer.h"

#include <array>
#include <cmath>
#include <optional>
#include <sstream>

#include "common/config_reader.h"
#include "model/control_plant.h"
#include "reports/run_writer.h"

namespace tricert::reports {

namespace {

std::string Num(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return FormatNumber(v);
}

}  // namespace

namespace {

/// One row of the comparison table, the values as optionals (absent = empty / null).
struct Row {
  std::string controller, channel, unit;
  std::array<std::optional<double>, 8> values;  ///< e0 .. settling_time_s
  bool settled{false};
  std::optional<double> peak_input;
  const char* peak_input_unit{""};  ///< "" when the channel has no actuator of its own
  std::optional<double> peak_input_fraction;
};

constexpr std::array<const char*, 8> kValueColumns{"e0",  "iae",       "itae",          "rms",
                                                   "max_abs", "overshoot", "settling_band",
                                                   "settling_time_s"};

std::vector<Row> Rows(const std::vector<verify::FlightMetrics>& flights) {
  std::vector<Row> rows;
  for (const verify::FlightMetrics& f : flights) {
    for (int i = 0; i < f.num_channels; ++i) {
      const verify::ChannelMetrics& c = f.channels[i];
      Row r;
      r.controller = f.controller;
      r.channel = model::ChannelName(i);
      r.unit = model::ChannelUnit(i);
      r.values = {c.e0, c.iae, c.itae, c.rms, c.max_abs, c.overshoot, c.settling_band, c.settling_time_s};
      r.settled = c.settling_time_s.has_value();
      if (i == model::kAltitude) {
        r.peak_input = f.peak_thrust_N;
        r.peak_input_unit = "N";
        r.peak_input_fraction = f.peak_thrust_fraction;
      } else if (i >= model::kRoll) {
        const int axis = i - model::kRoll;
        r.peak_input = f.peak_moment_Nm[axis];
        r.peak_input_unit = "N m";
        if (f.peak_moment_fraction) r.peak_input_fraction = (*f.peak_moment_fraction)[axis];
      }
      rows.push_back(std::move(r));
    }
  }
  return rows;
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

std::string CsvNum(const std::optional<double>& v) { return v ? Num(*v) : std::string(); }

nlohmann::ordered_json JsonNum(const std::optional<double>& v) {
  if (!v || !std::isfinite(*v)) return nullptr;
  return *v;
}

}  // namespace

std::string ComparisonCsv(const std::vector<verify::FlightMetrics>& flights) {
  std::ostringstream os;
  os << "controller,channel,unit";
  for (const char* c : kValueColumns) os << ',' << c;
  os << ",settled,peak_input,peak_input_unit,peak_input_fraction\n";
  for (const Row& r : Rows(flights)) {
    os << CsvField(r.controller) << ',' << r.channel << ',' << r.unit;
    for (const auto& v : r.values) os << ',' << CsvNum(v);
    os << ',' << (r.settled ? "true" : "false") << ',' << CsvNum(r.peak_input) << ','
       << CsvField(r.peak_input_unit) << ',' << CsvNum(r.peak_input_fraction) << '\n';
  }
  return os.str();
}

nlohmann::ordered_json ComparisonJson(const std::vector<verify::FlightMetrics>& flights) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const Row& r : Rows(flights)) {
    nlohmann::ordered_json j;
    j["controller"] = r.controller;
    j["channel"] = r.channel;
    j["unit"] = r.unit;
    for (std::size_t k = 0; k < kValueColumns.size(); ++k) j[kValueColumns[k]] = JsonNum(r.values[k]);
    j["settled"] = r.settled;
    j["peak_input"] = JsonNum(r.peak_input);
    j["peak_input_unit"] = *r.peak_input_unit == '\0' ? nlohmann::ordered_json(nullptr)
                                                       : nlohmann::ordered_json(r.peak_input_unit);
    j["peak_input_fraction"] = JsonNum(r.peak_input_fraction);
    rows.push_back(std::move(j));
  }
  return rows;
}

nlohmann::ordered_json CompareJson(const sim::Scenario& s, const verify::Comparison& c, double window_start_s) {
  nlohmann::ordered_json verdicts = nlohmann::ordered_json::object();
  for (const auto& f : c.flights) verdicts[f.result.gains] = verify::VerdictName(f.verdict);
  nlohmann::ordered_json skipped = nlohmann::ordered_json::object();
  for (const auto& [name, why] : c.skipped) skipped[name] = why;
  return {{"schema", "tricert.compare/1"},
          {"scenario", s.name},
          {"mode", c.flights.empty() ? "" : sim::ModeName(c.flights.front().result.mode)},
          {"window_start_s", std::isfinite(window_start_s) && window_start_s > -1e300 ? window_start_s : 0.0},
          {"rows", ComparisonJson(c.metrics)},
          {"verdicts", verdicts},
          {"skipped", skipped},
          {"provenance", Provenance()}};
}

}  // namespace tricert::reports
