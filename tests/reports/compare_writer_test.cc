// Tests of reports/compare_writer.h: the controller comparison table as CSV and JSON.

#include "reports/compare_writer.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "tests/common/compare.h"

namespace tricert::reports {
namespace {

using ::tricert::testing::CompareNear;
using verify::ComputeMetrics;
using verify::FlightMetrics;
using verify::MetricsOptions;

// ---- The comparison table ----

std::vector<FlightMetrics> TwoControllers() {
  MetricsOptions o;
  o.num_channels = 6;
  o.thrust_limit_N = 200.0;
  o.moment_limit_Nm = std::array<double, 3>{30.0, 30.0, 10.0};
  // Four samples with simple numbers: e_h = 0.5, 0.25, 0, 0 at t = 0, 1, 2, 3
  std::vector<sim::Sample> s(4);
  const double eh[4] = {0.5, 0.25, 0.0, 0.0};
  for (int k = 0; k < 4; ++k) {
    s[k].t = k;
    s[k].e1_true[0] = eh[k];
    s[k].u1_N = 90.0 + k;
    s[k].moment_Nm = {3.0, -1.5, 0.25};
  }
  FlightMetrics a = ComputeMetrics(s, o, "BLF IAOBS");
  o.moment_limit_Nm.reset();
  o.num_channels = 3;
  FlightMetrics b = ComputeMetrics(s, o, "PID, PX4-style");
  return {a, b};
}

TEST(CompareWriterTest, ComparisonCsvHasOneRowPerControllerAndChannel) {
  // GIVEN a six-channel flight and a three-channel (position-only) one
  const std::string csv = ComparisonCsv(TwoControllers());
  // THEN the header, then 6 + 3 rows
  std::vector<std::string> lines;
  std::istringstream is(csv);
  for (std::string l; std::getline(is, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 1u + 6 + 3);
  EXPECT_EQ(lines[0],
            "controller,channel,unit,e0,iae,itae,rms,max_abs,overshoot,settling_band,settling_time_s,"
            "settled,peak_input,peak_input_unit,peak_input_fraction");
  // AND the altitude row: IAE = (0.5+0.25)/2 + 0.25/2 = 0.5; ITAE = (0 + 0.25)/2 + 0.25/2 =
  // 0.25; RMS = sqrt((0.25+0.0625)/2 + 0.0625/2)/3) = sqrt(0.0625) = 0.25 (exact in binary);
  // band 0.01, settling at the crossing of 0.01 between t = 1 and 2: 1 + 0.24/0.25 = 1.96;
  // peak u1 93 N = 0.465 of 200 N
  EXPECT_EQ(lines[1], "BLF IAOBS,altitude,m,0.5,0.5,0.25,0.25,0.5,0,0.01,1.96,true,93,N,0.465");
  // AND x has no actuator column; roll has |M| = 3 N m, a tenth of 30
  EXPECT_EQ(lines[2], "BLF IAOBS,x,m,0,0,0,0,0,,0.01,0,true,,,");
  EXPECT_EQ(lines[4], "BLF IAOBS,roll,rad,0,0,0,0,0,,0.005,0,true,3,N m,0.1");
  // AND a name with a comma is quoted (RFC 4180); without moment limits no fraction
  EXPECT_EQ(lines[7].rfind("\"PID, PX4-style\",altitude,m,", 0), 0u) << lines[7];
  EXPECT_EQ(lines[9], "\"PID, PX4-style\",y,m,0,0,0,0,0,,0.01,0,true,,,");
}

TEST(CompareWriterTest, ComparisonJsonIsTheSameTable) {
  // GIVEN the same flights WHEN written as JSON
  const nlohmann::ordered_json j = ComparisonJson(TwoControllers());
  // THEN an array of 9 row objects with the CSV's keys in the CSV's order
  ASSERT_TRUE(j.is_array());
  ASSERT_EQ(j.size(), 9u);
  std::string keys;
  for (const auto& [k, v] : j[0].items()) keys += (keys.empty() ? "" : ",") + k;
  EXPECT_EQ(keys,
            "controller,channel,unit,e0,iae,itae,rms,max_abs,overshoot,settling_band,settling_time_s,"
            "settled,peak_input,peak_input_unit,peak_input_fraction");
  EXPECT_EQ(j[0]["controller"], "BLF IAOBS");
  EXPECT_EQ(j[0]["iae"].get<double>(), 0.5);
  EXPECT_TRUE(CompareNear(j[0]["settling_time_s"].get<double>(), 1.96, 1e-15, 0.0));
  EXPECT_EQ(j[0]["settled"], true);
  EXPECT_EQ(j[0]["peak_input_unit"], "N");
  // AND absent values are null: x's overshoot (e0 = 0) and its actuator
  EXPECT_TRUE(j[1]["overshoot"].is_null());
  EXPECT_TRUE(j[1]["peak_input"].is_null());
  EXPECT_TRUE(j[1]["peak_input_unit"].is_null());
  EXPECT_EQ(j[3]["peak_input"].get<double>(), 3.0);
  EXPECT_EQ(j[6]["controller"], "PID, PX4-style");
  EXPECT_TRUE(j[6]["peak_input_fraction"].is_number());
  EXPECT_EQ(j[8]["channel"], "y");
}

}  // namespace
}  // namespace tricert::reports
