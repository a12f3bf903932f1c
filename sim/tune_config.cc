#include "sim/tune_config.h"

#include <limits>
#include <string>

#include "common/config_reader.h"
#include "common/errors.h"
#include "common/validate.h"
#include "model/control_plant.h"

namespace tricert::sim {

namespace {

constexpr const char* kGainKeys[4] = {"c_a", "c_b", "l", "tau_s"};
constexpr double controller::ChannelGains::*kGainFields[4] = {
    &controller::ChannelGains::c_a, &controller::ChannelGains::c_b, &controller::ChannelGains::l,
    &controller::ChannelGains::tau_s};
constexpr const char* kUnits[4] = {"1/s", "1/s", "1/s", "s"};

/// One gain's `[lo, hi]`: an array of exactly two numbers.
void ReadInterval(ConfigReader& t, int k, GainBox* box) {
  const auto v = t.Numbers(kGainKeys[k]);
  if (!v) return;
  if (v->size() != 2) {
    throw ConfigError(t.Where(kGainKeys[k]) + t.Path(kGainKeys[k]) + " = an array of " + std::to_string(v->size()) +
                      " numbers: expected [lo, hi], two numbers");
  }
  box->lo.*kGainFields[k] = (*v)[0];
  box->hi.*kGainFields[k] = (*v)[1];
}

/// A group's table (position, attitude): every gain's interval, none left to a default.
GainBox ReadCompleteBox(ConfigReader& t) {
  GainBox b;
  for (int k = 0; k < 4; ++k) ReadInterval(t, k, &b);
  t.Finish();
  for (const char* key : kGainKeys) {
    if (!t.Has(key)) throw ConfigError(t.Where() + "missing field " + t.Path(key) + ": expected [lo, hi], two numbers");
  }
  return b;
}

std::string IntervalText(double lo, double hi) {
  std::string s(1, '[');  // (appended, not "[" + ...: GCC 12's -Wrestrict false positive)
  s += FormatNumber(lo);
  s += ", ";
  s += FormatNumber(hi);
  s += ']';
  return s;
}

}  // namespace

bool GainBox::Contains(const controller::ChannelGains& g) const {
  for (auto f : kGainFields) {
    if (!(lo.*f <= g.*f && g.*f <= hi.*f)) return false;
  }
  return true;
}

TuneConfig ReadTune(ConfigReader& t, int channels, bool full_vehicle) {
  TuneConfig c;
  c.before = t.String("before", c.before);
  c.effort_weight = t.Number("effort_weight", c.effort_weight);
  c.penalty = t.Number("penalty", c.penalty);
  c.allowed_saturation_s = t.Number("allowed_saturation_s", c.allowed_saturation_s);
  c.population = t.Integer("population", c.population);
  c.budget = t.Integer("budget", c.budget);
  const std::int64_t seed = t.Integer("seed", static_cast<std::int64_t>(c.seed));
  if (seed < 0) {
    ConfigErrorInfo i;
    i.field = t.Path("seed");
    i.value = std::to_string(seed);
    i.expected = "an integer >= 0";
    i.position = t.Position("seed");
    throw ConfigError(std::move(i));
  }
  c.seed = static_cast<std::uint64_t>(seed);
  // The attainable moment set needs moments: not on the position-only plant.
  if (channels <= model::kRoll && t.Has("attainability")) {
    throw ConfigError(t.Where("attainability") + t.Path("attainability") + " does not apply: plant = \"position_only\" "
                      "commands no moments; expected no " + t.Path("attainability"));
  }
  c.attainability = t.Bool("attainability", full_vehicle);
  c.certificate = t.Bool("certificate", full_vehicle);
  c.certificate_xi = t.Number("certificate_xi", c.certificate_xi);
  c.certificate_r_d = t.Number("certificate_r_d", c.certificate_r_d);
  c.certificate_max_boxes = t.Integer("certificate_max_boxes", c.certificate_max_boxes);
  // [tune.position] and, where attitude channels fly, [tune.attitude] give every gain's
  // interval; a channel's own table may override some of them (as [gains.NAME] does).
  auto pos = t.Table("position");
  const GainBox bp = ReadCompleteBox(pos);
  GainBox ba = bp;
  if (channels > model::kRoll) {
    auto att = t.Table("attitude");
    ba = ReadCompleteBox(att);
  } else {
    for (const char* k : {"attitude", "roll", "pitch", "yaw"}) {
      if (t.Has(k)) {
        throw ConfigError(t.Where(k) + t.Path(k) + " does not apply: plant = \"position_only\" flies the altitude, x and y "
                          "channels only (ideal attitude); expected no attitude box");
      }
    }
  }
  for (int i = 0; i < channels; ++i) {
    c.box[i] = i < model::kRoll ? bp : ba;
    for (const char* k : kGainKeys) {
      t.Alias(t.Path(std::string(model::ChannelName(i)) + "." + k),
              t.Path(std::string(i < model::kRoll ? "position." : "attitude.") + k));
    }
    if (auto over = t.OptTable(model::ChannelName(i))) {
      for (int k = 0; k < 4; ++k) ReadInterval(*over, k, &c.box[i]);
      over->Finish();
    }
  }
  t.Finish();
  return c;
}

void ValidateOrThrow(const TuneConfig& c, std::string_view where, int channels) {
  Check(where, "effort_weight", c.effort_weight, Range::Closed(0, 1e6));
  Check(where, "penalty", c.penalty, Range::LeftOpen(0, 1e12));
  Check(where, "allowed_saturation_s", c.allowed_saturation_s, Range::NonNegative(), "s");
  CheckInteger(where, "population", c.population, 4, 10000);
  CheckInteger(where, "budget", c.budget, 1, 10000000);
  Check(where, "certificate_xi", c.certificate_xi, Range::NonNegative());
  Check(where, "certificate_r_d", c.certificate_r_d, Range::NonNegative());
  CheckInteger(where, "certificate_max_boxes", c.certificate_max_boxes, 1, 10000000);
  if (c.attainability && channels <= model::kRoll) {
    FailField(where, "attainability", "true", "false: plant = \"position_only\" commands no moments");
  }
  for (int i = 0; i < channels; ++i) {
    const std::string ch = JoinPath(where, model::ChannelName(i));
    const GainBox& b = c.box[i];
    // Both ends inside the law's domain (the ranges of controller::ValidateOrThrow(
    // ChannelGains)), and lo < hi.
    const Range domain[4] = {Range::LeftOpen(0, 1e6), Range::LeftOpen(0, 1e6), Range::Positive(), Range::Positive()};
    for (int k = 0; k < 4; ++k) {
      const double lo = b.lo.*kGainFields[k], hi = b.hi.*kGainFields[k];
      if (!domain[k].Contains(lo) || !domain[k].Contains(hi) || !(lo < hi)) {
        FailField(ch, kGainKeys[k], IntervalText(lo, hi) + " " + kUnits[k],
                  "[lo, hi] with lo < hi, each " + ExpectedValue(domain[k], kUnits[k]) + " (the law's domain)");
      }
    }
  }
}

}  // namespace tricert::sim
