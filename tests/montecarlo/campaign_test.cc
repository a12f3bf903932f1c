// Tests of montecarlo/campaign.h: located errors of bad campaign files, the exact truncated
// normal, rejected initial-state draws counted (never clipped), run i a pure function.

#include "montecarlo/campaign.h"

#include <gtest/gtest.h>

#include <boost/math/distributions/normal.hpp>
#include <cmath>

#include "tests/common/compare.h"
#include "tests/montecarlo/campaign_files.h"

namespace tricert::montecarlo {
namespace {

using tricert::testing::CampaignText;
using tricert::testing::CompareNear;

class CampaignTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = tricert::testing::FreshDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    tricert::testing::WriteShortCase2(dir_, "2.0");
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  Campaign Load(const std::string& text) { return LoadCampaignFromString(text, dir_ / "c.toml"); }
  /// The ConfigError's message of loading `text` ("" if it loads).
  std::string Error(const std::string& text) {
    try {
      (void)Load(text);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  }
  std::filesystem::path dir_;
};

TEST_F(CampaignTest, LoadsTheDispersionsWithTheirNominalValues) {
  const Campaign c = Load(CampaignText("runs = 10\nseed = 3", tricert::testing::kNoiseDispersions));
  ASSERT_EQ(c.dispersions.size(), 3u);
  EXPECT_EQ(c.dispersions[1].field, "disturbance.altitude[0].cos");
  EXPECT_EQ(c.dispersions[1].mean, 0.5);  // the base's d4 amplitude
  EXPECT_TRUE(CompareNear(c.dispersions[1].std, 0.1, 1e-15, 0));  // std_relative 0.2
  EXPECT_EQ(c.runs, 10u);
  EXPECT_EQ(c.name, "c");
  EXPECT_EQ(c.recheck_worst, 20);  // the default
}

TEST_F(CampaignTest, BadFilesNameFileLineColumnFieldValueAndExpected) {
  // GIVEN campaign files with one mistake each WHEN loaded THEN the error says where and what
  EXPECT_NE(Error("base = \"base.toml\"\nseed = 1\n").find("missing field runs"), std::string::npos);
  const std::string neg_std = Error(CampaignText("runs = 10\nseed = 1",
                                                 "[[dispersion]]\nfield = \"controller.thrust_max_N\"\ndist = \"normal\"\nstd = -0.1\n"));
  EXPECT_NE(neg_std.find("c.toml:7:7: dispersion[0].std = -0.1: expected a value > 0"), std::string::npos) << neg_std;
  const std::string typo = Error(CampaignText("runs = 10\nseed = 1",
                                              "[[dispersion]]\nfield = \"vehicle.mas_kg\"\ndist = \"uniform\"\nlo = 1\nhi = 2\n"));
  EXPECT_NE(typo.find("c.toml:5:9: dispersion[0].field = \"vehicle.mas_kg\""), std::string::npos) << typo;
  EXPECT_NE(typo.find("vehicle.mas_kg"), std::string::npos) << typo;
  const std::string dist = Error(CampaignText("runs = 10\nseed = 1", "[[dispersion]]\nfield = \"vehicle.mass_kg\"\ndist = \"gauss\"\n"));
  EXPECT_NE(dist.find("c.toml:6:8"), std::string::npos) << dist;
  EXPECT_NE(dist.find("gauss"), std::string::npos) << dist;
  const std::string order = Error(CampaignText("runs = 10\nseed = 1",
                                               "[[dispersion]]\nfield = \"vehicle.mass_kg\"\ndist = \"uniform\"\nlo = 2\nhi = 1\n"));
  EXPECT_NE(order.find("c.toml:8:6: dispersion[0].hi = 1: expected a value > 2"), std::string::npos) << order;
  const std::string runs = Error(CampaignText("runs = 0\nseed = 1", ""));
  EXPECT_NE(runs.find("c.toml:2:8"), std::string::npos) << runs;
  const std::string recheck = Error(CampaignText("runs = 3\nseed = 1\nrecheck_worst = 201", ""));
  EXPECT_NE(recheck.find("c.toml:4:17: recheck_worst = 201: expected an integer in [0, 200]"), std::string::npos) << recheck;
  EXPECT_NE(Error(CampaignText("runs = 3\nseed = 1\nrecheck_worst = -1", "")).find("c.toml:4:17"), std::string::npos);
  const std::string unknown = Error(CampaignText("runs = 3\nseed = 1\nthreads = 2", ""));
  EXPECT_NE(unknown.find("threads"), std::string::npos) << unknown;
  const std::string path = Error(CampaignText("runs = 3\nseed = 1", "[[dispersion]]\nfield = \"vehicle..mass\"\ndist = \"list\"\nvalues = [1]\n"));
  EXPECT_NE(path.find("c.toml:5:9"), std::string::npos) << path;
}

/// Mean and variance of N(mu, s) truncated to [lo, hi].
std::pair<double, double> TruncatedMoments(double mu, double s, double lo, double hi) {
  const boost::math::normal_distribution<double> n;
  const double a = (lo - mu) / s, b = (hi - mu) / s;
  const double z = boost::math::cdf(n, b) - boost::math::cdf(n, a);
  const double pa = boost::math::pdf(n, a), pb = boost::math::pdf(n, b);
  const double m = (pa - pb) / z;
  const double v = 1 + (a * pa - b * pb) / z - m * m;
  return {mu + s * m, s * s * v};
}

TEST(TruncatedNormal, StaysInsideItsBoundsAndMatchesItsMoments) {
  // GIVEN a truncation on both sides of the mean and one far in the upper tail (drawn reflected)
  for (const auto& [lo, hi] : {std::pair{-0.5, 2.0}, std::pair{1.5, 4.0}}) {
    Dispersion d;
    d.kind = DistributionKind::kTruncatedNormal;
    d.mean = 1.0;
    d.std = 0.5;
    d.lo = 1.0 + 0.5 * lo;
    d.hi = 1.0 + 0.5 * hi;
    // WHEN 20000 runs draw it
    const int n = 20000;
    double sum = 0, sum2 = 0;
    for (int i = 0; i < n; ++i) {
      const double x = std::get<double>(Draw(d, CounterRng(7, i), 0, i));
      // THEN every draw lies inside [lo, hi] (drawn there, not clipped: no mass at the ends)
      ASSERT_GT(x, d.lo);
      ASSERT_LT(x, d.hi);
      sum += x;
      sum2 += x * x;
    }
    // AND the sample moments match the truncated normal's within 5 standard errors
    const auto [mean, var] = TruncatedMoments(d.mean, d.std, d.lo, d.hi);
    const double m = sum / n, v = sum2 / n - m * m;
    EXPECT_TRUE(CompareNear(m, mean, 0, 5 * std::sqrt(var / n)));
    EXPECT_TRUE(CompareNear(v, var, 0.05, 0));
  }
}

TEST_F(CampaignTest, RejectedInitialStateIsRedrawnAndCountedNeverClipped) {
  // GIVEN the initial altitude drawn uniformly over +-1 m around the reference (kb = 0.5 m)
  const std::string disp = "[[dispersion]]\nfield = \"initial.h_m\"\ndist = \"uniform\"\nlo = 9.0\nhi = 11.0\n";
  const Campaign once = Load(CampaignText("runs = 40\nseed = 5\nmax_draws = 1", disp));
  const Campaign redraw = Load(CampaignText("runs = 40\nseed = 5", disp));
  int rejected = 0;
  for (std::uint64_t i = 0; i < once.runs; ++i) {
    // WHEN a run's first draw is outside the barrier
    const RunSetup a = SetupRun(once, i);
    const double h0 = std::get<double>(a.values[0]);
    if (a.status != SetupStatus::kRejected) {
      EXPECT_LT(std::abs(h0 - 10.0), 0.5);
      continue;
    }
    ++rejected;
    // THEN with one draw allowed the run is rejected with the value drawn, not clipped to kb
    EXPECT_GE(std::abs(h0 - 10.0), 0.5) << "run " << i;
    EXPECT_FALSE(a.scenario.has_value());
    // AND with redraws the same run flies a later draw, the rejected ones counted in attempts
    const RunSetup b = SetupRun(redraw, i);
    ASSERT_EQ(b.status, SetupStatus::kReady);
    EXPECT_GT(b.attempts, 1);
    EXPECT_LT(std::abs(std::get<double>(b.values[0]) - 10.0), 0.5);
    EXPECT_EQ(b.scenario->initial[0], std::get<double>(b.values[0]));
  }
  EXPECT_GT(rejected, 5);  // about half of 40
}

TEST_F(CampaignTest, RunIsAPureFunctionOfSeedAndIndex) {
  const Campaign c = Load(CampaignText("runs = 10\nseed = 3", tricert::testing::kNoiseDispersions));
  const RunSetup a = SetupRun(c, 7), b = SetupRun(c, 7), other = SetupRun(c, 8);
  EXPECT_EQ(a.values, b.values);
  EXPECT_NE(a.values, other.values);
  EXPECT_EQ(a.scenario->seed, b.scenario->seed);
  EXPECT_NE(a.scenario->seed, other.scenario->seed);  // each run its own noise
  EXPECT_EQ(a.scenario->noise.position_std_m, std::get<double>(a.values[0]));
  EXPECT_EQ(a.scenario->disturbance.terms[0][0].cos_amp, std::get<double>(a.values[1]));
}

TEST_F(CampaignTest, ADispersedVehicleChangesThePlantNotWhatTheControllerKnows) {
  // GIVEN the mass and the roll inertia dispersed
  const Campaign c = Load(CampaignText("runs = 10\nseed = 3", R"(
[[dispersion]]
field = "vehicle.mass_kg"
dist = "uniform"
lo = 8.0
hi = 10.0

[[dispersion]]
field = "vehicle.inertia_rotor_mode_kg_m2.x"
dist = "uniform"
lo = 1.8
hi = 2.4
)"));
  const RunSetup r = SetupRun(c, 4);
  ASSERT_EQ(r.status, SetupStatus::kReady) << r.error;
  const sim::Scenario& s = *r.scenario;
  // THEN the plant flies the drawn values
  EXPECT_EQ(s.vehicle.mass_kg, std::get<double>(r.values[0]));
  EXPECT_EQ(s.vehicle.inertia_rotor_mode_kg_m2[0], std::get<double>(r.values[1]));
  EXPECT_NE(s.vehicle.mass_kg, c.nominal.vehicle.mass_kg);
  // and the controller, its allocation and its observers' model keep the base vehicle's
  ASSERT_TRUE(s.design_vehicle.has_value());
  EXPECT_EQ(s.DesignVehicle().mass_kg, c.nominal.vehicle.mass_kg);
  EXPECT_EQ(s.controller.mass_kg, c.nominal.controller.mass_kg);
  EXPECT_EQ(s.controller.inertia_kg_m2, c.nominal.controller.inertia_kg_m2);
  EXPECT_EQ(s.controller.thrust_max_N, c.nominal.controller.thrust_max_N);
}

TEST_F(CampaignTest, InvalidDrawFailsItsRunWithRunFieldAndValue) {
  // GIVEN a noise level drawn on both sides of 0 (its centre, 0.01, is valid)
  const Campaign c = Load(CampaignText("runs = 50\nseed = 2",
                                       "[[dispersion]]\nfield = \"noise.position_std_m\"\ndist = \"uniform\"\nlo = -0.02\nhi = 0.04\n"));
  bool seen = false;
  for (std::uint64_t i = 0; i < c.runs && !seen; ++i) {
    const RunSetup s = SetupRun(c, i);
    if (s.status != SetupStatus::kInvalid) continue;
    seen = true;
    // THEN the run (not the campaign) fails, naming the run, the field and the drawn value
    EXPECT_NE(s.error.find("run " + std::to_string(i) + ": noise.position_std_m = " + FormatValue(s.values[0])), std::string::npos)
        << s.error;
  }
  EXPECT_TRUE(seen);
}

}  // namespace
}  // namespace tricert::montecarlo
