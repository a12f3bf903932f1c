#include "montecarlo/campaign.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include <boost/math/distributions/normal.hpp>
#include <toml++/toml.h>

#include "common/config_reader.h"
#include "common/output_folder.h"
#include "common/rng.h"
#include "common/validate.h"

namespace tricert::montecarlo {

struct BaseDocument {
  toml::table doc;
  std::string text;
};

namespace {

/// One step of a field path: a key, then zero or more array indices ("terms[0]").
struct Segment {
  std::string key;
  std::vector<std::size_t> index;
};

std::vector<Segment> ParsePath(const std::string& field) {
  std::vector<Segment> out;
  std::size_t i = 0;
  const auto bad = [&field](const std::string& why) {
    FailField("", "field", "\"" + field + "\"",
              "a TOML path of a scenario field (keys of A-Z a-z 0-9 _ - joined by '.', array elements as [n]; "
              "\"vehicle.mass_kg\", \"disturbance.altitude[0].cos\"): " + why);
  };
  if (field.empty()) bad("empty");
  while (i <= field.size()) {
    Segment s;
    while (i < field.size() && (std::isalnum(static_cast<unsigned char>(field[i])) || field[i] == '_' || field[i] == '-')) {
      s.key += field[i++];
    }
    if (s.key.empty()) bad("an empty key at character " + std::to_string(i + 1));
    while (i < field.size() && field[i] == '[') {
      std::size_t j = i + 1;
      std::string digits;
      while (j < field.size() && std::isdigit(static_cast<unsigned char>(field[j]))) digits += field[j++];
      if (digits.empty() || digits.size() > 6 || j >= field.size() || field[j] != ']') bad("a bad index at character " + std::to_string(i + 1));
      s.index.push_back(static_cast<std::size_t>(std::stoul(digits)));
      i = j + 1;
    }
    out.push_back(std::move(s));
    if (i == field.size()) break;
    if (field[i] != '.') bad("unexpected '" + std::string(1, field[i]) + "' at character " + std::to_string(i + 1));
    ++i;
  }
  return out;
}

/// The node at the path, or nullptr.
const toml::node* Find(const toml::table& root, const std::vector<Segment>& path) {
  const toml::node* cur = &root;
  for (const Segment& s : path) {
    const toml::table* t = cur->as_table();
    if (t == nullptr) return nullptr;
    cur = t->get(s.key);
    for (std::size_t k : s.index) {
      const toml::array* a = cur != nullptr ? cur->as_array() : nullptr;
      if (a == nullptr || k >= a->size()) return nullptr;
      cur = a->get(k);
    }
    if (cur == nullptr) return nullptr;
  }
  return cur;
}

/// The value as a TOML node: an integer where the base has one and the number is integral.
template <typename Sink>
void Put(const Value& v, const toml::node* old, Sink&& sink) {
  if (const auto* s = std::get_if<std::string>(&v)) {
    sink(toml::value<std::string>(*s));
    return;
  }
  const double x = std::get<double>(v);
  if (old != nullptr && old->is_integer() && std::nearbyint(x) == x && std::abs(x) < 9e18) {
    sink(toml::value<std::int64_t>(static_cast<std::int64_t>(x)));
  } else {
    sink(toml::value<double>(x));
  }
}

/// Writes the value at the path; missing tables on the way are created. Throws ConfigError
/// when the path runs through a value that is not a table or an array index that is absent.
void SetAt(toml::table& root, const std::string& field, const std::vector<Segment>& path, const Value& v) {
  toml::table* t = &root;
  for (std::size_t n = 0; n < path.size(); ++n) {
    const Segment& s = path[n];
    const bool last = n + 1 == path.size();
    if (last && s.index.empty()) {
      const toml::node* old = t->get(s.key);
      Put(v, old, [&](auto&& node) { t->insert_or_assign(s.key, std::move(node)); });
      return;
    }
    toml::node* child = t->get(s.key);
    if (child == nullptr) {
      if (!s.index.empty()) FailField("", "field", "\"" + field + "\"", "an array " + s.key + " in the base scenario");
      t->insert(s.key, toml::table{});
      child = t->get(s.key);
    }
    for (std::size_t k = 0; k < s.index.size(); ++k) {
      toml::array* a = child->as_array();
      if (a == nullptr || s.index[k] >= a->size()) {
        FailField("", "field", "\"" + field + "\"",
                  "an element [" + std::to_string(s.index[k]) + "] of an array the base scenario has at " + s.key);
      }
      if (last && k + 1 == s.index.size()) {
        const toml::node* old = a->get(s.index[k]);
        Put(v, old, [&](auto&& node) { a->replace(a->cbegin() + static_cast<std::ptrdiff_t>(s.index[k]), std::move(node)); });
        return;
      }
      child = a->get(s.index[k]);
    }
    t = child->as_table();
    if (t == nullptr) FailField("", "field", "\"" + field + "\"", "a path through tables, but " + s.key + " is a value");
  }
}

std::string ReadText(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw IoError("cannot read " + p.string());
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::uint64_t Fnv1a(std::uint64_t h, const std::string& s) {
  for (unsigned char ch : s) h = (h ^ ch) * 1099511628211ULL;
  return h;
}

/// Inverse-CDF draw of the standard normal truncated to (a, b): exact up to rounding; a
/// rounded result outside [a, b] takes the next sub-draw (at most 4), never a clip.
double TruncatedStandardNormal(double a, double b, const CounterRng& rng, std::uint64_t counter) {
  const bool reflect = a > 0;  // the lower tail, where the CDF keeps its relative precision
  const double lo = reflect ? -b : a, hi = reflect ? -a : b;
  const boost::math::normal_distribution<double> n01;
  const double plo = lo == -std::numeric_limits<double>::infinity() ? 0.0 : boost::math::cdf(n01, lo);
  const double phi = hi == std::numeric_limits<double>::infinity() ? 1.0 : boost::math::cdf(n01, hi);
  for (std::uint64_t j = 0; j < 4; ++j) {
    const double p = plo + rng.Uniform(counter, j) * (phi - plo);
    if (p <= 0.0 || p >= 1.0) continue;
    const double z = boost::math::quantile(n01, p);
    if (z >= lo && z <= hi) return reflect ? -z : z;
  }
  throw SimulationError("truncated normal: four draws fell outside (" + FormatNumber(a) + ", " + FormatNumber(b) +
                        ") by rounding; the interval is too far in the tail for double precision");
}

/// A dispersion's centre: the value its field is tried with at load.
Value Centre(const Dispersion& d) {
  switch (d.kind) {
    case DistributionKind::kNormal: return d.mean;
    case DistributionKind::kUniform: return 0.5 * (d.lo + d.hi);
    case DistributionKind::kTruncatedNormal: return std::clamp(d.mean, d.lo, d.hi);
    case DistributionKind::kList: return d.values.front();
  }
  return 0.0;
}

void ValidateOrThrow(const Dispersion& d, std::string_view where) {
  switch (d.kind) {
    case DistributionKind::kNormal:
      Check(where, "mean", d.mean, Range::Any());
      Check(where, "std", d.std, Range::Positive());
      break;
    case DistributionKind::kUniform:
      Check(where, "lo", d.lo, Range::Any());
      Check(where, "hi", d.hi, Range::Above(d.lo), "", "lo");
      break;
    case DistributionKind::kTruncatedNormal: {
      Check(where, "mean", d.mean, Range::Any());
      Check(where, "std", d.std, Range::Positive());
      Check(where, "lo", d.lo, Range::Any());
      Check(where, "hi", d.hi, Range::Above(d.lo), "", "lo");
      const boost::math::normal_distribution<double> n01;
      double a = (d.lo - d.mean) / d.std, b = (d.hi - d.mean) / d.std;
      if (a > 0) {  // the reflected interval, as drawn
        const double na = -b, nb = -a;
        a = na;
        b = nb;
      }
      const double mass = boost::math::cdf(n01, std::max(b, -38.0)) - boost::math::cdf(n01, std::max(a, -38.0));
      if (!(mass > 1e-12)) {
        FailField(where, "lo", FormatNumber(d.lo),
                  "truncation points holding a probability > 1e-12 of the normal (mean " + FormatNumber(d.mean) +
                      ", std " + FormatNumber(d.std) + "); [" + FormatNumber(d.lo) + ", " + FormatNumber(d.hi) +
                      "] holds " + FormatNumber(mass));
      }
      break;
    }
    case DistributionKind::kList:
      if (d.values.empty() || d.values.size() > 100000) {
        FailField(where, "values", std::to_string(d.values.size()) + " values", "1 to 100000 numbers or strings");
      }
      for (std::size_t k = 0; k < d.values.size(); ++k) {
        if (const double* x = std::get_if<double>(&d.values[k])) Check(where, "values[" + std::to_string(k) + "]", *x, Range::Any());
      }
      break;
  }
}

sim::Scenario LoadDocument(const Campaign& c, const toml::table& doc) {
  std::ostringstream os;
  os << toml::toml_formatter{doc};
  // The controller stays designed for the base scenario's vehicle: a dispersed [vehicle]
  // changes the plant, not what the controller knows.
  return sim::LoadScenarioFromString(os.str(), c.base_file.string(), c.nominal.vehicle);
}

/// The base document with `values` written at the dispersions' fields.
toml::table Apply(const Campaign& c, const std::vector<Value>& values) {
  toml::table doc = c.base->doc;
  for (std::size_t d = 0; d < c.dispersions.size(); ++d) {
    SetAt(doc, c.dispersions[d].field, ParsePath(c.dispersions[d].field), values[d]);
  }
  return doc;
}

bool NamesSeed(const Campaign& c) {
  return std::any_of(c.dispersions.begin(), c.dispersions.end(), [](const Dispersion& d) { return d.field == "scenario.seed"; });
}

std::string DrawnText(const Campaign& c, const std::vector<Value>& values) {
  std::string s;
  for (std::size_t d = 0; d < c.dispersions.size(); ++d) {
    s += (d ? ", " : "") + c.dispersions[d].field + " = " + FormatValue(values[d]);
  }
  return s;
}

/// The InvalidDrawError of a scenario refusal: the dispersed field it names (the scenario's
/// field path, or a dispersion on the same table when the scenario names a cross-field
/// condition), with the drawn value.
InvalidDrawError Invalid(const Campaign& c, std::uint64_t run, const std::vector<Value>& values, const ConfigError& e) {
  const std::string& f = e.info().field;
  for (std::size_t d = 0; d < c.dispersions.size(); ++d) {
    if (!f.empty() && c.dispersions[d].field == f) return InvalidDrawError(run, f, FormatValue(values[d]), e);
  }
  return InvalidDrawError(run, f.empty() ? std::string("(scenario)") : f, "(drawn: " + DrawnText(c, values) + ")", e);
}

Campaign Load(ConfigReader& r, const std::filesystem::path& file, const std::string& text) {
  Campaign c;
  c.file = file;
  const std::string base = r.String("base");
  c.base_file = std::filesystem::path(base).is_absolute() ? std::filesystem::path(base) : file.parent_path() / base;
  c.name = r.String("name", file.stem().string());
  try {
    ValidateName(c.name, "name");
  } catch (const ConfigError& e) {
    throw r.Locate(e);
  }
  const auto required = [&r](const char* key) {
    if (!r.Has(key)) throw ConfigError(r.Where() + "missing field " + r.Path(key) + ": expected an integer");
  };
  required("runs");
  c.runs = static_cast<std::uint64_t>(r.Integer("runs", 1, 1, 1000000000));
  required("seed");
  c.seed = static_cast<std::uint64_t>(r.Integer("seed", 0, 0, std::numeric_limits<std::int64_t>::max()));
  c.controller = r.String("controller", "");
  if (r.Has("target_p")) c.target_p = r.Number("target_p", Range::Open(0.0, 1.0));
  c.integration_budget = r.Bool("integration_budget", true);
  c.attainability = r.Bool("attainability", true);
  c.max_draws = static_cast<int>(r.Integer("max_draws", 100, 1, 1000));
  c.recheck_worst = static_cast<int>(r.Integer("recheck_worst", 20, 0, kRecheckMax));
  try {
    c.require = verify::RequirementFilter::Parse(r.String("require", "all"), "require");
  } catch (const ConfigError& e) {
    throw ConfigError(r.Where("require") + e.what());
  }

  // The base scenario, through its own loader (its errors carry its own file:line:col).
  std::string base_text;
  try {
    base_text = ReadText(c.base_file);
  } catch (const IoError&) {
    FailField("", r.Where("base") + r.Path("base"), "\"" + base + "\"",
              "a readable scenario file (relative to the campaign file: " + c.base_file.string() + ")");
  }
  c.nominal = sim::LoadScenario(c.base_file);
  auto doc = std::make_shared<BaseDocument>();
  doc->doc = toml::parse(base_text, c.base_file.string());
  doc->text = base_text;
  c.base = doc;
  if (!c.nominal.IsPid(c.controller)) {
    try {
      (void)c.nominal.Gains(c.controller);
    } catch (const ConfigError& e) {
      throw ConfigError(r.Where("controller") + "controller = \"" + c.controller + "\": " + e.what());
    }
  }

  std::set<std::string> seen;
  std::vector<ConfigReader> entries = r.TableArray("dispersion");
  if (entries.size() >= kAttemptStride) {
    throw ConfigError(r.Where("dispersion") + "dispersion: " + std::to_string(entries.size()) +
                      " entries: expected fewer than " + std::to_string(kAttemptStride));
  }
  for (std::size_t k = 0; k < entries.size(); ++k) {
    ConfigReader& e = entries[k];
    const std::string where = "dispersion[" + std::to_string(k) + "]";
    Dispersion d;
    d.where = e.Where();
    d.field = e.String("field");
    std::vector<Segment> path;
    try {
      path = ParsePath(d.field);
    } catch (const ConfigError& err) {
      throw ConfigError(e.Where("field") + where + "." + err.WithoutPosition());
    }
    if (!seen.insert(d.field).second) {
      throw ConfigError(e.Where("field") + where + ".field = \"" + d.field + "\": expected each field dispersed once");
    }
    if (const toml::node* n = Find(c.base->doc, path); n != nullptr) {
      if (auto x = n->value<double>(); x && (n->is_integer() || n->is_floating_point())) d.nominal = *x;
    }
    const std::string dist = e.Choice("dist", "", {"normal", "uniform", "truncated_normal", "list"});
    if (dist.empty()) throw ConfigError(e.Where() + "missing field " + e.Path("dist") + ": expected normal, uniform, truncated_normal or list");
    d.kind = dist == "normal" ? DistributionKind::kNormal
             : dist == "uniform" ? DistributionKind::kUniform
             : dist == "truncated_normal" ? DistributionKind::kTruncatedNormal : DistributionKind::kList;
    const auto number = [&e](const char* key) {
      if (!e.Has(key)) throw ConfigError(e.Where() + "missing field " + e.Path(key) + ": expected a number");
      return e.Number(key);
    };
    if (d.kind == DistributionKind::kNormal || d.kind == DistributionKind::kTruncatedNormal) {
      if (e.Has("mean")) {
        d.mean = e.Number("mean");
      } else if (d.nominal) {
        d.mean = *d.nominal;
      } else {
        throw ConfigError(e.Where() + "missing field " + e.Path("mean") + ": expected a number (the base scenario gives " +
                          d.field + " no numeric value to default to)");
      }
      if (e.Has("std") == e.Has("std_relative")) {
        throw ConfigError(e.Where() + where + ": expected one of std (absolute) or std_relative (a fraction of |mean|)");
      }
      if (e.Has("std")) {
        d.std = e.Number("std");
      } else {
        const double rel = e.Number("std_relative");
        try {
          Check(where, "std_relative", rel, Range::Positive());
        } catch (const ConfigError& err) {
          throw r.Locate(err);
        }
        d.std = rel * std::abs(d.mean);
      }
    }
    if (d.kind == DistributionKind::kUniform || d.kind == DistributionKind::kTruncatedNormal) {
      d.lo = number("lo");
      d.hi = number("hi");
    }
    if (d.kind == DistributionKind::kList) {
      const toml::node* n = e.Node("values");
      const toml::array* a = n != nullptr ? n->as_array() : nullptr;
      if (a == nullptr) throw ConfigError(e.Where(n ? "values" : "") + e.Path("values") + ": expected an array of numbers or strings");
      for (std::size_t j = 0; j < a->size(); ++j) {
        const toml::node& v = *a->get(j);
        if (v.is_string()) {
          d.values.emplace_back(*v.value<std::string>());
        } else if (v.is_number()) {
          d.values.emplace_back(*v.value<double>());
        } else {
          throw ConfigError(e.Where("values") + e.Path("values") + "[" + std::to_string(j) + "]: expected a number or a string");
        }
      }
      d.pick = e.Choice("pick", "uniform", {"uniform", "cycle"}) == "cycle" ? ListPick::kCycle : ListPick::kUniform;
    }
    e.Finish();
    try {
      ValidateOrThrow(d, where);
    } catch (const ConfigError& err) {
      throw r.Locate(err);
    }
    // The field must be one the scenario accepts: its centre value alone, through the loader.
    c.dispersions.push_back(d);
    try {
      toml::table trial = c.base->doc;
      SetAt(trial, d.field, path, Centre(d));
      (void)LoadDocument(c, trial);
    } catch (const ConfigError& err) {
      if (!IsInitialOutsideBarrier(err)) {
        throw ConfigError(e.Where("field") + where + ".field = \"" + d.field + "\" at " + FormatValue(Centre(d)) +
                          ": expected a field the scenario accepts; the scenario loader says: " + err.WithoutPosition());
      }
    }
  }
  r.Finish();
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(Fnv1a(Fnv1a(1469598103934665603ULL, text), base_text)));
  c.hash = std::string("fnv1a64:") + buf;
  return c;
}

}  // namespace

const char* DistributionName(DistributionKind k) noexcept {
  switch (k) {
    case DistributionKind::kNormal: return "normal";
    case DistributionKind::kUniform: return "uniform";
    case DistributionKind::kTruncatedNormal: return "truncated_normal";
    case DistributionKind::kList: return "list";
  }
  return "?";
}

std::string FormatValue(const Value& v) {
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  return FormatNumber(std::get<double>(v));
}

double Dispersion::BoxLo() const {
  switch (kind) {
    case DistributionKind::kNormal: return mean - 3 * std;
    case DistributionKind::kList: return 0.0;
    default: return lo;
  }
}
double Dispersion::BoxHi() const {
  switch (kind) {
    case DistributionKind::kNormal: return mean + 3 * std;
    case DistributionKind::kList: return static_cast<double>(values.size());
    default: return hi;
  }
}

Campaign LoadCampaign(const std::filesystem::path& path) {
  ConfigReader r = ConfigReader::ParseFile(path);
  return Load(r, path, ReadText(path));
}

Campaign LoadCampaignFromString(const std::string& text, const std::filesystem::path& file) {
  ConfigReader r = ConfigReader::ParseString(text, file.string());
  return Load(r, file, text);
}

Value Draw(const Dispersion& d, const CounterRng& rng, std::uint64_t counter, std::uint64_t run) {
  switch (d.kind) {
    case DistributionKind::kNormal: return d.mean + d.std * rng.Normal(counter);
    case DistributionKind::kUniform: return d.lo + (d.hi - d.lo) * rng.Uniform(counter);
    case DistributionKind::kTruncatedNormal:
      return d.mean + d.std * TruncatedStandardNormal((d.lo - d.mean) / d.std, (d.hi - d.mean) / d.std, rng, counter);
    case DistributionKind::kList: {
      const std::size_t n = d.values.size();
      const std::size_t k = d.pick == ListPick::kCycle
                                ? static_cast<std::size_t>(run % n)
                                : std::min(n - 1, static_cast<std::size_t>(rng.Uniform(counter) * static_cast<double>(n)));
      return d.values[k];
    }
  }
  return 0.0;
}

InvalidDrawError::InvalidDrawError(std::uint64_t run, std::string field, std::string value, const ConfigError& cause)
    : ConfigError("run " + std::to_string(run) + ": " + field + " = " + value + ": " + cause.WithoutPosition()),
      run_(run), field_(std::move(field)), value_(std::move(value)) {}

bool IsInitialOutsideBarrier(const ConfigError& e) {
  const ConfigErrorInfo& i = e.info();
  return i.field.rfind("initial.", 0) == 0 && i.expected.rfind("|e1(0)| < kb", 0) == 0;
}

std::uint64_t NoiseSeed(const Campaign& c, std::uint64_t index) {
  // The scenario's seed is a TOML integer >= 0: 63 bits.
  return CounterRng(c.seed, index).Bits(kNoiseSeedCounter) >> 1;
}

verify::CheckOptions RunCheckOptions(const Campaign& c) {
  verify::CheckOptions o;
  o.integration_budget = c.integration_budget;
  o.attainability = c.attainability;
  o.threads = 1;
  o.require = c.require;
  return o;
}

sim::Scenario ScenarioWithValues(const Campaign& c, const std::vector<Value>& values, std::uint64_t noise_run) {
  toml::table doc;
  try {
    doc = Apply(c, values);
    sim::Scenario s = LoadDocument(c, doc);
    if (!NamesSeed(c)) s.seed = NoiseSeed(c, noise_run);
    return s;
  } catch (const ConfigError& e) {
    if (IsInitialOutsideBarrier(e)) throw;
    throw Invalid(c, noise_run, values, e);
  }
}

RunSetup SetupRun(const Campaign& c, std::uint64_t index) {
  RunSetup s;
  s.index = index;
  s.options.gains = c.controller;
  s.options.record = false;  // a campaign row needs no trajectory (CheckFlight records what its checks read)
  const CounterRng rng(c.seed, index);
  for (int a = 0; a < c.max_draws; ++a) {
    s.attempts = a + 1;
    s.values.clear();
    for (std::size_t d = 0; d < c.dispersions.size(); ++d) {
      s.values.push_back(Draw(c.dispersions[d], rng, static_cast<std::uint64_t>(a) * kAttemptStride + d, index));
    }
    try {
      s.scenario = ScenarioWithValues(c, s.values, index);
      s.status = SetupStatus::kReady;
      return s;
    } catch (const InvalidDrawError& e) {
      s.status = SetupStatus::kInvalid;
      s.error = e.what();
      return s;
    } catch (const ConfigError& e) {
      if (!IsInitialOutsideBarrier(e)) throw;
      // rejected, not clipped: every dispersion is drawn again on the next attempt
    }
  }
  s.status = SetupStatus::kRejected;
  return s;
}

}  // namespace tricert::montecarlo
