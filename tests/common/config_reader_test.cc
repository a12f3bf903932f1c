// Tests of common/config_reader.h: every error names file:line:col, the dotted field, the
// value found and what was expected (doc 00); unknown keys are errors.

#include "common/config_reader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "common/errors.h"
#include "tests/common/compare.h"

namespace tricert {
namespace {

using ::testing::HasSubstr;
using ::tricert::testing::CompareNear;
using ::tricert::testing::Tolerance;

/// Runs `f`, expects a ConfigError and returns its message ("" and a failure otherwise).
template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected ConfigError, got another exception: " << e.what();
    return "";
  }
  ADD_FAILURE() << "expected ConfigError, nothing was thrown";
  return "";
}

TEST(RangeTest, PrintsOpenAndClosedEndsAndNoInfiniteBound) {
  // GIVEN the named ranges WHEN printed THEN brackets follow openness, and a side without a
  // bound is not printed as a number (common/validate.h DescribeRange)
  EXPECT_EQ(DescribeRange(Range::Positive()), "> 0");
  EXPECT_EQ(DescribeRange(Range::NonNegative()), ">= 0");
  EXPECT_EQ(DescribeRange(Range::Closed(-1, 2.5)), "[-1, 2.5]");
  EXPECT_EQ(DescribeRange(Range::LeftOpen(0, 1)), "(0, 1]");
  EXPECT_EQ(DescribeRange(Range::Any()), "finite");
}

TEST(RangeTest, ContainsRespectsEndsAndRejectsNonFinite) {
  // GIVEN (0, 1] WHEN probed at and around its ends THEN only the closed end is inside
  const Range r = Range::LeftOpen(0, 1);
  EXPECT_FALSE(r.Contains(0.0));
  EXPECT_TRUE(r.Contains(1e-300));
  EXPECT_TRUE(r.Contains(1.0));
  EXPECT_FALSE(r.Contains(std::nextafter(1.0, 2.0)));
  // AND NaN and inf are never inside, even of Any()
  EXPECT_FALSE(Range::Any().Contains(std::nan("")));
  EXPECT_FALSE(Range::Any().Contains(INFINITY));
}

TEST(FormatNumberTest, IsShortestRoundTrip) {
  // GIVEN doubles without a short decimal form WHEN formatted THEN the shortest form that
  // reads back to the same double (not printf's %g 6 digits, not 17 digits)
  EXPECT_EQ(FormatNumber(0.1), "0.1");
  EXPECT_EQ(FormatNumber(-0.5), "-0.5");
  EXPECT_EQ(FormatNumber(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(FormatNumber(std::nan("")), "nan");
}

TEST(ConfigReaderTest, SyntaxErrorNamesFileLineAndColumn) {
  // GIVEN TOML text with a syntax error on line 3
  const std::string text = "a = 1\n[b]\nc = = 2\n";
  // WHEN it is parsed
  const std::string msg = ErrorOf([&] { ConfigReader::ParseString(text, "case.toml"); });
  // THEN the message starts with name:line:col of the error and says what it is
  EXPECT_THAT(msg, ::testing::StartsWith("case.toml:3:"));
  EXPECT_THAT(msg, HasSubstr("TOML syntax error"));
  // AND the column is a number (name:line:col: ...)
  const auto col_begin = std::string("case.toml:3:").size();
  ASSERT_GT(msg.size(), col_begin);
  EXPECT_TRUE(std::isdigit(static_cast<unsigned char>(msg[col_begin]))) << msg;
}

TEST(ConfigReaderTest, NumberReadsIntegersAndFloats) {
  // GIVEN an integer and a float field
  auto r = ConfigReader::ParseString("n = 3\nx = 0.25\n", "case.toml");
  // WHEN read as numbers THEN both convert exactly, and a missing field gives the fallback
  EXPECT_EQ(r.Number("n", Range::Positive()), 3.0);
  EXPECT_EQ(r.Number("x", Range::Positive()), 0.25);
  EXPECT_EQ(r.Number("absent", 7.5, Range::Positive()), 7.5);
  EXPECT_NO_THROW(r.Finish());
}

TEST(ConfigReaderTest, WrongTypeNamesFieldValueAndGotType) {
  // GIVEN a string where a number is expected, in a nested table
  auto r = ConfigReader::ParseString("[gains]\ntau_s = \"fast\"\n", "case.toml");
  auto gains = r.Table("gains");
  // WHEN the number is read
  const std::string msg = ErrorOf([&] { gains.Number("tau_s", Range::Positive()); });
  // THEN the message has the value's location, the dotted field, the value, the expected
  // range and the type found
  EXPECT_EQ(msg, "case.toml:2:9: gains.tau_s = \"fast\": expected a number > 0, got string");
}

TEST(ConfigReaderTest, OtherWrongTypesSayWhatWasFound) {
  // GIVEN fields of the wrong TOML type
  auto r = ConfigReader::ParseString("b = 1\ni = 1.5\ns = true\nt = 2\n", "case.toml");
  // WHEN read as bool, integer, string and table THEN each message names the type found
  EXPECT_THAT(ErrorOf([&] { r.Bool("b", false); }), HasSubstr("b = 1: expected true or false, got integer"));
  EXPECT_THAT(ErrorOf([&] { r.Integer("i", 0, 0, 10); }),
              HasSubstr("i = 1.5: expected an integer in [0, 10], got number"));
  EXPECT_THAT(ErrorOf([&] { r.String("s"); }), HasSubstr("s = true: expected a string, got boolean"));
  EXPECT_THAT(ErrorOf([&] { r.Table("t"); }), HasSubstr("t = 2: expected a table, got integer"));
}

TEST(ConfigReaderTest, OutOfRangeNamesFieldValueAndRange) {
  // GIVEN a negative time constant and an integer above its maximum
  auto r = ConfigReader::ParseString("[gains.BS.attitude]\ntau_s = -0.5\nn = 11\n", "x.toml");
  auto att = r.Table("gains").Table("BS").Table("attitude");
  // WHEN read with their ranges THEN the message has location, dotted path, value, range
  EXPECT_EQ(ErrorOf([&] { att.Number("tau_s", Range::Positive()); }),
            "x.toml:2:9: gains.BS.attitude.tau_s = -0.5: expected a number > 0");
  EXPECT_EQ(ErrorOf([&] { att.Integer("n", 1, 0, 10); }),
            "x.toml:3:5: gains.BS.attitude.n = 11: expected an integer in [0, 10]");
  // AND a value on the edge of a closed range is accepted
  EXPECT_EQ(att.Integer("n", 1, 0, 11), 11);
}

TEST(ConfigReaderTest, MissingRequiredFieldOrTableIsNamed) {
  // GIVEN a table without the required field and without the required sub-table
  auto r = ConfigReader::ParseString("[gains]\nc_a = 1\n", "case.toml");
  auto gains = r.Table("gains");
  // WHEN they are read THEN the message names the dotted path and what was expected
  EXPECT_THAT(ErrorOf([&] { gains.Number("tau_s", Range::Positive()); }),
              HasSubstr("missing field gains.tau_s: expected a number > 0"));
  EXPECT_THAT(ErrorOf([&] { gains.Table("roll"); }), HasSubstr("missing table [gains.roll]"));
  EXPECT_THAT(ErrorOf([&] { gains.String("name"); }), HasSubstr("missing field gains.name"));
}

TEST(ConfigReaderTest, FinishRejectsUnknownKeyWithItsLocation) {
  // GIVEN a misspelt gain on line 3 of a table whose other keys are read
  auto r = ConfigReader::ParseString("[gains]\nc_a = 1.0\ntua_s = 0.2\n", "case.toml");
  auto gains = r.Table("gains");
  EXPECT_EQ(gains.Number("c_a", Range::Positive()), 1.0);
  EXPECT_EQ(gains.Number("tau_s", 0.5, Range::Positive()), 0.5);  // the default is kept...
  // WHEN the table is finished
  const std::string msg = ErrorOf([&] { gains.Finish(); });
  // THEN ...but the misspelling is an error that names its file and line and dotted path
  EXPECT_THAT(msg, ::testing::StartsWith("case.toml:3:1: "));  // the key, not its value
  EXPECT_THAT(msg, HasSubstr("unknown field gains.tua_s"));
  EXPECT_THAT(msg, HasSubstr("[gains]"));
  // AND the root, whose only key was read, finishes cleanly
  EXPECT_NO_THROW(r.Finish());
}

TEST(ConfigReaderTest, FinishRejectsUnreadTopLevelTable) {
  // GIVEN a top-level table nobody reads
  auto r = ConfigReader::ParseString("a = 1\n[extra]\nb = 2\n", "case.toml");
  r.Number("a", Range::Any());
  // WHEN the root is finished THEN the unread table is named, at top level
  const std::string msg = ErrorOf([&] { r.Finish(); });
  EXPECT_THAT(msg, HasSubstr("unknown field extra"));
  EXPECT_THAT(msg, HasSubstr("top level"));
}

TEST(ConfigReaderTest, AngleInDegreesOrRadians) {
  // GIVEN one angle in degrees and one in radians
  auto r = ConfigReader::ParseString("roll_deg = 30\npitch_rad = 0.25\n", "case.toml");
  // WHEN read as angles THEN both come back in radians; the degree one within one
  // rounding of the product 30 * (pi/180) plus the rounding of pi/180 (2 eps relative)
  EXPECT_TRUE(CompareNear(r.Angle("roll", Range::Closed(0, 1)), std::numbers::pi / 6,
                          Tolerance<double>::Rel(2), 0.0));
  EXPECT_EQ(r.Angle("pitch", Range::Closed(0, 1)), 0.25);
  EXPECT_EQ(r.Angle("yaw", 0.125, Range::Closed(0, 1)), 0.125);  // fallback when absent
  // AND reading marked the keys: nothing is unknown
  EXPECT_NO_THROW(r.Finish());
}

TEST(ConfigReaderTest, AngleRangeIsCheckedAndPrintedInTheFileUnit) {
  // GIVEN a tilt of 120 deg against a range of [0, pi/2] rad
  auto r = ConfigReader::ParseString("tilt_deg = 120\nlimit_deg = 90\n", "case.toml");
  // WHEN read THEN the range is printed in degrees, the unit the file used
  EXPECT_EQ(ErrorOf([&] { r.Angle("tilt", Range::Closed(0, std::numbers::pi / 2)); }),
            "case.toml:1:12: tilt_deg = 120: expected a number in [0, 90]");
  // AND the closed end itself (90 deg) is accepted
  EXPECT_TRUE(CompareNear(r.Angle("limit", Range::Closed(0, std::numbers::pi / 2)),
                          std::numbers::pi / 2, Tolerance<double>::Rel(2), 0.0));
}

TEST(ConfigReaderTest, AngleGivenInBothUnitsIsAnError) {
  // GIVEN the same angle as _deg and _rad
  auto r = ConfigReader::ParseString("[att]\nlimit_deg = 20\nlimit_rad = 0.35\n", "case.toml");
  auto att = r.Table("att");
  // WHEN read THEN the message names both fields and where the first one is
  const std::string msg = ErrorOf([&] { att.Angle("limit", Range::Positive()); });
  EXPECT_THAT(msg, ::testing::StartsWith("case.toml:2:"));
  EXPECT_THAT(msg, HasSubstr("only one of att.limit_deg and att.limit_rad, got both"));
}

TEST(ConfigReaderTest, MissingRequiredAngleNamesBothSpellings) {
  // GIVEN no angle WHEN a required one is read THEN both spellings and the range appear
  auto r = ConfigReader::ParseString("a = 1\n", "case.toml");
  const std::string msg = ErrorOf([&] { r.Angle("tilt", Range::Closed(0, 1)); });
  EXPECT_THAT(msg, HasSubstr("missing field tilt_deg (or tilt_rad)"));
  EXPECT_THAT(msg, HasSubstr("[0, 1] rad"));
}

TEST(ConfigReaderTest, ChoiceListsTheChoices) {
  // GIVEN an integrator name that is not one of the choices
  auto r = ConfigReader::ParseString("integrator = \"rk5\"\n", "case.toml");
  const std::vector<std::string> choices{"cvode", "arkode", "rk4"};
  // WHEN read as a choice THEN the message quotes the value and every choice
  EXPECT_EQ(ErrorOf([&] { r.Choice("integrator", "cvode", choices); }),
            "case.toml:1:14: integrator = \"rk5\": expected one of \"cvode\", \"arkode\", \"rk4\"");
  // AND a valid value or the fallback passes
  auto ok = ConfigReader::ParseString("integrator = \"rk4\"\n", "case.toml");
  EXPECT_EQ(ok.Choice("integrator", "cvode", choices), "rk4");
  EXPECT_EQ(ok.Choice("absent", "arkode", choices), "arkode");
}

TEST(ConfigReaderTest, TableArrayKeepsFileOrderWithIndexedPaths) {
  // GIVEN an array of three tables, the last with a wrongly typed field
  const std::string text = "[[run]]\nseed = 1\n[[run]]\nseed = 2\n[[run]]\nseed = \"x\"\n";
  auto r = ConfigReader::ParseString(text, "case.toml");
  // WHEN read THEN the entries come in file order and messages carry the index
  auto runs = r.TableArray("run");
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[0].Integer("seed", 0, 0, 10), 1);
  EXPECT_EQ(runs[1].Integer("seed", 0, 0, 10), 2);
  EXPECT_EQ(runs[2].Path("seed"), "run[2].seed");
  EXPECT_THAT(ErrorOf([&] { runs[2].Integer("seed", 0, 0, 10); }),
              HasSubstr("case.toml:6:8: run[2].seed = \"x\": expected an integer in [0, 10], got string"));
  EXPECT_TRUE(r.TableArray("absent").empty());
  // AND a scalar where an array of tables is expected is named
  auto bad = ConfigReader::ParseString("run = 3\n", "case.toml");
  EXPECT_THAT(ErrorOf([&] { bad.TableArray("run"); }),
              HasSubstr("run = 3: expected an array of tables, got integer"));
}

TEST(ConfigReaderTest, NumberAndStringArraysNameTheElementThatIsNotOne) {
  // GIVEN arrays of numbers (integers and floats) and of strings, and bad ones
  auto r = ConfigReader::ParseString("box = [1, 2.5]\nfiles = [\"a.toml\", \"b.toml\"]\nbad = [1, \"x\"]\n"
                                     "badfiles = [\"a\", 3]\nscalar = 3\n",
                                     "case.toml");
  // WHEN read THEN the values come in order, absent ones are nullopt or empty
  EXPECT_EQ(r.Numbers("box"), (std::vector<double>{1.0, 2.5}));
  EXPECT_EQ(r.Strings("files"), (std::vector<std::string>{"a.toml", "b.toml"}));
  EXPECT_FALSE(r.Numbers("absent").has_value());
  EXPECT_TRUE(r.Strings("absent2").empty());
  // AND an element of the wrong type is named with its index and position
  EXPECT_THAT(ErrorOf([&] { (void)r.Numbers("bad"); }), HasSubstr("case.toml:3:11: bad[1] = \"x\": expected a number, got string"));
  EXPECT_THAT(ErrorOf([&] { (void)r.Strings("badfiles"); }), HasSubstr("case.toml:4:18: badfiles[1] = 3: expected a string, got integer"));
  EXPECT_THAT(ErrorOf([&] { (void)r.Numbers("scalar"); }), HasSubstr("scalar = 3: expected an array of numbers, got integer"));
}

TEST(ConfigReaderTest, KeysKeepFileOrder) {
  // GIVEN a table of named entries not in alphabetical order
  auto r = ConfigReader::ParseString("[gains.IAOBS]\n[gains.BS]\n[gains.PID]\n", "case.toml");
  // WHEN its keys are listed THEN they come in file order (config_reader.h: "in file order")
  EXPECT_EQ(r.Table("gains").Keys(), (std::vector<std::string>{"IAOBS", "BS", "PID"}));
}

TEST(ConfigReaderTest, ParseFileOfMissingFileIsConfigError) {
  // GIVEN a path that does not exist WHEN parsed THEN a ConfigError names it
  const std::filesystem::path p = std::filesystem::path(::testing::TempDir()) / "no_such.toml";
  EXPECT_THAT(ErrorOf([&] { ConfigReader::ParseFile(p); }), HasSubstr("no_such.toml: cannot read"));
}

TEST(ConfigReaderTest, KeysAreInFileOrderForHeadersInlineTablesAndDottedKeys) {
  // GIVEN named entries in an order that is not alphabetical, written three ways
  auto r = ConfigReader::ParseString(
      "[sets.zulu]\nx = 1\n[sets.alpha]\nx = 2\n[sets.mike]\nx = 3\n"
      "[inline]\nb = { x = 1 }\na = { x = 2 }\n"
      "[dotted]\nq.x = 1\np.x = 2\n",
      "order.toml");
  // WHEN their keys are listed THEN they come in file order (toml++ sorts them)
  EXPECT_EQ(r.Table("sets").Keys(), (std::vector<std::string>{"zulu", "alpha", "mike"}));
  EXPECT_EQ(r.Table("inline").Keys(), (std::vector<std::string>{"b", "a"}));
  EXPECT_EQ(r.Table("dotted").Keys(), (std::vector<std::string>{"q", "p"}));
}

TEST(ConfigReaderTest, LocateAddsTheValuesFileLineColumnToAValidationError) {
  // GIVEN a file read without ranges, and a validation error for one of its fields
  auto r = ConfigReader::ParseString("[gains]\nc_a = 1\ntau_s = -0.5\n", "case.toml");
  auto g = r.Table("gains");
  const double tau = g.Number("tau_s", 0.2);
  g.Number("c_a", 1.0);
  try {
    Check("gains", "tau_s", tau, Range::Positive(), "s");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    // WHEN the reader locates it THEN the message gains only the position of the value
    const ConfigError located = r.Locate(e);
    EXPECT_EQ(std::string(located.what()), "case.toml:3:9: gains.tau_s = -0.5 s: expected a value > 0 s");
    EXPECT_EQ(located.info().position, "case.toml:3:9");
    EXPECT_EQ(located.info().field, "gains.tau_s");
    EXPECT_EQ(located.WithoutPosition(), e.what());
  }
  // AND a field the file does not set is located at the nearest table it has
  try {
    Check("gains.roll", "l", -1.0, Range::NonNegative(), "1/s");
  } catch (const ConfigError& e) {
    EXPECT_EQ(r.Locate(e).info().position, "case.toml:1:1");
  }
  // AND one the file has no table for at the file
  try {
    Check("noise", "u1_std_N", -1.0, Range::NonNegative(), "N");
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(r.Locate(e).what()), "case.toml: noise.u1_std_N = -1 N: expected a value >= 0 N");
  }
}

TEST(ConfigReaderTest, LocateGivesARadianFieldInTheDegreesTheFileUsed) {
  // GIVEN an angle given in degrees, validated in radians
  auto r = ConfigReader::ParseString("limit_deg = 100\n", "case.toml");
  const double limit = r.Angle("limit", 0.4);
  try {
    Check("", "limit_rad", limit, Range::Open(0, std::numbers::pi / 2), "rad");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "limit_rad = 1.7453292519943295 rad: expected a value in (0, pi/2) rad");
    // WHEN located THEN field, value and range are the file's, in degrees
    EXPECT_EQ(std::string(r.Locate(e).what()), "case.toml:1:13: limit_deg = 100 deg: expected a value in (0, 90) deg");
  }
}

TEST(ConfigReaderTest, LocateFollowsAnAlias) {
  // GIVEN a default table whose values fill a named entry (a gain set's [attitude] -> roll)
  auto r = ConfigReader::ParseString("[set.attitude]\ntau_s = -1\n", "case.toml");
  auto att = r.Table("set").Table("attitude");
  att.Number("tau_s", 0.2);
  r.Alias("set.roll.tau_s", "set.attitude.tau_s");
  try {
    Check("set.roll", "tau_s", -1.0, Range::Positive(), "s");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    // WHEN located THEN the message names the key the user wrote, at its value
    EXPECT_EQ(std::string(r.Locate(e).what()), "case.toml:2:9: set.attitude.tau_s = -1 s: expected a value > 0 s");
  }
}

}  // namespace
}  // namespace tricert
