// Tests of optimize/tuning.h (the gain tuner of issue 15), of the [tune] table and the
// gain files it writes (sim/scenario.h, sim/tune_config.h) and of reports/tune_writer.h's
// gains.toml: the tuner improves on the before gains, the penalties fire and grow with how
// far a candidate is from acceptable, a seed gives the same gains bit for bit on 1 and 2
// threads, gains.toml round-trips through the scenario loader, and bad [tune] fields and
// gain files are named with their file, line and column.

#include "optimize/tuning.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/errors.h"
#include "model/control_plant.h"
#include "reports/tune_writer.h"
#include "sim/scenario.h"
#include "tests/common/files.h"

namespace tricert::optimize {
namespace {

namespace fs = std::filesystem;
using tricert::testing::kCase1;
using tricert::testing::kSourceDir;
using tricert::testing::ReadText;
using tricert::testing::ScenarioText;

constexpr double kP = 1000.0;  // paper_case1.toml's [tune] penalty

/// A fresh folder under TempDir(), unique per test and process.
fs::path FreshDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::path(::testing::TempDir()) /
                       (std::string("tricert_tuning_") + info->test_suite_name() + "_" + info->name() + "_" +
                        std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << "cannot write " << path;
}

/// `text` with the one occurrence of `from` replaced by `to` (fails unless exactly one);
/// `at` (optional) receives the offset of the replacement.
::testing::AssertionResult EditOnce(std::string* text, const std::string& from, const std::string& to,
                                    std::size_t* at_out = nullptr) {
  const auto at = text->find(from);
  if (at == std::string::npos) return ::testing::AssertionFailure() << "\"" << from << "\" not found";
  if (text->find(from, at + 1) != std::string::npos) {
    return ::testing::AssertionFailure() << "\"" << from << "\" occurs more than once";
  }
  text->replace(at, from.size(), to);
  if (at_out != nullptr) *at_out = at;
  return ::testing::AssertionSuccess();
}

/// "name:line:col" of the offset `at` of `text`.
std::string PositionAt(const std::string& text, std::size_t at, const std::string& name) {
  const auto line_start = at == 0 ? std::string::npos : text.rfind('\n', at - 1);
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
  const int col = static_cast<int>(at - (line_start == std::string::npos ? 0 : line_start + 1)) + 1;
  return name + ":" + std::to_string(line) + ":" + std::to_string(col);
}

/// "name:line:col" of the first occurrence of `marker` in `text`.
std::string PositionOf(const std::string& text, const std::string& marker, const std::string& name) {
  const auto at = text.find(marker);
  if (at == std::string::npos) return "(marker not found)";
  return PositionAt(text, at, name);
}

/// "name:line:" of the first occurrence of `marker` (where a table's column is toml++'s).
std::string LineOf(const std::string& text, const std::string& marker, const std::string& name) {
  const std::string p = PositionOf(text, marker, name);
  return p.substr(0, p.rfind(':') + 1);
}

std::string LoadError(const std::string& text, const std::string& name) {
  try {
    sim::LoadScenarioFromString(text, name);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

::testing::AssertionResult Contains(const std::string& msg, const std::string& part) {
  if (msg.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "message does not contain \"" << part << "\":\n  " << msg;
}

/// Bit-for-bit equality of two gain sets' channel (no tolerance: the same doubles).
::testing::AssertionResult SameBits(const controller::ChannelGains& a, const controller::ChannelGains& b) {
  const auto x = ToVector(a), y = ToVector(b);
  for (int k = 0; k < 4; ++k) {
    if (std::bit_cast<std::uint64_t>(x[k]) != std::bit_cast<std::uint64_t>(y[k])) {
      return ::testing::AssertionFailure() << "gain " << k << ": " << x[k] << " vs " << y[k] << " (not the same bits)";
    }
  }
  return ::testing::AssertionSuccess();
}

double Penalty(const TuneEvaluation& e, const std::string& name) {
  for (const auto& [n, v] : e.penalties) {
    if (n == name) return v;
  }
  return 0.0;
}

// ---------------------------------------------------------------------------------------
// The objective and the search.

TEST(TuningTest, TheTunerImprovesOnTheBeforeGainsForRollWithinASmallBudget) {
  // GIVEN paper_case1 and its [tune] table (before = BS: 10, 5, 1, 0.5 in roll)
  const sim::Scenario s = sim::LoadScenario(kCase1);
  ASSERT_TRUE(s.tune.has_value());
  TuneOptions o;
  o.budget = 240;
  o.threads = 2;
  // WHEN the roll channel is tuned with 240 evaluations (one flight each)
  const auto t0 = std::chrono::steady_clock::now();
  const ChannelTuning t = TuneChannel(s, model::kRoll, s.Gains("BS"), o);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("  roll, 240 evaluations on 2 threads: %.2f s; tuned %.6g %.6g %.6g %.6g, J %.6g -> %.6g\n", wall,
              t.after_eval.gains.c_a, t.after_eval.gains.c_b, t.after_eval.gains.l, t.after_eval.gains.tau_s,
              t.before_eval.objective, t.after_eval.objective);
  // THEN every evaluation was made and the history is the best so far, never increasing
  EXPECT_EQ(t.search.evaluations, 240);
  ASSERT_EQ(t.search.history.size(), 240u);
  for (std::size_t k = 1; k < t.search.history.size(); ++k) EXPECT_LE(t.search.history[k], t.search.history[k - 1]);
  // AND the before gains score their flight cost 1 + w (the normalisation is their flight)
  // plus the rho = 0 penalty (l = 1), and the tuned gains beat both that and the flight
  // cost itself, without any penalty, with rho > 0
  EXPECT_DOUBLE_EQ(t.before_eval.flight_cost, 1.0 + s.tune->effort_weight);
  EXPECT_GT(Penalty(t.before_eval, "gains"), 0.0);
  EXPECT_TRUE(t.after_eval.penalties.empty());
  EXPECT_LT(t.after_eval.objective, t.before_eval.flight_cost);
  EXPECT_LT(t.after_eval.itae, t.before_eval.itae);
  EXPECT_GT(t.after_eval.analysis.rho, 0.0);
  EXPECT_EQ(t.after_eval.objective, t.search.best_f);  // re-flown: the same score
  // AND the paper's Table 3 gains were scored in the same objective
  ASSERT_TRUE(t.paper_eval.has_value());
  EXPECT_TRUE(SameBits(t.paper_eval->gains, kPaperTable3RollAfter));
  EXPECT_LT(wall, 30.0);
}

TEST(TuningTest, GainsBreakingRhoArePenalisedWithoutFlyingAndMoreTheFurtherTheyAre) {
  // GIVEN the roll objective of paper_case1
  const sim::Scenario s = sim::LoadScenario(kCase1);
  const ChannelObjective f(s, model::kRoll, s.Gains("BS"));
  // WHEN gains with rho = 0 (l = 1) and rho = -0.2 (l = 0.8) are scored
  controller::ChannelGains g0 = kPaperTable3RollAfter, g1 = kPaperTable3RollAfter;
  g0.l = 1.0;
  g1.l = 0.8;
  const TuneEvaluation e0 = f.Evaluate(g0), e1 = f.Evaluate(g1);
  // THEN neither is flown, each scores P (its flight cost) + P (705 - rho): above the most
  // a flown candidate can score (704 P), and the farther the more
  EXPECT_FALSE(e0.flown);
  EXPECT_FALSE(e1.flown);
  EXPECT_DOUBLE_EQ(e0.objective, kP + kP * (705.0 + 0.0));
  EXPECT_DOUBLE_EQ(e1.objective, kP + kP * (705.0 + 0.2));
  EXPECT_GT(e1.objective, e0.objective);
  ASSERT_EQ(e0.penalties.size(), 1u);
  EXPECT_EQ(e0.penalties[0].first, "gains");
  // AND with rho > 0 the same gains fly and score their flight cost, no penalty
  const TuneEvaluation ok = f.Evaluate(kPaperTable3RollAfter);
  EXPECT_TRUE(ok.flown);
  EXPECT_TRUE(ok.penalties.empty());
  EXPECT_EQ(ok.objective, ok.flight_cost);
  EXPECT_LT(ok.objective, kP);
}

TEST(TuningTest, ABarrierViolationIsPenalisedByHowFarAndHowSoon) {
  // GIVEN paper_case1 with a roll barrier of 0.05 rad and a roll moment of at most 1 or
  // 2 N m, too little to hold it (saturation allowed: only the barrier penalty is left)
  sim::Scenario s1 = sim::LoadScenario(kCase1);
  s1.kb[model::kRoll] = 0.05;
  s1.tune->allowed_saturation_s = s1.duration_s;
  sim::Scenario s2 = s1;
  s1.controller.moment_limit_Nm[0] = 1.0;
  s2.controller.moment_limit_Nm[0] = 2.0;
  const TuneEvaluation e1 = ChannelObjective(s1, model::kRoll, s1.Gains("BS")).Evaluate(kPaperTable3RollAfter);
  const TuneEvaluation e2 = ChannelObjective(s2, model::kRoll, s2.Gains("BS")).Evaluate(kPaperTable3RollAfter);
  for (const auto* e : {&e1, &e2}) {
    // THEN the flight crosses the barrier and scores P (1 + (ratio - 1) + (1 - t_first / T))
    // plus its flight cost capped at P: above P times the ratio
    ASSERT_TRUE(e->flown);
    ASSERT_TRUE(e->first_violation_s.has_value());
    EXPECT_GT(e->max_barrier_ratio, 1.0);
    ASSERT_EQ(e->penalties.size(), 1u);
    EXPECT_EQ(e->penalties[0].first, "barrier");
    EXPECT_DOUBLE_EQ(e->penalties[0].second,
                     kP * (1.0 + (e->max_barrier_ratio - 1.0) + (1.0 - *e->first_violation_s / s1.duration_s)));
    EXPECT_DOUBLE_EQ(e->objective, std::min(e->flight_cost, kP) + e->penalties[0].second);
    EXPECT_GT(e->objective, kP * e->max_barrier_ratio);
  }
  // AND two different crossings score differently: the landscape is not flat there
  EXPECT_NE(e1.objective, e2.objective);
}

TEST(TuningTest, SaturationBeyondTheAllowedTimeIsPenalised) {
  // GIVEN paper_case1 with a roll moment limit of 1 N m (the loop asks for more)
  sim::Scenario s = sim::LoadScenario(kCase1);
  s.controller.moment_limit_Nm[0] = 1.0;
  const ChannelObjective f(s, model::kRoll, s.Gains("BS"));
  const TuneEvaluation e = f.Evaluate(kPaperTable3RollAfter);
  ASSERT_GT(e.saturated_s, 0.0);
  // THEN the saturation penalty is P (1 + saturated time / duration)
  EXPECT_DOUBLE_EQ(Penalty(e, "saturation"), kP * (1.0 + e.saturated_s / s.duration_s));
  // AND with that much saturation allowed it is not penalised
  s.tune->allowed_saturation_s = e.saturated_s;
  EXPECT_EQ(Penalty(ChannelObjective(s, model::kRoll, s.Gains("BS")).Evaluate(kPaperTable3RollAfter), "saturation"), 0.0);
}

TEST(TuningTest, TheCertificateTermPenalisesALevelSetOutsideTheBoxAndProvesTheOthers) {
  // GIVEN hover_certify (the flight `tricert prove --channel roll` certifies) with a
  // [tune] table that scores the certificate
  std::string text = ScenarioText(kSourceDir + "/scenarios/hover_certify.toml");
  text += "\n[tune]\ncertificate = true\n"
          "attitude = { c_a = [1.0, 20.0], c_b = [0.6, 15.0], l = [1.0, 20.0], tau_s = [0.02, 1.0] }\n"
          "position = { c_a = [0.2, 5.0], c_b = [0.6, 10.0], l = [1.0, 20.0], tau_s = [0.02, 1.0] }\n";
  const sim::Scenario s = sim::LoadScenarioFromString(text, "hover_certify_tune.toml");
  const ChannelObjective f(s, model::kRoll, s.Gains("BS"));
  // WHEN Table 3's gains (rho = 0.33: M / rho = 0.57 reaches past 0.95 kb) and gains with
  // rho = 2 are scored
  const TuneEvaluation weak = f.Evaluate(kPaperTable3RollAfter);
  const TuneEvaluation strong = f.Evaluate(controller::ChannelGains{10.0, 5.0, 3.0, 0.2});
  // THEN the first fails the static check (no proof, penalised), the second passes it and
  // the interval proof closes within the per-evaluation box budget (no penalty)
  ASSERT_TRUE(weak.certificate.has_value());
  EXPECT_FALSE(weak.certificate->contained);
  EXPECT_FALSE(weak.certificate->proof_run);
  EXPECT_GT(Penalty(weak, "certificate"), kP);
  ASSERT_TRUE(strong.certificate.has_value());
  EXPECT_TRUE(strong.certificate->contained) << "level " << strong.certificate->level;
  EXPECT_TRUE(strong.certificate->proof_run);
  EXPECT_TRUE(strong.certificate->proved);
  EXPECT_LE(strong.certificate->boxes, static_cast<std::size_t>(s.tune->certificate_max_boxes));
  EXPECT_TRUE(strong.penalties.empty());
  // AND on paper_case1 no attitude gains can pass: V(0) holds ef(0)^2 / 2 of the command
  // filter's first acceleration (about 6.8 rad/s^2, past the box's 1), whatever the gains
  sim::Scenario c1 = sim::LoadScenario(kCase1);
  c1.tune->certificate = true;
  const TuneEvaluation e = ChannelObjective(c1, model::kRoll, c1.Gains("BS")).Evaluate(controller::ChannelGains{10.0, 5.0, 3.0, 0.2});
  ASSERT_TRUE(e.certificate.has_value());
  EXPECT_GT(e.certificate->other_extent, 1.0);
  EXPECT_FALSE(e.certificate->contained);
}

TEST(TuningTest, ASeedGivesTheSameGainsBitForBitOnOneAndTwoThreads) {
  // GIVEN the roll search of paper_case1 with seed 7 and 150 evaluations
  const sim::Scenario s = sim::LoadScenario(kCase1);
  TuneOptions o;
  o.budget = 150;
  o.seed = 7;
  // WHEN it runs on 1 thread and on 2
  o.threads = 1;
  const ChannelTuning a = TuneChannel(s, model::kRoll, s.Gains("BS"), o);
  o.threads = 2;
  const ChannelTuning b = TuneChannel(s, model::kRoll, s.Gains("BS"), o);
  // THEN the tuned gains, the best objective and the whole history have the same bits
  EXPECT_TRUE(SameBits(a.after_eval.gains, b.after_eval.gains));
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a.search.best_f), std::bit_cast<std::uint64_t>(b.search.best_f));
  ASSERT_EQ(a.search.history.size(), b.search.history.size());
  for (std::size_t k = 0; k < a.search.history.size(); ++k) {
    ASSERT_EQ(std::bit_cast<std::uint64_t>(a.search.history[k]), std::bit_cast<std::uint64_t>(b.search.history[k]))
        << "evaluation " << k + 1;
  }
  // AND another seed searches elsewhere
  o.seed = 8;
  const ChannelTuning c = TuneChannel(s, model::kRoll, s.Gains("BS"), o);
  EXPECT_FALSE(SameBits(a.after_eval.gains, c.after_eval.gains));
}

TEST(TuningTest, TuneAllFliesTheInnerLoopsFirstEachAgainstTheChannelsTunedBefore) {
  // GIVEN paper_case1 and a tiny budget per channel
  const sim::Scenario s = sim::LoadScenario(kCase1);
  EXPECT_EQ(TuneOrder(s), (std::vector<int>{model::kRoll, model::kPitch, model::kYaw, model::kAltitude, model::kX,
                                            model::kY}));
  TuneOptions o;
  o.budget = 30;
  o.threads = 2;
  // WHEN roll then pitch are tuned
  const TuneResult r = Tune(s, {model::kRoll, model::kPitch}, o, "TUNED");
  // THEN the result holds them in order, the tuned set has their gains and the before
  // set's elsewhere, and pitch was normalised on a flight with the tuned roll
  ASSERT_EQ(r.channels.size(), 2u);
  EXPECT_EQ(r.channels[0].channel_name, "roll");
  EXPECT_EQ(r.channels[1].channel_name, "pitch");
  EXPECT_EQ(r.tuned.name, "TUNED");
  EXPECT_TRUE(SameBits(r.tuned.channel[model::kRoll], r.channels[0].after_eval.gains));
  EXPECT_TRUE(SameBits(r.tuned.channel[model::kPitch], r.channels[1].after_eval.gains));
  for (int i : {model::kAltitude, model::kX, model::kY, model::kYaw}) {
    EXPECT_TRUE(SameBits(r.tuned.channel[i], s.Gains("BS").channel[i]));
  }
  sim::GainSet roll_tuned = s.Gains("BS");
  roll_tuned.channel[model::kRoll] = r.channels[0].after_eval.gains;
  const ChannelObjective pitch(s, model::kPitch, roll_tuned);
  EXPECT_EQ(pitch.itae_base(), r.channels[1].itae_base);
}

TEST(TuningTest, ScenariosWithoutATuneTableOrAChannelTheyDoNotFlyAreRefused) {
  sim::Scenario s = sim::LoadScenario(kCase1);
  s.tune.reset();
  EXPECT_THROW(ChannelObjective(s, model::kRoll, s.Gains("BS")), ConfigError);
  const sim::Scenario c2 = sim::LoadScenario(tricert::testing::kCase2);
  EXPECT_THROW(ChannelObjective(c2, model::kRoll, c2.gain_sets.front()), ConfigError);
}

// ---------------------------------------------------------------------------------------
// gains.toml and [scenario] gain_files.

/// paper_case1's text with [scenario] gain_files = [files] in place of its own (the file of
/// its tool-tuned IAOBS), flying the paper's IAOBS_PAPER by default.
std::string Case1WithGainFiles(const std::string& files) {
  std::string text = ReadText(kCase1);
  EXPECT_TRUE(EditOnce(&text, "default_gains = \"IAOBS\"\n", "default_gains = \"IAOBS_PAPER\"\n"));
  EXPECT_TRUE(EditOnce(&text, "gain_files = [\"gains/paper_case1_iaobs.toml\"]\n", "gain_files = " + files + "\n"));
  return text;
}

TEST(GainFilesTest, TheTunersGainsTomlRoundTripsThroughTheScenarioLoaderBitForBit) {
  // GIVEN a tuned set whose channels all differ and whose numbers have no short decimal
  const sim::Scenario s = sim::LoadScenario(kCase1);
  TuneResult r;
  r.algorithm = "IAO";
  r.before = s.Gains("BS");
  r.tuned = r.before;
  r.tuned.name = "TUNED";
  for (int i = 0; i < 6; ++i) {
    r.tuned.channel[i] = {0.1 + 0.2 + i, 1.0 / 3.0 + i, 1.0 + 1.0 / 7.0 + 0.1 * i, 0.2265 + 1e-17 * i + 0.01 * i / 3.0};
  }
  r.tuned.channel[model::kPitch] = r.tuned.channel[model::kRoll];  // one channel left to its group table
  reports::TuneProvenance p;
  p.command = "tricert tune scenarios/paper_case1.toml --channel all --budget 3 --seed 1 --out x";
  p.scenario_file = "scenarios/paper_case1.toml";
  const std::string toml = reports::TunedGainsToml(s, r, p);
  EXPECT_TRUE(Contains(toml, "# Reproduce: " + p.command));
  EXPECT_TRUE(Contains(toml, "[gains.TUNED]"));
  // WHEN it is written beside a scenario that loads it by gain_files
  const fs::path dir = FreshDir();
  fs::create_directories(dir / "tuned");
  WriteText(dir / "tuned" / "gains.toml", toml);
  WriteText(dir / "case1.toml", Case1WithGainFiles("[\"tuned/gains.toml\"]"));
  const sim::Scenario loaded = sim::LoadScenario(dir / "case1.toml");
  // THEN the set is there after the inline ones, with the same bits in every channel, and
  // the file's position
  ASSERT_EQ(loaded.gain_sets.size(), 3u);
  EXPECT_EQ(loaded.gain_sets.back().name, "TUNED");
  EXPECT_TRUE(Contains(loaded.gain_sets.back().where, (dir / "tuned" / "gains.toml").string() + ":"));
  for (int i = 0; i < 6; ++i) {
    EXPECT_TRUE(SameBits(loaded.Gains("TUNED").channel[i], r.tuned.channel[i])) << model::ChannelName(i);
  }
  EXPECT_EQ(loaded.gain_files, (std::vector<std::string>{"tuned/gains.toml"}));
}

TEST(GainFilesTest, TheShippedTunedSetLoadsAndKeepsThePapersConditions) {
  // GIVEN the set `tricert tune` wrote for paper_case1 (scenarios/gains/paper_case1_iaobs.toml,
  // its header the command that reproduces it), the set paper_case1 flies as IAOBS
  const fs::path shipped = fs::path(kSourceDir) / "scenarios" / "gains" / "paper_case1_iaobs.toml";
  const std::string header = ReadText(shipped);
  EXPECT_TRUE(Contains(header, "# Reproduce: tricert tune scenarios/paper_case1.toml --channel all --budget 3000 --seed 1 "
                               "--algorithm IAO --name IAOBS"));
  EXPECT_TRUE(Contains(header, "\n[gains.IAOBS]\n"));
  // WHEN paper_case1 loads it (its gain_files)
  const sim::Scenario s = sim::LoadScenario(kCase1);
  // THEN every channel has the paper's rho > 0 (the tuner refuses rho <= 0), the roll
  // channel is the README's Table 3 column, and it differs from the paper's
  const sim::GainSet& g = s.Gains("IAOBS");
  EXPECT_TRUE(Contains(g.where, shipped.string() + ":")) << g.where;
  for (int i = 0; i < 6; ++i) EXPECT_GT(controller::AnalyzeGains(g.channel[i]).rho, 0.0) << model::ChannelName(i);
  EXPECT_NEAR(g.channel[model::kRoll].c_a, 7.2703, 5e-5);
  EXPECT_NEAR(g.channel[model::kRoll].tau_s, 0.1508, 5e-5);
  EXPECT_NE(g.channel[model::kRoll].c_a, kPaperTable3RollAfter.c_a);
}

TEST(GainFilesTest, AMissingFileIsAnErrorNamingTheField) {
  const fs::path dir = FreshDir();
  const std::string text = Case1WithGainFiles("[\"nope.toml\"]");
  WriteText(dir / "case1.toml", text);
  try {
    sim::LoadScenario(dir / "case1.toml");
    FAIL() << "loaded";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_TRUE(Contains(msg, PositionOf(text, "[\"nope.toml\"]", (dir / "case1.toml").string()))) << msg;
    EXPECT_TRUE(Contains(msg, "scenario.gain_files[0] = \"nope.toml\"")) << msg;
    EXPECT_TRUE(Contains(msg, (dir / "nope.toml").string())) << msg;
  }
}

TEST(GainFilesTest, ANameClashingWithAnInlineSetNamesBothPlaces) {
  // GIVEN a gain file defining BS, which paper_case1 defines inline
  const fs::path dir = FreshDir();
  const std::string gains = "# a second BS\n[gains.BS]\nposition = { c_a = 1, c_b = 2, l = 3, tau_s = 0.5 }\n"
                            "attitude = { c_a = 1, c_b = 2, l = 3, tau_s = 0.5 }\n";
  WriteText(dir / "gains.toml", gains);
  const std::string text = Case1WithGainFiles("[\"gains.toml\"]");
  WriteText(dir / "case1.toml", text);
  try {
    sim::LoadScenario(dir / "case1.toml");
    FAIL() << "loaded";
  } catch (const ConfigError& e) {
    // THEN the message gives the gain file's place and the inline set's
    const std::string msg = e.what();
    EXPECT_TRUE(Contains(msg, LineOf(gains, "[gains.BS]", (dir / "gains.toml").string()))) << msg;
    EXPECT_TRUE(Contains(msg, "gains.BS is already defined at " + (dir / "case1.toml").string() + ":")) << msg;
  }
}

TEST(GainFilesTest, AGainFileHoldsGainSetsOnlyAndItsErrorsAreLocatedInIt) {
  const fs::path dir = FreshDir();
  WriteText(dir / "case1.toml", Case1WithGainFiles("[\"gains.toml\"]"));
  // GIVEN a gain file with another table
  const std::string other = "[gains.X]\nposition = { c_a = 1, c_b = 2, l = 3, tau_s = 0.5 }\n"
                            "attitude = { c_a = 1, c_b = 2, l = 3, tau_s = 0.5 }\n[barrier]\nx_m = 2\n";
  WriteText(dir / "gains.toml", other);
  std::string msg = LoadError(ReadText(dir / "case1.toml"), (dir / "case1.toml").string());
  EXPECT_TRUE(Contains(msg, LineOf(other, "[barrier]", (dir / "gains.toml").string()))) << msg;
  EXPECT_TRUE(Contains(msg, "barrier does not apply: a gain file")) << msg;
  // GIVEN a gain file with a bad value: its position in the gain file
  const std::string bad = "[gains.X]\nposition = { c_a = 1, c_b = 2, l = 3, tau_s = 0.5 }\n"
                          "attitude = { c_a = 1, c_b = 2, l = 3, tau_s = -0.5 }\n";
  WriteText(dir / "gains.toml", bad);
  msg = LoadError(ReadText(dir / "case1.toml"), (dir / "case1.toml").string());
  EXPECT_TRUE(Contains(msg, PositionOf(bad, "-0.5", (dir / "gains.toml").string()) + ": gains.X.attitude.tau_s = -0.5 s"))
      << msg;
  // GIVEN a scenario whose only sets come from a gain file: no inline [gains] needed
  const std::string good = "[gains.ONLY]\nposition = { c_a = 1, c_b = 2, l = 3, tau_s = 0.5 }\n"
                           "attitude = { c_a = 7, c_b = 4, l = 1.5, tau_s = 0.25 }\n";
  WriteText(dir / "gains.toml", good);
  std::string text = ReadText(dir / "case1.toml");
  const auto at = text.find("[gains.IAOBS_PAPER]");
  const auto end = text.find("[pid]");
  ASSERT_NE(at, std::string::npos);
  ASSERT_NE(end, std::string::npos);
  text.erase(at, end - at);
  ASSERT_TRUE(EditOnce(&text, "default_gains = \"IAOBS_PAPER\"\n", ""));
  ASSERT_TRUE(EditOnce(&text, "before = \"BS\"\n", "before = \"ONLY\"\n"));
  WriteText(dir / "only.toml", text);
  const sim::Scenario s = sim::LoadScenario(dir / "only.toml");
  ASSERT_EQ(s.gain_sets.size(), 1u);
  EXPECT_EQ(s.default_gains, "ONLY");
}

// ---------------------------------------------------------------------------------------
// [tune] field errors.

struct TuneEdit {
  const char* label;
  const char* from;    ///< in paper_case1.toml's [tune] table, exactly once
  const char* to;
  const char* marker;  ///< where the error must point (in `to`)
  std::vector<std::string> parts;
};

class TuneFieldTest : public ::testing::TestWithParam<TuneEdit> {};

TEST_P(TuneFieldTest, TheErrorNamesFileLineColumnFieldAndExpectation) {
  const TuneEdit& e = GetParam();
  // GIVEN paper_case1.toml with one edit of its [tune] table
  std::string text = ScenarioText(kCase1);
  std::size_t at = 0;
  ASSERT_TRUE(EditOnce(&text, e.from, e.to, &at));
  const std::string name = std::string("tune_") + e.label + ".toml";
  // WHEN it is loaded THEN the error gives the line and column of the value the edit put
  // there (or of the misspelt key), the field and what is accepted
  const std::string msg = LoadError(text, name);
  ASSERT_FALSE(msg.empty()) << "loaded";
  const std::size_t marker = std::string(e.to).find(e.marker);
  ASSERT_NE(marker, std::string::npos);
  EXPECT_TRUE(Contains(msg, PositionAt(text, at + marker, name) + ": ")) << msg;
  for (const auto& p : e.parts) EXPECT_TRUE(Contains(msg, p)) << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Tune, TuneFieldTest,
    ::testing::Values(
        TuneEdit{"reversed_box", "c_a = [1.0, 20.0]", "c_a = [20.0, 1.0]", "[20.0, 1.0]",
                 {"tune.attitude.c_a = [20, 1] 1/s", "expected [lo, hi] with lo < hi"}},
        TuneEdit{"box_without_before", "l = [1.0, 20.0], tau_s = [0.02, 2.0] }\nposition",
                 "l = [1.05, 20.0], tau_s = [0.02, 2.0] }\nposition", "[1.05, 20.0]",
                 {"tune.attitude.l = [1.05, 20] 1/s", "a box containing gains.BS.roll.l = 1 1/s"}},
        TuneEdit{"three_numbers", "c_b = [0.6, 10.0]", "c_b = [0.6, 5.0, 10.0]", "[0.6, 5.0, 10.0]",
                 {"tune.position.c_b = an array of 3 numbers", "expected [lo, hi]"}},
        TuneEdit{"not_a_number", "c_b = [0.6, 10.0]", "c_b = [0.6, \"ten\"]", "\"ten\"",
                 {"tune.position.c_b[1] = \"ten\"", "expected a number"}},
        TuneEdit{"tau_below_the_sample_period", "tau_s = [0.02, 2.0] }\nposition", "tau_s = [0.005, 2.0] }\nposition",
                 "[0.005, 2.0]", {"tune.attitude.tau_s = [0.005, 2] s", "lo > integration.sample_period_s = 0.01 s"}},
        TuneEdit{"unknown_field", "population = 30\n", "populaton = 30\n", "populaton",
                 {"unknown field tune.populaton", "population"}},
        TuneEdit{"population", "population = 30\n", "population = 2\n", "2", {"tune.population = 2", "[4, 10000]"}},
        TuneEdit{"unknown_before", "before = \"BS\"", "before = \"BSX\"", "\"BSX\"",
                 {"tune.before = \"BSX\"", "one of the gain sets: IAOBS_PAPER, BS, IAOBS"}},
        TuneEdit{"negative_weight", "effort_weight = 1.0", "effort_weight = -1.0", "-1.0",
                 {"tune.effort_weight = -1", "[0, 1e+06]"}},
        TuneEdit{"channel_override", "position = { c_a = [0.05, 5.0]", "yaw = { c_b = [0.0, 2.0] }\nposition = { c_a = [0.05, 5.0]",
                 "[0.0, 2.0]", {"tune.yaw.c_b = [0, 2] 1/s", "(the law's domain)"}}),
    [](const ::testing::TestParamInfo<TuneEdit>& info) { return std::string(info.param.label); });

TEST(TuneTableTest, TheShippedTablesHoldBothColumnsOfTable3AndTheBeforeSets) {
  for (const char* f : {"paper_case1.toml", "paper_case1_full_hover.toml"}) {
    const sim::Scenario s = sim::LoadScenario(kSourceDir + "/scenarios/" + f);
    ASSERT_TRUE(s.tune.has_value()) << f;
    for (int i = model::kRoll; i <= model::kYaw; ++i) {
      EXPECT_TRUE(s.tune->box[i].Contains(kPaperTable3RollBefore)) << f << " " << model::ChannelName(i);
      EXPECT_TRUE(s.tune->box[i].Contains(kPaperTable3RollAfter)) << f << " " << model::ChannelName(i);
    }
    for (const auto& g : s.gain_sets) {
      for (int i = 0; i < 6; ++i) EXPECT_TRUE(s.tune->box[i].Contains(g.channel[i])) << f << " " << g.name;
    }
    EXPECT_EQ(s.tune->attainability, s.full_vehicle) << f;
    EXPECT_EQ(s.tune->certificate, s.full_vehicle) << f;
  }
}

TEST(TuneTableTest, AttainabilityDoesNotApplyToThePositionOnlyPlant) {
  std::string text = ScenarioText(tricert::testing::kCase2);
  text += "\n[tune]\nattainability = true\nposition = { c_a = [0.2, 5.0], c_b = [0.6, 10.0], l = [1.0, 20.0], "
          "tau_s = [0.02, 1.0] }\n";
  const std::string msg = LoadError(text, "case2_tune.toml");
  EXPECT_TRUE(Contains(msg, "tune.attainability does not apply")) << msg;
  EXPECT_TRUE(Contains(msg, PositionOf(text, "true", "case2_tune.toml"))) << msg;
}

}  // namespace
}  // namespace tricert::optimize
