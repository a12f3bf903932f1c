#include "reports/optbench_writer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include "common/errors.h"
#include "common/parallel.h"
#include "common/validate.h"
#include "optimize/peers.h"
#include "reports/gnuplot.h"

namespace tricert::reports {

namespace {

using json = nlohmann::ordered_json;
using optimize::OptbenchResult;

/// A number for JSON: null when not finite (JSON has no inf).
json Num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string DimName(const OptbenchResult& r, std::size_t d) { return std::to_string(r.options.dims[d]); }

std::string BudgetsText(const OptbenchResult& r) {
  std::string s;
  for (std::size_t d = 0; d < r.options.dims.size(); ++d) {
    s += (d ? ", " : "") + std::to_string(r.budgets[d]) + " at D = " + DimName(r, d);
  }
  return s;
}

std::string Rank(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

std::string IaoVsAoText(int outcome) {
  return outcome > 0 ? "IAO better" : outcome < 0 ? "IAO worse" : "no significant difference";
}

}  // namespace

std::string FormatError(double e) {
  if (e == 0.0) return "0";
  if (!std::isfinite(e)) return e > 0 ? "inf" : "nan";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2e", e);
  return buf;
}

json OptbenchJson(const OptbenchResult& r) {
  const auto& o = r.options;
  json j;
  j["schema"] = "tricert.optbench/1";
  json settings;
  settings["functions"] = o.functions;
  settings["dims"] = o.dims;
  settings["algorithms"] = o.algorithms;
  settings["seeds"] = o.seeds;
  settings["budget_per_dim"] = o.budget_per_dim;
  json budgets = json::object();
  for (std::size_t d = 0; d < o.dims.size(); ++d) budgets[DimName(r, d)] = r.budgets[d];
  settings["budgets"] = budgets;
  settings["error_floor"] = optimize::kErrorFloor;
  settings["error"] = "f_best - f*, 0 below error_floor (CEC 2014 rule)";
  settings["quartiles"] = "linear interpolation between order statistics (type 7)";
  settings["rank"] = "per function and dim, by median error, 1 = best, ties averaged";
  settings["iao_vs_ao_test"] =
      "Wilcoxon rank-sum (Mann-Whitney U), two-sided, normal approximation with tie and continuity corrections, 5%; "
      "signed-rank on the seed pairs beside it";
  j["settings"] = settings;
  json functions = json::array();
  for (const auto& p : r.problems) {
    functions.push_back({{"name", p.name},
                         {"dim", p.dim},
                         {"description", p.description},
                         {"f_star", p.f_star},
                         {"lower", p.box.lower.front()},
                         {"upper", p.box.upper.front()}});
  }
  j["functions"] = functions;
  json algorithms = json::array();
  for (const auto& a : o.algorithms) {
    json pop = json::object();
    for (int d : o.dims) pop[std::to_string(d)] = optimize::AlgorithmPopulation(a, d);
    algorithms.push_back({{"name", a}, {"description", optimize::AlgorithmDescription(a)}, {"population", pop}});
  }
  j["algorithms"] = algorithms;
  const std::size_t ns = static_cast<std::size_t>(o.seeds);
  json cells = json::array();
  for (std::size_t k = 0; k < r.cells.size(); ++k) {
    const auto& c = r.cells[k];
    json errors = json::array(), best = json::array();
    for (std::size_t s = 0; s < ns; ++s) {
      const auto& run = r.runs[k * ns + s];
      errors.push_back(Num(run.error));
      best.push_back(Num(run.best_f));
    }
    cells.push_back({{"function", o.functions[c.function]},
                     {"dim", o.dims[c.dim]},
                     {"algorithm", o.algorithms[c.algorithm]},
                     {"median", Num(c.error.median)},
                     {"q1", Num(c.error.q1)},
                     {"q3", Num(c.error.q3)},
                     {"min", Num(c.error.min)},
                     {"max", Num(c.error.max)},
                     {"rank", c.rank},
                     {"errors", errors},
                     {"best_f", best}});
  }
  j["statistics"] = cells;
  json mean_rank = json::object();
  for (std::size_t d = 0; d < o.dims.size(); ++d) {
    json m = json::object();
    for (std::size_t a = 0; a < o.algorithms.size(); ++a) m[o.algorithms[a]] = r.mean_rank[d][a];
    mean_rank[DimName(r, d)] = m;
  }
  json all = json::object();
  for (std::size_t a = 0; a < o.algorithms.size(); ++a) all[o.algorithms[a]] = r.overall_mean_rank[a];
  mean_rank["all"] = all;
  j["mean_rank"] = mean_rank;
  json versus = json::array();
  int better = 0, worse = 0, same = 0;
  for (const auto& v : r.iao_vs_ao) {
    (v.outcome > 0 ? better : v.outcome < 0 ? worse : same) += 1;
    versus.push_back({{"function", o.functions[v.function]},
                      {"dim", o.dims[v.dim]},
                      {"median_iao", Num(v.median_iao)},
                      {"median_ao", Num(v.median_ao)},
                      {"rank_sum", {{"u", v.rank_sum.statistic}, {"z", v.rank_sum.z}, {"p", v.rank_sum.p}}},
                      {"signed_rank",
                       {{"w_plus", v.signed_rank.statistic}, {"n", v.signed_rank.n}, {"z", v.signed_rank.z}, {"p", v.signed_rank.p}}},
                      {"result", IaoVsAoText(v.outcome)}});
  }
  j["iao_vs_ao"] = versus;
  j["iao_vs_ao_count"] = {{"iao_better", better}, {"iao_worse", worse}, {"no_significant_difference", same}};
  json timing;
  timing["wall_s"] = r.wall_s;
  json cpu = json::object();
  for (std::size_t a = 0; a < o.algorithms.size(); ++a) {
    double s = 0.0;
    for (const auto& c : r.cells) {
      if (c.algorithm == a) s += c.cpu_s;
    }
    cpu[o.algorithms[a]] = s;
  }
  timing["run_s_per_algorithm"] = cpu;
  timing["note"] = "wall times: the only part of this file that changes from one run to the next";
  j["timing"] = timing;
  return j;
}

std::string OptbenchSummaryCsv(const OptbenchResult& r) {
  const auto& o = r.options;
  std::string s = "function,dim,algorithm,f_star,budget,runs,median_error,q1_error,q3_error,min_error,max_error,rank\n";
  for (const auto& c : r.cells) {
    const auto& p = r.Problem(c.function, c.dim);
    s += o.functions[c.function] + "," + std::to_string(o.dims[c.dim]) + "," + o.algorithms[c.algorithm] + "," +
         FormatNumber(p.f_star) + "," + std::to_string(r.budgets[c.dim]) + "," + std::to_string(o.seeds) + "," +
         FormatNumber(c.error.median) + "," + FormatNumber(c.error.q1) + "," + FormatNumber(c.error.q3) + "," +
         FormatNumber(c.error.min) + "," + FormatNumber(c.error.max) + "," + FormatNumber(c.rank) + "\n";
  }
  return s;
}

std::string OptbenchRanksMarkdown(const OptbenchResult& r) {
  const auto& o = r.options;
  const std::size_t nf = o.functions.size(), na = o.algorithms.size();
  std::string header = "| function |", rule = "|---|";
  for (const auto& a : o.algorithms) {
    header += " " + a + " |";
    rule += "---:|";
  }
  std::string s = "# Optimiser benchmark: median final error f_best - f* over " + std::to_string(o.seeds) + " seeds\n\n";
  s += "Every run has the same budget, " + std::to_string(o.budget_per_dim) + " D function evaluations (" + BudgetsText(r) +
       "); errors below " + FormatNumber(optimize::kErrorFloor) +
       " count as 0 (CEC 2014 rule). The classic functions are shifted and rotated (optimum never at the origin or the "
       "box centre); cec14_fN is CEC 2014 function N (pagmo2). Rank: per function, the algorithms ranked by median error "
       "(1 = best, ties averaged); bold: the best median of the row.\n";
  for (std::size_t d = 0; d < o.dims.size(); ++d) {
    s += "\n## D = " + DimName(r, d) + "\n\n" + header + "\n" + rule + "\n";
    for (std::size_t f = 0; f < nf; ++f) {
      double best = r.Cell(f, d, 0).error.median;
      for (std::size_t a = 1; a < na; ++a) best = std::min(best, r.Cell(f, d, a).error.median);
      s += "| " + o.functions[f] + " |";
      for (std::size_t a = 0; a < na; ++a) {
        const double m = r.Cell(f, d, a).error.median;
        s += m == best ? " **" : " ";
        s += FormatError(m);
        s += m == best ? "** |" : " |";
      }
      s += "\n";
    }
    s += "| mean rank |";
    for (std::size_t a = 0; a < na; ++a) s.append(" ").append(Rank(r.mean_rank[d][a])).append(" |");
    s += "\n";
  }
  s += "\n## Mean rank over every function and dimension\n\n|   |";
  for (const auto& a : o.algorithms) s += " " + a + " |";
  s += "\n|---|";
  for (std::size_t a = 0; a < na; ++a) s += "---:|";
  s += "\n| mean rank |";
  for (std::size_t a = 0; a < na; ++a) s.append(" ").append(Rank(r.overall_mean_rank[a])).append(" |");
  s += "\n";
  if (!r.iao_vs_ao.empty()) {
    s += "\n## IAO against AO\n\nWilcoxon rank-sum test (Mann-Whitney U) of the final errors over the " + std::to_string(o.seeds) +
         " seeds, two-sided, normal approximation with tie and continuity corrections, at 5%; the signed-rank test on "
         "the seed pairs (same initial random population) beside it.\n\n"
         "| function | D | median IAO | median AO | p rank-sum | p signed-rank | result |\n|---|---:|---:|---:|---:|---:|---|\n";
    int better = 0, worse = 0, same = 0;
    for (const auto& v : r.iao_vs_ao) {
      (v.outcome > 0 ? better : v.outcome < 0 ? worse : same) += 1;
      s += "| " + o.functions[v.function] + " | " + DimName(r, v.dim) + " | " + FormatError(v.median_iao) + " | " +
           FormatError(v.median_ao) + " | " + FormatMeasured(v.rank_sum.p, 2) + " | " + FormatMeasured(v.signed_rank.p, 2) +
           " | " + IaoVsAoText(v.outcome) + " |\n";
    }
    s += "\nIAO better on " + std::to_string(better) + ", worse on " + std::to_string(worse) +
         ", no significant difference on " + std::to_string(same) + " of " + std::to_string(r.iao_vs_ao.size()) +
         " (function, D) pairs.\n";
  }
  return s;
}

std::string OptbenchConvergenceCsv(const OptbenchResult& r) {
  const auto& o = r.options;
  std::string s = "function,dim,algorithm,evaluations,median_error,q1_error,q3_error\n";
  for (const auto& c : r.cells) {
    const std::string key = o.functions[c.function] + "," + std::to_string(o.dims[c.dim]) + "," + o.algorithms[c.algorithm] + ",";
    for (std::size_t k = 0; k < r.checkpoints[c.dim].size(); ++k) {
      s += key + std::to_string(r.checkpoints[c.dim][k]) + "," + FormatNumber(c.median_curve[k]) + "," +
           FormatNumber(c.q1_curve[k]) + "," + FormatNumber(c.q3_curve[k]) + "\n";
    }
  }
  return s;
}

std::string OptbenchPlotName(const OptbenchResult& r, std::size_t function, std::size_t dim) {
  return "convergence_" + r.options.functions[function] + "_d" + DimName(r, dim) + ".svg";
}

std::string OptbenchPlotScript(const OptbenchResult& r, std::size_t function, std::size_t dim) {
  const auto& o = r.options;
  const auto& p = r.Problem(function, dim);
  std::string s =
      "set terminal svg size 900,560 dynamic noenhanced font 'sans,11' background rgb 'white'\n"
      "set datafile separator ','\nset grid\nset key outside right font ',10'\nset logscale xy\nset format y '%.0e'\n"
      "set xlabel 'function evaluations'\n";
  s += "set ylabel " + GnuplotQuote("median best error f - f* over " + std::to_string(o.seeds) + " seeds (below " +
                                    FormatNumber(optimize::kErrorFloor) + " drawn at it)") + "\n";
  s += "set title " + GnuplotQuote(p.description + " (" + p.name + "), D = " + DimName(r, dim) + ", budget " +
                                   std::to_string(r.budgets[dim])) + "\n";
  std::string plot;
  for (std::size_t a = 0; a < o.algorithms.size(); ++a) {
    const auto& c = r.Cell(function, dim, a);
    std::string block;
    for (std::size_t k = 0; k < r.checkpoints[dim].size(); ++k) {
      const double v = c.median_curve[k];
      if (!std::isfinite(v)) continue;
      block += std::to_string(r.checkpoints[dim][k]) + "," + FormatNumber(std::max(v, optimize::kErrorFloor)) + "\n";
    }
    if (block.empty()) continue;
    const std::string name = "$A" + std::to_string(a);
    s += name + " << EOD\n" + block + "EOD\n";
    const bool ours = o.algorithms[a] == "IAO" || o.algorithms[a] == "AO";
    plot += std::string(plot.empty() ? "plot " : ", ") + name + " using 1:2 with lines lw " + (ours ? "3" : "1.5") + " title " +
            GnuplotQuote(o.algorithms[a]);
  }
  if (plot.empty()) throw IoError("plot '" + OptbenchPlotName(r, function, dim) + "': no finite median error");
  return s + plot + "\n";
}

std::vector<std::pair<std::string, std::string>> RenderOptbenchPlots(const OptbenchResult& r, int threads) {
  const std::size_t nf = r.options.functions.size(), nd = r.options.dims.size();
  std::vector<std::pair<std::string, std::string>> out(nf * nd);
  std::vector<std::string> errors(nf * nd);
  std::vector<std::function<void()>> tasks;
  for (std::size_t f = 0; f < nf; ++f) {
    for (std::size_t d = 0; d < nd; ++d) {
      tasks.emplace_back([&, f, d] {
        const std::size_t i = f * nd + d;
        try {
          out[i].first = OptbenchPlotName(r, f, d);
          out[i].second = RunGnuplot(OptbenchPlotScript(r, f, d), out[i].first);
        } catch (const std::exception& e) {
          errors[i] = e.what();
        }
      });
    }
  }
  RunAll(tasks, threads);
  std::string all;
  int failed = 0;
  for (const auto& e : errors) {
    if (e.empty()) continue;
    ++failed;
    all += "\n  " + e;
  }
  if (failed > 0) throw IoError(std::to_string(failed) + " of " + std::to_string(errors.size()) + " plots failed:" + all);
  return out;
}

}  // namespace tricert::reports
