#include "tools/tricert/tune_job.h"

#include <CLI/CLI.hpp>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "common/errors.h"
#include "common/interrupt.h"
#include "common/output_folder.h"
#include "common/parallel.h"
#include "common/validate.h"
#include "model/control_plant.h"
#include "optimize/tuning.h"
#include "reports/tune_writer.h"
#include "sim/scenario.h"

namespace tricert::cli {

namespace {

/// An integer flag: digits only (no sign, no wrap), in [lo, hi] (CheckInteger's message).
std::int64_t ParseInteger(const std::string& flag, const std::string& text, std::int64_t lo, std::int64_t hi) {
  const bool digits = !text.empty() && text.size() <= 19 && text.find_first_not_of("0123456789") == std::string::npos;
  errno = 0;
  const unsigned long long v = digits ? std::strtoull(text.c_str(), nullptr, 10) : 0;
  if (!digits || errno == ERANGE || v > static_cast<unsigned long long>(std::numeric_limits<std::int64_t>::max())) {
    FailField("", flag, text, "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  CheckInteger("", flag, static_cast<std::int64_t>(v), lo, hi);
  return static_cast<std::int64_t>(v);
}

/// A word of the reproducing command, quoted for a POSIX shell when it needs it.
std::string ShellWord(const std::string& w) {
  if (!w.empty() && w.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_./=:+-") ==
                        std::string::npos) {
    return w;
  }
  std::string q = "'";
  for (char c : w) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

void AddTuneCommand(CLI::App& app, TuneArgs* a) {
  auto* t = app.add_subcommand("tune", "Tune the gains of one channel or all with the (improved) Aquila Optimizer against "
                                       "the scenario's [tune] objective; write gains.toml, tune.json, convergence.csv and "
                                       ".svg, table3.md");
  t->add_option("scenario", a->scenario, "Scenario TOML file with a [tune] table")->required();
  t->add_option("--channel", a->channel, "altitude | x | y | roll | pitch | yaw | all (default all: roll, pitch, yaw, "
                                         "then altitude, x, y)");
  t->add_option("--budget", a->budget_text, "Evaluations (flights) per channel, in [1, 10^7] (default: the [tune] budget)");
  t->add_option("--seed", a->seed_text, "Optimiser seed, an integer in [0, 2^63 - 1] (default: the [tune] seed)");
  t->add_option("--threads", a->threads_text, "Evaluation threads, in [1, 64] (default: the machine's hardware threads); "
                                              "the tuned gains do not depend on it");
  t->add_option("--algorithm", a->algorithm, "IAO (the paper's chaotic elite opposition initialisation, default) | AO");
  t->add_option("--name", a->name, "Name of the tuned gain set in gains.toml (default IAOBS)");
  t->add_option("--out", a->out, "Output folder")->required();
}

void CheckTuneArgs(TuneArgs* a) {
  CheckChoice("", "--channel", a->channel, {"altitude", "x", "y", "roll", "pitch", "yaw", "all"});
  CheckChoice("", "--algorithm", a->algorithm, {"IAO", "AO"});
  ValidateName(a->name, "--name");
  if (a->out.empty()) FailField("", "--out", "\"\"", "a folder");
  if (!a->budget_text.empty()) a->budget = ParseInteger("--budget", a->budget_text, 1, 10000000);
  if (!a->seed_text.empty()) {
    a->seed = static_cast<std::uint64_t>(ParseInteger("--seed", a->seed_text, 0, std::numeric_limits<std::int64_t>::max()));
  }
  if (!a->threads_text.empty()) a->threads = static_cast<int>(ParseInteger("--threads", a->threads_text, 1, 64));
}

int RunTune(const TuneArgs& a) {
  const sim::Scenario s = sim::LoadScenario(a.scenario);
  if (!s.tune) {
    throw ConfigError(a.scenario + ": no [tune] table: expected one with the search boxes of the gains "
                      "(scenarios/README.md, [tune])");
  }
  std::vector<int> channels;
  if (a.channel == "all") {
    channels = optimize::TuneOrder(s);
  } else {
    for (int i = 0; i < s.NumChannels(); ++i) {
      if (a.channel == model::ChannelName(i)) channels.push_back(i);
    }
    if (channels.empty()) {
      FailField("", "--channel", a.channel, "a channel this scenario flies (plant = \"position_only\": altitude, x, y, all)");
    }
  }
  if (a.name == s.tune->before) {
    FailField("", "--name", "\"" + a.name + "\"",
              "a name other than the before set's (tune.before = \"" + s.tune->before + "\"), which it is compared with");
  }
  // The folder is taken before the search (a second writer is refused now, not after it).
  OutputFolder folder(a.out);
  for (const auto& p : folder.cleaned()) std::fprintf(stderr, "tricert: removed the stale '%s'\n", p.string().c_str());
  optimize::TuneOptions o;
  o.budget = a.budget;
  o.seed = a.seed;
  o.threads = ThreadCount(a.threads);
  o.init = a.algorithm == "AO" ? optimize::Initialisation::kRandom : optimize::Initialisation::kChaoticEliteOpposition;
  o.cancel = &InterruptFlag();
  const optimize::TuneResult r = optimize::Tune(s, channels, o, a.name);

  reports::TuneProvenance p;
  p.scenario_file = a.scenario;
  p.threads = o.threads;
  // Every setting explicit, so the command reproduces the gains whatever the defaults become.
  const auto budget = r.channels.empty() ? s.tune->budget : r.channels.front().budget;
  const auto seed = r.channels.empty() ? s.tune->seed : r.channels.front().seed;
  for (const std::string& w : {std::string("tricert"), std::string("tune"), a.scenario, std::string("--channel"), a.channel,
                               std::string("--budget"), std::to_string(budget), std::string("--seed"), std::to_string(seed),
                               std::string("--algorithm"), a.algorithm, std::string("--name"), a.name,
                               std::string("--threads"), std::to_string(o.threads), std::string("--out"), a.out}) {
    p.command += (p.command.empty() ? "" : " ") + ShellWord(w);
  }
  folder.Commit(reports::TuneOutputFiles(s, r, p));
  std::fputs(reports::TuneText(s, r, a.out).c_str(), stdout);
  return 0;
}

}  // namespace tricert::cli
