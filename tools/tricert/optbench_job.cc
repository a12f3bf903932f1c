#include "tools/tricert/optbench_job.h"

#include <chrono>
#include <cstdio>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/errors.h"
#include "common/interrupt.h"
#include "common/output_folder.h"
#include "common/parallel.h"
#include "common/validate.h"
#include "optimize/benchmark_functions.h"
#include "optimize/peers.h"
#include "reports/optbench_writer.h"

namespace tricert::cli {

namespace {

/// "text" in double quotes, as the messages print a name (appended, not by operator+: GCC 12's
/// -Wrestrict misfires on "\"" + std::string(...)).
std::string Quoted(std::string_view text) {
  std::string q = "\"";
  q.append(text);
  q += '"';
  return q;
}

/// The comma-separated items of a flag, spaces around them dropped; an empty item is an error.
std::vector<std::string> SplitList(std::string_view flag, const std::string& text) {
  std::vector<std::string> items;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const auto first = item.find_first_not_of(' '), last = item.find_last_not_of(' ');
    item = first == std::string::npos ? "" : item.substr(first, last - first + 1);
    if (item.empty()) FailField("", flag, Quoted(text), "a comma-separated list without empty items");
    items.push_back(item);
    if (comma == std::string::npos) return items;
    start = comma + 1;
  }
}

/// A decimal integer in [lo, hi]: digits only (no sign, no exponent, no wrap).
std::int64_t ParseInteger(std::string_view flag, const std::string& text, std::int64_t lo, std::int64_t hi) {
  const bool digits = !text.empty() && text.size() <= 18 && text.find_first_not_of("0123456789") == std::string::npos;
  if (!digits) FailField("", flag, text, "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  const std::int64_t v = std::stoll(text);
  CheckInteger("", flag, v, lo, hi);
  return v;
}

std::string Join(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

/// --functions' names with the groups expanded.
std::vector<std::string> ParseFunctions(const std::string& text) {
  std::vector<std::string> out;
  for (const std::string& item : SplitList("--functions", text)) {
    const std::vector<std::string>* group = item == "classic"   ? &optimize::ClassicBenchmarkNames()
                                            : item == "cec2014" ? &optimize::Cec2014BenchmarkNames()
                                            : item == "default" ? &optimize::DefaultOptbenchFunctions()
                                            : item == "all"     ? &optimize::BenchmarkNames()
                                                                : nullptr;
    if (group != nullptr) {
      out.insert(out.end(), group->begin(), group->end());
    } else if (optimize::IsBenchmarkName(item)) {
      out.push_back(item);
    } else {
      FailField("", "--functions", Quoted(item),
                "one of " + Join(optimize::ClassicBenchmarkNames()) +
                    ", cec14_f1 ... cec14_f30, or a group: classic, cec2014, default, all");
    }
  }
  return out;
}

/// The flag of an OptbenchOptions field.
std::string FlagOf(const std::string& field) {
  if (field == "budget_per_dim") return "--budget-per-dim";
  return "--" + field;
}

}  // namespace

optimize::OptbenchOptions OptbenchOptionsFrom(const OptbenchArgs& a) {
  optimize::OptbenchOptions o = a.quick ? optimize::QuickOptbenchOptions() : optimize::DefaultOptbenchOptions();
  if (!a.seeds.empty()) o.seeds = static_cast<int>(ParseInteger("--seeds", a.seeds, 1, 1000));
  if (!a.budget_per_dim.empty()) o.budget_per_dim = ParseInteger("--budget-per-dim", a.budget_per_dim, 1, 1000000);
  if (!a.threads.empty()) o.threads = static_cast<int>(ParseInteger("--threads", a.threads, 1, 64));
  if (!a.dims.empty()) {
    o.dims.clear();
    std::string dims;
    for (int d : optimize::kBenchmarkDims) dims += (dims.empty() ? "" : ", ") + std::to_string(d);
    for (const std::string& item : SplitList("--dims", a.dims)) {
      const bool digits = item.size() <= 3 && item.find_first_not_of("0123456789") == std::string::npos;
      const int d = digits ? std::stoi(item) : -1;
      bool known = false;
      for (int k : optimize::kBenchmarkDims) known = known || k == d;
      if (!known) FailField("", "--dims", item, "one of " + dims);
      o.dims.push_back(d);
    }
  }
  if (!a.functions.empty()) o.functions = ParseFunctions(a.functions);
  if (!a.algorithms.empty()) {
    o.algorithms = SplitList("--algorithms", a.algorithms);
    for (const auto& name : o.algorithms) {
      if (!optimize::IsAlgorithmName(name)) {
        FailField("", "--algorithms", Quoted(name), "one of " + Join(optimize::AlgorithmNames()));
      }
    }
  }
  try {
    optimize::ValidateOrThrow(o, "");
  } catch (const ConfigError& e) {  // the same message, naming the flag instead of the field
    ConfigErrorInfo info = e.info();
    if (info.field.empty()) throw;
    info.field = FlagOf(info.field);
    throw ConfigError(std::move(info));
  }
  return o;
}

int RunOptbench(const OptbenchArgs& a) {
  if (a.out.empty()) throw ConfigError("--out = \"\": expected a folder");
  optimize::OptbenchOptions o = OptbenchOptionsFrom(a);
  OutputFolder folder(a.out);
  for (const auto& p : folder.cleaned()) std::fprintf(stderr, "tricert: removed the stale '%s'\n", p.string().c_str());
  const std::size_t runs = o.functions.size() * o.dims.size() * o.algorithms.size() * static_cast<std::size_t>(o.seeds);
  const int threads = ThreadCount(o.threads);
  std::fprintf(stderr, "optbench: %zu functions x %zu dims x %zu algorithms x %d seeds = %zu runs of %lld D evaluations, %d threads\n",
               o.functions.size(), o.dims.size(), o.algorithms.size(), o.seeds, runs,
               static_cast<long long>(o.budget_per_dim), threads);
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&t0] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  double last_report = 0.0;
  o.cancel = &InterruptFlag();
  o.progress = [&](std::size_t done, std::size_t total) {
    const double t = elapsed();
    if (done == total || t - last_report >= 30.0) {
      last_report = t;
      std::fprintf(stderr, "optbench: %zu of %zu runs (%.0f%%) in %.0f s\n", done, total,
                   100.0 * static_cast<double>(done) / static_cast<double>(total), t);
    }
  };
  const optimize::OptbenchResult r = optimize::RunOptbench(o);
  const std::string md = reports::OptbenchRanksMarkdown(r);
  std::vector<std::pair<std::string, std::string>> files = {
      {"optbench.json", reports::OptbenchJson(r).dump(2) + "\n"},
      {"summary.csv", reports::OptbenchSummaryCsv(r)},
      {"ranks.md", md},
      {"convergence.csv", reports::OptbenchConvergenceCsv(r)}};
  for (auto& plot : reports::RenderOptbenchPlots(r, threads)) files.push_back(std::move(plot));
  folder.Commit(files);
  std::fputs(md.c_str(), stdout);
  std::printf("\n  %zu runs in %.1f s (%d threads); wrote %s/optbench.json, summary.csv, ranks.md, convergence.csv and %zu "
              "convergence plots\n", runs, elapsed(), threads, a.out.c_str(), files.size() - 4);
  return 0;
}

}  // namespace tricert::cli
