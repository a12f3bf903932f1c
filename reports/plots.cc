#include "reports/plots.h"

#include <cmath>
#include <fstream>
#include <functional>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "common/output_folder.h"
#include "common/parallel.h"
#include "common/validate.h"
#include "reports/gnuplot.h"

namespace tricert::reports {

namespace {

using json = nlohmann::ordered_json;
namespace fs = std::filesystem;

constexpr const char* kHeader =
    "set terminal svg size 1000,560 dynamic noenhanced font 'sans,11' background rgb 'white'\n"
    "set datafile separator ','\n"
    "set grid\n"
    "set key top right font ',9' opaque box\n";

/// A flight's data file as the script reads it, with its columns.
struct Data {
  std::string quoted;            ///< the absolute path as a gnuplot string
  std::set<std::string> columns;
  std::string label;             ///< the flight's controller
};

[[noreturn]] void Fail(const json& plot, const std::string& what) {
  throw IoError("plot '" + plot.value("id", std::string("?")) + "': " + what);
}

Data Open(const json& plot, const json& flight, const fs::path& root) {
  const std::string rel = flight.at("trajectory_csv").get<std::string>();
  const fs::path p = PathUnder(root, rel);  // a name from the document stays under its folder
  std::ifstream in(p);
  std::string header;
  if (!in || !std::getline(in, header)) Fail(plot, "cannot read its data " + p.string());
  Data d;
  std::stringstream ss(header);
  for (std::string c; std::getline(ss, c, ',');) d.columns.insert(c);
  d.quoted = GnuplotQuote(fs::absolute(p).lexically_normal().string());
  d.label = flight.at("controller").get<std::string>();
  return d;
}

const std::string& Need(const json& plot, const Data& d, const std::string& column) {
  if (d.columns.count(column) == 0) Fail(plot, "its data has no column '" + column + "'");
  return column;
}

std::string Using(const std::string& x, const std::string& y) { return "using '" + x + "':'" + y + "'"; }
std::string UsingAbs(const std::string& x, const std::string& y) { return "using '" + x + "':(abs(column('" + y + "')))"; }

std::string Layout(std::size_t n) {
  const std::size_t cols = n <= 3 ? n : 3;
  const std::size_t rows = (n + cols - 1) / cols;
  return "set multiplot layout " + std::to_string(rows) + "," + std::to_string(cols) + " title " ;
}

std::string Num(double v) { return FormatNumber(v); }

std::string Script(const json& doc, const json& plot, const fs::path& root) {
  const std::string kind = plot.at("kind").get<std::string>();
  const std::string title = GnuplotQuote(plot.at("title").get<std::string>());
  const json& flights = doc.at("flights");
  std::vector<Data> data;
  std::vector<const json*> fl;
  for (const auto& i : plot.at("flights")) {
    const json& f = flights.at(i.get<std::size_t>());
    fl.push_back(&f);
    data.push_back(Open(plot, f, root));
  }
  std::string s = kHeader;
  if (kind == "trajectory" || kind == "trajectory_3view") {
    if (data.empty()) Fail(plot, "no flight");
    s += "set multiplot layout 1,2 title " + title + "\n";
    s += "set title 'top view'\nset xlabel 'x [m]'\nset ylabel 'y [m]'\nplot ";
    for (std::size_t k = 0; k < data.size(); ++k) {
      s += data[k].quoted + " " + Using(Need(plot, data[k], "x_m"), Need(plot, data[k], "y_m")) + " with lines lw 1.5 title " +
           GnuplotQuote(data[k].label) + ", ";
    }
    s += data[0].quoted + " " + Using(Need(plot, data[0], "ref_x"), Need(plot, data[0], "ref_y")) +
         " with lines dt 2 lc rgb 'black' title 'reference'\n";
    s += "set title 'altitude'\nset xlabel 't [s]'\nset ylabel 'h [m]'\nplot ";
    for (std::size_t k = 0; k < data.size(); ++k) {
      s += data[k].quoted + " " + Using("t_s", Need(plot, data[k], "h_m")) + " with lines lw 1.5 title " + GnuplotQuote(data[k].label) + ", ";
    }
    s += data[0].quoted + " " + Using("t_s", Need(plot, data[0], "ref_altitude")) + " with lines dt 2 lc rgb 'black' title 'reference'\n";
    return s + "unset multiplot\n";
  }
  if (kind == "tracking_errors" || kind == "barrier" || kind == "lyapunov" || kind == "observer") {
    if (data.empty()) Fail(plot, "no flight");
    const json& channels = fl[0]->at("channels");
    s += Layout(channels.size()) + title + "\nset xlabel 't [s]'\n";
    if (kind == "lyapunov") s += "set logscale y\nset format y '%.0e'\n";
    for (const auto& ch : channels) {
      const std::string name = ch.at("name").get<std::string>(), unit = ch.at("unit").get<std::string>();
      s += "set title " + GnuplotQuote(name) + "\n";
      if (kind == "tracking_errors") {
        s += "set ylabel " + GnuplotQuote("e1 [" + unit + "]") + "\nplot ";
        for (std::size_t k = 0; k < data.size(); ++k) {
          s += std::string(k ? ", " : "") + data[k].quoted + " " + Using("t_s", Need(plot, data[k], "e1_" + name)) +
               " with lines title " + GnuplotQuote(data[k].label);
        }
        s += "\n";
      } else if (kind == "barrier") {
        const double kb = ch.at("kb").get<double>();
        s += "set ylabel " + GnuplotQuote("|e1| [" + unit + "]") + "\nset yrange [0:" + Num(1.15 * kb) + "]\nplot " + data[0].quoted +
             " " + UsingAbs("t_s", Need(plot, data[0], "e1_" + name)) + " with lines lw 1.5 title '|e1|', " + Num(kb) +
             " with lines lw 2 lc rgb 'red' title 'kb'";
        if (fl[0]->at("envelopes").get<bool>()) {
          s += ", " + data[0].quoted + " " + Using("t_s", Need(plot, data[0], "e1_bound_" + name)) +
               " with lines dt 2 lc rgb 'dark-green' title 'Lyapunov-implied bound'";
        }
        s += "\nset autoscale y\n";
      } else if (kind == "lyapunov") {
        s += "set ylabel 'V'\nplot " + data[0].quoted + " " + Using("t_s", Need(plot, data[0], "V_" + name)) +
             " with lines lw 1.5 title 'V(t)', " + data[0].quoted + " " + Using("t_s", Need(plot, data[0], "B_" + name)) +
             " with lines dt 2 lc rgb 'red' title 'envelope B(t)'\n";
      } else {
        s += "set ylabel " + GnuplotQuote("d [" + unit + "/s^2]") + "\nplot " + data[0].quoted + " " +
             Using("t_s", Need(plot, data[0], "d_" + name)) + " with lines lw 1.5 lc rgb 'black' title 'true d', " + data[0].quoted +
             " " + Using("t_s", Need(plot, data[0], "dhat_" + name)) + " with lines lc rgb 'blue' title 'estimate dhat'\n";
      }
    }
    return s + "unset multiplot\n";
  }
  if (kind == "actuators") {
    if (data.empty()) Fail(plot, "no flight");
    const json& f = *fl[0];
    s += "set multiplot layout 2,2 title " + title + "\nset xlabel 't [s]'\n";
    const double thrust = f.at("thrust_limit_N").get<double>();
    s += "set title 'thrust u1'\nset ylabel 'N'\nplot " + data[0].quoted + " " + Using("t_s", Need(plot, data[0], "u1_N")) +
         " with lines lw 1.5 title 'u1', " + Num(thrust) + " with lines lw 2 lc rgb 'red' title 'limit'\n";
    if (f.at("plant").get<std::string>() == "position_only") {
      // the position-only plant has no attitude: its inputs are the thrust direction's ux, uy
      for (const char* col : {"ux", "uy"}) {
        s += std::string("set title ") + GnuplotQuote(col) + "\nset ylabel ''\nplot " + data[0].quoted + " " +
             Using("t_s", Need(plot, data[0], col)) + " with lines lw 1.5 title " + GnuplotQuote(col) + "\n";
      }
      return s + "unset multiplot\n";
    }
    const char* cols[] = {"mx_Nm", "my_Nm", "mz_Nm"};
    for (int i = 0; i < 3; ++i) {
      const json& lim = f.at("moment_limit_Nm").at(i);
      s += std::string("set title ") + GnuplotQuote(std::string("moment ") + "xyz"[i] + (lim.is_null() ? " (no limit in this model)" : "")) +
           "\nset ylabel 'N m'\nplot " + data[0].quoted + " " + Using("t_s", Need(plot, data[0], cols[i])) + " with lines lw 1.5 title " +
           GnuplotQuote(cols[i]);
      if (!lim.is_null()) {
        s += ", " + Num(lim.get<double>()) + " with lines lw 2 lc rgb 'red' title 'limit', " + Num(-lim.get<double>()) +
             " with lines lw 2 lc rgb 'red' notitle";
      }
      s += "\n";
    }
    return s + "unset multiplot\n";
  }
  if (kind == "mc_histogram") {
    const json& hist = plot.at("histograms");
    if (hist.empty()) Fail(plot, "no histogram");
    s += Layout(hist.size()) + title + "\nset style fill solid 0.6\nset xlabel 'max |e1|/kb'\nset ylabel 'runs'\n";
    for (std::size_t h = 0; h < hist.size(); ++h) {
      const json& x = hist[h];
      const double lo = x.at("bin_lo").get<double>(), hi = x.at("bin_hi").get<double>();
      const auto& bins = x.at("bins");
      const double w = bins.size() > 0 && hi > lo ? (hi - lo) / static_cast<double>(bins.size()) : 0.01;
      std::string block = "$H" + std::to_string(h) + " << EOD\n";
      for (std::size_t b = 0; b < bins.size(); ++b) {
        block += Num(lo + (static_cast<double>(b) + 0.5) * w) + "," + std::to_string(bins[b].get<std::uint64_t>()) + "\n";
      }
      s += block + "EOD\n";
      std::string ci;
      if (!x.at("violation").is_null()) {
        const json& v = x.at("violation");
        ci = ": " + std::to_string(v.at("x").get<std::uint64_t>()) + "/" + std::to_string(v.at("n").get<std::uint64_t>()) +
             " crossed, 95% CI [" + FormatMeasured(v.at("lower").get<double>(), 3) + ", " + FormatMeasured(v.at("upper").get<double>(), 3) + "]";
      }
      s += "set title " + GnuplotQuote(x.at("channel").get<std::string>() + ci) + "\nset boxwidth " + Num(0.9 * w) +
           "\nplot $H" + std::to_string(h) + " using 1:2 with boxes title 'runs'\n";
    }
    return s + "unset multiplot\n";
  }
  if (kind == "ulps_histogram") {
    // Bin 0: exactly 0; bin 1: (0, 1]; bin k: (2^(k-2), 2^(k-1)] ulps (firmware/numerics.h).
    const json& hist = plot.at("histograms");
    if (hist.empty()) Fail(plot, "no histogram");
    s += Layout(hist.size()) + title +
         "\nset style fill solid 0.6\nset xlabel 'error: at most 2^x ulps (x = -1: exact)'\nset ylabel 'inputs'\n"
         "set logscale y\nset yrange [0.8:*]\nunset key\n";
    for (std::size_t h = 0; h < hist.size(); ++h) {
      const json& x = hist[h];
      const auto& bins = x.at("bins");
      std::string block = "$U" + std::to_string(h) + " << EOD\n";
      for (std::size_t b = 0; b < bins.size(); ++b) {
        const auto n = bins[b].get<std::uint64_t>();
        if (n > 0) block += std::to_string(static_cast<int>(b) - 1) + "," + std::to_string(n) + "\n";
      }
      s += block + "EOD\n";
      s += "set title " + GnuplotQuote(x.at("type").get<std::string>() + " " + x.at("output").get<std::string>()) +
           "\nset boxwidth 0.8\nplot $U" + std::to_string(h) + " using 1:2 with boxes notitle\n";
    }
    return s + "unset multiplot\n";
  }
  if (kind == "convergence") {
    // An optimiser's convergence (tricert tune): series[].values[k] is the best objective
    // after evaluation k + 1, drawn as steps on a log scale; only the changes (and the last
    // evaluation) are written, so 10^4 evaluations stay a small SVG.
    const json& series = plot.at("series");
    if (series.empty()) Fail(plot, "no series");
    s += "set title " + title + "\nset xlabel 'evaluation'\nset ylabel 'best objective'\nset logscale y\n";
    std::string cmd = "plot ";
    for (std::size_t h = 0; h < series.size(); ++h) {
      const json& values = series[h].at("values");
      std::string block = "$C" + std::to_string(h) + " << EOD\n";
      std::size_t points = 0;
      double last = 0.0;
      for (std::size_t k = 0; k < values.size(); ++k) {
        const double v = values[k].is_number() ? values[k].get<double>() : 0.0;
        if (!(v > 0.0) || !std::isfinite(v)) continue;  // none yet (inf) or not drawable on a log scale
        if (points == 0 || v != last || k + 1 == values.size()) {
          block += std::to_string(k + 1) + "," + Num(v) + "\n";
          ++points;
          last = v;
        }
      }
      if (points == 0) Fail(plot, "series " + std::to_string(h) + " has no finite positive value");
      s += block + "EOD\n";
      cmd += std::string(h ? ", " : "") + "$C" + std::to_string(h) + " using 1:2 with steps lw 1.5 title " +
             GnuplotQuote(series[h].at("title").get<std::string>());
    }
    return s + cmd + "\n";
  }
  Fail(plot, "unknown kind '" + kind + "'");
}

}  // namespace

std::string PlotScript(const json& doc, const json& plot, const fs::path& data_root) {
  try {
    return Script(doc, plot, data_root);
  } catch (const json::exception& e) {
    Fail(plot, std::string("malformed plot entry: ") + e.what());
  } catch (const ConfigError& e) {
    Fail(plot, e.what());
  }
}

void RenderPlots(const json& doc, const fs::path& data_root, const fs::path& out, int threads) {
  const json& plots = doc.at("plots");
  std::vector<std::string> errors(plots.size());
  std::vector<std::function<void()>> tasks;
  for (std::size_t i = 0; i < plots.size(); ++i) {
    tasks.emplace_back([&, i] {
      try {
        const json& p = plots[i];
        const std::string image = RunGnuplot(PlotScript(doc, p, data_root), p.at("id").get<std::string>());
        WriteFileAtomically(PathUnder(out, p.at("file").get<std::string>()), image);
      } catch (const std::exception& e) {
        errors[i] = e.what();
      }
    });
  }
  RunAll(tasks, threads);
  std::string all;
  int failed = 0;
  for (const auto& e : errors) {
    if (e.empty()) continue;
    ++failed;
    all += "\n  " + e;
  }
  if (failed > 0) throw IoError(std::to_string(failed) + " of " + std::to_string(plots.size()) + " plots failed:" + all);
}

}  // namespace tricert::reports
