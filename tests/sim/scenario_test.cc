// Tests of sim/scenario.h: the shipped files load with the values they state, and bad
// files give a ConfigError that names the file, line:column, the dotted field and what was
// expected (scenarios/README.md; doc 00 "Config structs").
//
// The bad files are scenarios/paper_case1.toml with one edit of its text; every edit is
// checked to have happened exactly once, so a change of the shipped file cannot turn these
// tests into tests of an unchanged file.

#include "sim/scenario.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <functional>
#include <numbers>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "common/errors.h"
#include "common/range.h"
#include "sim/simulate.h"
#include "model/control_plant.h"
#include "tests/common/compare.h"
#include "tests/common/files.h"

namespace tricert::sim {
namespace {

using tricert::testing::CompareNear;
using tricert::testing::kCase1;
using tricert::testing::kCase2;
using tricert::testing::kSourceDir;
using tricert::testing::ReadText;
using tricert::testing::ScenarioText;

constexpr double kPi = std::numbers::pi;


/// Where an edit landed: 1-based line and the 1-based column of a marker on that line.
struct Place {
  int line{0};
  int column{0};
};

/// Replaces the one occurrence of `from` in `text` by `to`; fails unless `from` occurs
/// exactly once. `marker` (a substring of `to`, default all of it) gives the column.
::testing::AssertionResult EditOnce(std::string* text, const std::string& from,
                                    const std::string& to, Place* place,
                                    const std::string& marker = "") {
  const auto at = text->find(from);
  if (at == std::string::npos) return ::testing::AssertionFailure() << "\"" << from << "\" not found";
  if (text->find(from, at + 1) != std::string::npos) {
    return ::testing::AssertionFailure() << "\"" << from << "\" occurs more than once";
  }
  text->replace(at, from.size(), to);
  const auto m = to.find(marker.empty() ? to : marker);
  if (m == std::string::npos) return ::testing::AssertionFailure() << "marker not in the replacement";
  const auto pos = at + m;
  const auto line_start = text->rfind('\n', pos);
  place->line = 1 + static_cast<int>(std::count(text->begin(), text->begin() + static_cast<long>(pos), '\n'));
  place->column = static_cast<int>(pos - (line_start == std::string::npos ? 0 : line_start + 1)) + 1;
  return ::testing::AssertionSuccess();
}

/// The message of the ConfigError that loading `text` throws ("" if none is thrown).
std::string LoadError(const std::string& text, const std::string& name) {
  try {
    LoadScenarioFromString(text, name);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

::testing::AssertionResult Contains(const std::string& msg, const std::string& part) {
  if (msg.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "message does not contain \"" << part << "\":\n  " << msg;
}

// ---------------------------------------------------------------------------------------
// The shipped files.

TEST(ScenarioTest, PaperCase1LoadsTheValuesItStates) {
  // GIVEN/WHEN the shipped Case 1 file is loaded
  const Scenario s = LoadScenario(kCase1);
  // THEN the fields carry the file's values, angles converted to radians
  EXPECT_EQ(s.name, "paper_case1");
  EXPECT_EQ(s.file.string(), kCase1);
  EXPECT_EQ(s.plant, model::PlantKind::kCascade);
  EXPECT_EQ(s.NumChannels(), 6);
  EXPECT_EQ(s.duration_s, 12.0);
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.default_gains, "IAOBS");
  EXPECT_EQ(s.integration.mode, Mode::kSampled);
  EXPECT_EQ(s.integration.sampled_method, "dormand_prince");
  EXPECT_EQ(s.integration.rtol, 1e-8);
  EXPECT_EQ(s.integration.sample_period_s, 0.01);
  EXPECT_TRUE(CompareNear(s.tilt.end_rad, kPi / 2, 4 * tricert::testing::Tolerance<double>::Rel(1), 0.0));
  EXPECT_EQ(s.tilt.t_start_s, 2.0);
  EXPECT_EQ(s.tilt.t_end_s, 10.0);
  const std::array<double, 6> kb{0.5, 1.0, 1.0, 0.35, 0.35, 0.5};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(s.kb[i], kb[i]) << model::ChannelName(i);
  const model::PlantState x0{9.7, 0, 0.5, 0, -0.3, 0, 0.1, 0, -0.1, 0, 0.2, 0};
  for (int i = 0; i < model::kPlantStateSize; ++i) EXPECT_EQ(s.initial[i], x0[i]) << "x0[" << i << "]";
  ASSERT_EQ(s.gain_sets.size(), 3u);  // IAOBS_PAPER, BS inline; IAOBS from gain_files
  const GainSet& ia = s.Gains("IAOBS_PAPER");
  EXPECT_EQ(ia.channel[model::kRoll].c_a, 7.4261);
  EXPECT_EQ(ia.channel[model::kYaw].tau_s, 0.2265);
  EXPECT_EQ(ia.channel[model::kAltitude].l, 10.0);
  EXPECT_EQ(ia.channel[model::kY].tau_s, 0.2);
  EXPECT_EQ(s.Gains("BS").channel[model::kPitch].l, 1.0);
  EXPECT_EQ(&s.Gains(""), &s.Gains("IAOBS"));  // "" = the default set, the tool-tuned one
  // The controller configuration carries the gain set, kb and a = -G/m, -G/J (doc 01 s4).
  const auto c = s.ControllerFor(ia);
  EXPECT_EQ(c.channels[model::kPitch].gains.c_b, 4.2764);
  EXPECT_EQ(c.channels[model::kX].kb, 1.0);
  EXPECT_TRUE(CompareNear(c.channels[model::kX].a, -0.2 / 9.0, 1e-15, 0.0));
  EXPECT_TRUE(CompareNear(c.channels[model::kRoll].a, -0.1 / 2.1653, 1e-15, 0.0));
  EXPECT_EQ(c.thrust_max_N, 225.0);
  EXPECT_FALSE(s.noise.Any());
}

TEST(ScenarioTest, PaperCase2LoadsItsDisturbancesNoiseAndReference) {
  // GIVEN/WHEN the shipped Case 2 file is loaded
  const Scenario s = LoadScenario(kCase2);
  // THEN the position-only plant flies three channels under d4, d5, d6 and the noise
  EXPECT_EQ(s.plant, model::PlantKind::kPositionOnly);
  EXPECT_EQ(s.NumChannels(), 3);
  EXPECT_TRUE(s.noise.Any());
  EXPECT_EQ(s.noise.position_std_m, 0.01);
  EXPECT_EQ(s.noise.position_bias_m, 0.01);
  EXPECT_EQ(s.noise.u1_std_N, 0.01);
  ASSERT_EQ(s.disturbance.terms[model::kAltitude].size(), 2u);
  ASSERT_EQ(s.disturbance.terms[model::kRoll].size(), 0u);
  // d4 = 0.5 cos(t) + 0.5 sin(1.5 t), d5 = 0.4 cos(t) + 0.6 sin(2 t), d6 = 0.3 cos(2 t) + 0.7 sin(t)
  const double t = 0.7;
  const auto d = s.disturbance.At(t);
  const auto dd = s.disturbance.DerivativeAt(t);
  EXPECT_TRUE(CompareNear(d[0], 0.5 * std::cos(t) + 0.5 * std::sin(1.5 * t), 1e-15, 0.0));
  EXPECT_TRUE(CompareNear(d[1], 0.4 * std::cos(t) + 0.6 * std::sin(2 * t), 1e-15, 0.0));
  EXPECT_TRUE(CompareNear(d[2], 0.3 * std::cos(2 * t) + 0.7 * std::sin(t), 1e-15, 0.0));
  EXPECT_TRUE(CompareNear(dd[0], -0.5 * std::sin(t) + 0.75 * std::cos(1.5 * t), 1e-15, 0.0));
  EXPECT_TRUE(CompareNear(dd[1], -0.4 * std::sin(t) + 1.2 * std::cos(2 * t), 1e-15, 0.0));
  EXPECT_TRUE(CompareNear(dd[2], -0.6 * std::sin(2 * t) + 0.7 * std::cos(t), 1e-15, 0.0));
  EXPECT_EQ(d[model::kRoll], 0.0);
  // The circle at a quarter period (t = 3 s): x_d = R, y_d = R, velocity (0, R w).
  std::array<double, 3> pos{}, vel{};
  s.reference.At(3.0, &pos, &vel);
  const double w = 2 * kPi / 12.0;
  EXPECT_EQ(pos[0], 10.0);
  EXPECT_TRUE(CompareNear(pos[1], 5.0, 1e-15, 0.0));
  EXPECT_TRUE(CompareNear(pos[2], 5.0, 1e-15, 0.0));
  EXPECT_TRUE(CompareNear(vel[1], 0.0, 0.0, 1e-15));
  EXPECT_TRUE(CompareNear(vel[2], 5.0 * w, 1e-15, 0.0));
  // It starts on the circle, moving with it.
  s.reference.At(0.0, &pos, &vel);
  EXPECT_TRUE(CompareNear(s.initial[3], vel[1], 1e-15, 0.0));
}

TEST(ScenarioTest, MissingFileNamesTheFile) {
  // GIVEN a path with no file WHEN it is loaded THEN the error names it
  const std::string path = ::testing::TempDir() + "/no_such_scenario_file.toml";
  try {
    LoadScenario(path);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(Contains(e.what(), path));
  }
}

// ---------------------------------------------------------------------------------------
// Bad files: one edit of paper_case1.toml each.

struct BadEdit {
  const char* label;
  const char* from;              ///< text of paper_case1.toml to replace (exactly once)
  const char* to;                ///< its replacement
  const char* column_marker;     ///< the error's column is that of this part of `to`; "" = any
  std::vector<std::string> says; ///< parts the message must contain (besides file:line:col)
};

void PrintTo(const BadEdit& b, std::ostream* os) { *os << b.label; }

class BadScenarioTest : public ::testing::TestWithParam<BadEdit> {};

TEST_P(BadScenarioTest, ConfigErrorNamesFileLineColumnFieldAndExpectation) {
  const BadEdit& b = GetParam();
  // GIVEN paper_case1.toml with one edit
  std::string text = ScenarioText(kCase1);
  Place place;
  ASSERT_TRUE(EditOnce(&text, b.from, b.to, &place, b.column_marker));
  const std::string name = std::string("bad_") + b.label + ".toml";
  // WHEN it is loaded
  const std::string msg = LoadError(text, name);
  // THEN a ConfigError names the file, the line and column of the edit, the field and what
  // was expected
  ASSERT_FALSE(msg.empty()) << "no ConfigError for " << b.label;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(msg, m, std::regex("^" + name + ":([0-9]+):([0-9]+): ")))
      << "no file:line:col prefix: " << msg;
  EXPECT_EQ(std::stoi(m[1]), place.line) << msg;
  if (*b.column_marker != '\0') {
    EXPECT_EQ(std::stoi(m[2]), place.column) << msg;
  }
  for (const auto& part : b.says) EXPECT_TRUE(Contains(msg, part));
}

INSTANTIATE_TEST_SUITE_P(
    PaperCase1Edits, BadScenarioTest,
    ::testing::Values(
        // An unterminated string: the parser's message, at the line of the error.
        BadEdit{"toml_syntax", "name = \"paper_case1\"\n", "name = \"paper_case1\n", "",
                {"TOML syntax error"}},
        BadEdit{"wrong_type", "duration_s = 12.0", "duration_s = \"twelve\"", "\"twelve\"",
                {"scenario.duration_s = \"twelve\"", "expected a number, got string"}},
        // The range is Validate()'s, located by the reader at the value.
        BadEdit{"duration_out_of_range", "duration_s = 12.0", "duration_s = 7200.0", "7200.0",
                {"scenario.duration_s = 7200 s: expected a value in (0, 3600] s"}},
        // An angle given in degrees is reported in degrees, at its value.
        BadEdit{"yaw_in_degrees", "yaw_deg = 0.0", "yaw_deg = 200.0", "200.0",
                {"reference.yaw_deg = 200 deg: expected a value in [-180, 180] deg"}},
        BadEdit{"negative_tau", "tau_s = 0.2265 }", "tau_s = -0.5 }", "-0.5",
                {"gains.IAOBS_PAPER.attitude.tau_s = -0.5 s: expected a value > 0 s"}},
        BadEdit{"kb_zero", "altitude_m = 0.5", "altitude_m = 0", "0",
                {"barrier.altitude_m = 0 m: expected a value in (0, 10000] m"}},
        // 9.0 m against h_d = 10 m: |e1(0)| = 1 m >= kb = 0.5 m.
        BadEdit{"initial_outside_barrier", "h_m = 9.7", "h_m = 9.0", "9.0",
                {"initial.h_m = 9", "altitude channel", "|e1(0)| = 1 m", "kb = 0.5 m"}},
        // toml++ locates the misspelt key's value, not the key: the column is that of 7.4261.
        BadEdit{"unknown_field", "{ c_a = 7.4261", "{ c_aa = 7.4261", "c_aa",
                {"unknown field gains.IAOBS_PAPER.attitude.c_aa", "expected"}},
        BadEdit{"bad_choice", "mode = \"sampled\"", "mode = \"sample\"", "\"sample\"",
                {"integration.mode = \"sample\"", "expected one of \"continuous\", \"sampled\""}},
        BadEdit{"both_deg_and_rad", "yaw_deg = 0.0", "yaw_deg = 0.0\nyaw_rad = 0.0", "",
                {"reference.yaw_deg", "reference.yaw_rad"}}),
    [](const ::testing::TestParamInfo<BadEdit>& info) { return std::string(info.param.label); });

TEST(ScenarioTest, UnknownFieldErrorListsTheAcceptedFields) {
  // GIVEN a misspelt gain (c_aa for c_a)
  std::string text = ScenarioText(kCase1);
  Place place;
  ASSERT_TRUE(EditOnce(&text, "{ c_a = 7.4261", "{ c_aa = 7.4261", &place));
  // WHEN it is loaded
  const std::string msg = LoadError(text, "bad_unknown_field.toml");
  ASSERT_FALSE(msg.empty());
  // THEN the message says which fields the table accepts (the "accepted range" of a name):
  // ConfigReader::Finish() lists the keys the table's reader asked for
  EXPECT_TRUE(Contains(msg, "expected one of the fields of [gains.IAOBS_PAPER.attitude]: c_a, c_b, l, tau_s")) << msg;
}

TEST(ScenarioTest, UnknownDefaultGainSetNamesFieldLineAndKnownSets) {
  // GIVEN a default_gains that names no [gains.*] table
  std::string text = ScenarioText(kCase1);
  Place place;
  ASSERT_TRUE(EditOnce(&text, "default_gains = \"IAOBS\"", "default_gains = \"IAOBSX\"", &place,
                       "\"IAOBSX\""));
  // WHEN it is loaded
  const std::string msg = LoadError(text, "bad_default_gains.toml");
  // THEN a ConfigError lists the known sets ...
  ASSERT_FALSE(msg.empty());
  EXPECT_TRUE(Contains(msg, "bad_default_gains.toml"));
  EXPECT_TRUE(Contains(msg, "\"IAOBSX\""));
  EXPECT_TRUE(Contains(msg, "expected one of"));
  EXPECT_TRUE(Contains(msg, "IAOBS"));
  EXPECT_TRUE(Contains(msg, "BS"));
  // ... and, like every other field error, names the line:column and the dotted field
  const std::string where = "bad_default_gains.toml:" + std::to_string(place.line) + ":" +
                            std::to_string(place.column) + ": ";
  // (ValidateOrThrow(Scenario) checks it; the reader adds the value's position.)
  EXPECT_TRUE(Contains(msg, where + "scenario.default_gains = \"IAOBSX\": expected one of the "
                              "[gains.NAME] tables: IAOBS_PAPER, BS, IAOBS")) << msg;
}

TEST(ScenarioTest, ContinuousMethodIsAutoByDefaultAndAnUnknownOneIsRefusedWithItsPosition) {
  // GIVEN Case 1 as shipped ("auto") and without the field
  std::string text = ScenarioText(kCase1);
  EXPECT_EQ(LoadScenario(kCase1).integration.continuous_method, "auto");
  Place place;
  std::string without = text;
  ASSERT_TRUE(EditOnce(&without, "continuous_method = \"auto\"", "", &place));
  // THEN the default is "auto" too, and every named method is accepted
  EXPECT_EQ(LoadScenarioFromString(without, "no_method.toml").integration.continuous_method, "auto");
  for (const char* m : {"bdf", "adams", "dormand_prince", "verner"}) {
    std::string named = text;
    ASSERT_TRUE(EditOnce(&named, "continuous_method = \"auto\"", std::string("continuous_method = \"") + m + "\"",
                         &place));
    EXPECT_EQ(LoadScenarioFromString(named, "named.toml").integration.continuous_method, m);
  }
  // WHEN an unknown name is given THEN the validator's error names the field, the value and
  // the accepted values, and the reader adds the value's line:column
  ASSERT_TRUE(EditOnce(&text, "continuous_method = \"auto\"", "continuous_method = \"rk4\"", &place, "\"rk4\""));
  const std::string msg = LoadError(text, "bad_method.toml");
  const std::string where = "bad_method.toml:" + std::to_string(place.line) + ":" + std::to_string(place.column) + ": ";
  EXPECT_TRUE(Contains(msg, where + "integration.continuous_method = \"rk4\": expected one of \"auto\", \"bdf\", "
                                    "\"adams\", \"dormand_prince\", \"bogacki_shampine\", \"cash_karp\", "
                                    "\"fehlberg\", \"verner\""));
  // AND a scenario built in C++ gets the same check (ValidateOrThrow), without a position
  Scenario s = LoadScenario(kCase1);
  s.integration.continuous_method = "Adams";
  try {
    ValidateOrThrow(s);
    ADD_FAILURE() << "\"Adams\" (capitalised) was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.info().field, "integration.continuous_method");
    EXPECT_EQ(e.info().value, "\"Adams\"");
    EXPECT_EQ(e.info().position, "");
  }
}

TEST(ScenarioTest, DefaultGainSetIsTheFirstInTheFile) {
  // GIVEN Case 1 without default_gains (scenarios/README.md: "default: the first")
  std::string text = ScenarioText(kCase1);
  Place place;
  ASSERT_TRUE(EditOnce(&text, "default_gains = \"IAOBS\"\n", "\n", &place));
  // WHEN it is loaded
  const Scenario s = LoadScenarioFromString(text, "no_default_gains.toml");
  // THEN the default is the first set of the file, [gains.IAOBS_PAPER], not the
  // alphabetically first "BS" (ConfigReader::Keys() returns the file order) nor the gain
  // file's IAOBS (inline sets come first)
  EXPECT_EQ(s.default_gains, "IAOBS_PAPER");
  ASSERT_EQ(s.gain_sets.size(), 3u);
  EXPECT_EQ(s.gain_sets[0].name, "IAOBS_PAPER");
  EXPECT_EQ(s.gain_sets[2].name, "IAOBS");
}

TEST(ScenarioTest, SamplePeriodTooLongForTheForwardEulerObserverIsRefused) {
  // GIVEN Case 2 at 10 Hz: l * sample_period_s = 10 * 0.1 = 1 for IAOBS_PAPER's position
  // channels (the first set checked)
  std::string text = ScenarioText(kCase2);
  Place place;
  ASSERT_TRUE(EditOnce(&text, "sample_period_s = 0.01", "sample_period_s = 0.1", &place));
  // WHEN it is loaded THEN the error names the gain set, channel and condition
  const std::string msg = LoadError(text, "case2_10hz.toml");
  ASSERT_FALSE(msg.empty());
  EXPECT_TRUE(Contains(msg, "case2_10hz.toml"));
  EXPECT_TRUE(Contains(msg, "gains.IAOBS_PAPER.altitude"));
  EXPECT_TRUE(Contains(msg, "l * sample_period_s < 1"));
}

// ---------------------------------------------------------------------------------------
// The one validation: ValidateOrThrow(Scenario) and its parts, for scenarios built in C++.

/// The ConfigError of f (its info), or a failure.
template <typename F>
::testing::AssertionResult ThrowsConfigError(F&& f, ConfigErrorInfo* info) {
  try {
    f();
  } catch (const ConfigError& e) {
    *info = e.info();
    return ::testing::AssertionSuccess();
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "another exception: " << e.what();
  }
  return ::testing::AssertionFailure() << "nothing was thrown";
}

// The full vehicle's [controller] observer_force, observer_actuators and front_pair
// (sim/scenario.h ObserverFeed, controller::FrontPairRule).
struct FullOnlyKey {
  const char* key;
  std::vector<std::string> values;  ///< the accepted values, the default first
};
const std::vector<FullOnlyKey>& FullOnlyKeys() {
  static const std::vector<FullOnlyKey> keys = {{"observer_force", {"thrust_axis", "rotor_force"}},
                                                {"observer_actuators", {"commanded", "measured"}},
                                                {"front_pair", {"along_collective", "equal_tilts"}},
                                                {"airmode", {"disabled", "roll_pitch"}}};
  return keys;
}
/// Which value of `key` the scenario holds (an index into FullOnlyKey::values).
int HeldValue(const Scenario& s, const std::string& key) {
  if (key == "observer_force") return s.observer_feed.force == ObserverForce::kRotorForce ? 1 : 0;
  if (key == "observer_actuators") return s.observer_feed.actuators == ObserverActuators::kMeasured ? 1 : 0;
  if (key == "airmode") return s.airmode == controller::Airmode::kRollPitch ? 1 : 0;
  return s.front_pair == controller::FrontPairRule::kEqualTilts ? 1 : 0;
}
const std::string kFullHoverFile = kSourceDir + "/scenarios/paper_case1_full_hover.toml";

TEST(ScenarioTest, ObserverFeedAndFrontPairParseTheirValuesOrAreRefusedWithTheirPosition) {
  // GIVEN the full-vehicle hover circle as shipped (none of the three keys)
  const Scenario shipped = LoadScenario(kFullHoverFile);
  // THEN the defaults: the thrust axis, the commanded actuators, the pair along the collective
  EXPECT_EQ(shipped.observer_feed.force, ObserverForce::kThrustAxis);
  EXPECT_EQ(shipped.observer_feed.actuators, ObserverActuators::kCommanded);
  EXPECT_EQ(shipped.front_pair, controller::FrontPairRule::kAlongCollective);
  for (const FullOnlyKey& k : FullOnlyKeys()) {
    SCOPED_TRACE(k.key);
    // WHEN each value is given THEN it is the one the scenario holds (the others default)
    for (std::size_t v = 0; v < k.values.size(); ++v) {
      std::string text = ScenarioText(kFullHoverFile);
      Place place;
      ASSERT_TRUE(EditOnce(&text, "thrust_min_N = 0.0\n",
                           "thrust_min_N = 0.0\n" + std::string(k.key) + " = \"" + k.values[v] + "\"\n", &place));
      const Scenario s = LoadScenarioFromString(text, "full_key.toml");
      EXPECT_EQ(HeldValue(s, k.key), static_cast<int>(v)) << k.values[v];
      for (const FullOnlyKey& other : FullOnlyKeys()) {
        if (other.key != k.key) EXPECT_EQ(HeldValue(s, other.key), 0) << other.key;
      }
    }
    // WHEN an unknown value is given THEN the error has the value's file:line:col, the
    // field, the value and the choices
    std::string text = ScenarioText(kFullHoverFile);
    Place place;
    ASSERT_TRUE(EditOnce(&text, "thrust_min_N = 0.0\n", "thrust_min_N = 0.0\n" + std::string(k.key) + " = \"both\"\n",
                         &place, "\"both\""));
    const std::string msg = LoadError(text, "bad_full_key.toml");
    const std::string where = "bad_full_key.toml:" + std::to_string(place.line) + ":" + std::to_string(place.column) + ": ";
    EXPECT_TRUE(Contains(msg, where + "controller." + k.key + " = \"both\": expected one of \"" + k.values[0] +
                                  "\", \"" + k.values[1] + "\""));
  }
}

TEST(ScenarioTest, ObserverFeedAndFrontPairApplyToTheFullVehicleOnly) {
  for (const std::string* file : {&kCase1, &kCase2}) {
    const Scenario base = LoadScenario(*file);
    ASSERT_FALSE(base.full_vehicle) << *file;
    for (const FullOnlyKey& k : FullOnlyKeys()) {
      SCOPED_TRACE(*file + ": " + k.key);
      // GIVEN the cascade (Case 1) or the position-only plant (Case 2) with the key set in
      // its file, to its default value too
      for (const std::string& value : k.values) {
        std::string text = ScenarioText(*file);
        Place place;
        ASSERT_TRUE(EditOnce(&text, "thrust_min_N = 0.0\n",
                             "thrust_min_N = 0.0\n" + std::string(k.key) + " = \"" + value + "\"\n", &place,
                             "\"" + value + "\""));
        // WHEN loaded THEN the error is at the value, names the field and says why
        const std::string msg = LoadError(text, "not_full.toml");
        const std::string where = "not_full.toml:" + std::to_string(place.line) + ":" + std::to_string(place.column) + ": ";
        EXPECT_TRUE(Contains(msg, where + "controller." + k.key + " = ")) << value;
        EXPECT_TRUE(Contains(msg, "applies to plant = \"full\" only")) << value;
      }
      // AND a scenario built in C++ with the non-default value is refused by ValidateOrThrow,
      // the message naming the field, without a position
      Scenario s = base;
      if (std::string(k.key) == "observer_force") s.observer_feed.force = ObserverForce::kRotorForce;
      if (std::string(k.key) == "observer_actuators") s.observer_feed.actuators = ObserverActuators::kMeasured;
      if (std::string(k.key) == "front_pair") s.front_pair = controller::FrontPairRule::kEqualTilts;
      if (std::string(k.key) == "airmode") s.airmode = controller::Airmode::kRollPitch;
      ConfigErrorInfo i;
      ASSERT_TRUE(ThrowsConfigError([&] { ValidateOrThrow(s); }, &i));
      EXPECT_EQ(i.field, "controller." + std::string(k.key));
      EXPECT_TRUE(Contains(i.expected, "to plant = \"full\" only"));
      EXPECT_EQ(i.position, "");
    }
    // AND the defaults built in C++ pass
    EXPECT_NO_THROW(ValidateOrThrow(base)) << *file;
  }
}

TEST(ScenarioValidateTest, EveryShippedScenarioIsValid) {
  // GIVEN every scenario file the project ships WHEN loaded and validated again in C++ THEN
  // no error (LoadScenario validated them once; the C++ call must agree)
  for (const char* f : {"paper_case1", "paper_case2", "paper_case2_variance", "paper_case1_full",
                        "paper_case1_full_hover", "hover_certify", "transition", "back_transition"}) {
    SCOPED_TRACE(f);
    const Scenario s = LoadScenario(kSourceDir + "/scenarios/" + f + ".toml");
    EXPECT_NO_THROW(ValidateOrThrow(s));
  }
}

TEST(ScenarioValidateTest, ACrossFieldErrorInAScenarioBuiltInCxxIsRejected) {
  // GIVEN Case 1 changed in C++ as a Monte-Carlo dispersion would: the initial altitude
  // moved outside the altitude barrier (|e1(0)| = 0.6 m >= kb = 0.5 m)
  Scenario s = LoadScenario(kCase1);
  s.initial[0] = s.reference.altitude_m - 0.6;
  // WHEN validated THEN the error names the field, the value and the condition, without a
  // file position (the scenario did not come from a file)
  ConfigErrorInfo i;
  ASSERT_TRUE(ThrowsConfigError([&] { ValidateOrThrow(s); }, &i));
  EXPECT_EQ(i.field, "initial.h_m");
  EXPECT_EQ(i.value, "9.4 m");  // a condition in words carries its unit in the value
  EXPECT_TRUE(Contains(i.expected, "|e1(0)| < kb = 0.5 m")) << i.expected;
  EXPECT_EQ(i.position, "");
  // AND the simulator refuses to fly it (ClosedLoop validates what it is given)
  EXPECT_THROW(Simulate(s, RunOptions{}), ConfigError);
}

TEST(ScenarioValidateTest, DefaultGainsMustNameASetInCxxToo) {
  // GIVEN Case 1 with default_gains set in C++ to a set it does not have
  Scenario s = LoadScenario(kCase1);
  s.default_gains = "NOPE";
  // WHEN validated THEN the error names scenario.default_gains and lists the sets
  ConfigErrorInfo i;
  ASSERT_TRUE(ThrowsConfigError([&] { ValidateOrThrow(s); }, &i));
  EXPECT_EQ(i.field, "scenario.default_gains");
  EXPECT_EQ(i.value, "\"NOPE\"");
  EXPECT_EQ(i.expected, "one of the [gains.NAME] tables: IAOBS_PAPER, BS, IAOBS");
}

TEST(ScenarioValidateTest, EachPartRejectsABadValueWithFieldValueRangeAndUnit) {
  // GIVEN one bad field in each config struct of a scenario WHEN it is validated THEN the
  // error's info has the dotted field, the value, the accepted range and the unit
  struct Case {
    const char* field;
    double value;
    Range range;
    const char* unit;
    std::function<void(Scenario*)> edit;
  };
  const double half_pi = kPi / 2;
  const std::vector<Case> cases = {
      {"scenario.duration_s", -1.0, Range::LeftOpen(0, 3600), "s", [](Scenario* s) { s->duration_s = -1.0; }},
      {"integration.rtol", 2.0, Range::Open(0, 1), "", [](Scenario* s) { s->integration.rtol = 2.0; }},
      {"vehicle.mass_kg", 0.0, Range::Positive(), "kg", [](Scenario* s) { s->vehicle.mass_kg = 0.0; }},
      {"vehicle.tilt_min_rad", 0.2, Range::Closed(-half_pi, 0), "rad",
       [](Scenario* s) { s->vehicle.tilt_min_rad = 0.2; }},
      {"tilt.end_rad", 2.0, Range::Closed(0, half_pi), "rad", [](Scenario* s) { s->tilt.end_rad = 2.0; }},
      {"reference.period_s", 0.0, Range::Positive(), "s", [](Scenario* s) { s->reference.period_s = 0.0; }},
      {"barrier.roll_rad", 2.0, Range::Open(0, half_pi), "rad", [](Scenario* s) { s->kb[model::kRoll] = 2.0; }},
      {"gains.BS.pitch.l", -1.0, Range::Positive(), "1/s",
       [](Scenario* s) { s->gain_sets[1].channel[model::kPitch].l = -1.0; }},
      {"noise.position_std_m", -0.1, Range::NonNegative(), "m", [](Scenario* s) { s->noise.position_std_m = -0.1; }},
      {"disturbance.roll[0].w_rad_s", -1.0, Range::Closed(0, 1e4), "rad/s",
       [](Scenario* s) { s->disturbance.terms[model::kRoll].push_back({0.1, 0.0, -1.0}); }},
      {"controller.command_filter_zeta", 0.0, Range::Positive(), "",
       [](Scenario* s) { s->controller.command_filter_zeta = 0.0; }},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.field);
    Scenario s = LoadScenario(kCase1);
    c.edit(&s);
    ConfigErrorInfo i;
    ASSERT_TRUE(ThrowsConfigError([&] { ValidateOrThrow(s); }, &i));
    EXPECT_EQ(i.field, c.field);
    ASSERT_TRUE(i.number.has_value());
    EXPECT_EQ(*i.number, c.value);
    ASSERT_TRUE(i.range.has_value());
    EXPECT_EQ(i.range->lo, c.range.lo);
    EXPECT_EQ(i.range->hi, c.range.hi);
    EXPECT_EQ(i.range->lo_open, c.range.lo_open);
    EXPECT_EQ(i.range->hi_open, c.range.hi_open);
    EXPECT_EQ(i.unit, c.unit);
  }
}

TEST(ScenarioValidateTest, TransitionLimitsAgainstTheVehicleAreTheScenariosChecks) {
  // GIVEN the transition scenario with a tilt rate above the servo's limit, set in C++
  Scenario s = LoadScenario(kSourceDir + "/scenarios/transition.toml");
  ASSERT_TRUE(s.transition.has_value());
  s.transition->config.tilt_rate_rad_s = s.vehicle.tilt_rate_limit_rad_s + 1.0;
  // WHEN validated THEN the bound is the vehicle's field, named
  try {
    ValidateOrThrow(s);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "transition.tilt_rate_rad_s = 11.5 rad/s: expected a value in (0, 10.5] rad/s "
              "(bound: vehicle.tilt_rate_limit_rad_s)");
  }
  // AND the alpha_min range is the negative one in C++ as in a file (it used to be
  // (-pi/2, 0) in the reader and (-pi/2, pi/2) in the manager's check)
  Scenario a = LoadScenario(kSourceDir + "/scenarios/transition.toml");
  a.transition->config.alpha_min_rad = 0.05;
  ConfigErrorInfo i;
  ASSERT_TRUE(ThrowsConfigError([&] { ValidateOrThrow(a); }, &i));
  EXPECT_EQ(i.field, "transition.alpha_min_rad");
  EXPECT_EQ(i.expected, "a value in (-pi/2, 0) rad");
}

TEST(ScenarioValidateTest, BackTransitionFieldsAreCheckedAndNamed) {
  const std::string file = kSourceDir + "/scenarios/back_transition.toml";
  const std::string text = ScenarioText(file);
  // GIVEN the back-transition scenario with one field edited WHEN loaded THEN a located
  // error names the field, its value and what was expected
  struct Bad {
    std::string from, to, field, expected;
  };
  const Bad bad[] = {
      // not after the front transition's start (bound: start_s)
      {"back_start_s = 12.0", "back_start_s = 0.5", "reference.back_start_s", "a value > 1 s"},
      // not inside the flight
      {"back_start_s = 12.0", "back_start_s = 32.0", "reference.back_start_s", "a value in (1, 32) s"},
      // not at a sample instant
      {"back_start_s = 12.0", "back_start_s = 12.005", "reference.back_start_s",
       "a multiple of integration.sample_period_s = 0.01 s"},
      // a tilt-back faster than the servo's 10.5 rad/s (90 deg in 0.1 s: 15.7 rad/s)
      {"back_tilt_duration_s = 1.0", "back_tilt_duration_s = 0.1", "transition.back_tilt_duration_s",
       "a value in [0.14959965"},
      // PX4's VT_B_DEC_MSS range
      {"back_deceleration_m_s2 = 2.0", "back_deceleration_m_s2 = 0.2", "transition.back_deceleration_m_s2",
       "a value in [0.5, 10] m/s^2"},
      // the ramp within the back-transition's duration (PX4 keeps VT_B_TRANS_RAMP <= VT_B_TRANS_DUR)
      {"back_ramp_s = 3.0", "back_ramp_s = 11.0", "transition.back_ramp_s", "a value in (0, 10] s"},
      // the hand-back airspeed at most the blend airspeed
      {"back_handback_airspeed_m_s = 5.0", "back_handback_airspeed_m_s = 12.0",
       "transition.back_handback_airspeed_m_s", "a value in (0, 10] m/s"},
      // forward-Euler stability of the sampled hold
      {"hold_gain_1_s = 20.0", "hold_gain_1_s = 150.0", "transition.hold_gain_1_s", "a value in (0, 100) 1/s"},
      {"max_back_transition_s = 12.0", "max_back_transition_s = 0.0", "transition.max_back_transition_s",
       "a value > 0 s"},
  };
  for (const Bad& c : bad) {
    SCOPED_TRACE(c.to);
    std::string t = text;
    Place where;
    ASSERT_TRUE(EditOnce(&t, c.from, c.to, &where, c.to.substr(c.to.find("= ") + 2)));  // at the value
    ConfigErrorInfo i;
    ASSERT_TRUE(ThrowsConfigError([&] { LoadScenarioFromString(t, "back.toml"); }, &i));
    EXPECT_EQ(i.field, c.field);
    EXPECT_TRUE(Contains(i.expected, c.expected)) << i.expected;
    EXPECT_EQ(i.position, "back.toml:" + std::to_string(where.line) + ":" + std::to_string(where.column));
  }
  // AND a back-transition time on a reference that is not a transition is an error, not
  // ignored: in a file (an unknown field) and in C++ (no value: it does not apply)
  std::string hover = ScenarioText(kSourceDir + "/scenarios/paper_case1_full_hover.toml");
  const auto at = hover.find("[reference]");
  ASSERT_NE(at, std::string::npos);
  hover.insert(hover.find('\n', at) + 1, "back_start_s = 5.0\n");
  try {
    LoadScenarioFromString(hover, "hover.toml");
    ADD_FAILURE() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(Contains(e.what(), "unknown field reference.back_start_s"));
  }
  ConfigErrorInfo i;
  Scenario c = LoadScenario(kCase1);
  c.reference.back_start_s = 5.0;
  ASSERT_TRUE(ThrowsConfigError([&] { ValidateOrThrow(c); }, &i));
  EXPECT_EQ(i.field, "reference.back_start_s");
  EXPECT_TRUE(Contains(i.expected, "it applies to type = \"transition\" only")) << i.expected;
}

TEST(ScenarioValidateTest, ACrossFieldErrorFromAFileIsLocatedAtTheFieldItNames) {
  // GIVEN Case 1 with a sample period that does not divide the duration
  std::string text = ScenarioText(kCase1);
  Place place;
  ASSERT_TRUE(EditOnce(&text, "sample_period_s = 0.01", "sample_period_s = 0.007", &place, "0.007"));
  // WHEN loaded THEN the error is at scenario.duration_s's value (the field it names), with
  // the condition in words
  const std::string msg = LoadError(text, "bad_period.toml");
  std::string text0 = ScenarioText(kCase1);
  Place duration;
  ASSERT_TRUE(EditOnce(&text0, "duration_s = 12.0", "duration_s = 12.0", &duration, "12.0"));
  EXPECT_TRUE(Contains(msg, "bad_period.toml:" + std::to_string(duration.line) + ":" +
                                std::to_string(duration.column) +
                                ": scenario.duration_s = 12 s: expected a multiple of "
                                "integration.sample_period_s = 0.007 s")) << msg;
}

}  // namespace
}  // namespace tricert::sim

// ---------------------------------------------------------------------------------------
// Hostile input (issue 9): names are data, fields that do not apply are errors, gain tables
// are complete, work is bounded before a flight starts.

namespace tricert::sim {
namespace {

/// The shipped file's text with `from` replaced (the test fails if it is not there).
std::string Edit(const std::string& file, const std::string& from, const std::string& to) {
  std::string text = ScenarioText(file);
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// The ConfigError message of loading `text` ("" if it loads).
std::string LoadError(const std::string& text) {
  try {
    LoadScenarioFromString(text, "hostile.toml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(HostileScenarioTest, NamesThatWouldBePathsAreRefusedWithTheirPosition) {
  for (const char* bad : {"/tmp/elsewhere", "../escape", "..", ".", "", "a/b"}) {
    SCOPED_TRACE(bad);
    const std::string m = LoadError(Edit(kCase1, "name = \"paper_case1\"", std::string("name = \"") + bad + "\""));
    EXPECT_NE(m.find("scenario.name"), std::string::npos) << m;
    EXPECT_NE(m.find("hostile.toml:"), std::string::npos) << m;
    EXPECT_NE(m.find("names an output folder"), std::string::npos) << m;
  }
  const std::string g = LoadError(Edit(kCase1, "[gains.BS]", "[gains.\"../../x\"]"));
  EXPECT_NE(g.find("../../x"), std::string::npos) << g;
  EXPECT_NE(g.find("names an output folder"), std::string::npos) << g;
}

TEST(HostileScenarioTest, FieldsThatDoNotApplyToThePlantAreErrors) {
  struct Case {
    const std::string* file;
    const char* from;
    const char* to;
    const char* says;
  };
  const std::vector<Case> cases = {
      {&kCase1, "[barrier]", "[wind]\nnorth_m_s = 3.0\n\n[barrier]", "wind.north_m_s"},
      {&kCase2, "[barrier]", "[wind]\nnorth_m_s = 3.0\n\n[barrier]", "wind.north_m_s"},
      {&kCase2, "[noise]", "[noise]\nattitude_std_rad = 0.01", "noise.attitude_std_rad"},
      {&kCase2, "[disturbance]", "[disturbance]\nroll = [ { sin = 0.1, w_rad_s = 1.0 } ]", "disturbance.roll"},
      {&kCase2, "y_m = 1.0\n", "y_m = 1.0\nroll_rad = 0.35\n", "barrier.roll_rad does not apply"},
      {&kCase2, "[gains.BS]\n", "[gains.BS]\nattitude = { c_a = 10.0, c_b = 5.0, l = 1.0, tau_s = 0.5 }\n",
       "gains.BS.attitude does not apply"},
      {&kCase2, "[initial]", "[plant_options]\naerodynamics = false\n\n[initial]", "plant_options"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.says);
    const std::string m = LoadError(Edit(*c.file, c.from, c.to));
    EXPECT_NE(m.find(c.says), std::string::npos) << m;
    EXPECT_NE(m.find("hostile.toml:"), std::string::npos) << m;
  }
  // AND ux_std, an input of the position-only plant, is refused on the cascade
  Scenario s = LoadScenario(kCase1);
  s.noise.ux_std = 0.1;
  try {
    ValidateOrThrow(s);
    ADD_FAILURE() << "ux_std accepted on the cascade";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.info().field, "noise.ux_std");
  }
}

TEST(HostileScenarioTest, TheCgOffsetIsRangeCheckedAndFullVehicleOnly) {
  const std::string hover = kSourceDir + "/scenarios/paper_case1_full_hover.toml";
  // GIVEN a CG offset within +-0.1 m on the full vehicle: it loads, in body FRD metres
  const Scenario s = LoadScenarioFromString(Edit(hover, "[tilt]", "[vehicle]\ncg_offset_m = { x = 0.03, z = -0.01 }\n\n[tilt]"),
                                            "cg.toml");
  EXPECT_EQ(s.vehicle.cg_offset_m, (std::array<double, 3>{0.03, 0.0, -0.01}));
  // AND beyond it, or on another plant, it is refused naming the field, value and range
  std::string m = LoadError(Edit(hover, "[tilt]", "[vehicle]\ncg_offset_m = { y = 0.2 }\n\n[tilt]"));
  EXPECT_NE(m.find("hostile.toml:"), std::string::npos) << m;
  EXPECT_NE(m.find("vehicle.cg_offset_m.y = 0.2 m: expected a value in [-0.1, 0.1] m"), std::string::npos) << m;
  m = LoadError(Edit(kCase1, "[barrier]", "[vehicle]\ncg_offset_m = { x = 0.02 }\n\n[barrier]"));
  EXPECT_NE(m.find("vehicle.cg_offset_m.x = 0.02: expected no value"), std::string::npos) << m;
  EXPECT_NE(m.find("hostile.toml:"), std::string::npos) << m;
}

TEST(HostileScenarioTest, RotorActuatorAndAeroCoefficientsAreReadCheckedAndFullVehicleOnly) {
  const std::string hover = kSourceDir + "/scenarios/paper_case1_full_hover.toml";
  // GIVEN kf, km, the lags and two aerodynamic coefficients on the full vehicle: they load
  const Scenario s = LoadScenarioFromString(
      Edit(hover, "[tilt]",
           "[vehicle]\nthrust_coeff_N_s2 = 8.2e-5\ntorque_coeff_Nm_s2 = 1.7e-6\nservo_time_constant_s = 0.04\n"
           "rotor_time_constant_s = 0.02\n\n[vehicle.aero]\ncl_alpha = 3.6\ncn_r = -0.3\n\n[tilt]"),
      "coeffs.toml");
  EXPECT_EQ(s.vehicle.thrust_coeff_N_s2, 8.2e-5);
  EXPECT_EQ(s.vehicle.torque_coeff_Nm_s2, 1.7e-6);
  EXPECT_EQ(s.vehicle.servo_time_constant_s, 0.04);
  EXPECT_EQ(s.vehicle.rotor_time_constant_s, 0.02);
  EXPECT_EQ(s.vehicle.aero.cl_alpha, 3.6);
  EXPECT_EQ(s.vehicle.aero.cn_r, -0.3);
  // AND a destabilising sign, an unknown coefficient, or a full-vehicle-only field on the
  // cascade plant is refused naming the field, the value and what was expected
  std::string m = LoadError(Edit(hover, "[tilt]", "[vehicle.aero]\ncm_alpha = 0.2\n\n[tilt]"));
  EXPECT_NE(m.find("vehicle.aero.cm_alpha = 0.2: expected a value in [-100, 0)"), std::string::npos) << m;
  m = LoadError(Edit(hover, "[tilt]", "[vehicle.aero]\ncl_beta = 0.2\n\n[tilt]"));
  EXPECT_NE(m.find("unknown field vehicle.aero.cl_beta"), std::string::npos) << m;
  m = LoadError(Edit(kCase1, "[barrier]", "[vehicle.aero]\ncl_alpha = 3.6\n\n[barrier]"));
  EXPECT_NE(m.find("vehicle.aero.cl_alpha = 3.6: expected no value"), std::string::npos) << m;
  m = LoadError(Edit(kCase1, "[barrier]", "[vehicle]\nservo_time_constant_s = 0.05\n\n[barrier]"));
  EXPECT_NE(m.find("vehicle.servo_time_constant_s = 0.05 s: expected no value"), std::string::npos) << m;
  m = LoadError(Edit(hover, "[tilt]", "[vehicle]\nthrust_coeff_N_s2 = -1e-5\n\n[tilt]"));
  EXPECT_NE(m.find("vehicle.thrust_coeff_N_s2 = -1e-05"), std::string::npos) << m;
}

TEST(HostileScenarioTest, AMisspeltKeyIsUnknownNotAMissingOne) {
  const std::string m = LoadError(Edit(kCase1, "altitude_m = 0.5", "altitude_deg = 0.5"));
  EXPECT_NE(m.find("unknown field barrier.altitude_deg"), std::string::npos) << m;
}

TEST(HostileScenarioTest, AGainTableMustGiveEveryGain) {
  const std::string m = LoadError(
      Edit(kCase1, "position = { c_a = 1.0, c_b = 2.0, l = 1.0, tau_s = 0.5 }", "position = { c_a = 1.0 }"));
  EXPECT_NE(m.find("gains.BS.position.c_b"), std::string::npos) << m;
  EXPECT_NE(m.find("missing"), std::string::npos) << m;
}

TEST(HostileScenarioTest, WindBeyondTheAerodynamicModelIsRefusedBeforeFlying) {
  const std::string m = LoadError(Edit(kSourceDir + "/scenarios/paper_case1_full_hover.toml", "[barrier]",
                                       "[wind]\nnorth_m_s = 400.0\n\n[barrier]"));
  EXPECT_NE(m.find("wind.north_m_s = 400 m/s: expected a value in [-50, 50] m/s"), std::string::npos) << m;
}

TEST(HostileScenarioTest, AHugeBarrierOrManyDisturbanceTermsAreRefused) {
  Scenario s = LoadScenario(kCase1);
  s.kb[model::kX] = 1e160;
  EXPECT_THROW(ValidateOrThrow(s), ConfigError);
  s = LoadScenario(kCase1);
  s.disturbance.terms[model::kAltitude].resize(1001, SinusoidTerm{0.1, 0.0, 1.0});
  EXPECT_THROW(ValidateOrThrow(s), ConfigError);
}

TEST(HostileScenarioTest, ARecordThatWouldNotFitIsRefusedBeforeTheFlight) {
  // GIVEN Case 1 at a 1 us sample period (12 million samples) and at 1 ns
  for (double dt : {1e-6, 1e-9}) {
    Scenario s = LoadScenario(kCase1);
    s.integration.sample_period_s = dt;
    // WHEN flown with recording THEN a ConfigError names the fields and the limit, at once
    RunOptions o;
    o.max_memory_bytes = std::size_t{1} << 30;
    try {
      (void)Simulate(s, o);
      ADD_FAILURE() << "flew at dt = " << dt;
    } catch (const ConfigError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("integration.sample_period_s"), std::string::npos) << m;
      EXPECT_NE(m.find("--max-memory"), std::string::npos) << m;
    }
  }
  // AND the estimate itself is the sample count times a sample
  const Scenario s = LoadScenario(kCase1);
  EXPECT_EQ(EstimateWork(s).samples, 1201);
  EXPECT_EQ(EstimateWork(s).record_bytes, 1201 * sizeof(Sample));
}

TEST(HostileScenarioTest, AFlightPastItsWallClockLimitStopsAndSaysWhy) {
  // GIVEN the full-vehicle circle in continuous mode (Adams as "auto" chooses, about 50 ms;
  // BDF 0.2 s; ERK 0.1 s) with a 1 ms limit
  Scenario s = LoadScenario(kSourceDir + "/scenarios/paper_case1_full_hover.toml");
  s.integration.max_wall_s = 1e-3;
  for (const char* method : {"auto", "adams", "bdf", "dormand_prince"}) {
    s.integration.continuous_method = method;
    RunOptions o;
    o.mode = Mode::kContinuous;
    const SimulationResult r = Simulate(s, o);
    // THEN the integration stops, and its message names the limit (CVODE Adams too, whose
    // fixed-point solver would step around a single failed evaluation)
    EXPECT_FALSE(r.integration_ok) << method;
    EXPECT_LT(r.t_end, s.duration_s) << method;
    EXPECT_NE(r.integration_message.find("integration.max_wall_s"), std::string::npos) << method << ": "
                                                                                        << r.integration_message;
  }
}

}  // namespace
}  // namespace tricert::sim
