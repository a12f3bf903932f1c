#include "common/config_reader.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <sstream>
#include <toml++/toml.h>

#include "common/errors.h"

namespace tricert {

namespace {

/// "a number in (0, 2)", "a number > 0", "a number" (the reader's own range messages).
std::string NumberIn(const Range& r) {
  const std::string d = DescribeRange(r);
  if (d == "finite") return "a finite number";
  return std::string("a number ") + (d[0] == '(' || d[0] == '[' ? "in " : "") + d;
}

}  // namespace

struct ConfigReader::Source {
  toml::table root;
  /// Where each value and table the readers saw came from, by dotted path.
  struct Origin {
    std::string position;   ///< "file:line:col"
    std::string file_key;   ///< the key the file used (a <base>_deg for a <base>_rad field)
    bool degrees{false};    ///< the file gave this radian field in degrees
  };
  std::map<std::string, Origin> origins;
  std::map<std::string, std::string> aliases;  ///< config field path -> file path
};

namespace {

std::string NodeText(const toml::node& n) {
  if (const auto* s = n.as_string()) return "\"" + s->get() + "\"";
  if (const auto* i = n.as_integer()) return std::to_string(i->get());
  if (const auto* f = n.as_floating_point()) return FormatNumber(f->get());
  if (const auto* b = n.as_boolean()) return b->get() ? "true" : "false";
  if (n.is_table()) return "a table";
  if (n.is_array()) return "an array";
  return "a date/time";
}

std::string TypeName(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "string";
    case toml::node_type::integer: return "integer";
    case toml::node_type::floating_point: return "number";
    case toml::node_type::boolean: return "boolean";
    case toml::node_type::table: return "table";
    case toml::node_type::array: return "array";
    default: return "date/time";
  }
}

std::string Pos(const std::string& file, const toml::source_region& r) {
  std::ostringstream os;
  os << file;
  if (r.begin.line > 0) os << ':' << r.begin.line << ':' << r.begin.column;
  return os.str();
}

std::string Loc(const std::string& file, const toml::source_region& r) { return Pos(file, r) + ": "; }

}  // namespace

ConfigReader::ConfigReader(std::shared_ptr<Source> src, const toml::table* table,
                           std::string path)
    : src_(std::move(src)), table_(table), path_(std::move(path)) {}

ConfigReader::ConfigReader(ConfigReader&&) noexcept = default;
ConfigReader::~ConfigReader() = default;

ConfigReader ConfigReader::ParseFile(const std::filesystem::path& path) {
  auto src = std::make_shared<Source>();
  auto name = std::make_shared<std::string>(path.string());
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw ConfigError(path.string() + ": cannot read the file (expected a TOML file)");
  }
  try {
    src->root = toml::parse_file(path.string());
  } catch (const toml::parse_error& e) {
    throw ConfigError(Loc(*name, e.source()) + "TOML syntax error: " +
                      std::string(e.description()));
  }
  ConfigReader r(src, &src->root, "");
  r.file_ = name;
  return r;
}

ConfigReader ConfigReader::ParseString(std::string_view text, std::string name) {
  auto src = std::make_shared<Source>();
  auto fname = std::make_shared<std::string>(std::move(name));
  try {
    src->root = toml::parse(text, *fname);
  } catch (const toml::parse_error& e) {
    throw ConfigError(Loc(*fname, e.source()) + "TOML syntax error: " +
                      std::string(e.description()));
  }
  ConfigReader r(src, &src->root, "");
  r.file_ = fname;
  return r;
}

bool ConfigReader::Has(std::string_view key) const { return table_->contains(key); }

std::string ConfigReader::Path(std::string_view key) const {
  if (path_.empty()) return std::string(key);
  if (key.empty()) return path_;
  return path_ + "." + std::string(key);
}

std::string ConfigReader::Position(std::string_view key) const {
  const toml::node* n = key.empty() ? table_ : table_->get(key);
  if (n == nullptr) n = table_;
  return Pos(*file_, n->source());
}

std::string ConfigReader::Where(std::string_view key) const { return Position(key) + ": "; }

void ConfigReader::Fail(std::string_view key, const std::string& value,
                        const std::string& expected) const {
  ConfigErrorInfo i;
  i.field = Path(key);
  i.value = value;
  i.expected = expected;
  i.position = Position(key);
  throw ConfigError(std::move(i));
}

const toml::node* ConfigReader::Get(std::string_view key) {
  read_.insert(std::string(key));
  const toml::node* n = table_->get(key);
  if (n != nullptr) src_->origins[Path(key)] = {Position(key), Path(key), false};
  return n;
}

void ConfigReader::Alias(const std::string& field_path, const std::string& file_path) {
  src_->aliases[field_path] = file_path;
}

ConfigError ConfigReader::Locate(const ConfigError& error) const {
  ConfigErrorInfo i = error.info();
  if (i.field.empty() || !i.position.empty()) return error;
  const auto& origins = src_->origins;
  auto o = origins.find(i.field);
  if (o == origins.end()) {
    const auto a = src_->aliases.find(i.field);
    if (a != src_->aliases.end()) o = origins.find(a->second);
  }
  if (o != origins.end()) {
    i.position = o->second.position;
    if (o->second.degrees && i.number && i.unit == "rad") {
      // In the file's unit, rounded to 12 digits (95 deg, not 95.00000000000001).
      const auto deg = [](double rad) {
        return std::isfinite(rad) ? std::stod(FormatMeasured(rad * 180.0 / std::numbers::pi, 12)) : rad;
      };
      i.number = deg(*i.number);
      i.value = FormatNumber(*i.number);
      i.unit = "deg";
      if (i.range) {
        i.range->lo = deg(i.range->lo);
        i.range->hi = deg(i.range->hi);
        i.expected = ExpectedValue(*i.range, "deg", i.bound_by);
      }
    }
    i.field = o->second.file_key;
    return ConfigError(std::move(i));
  }
  // Not in the file (a default, or a field the file cannot set): the nearest table it has.
  std::string p = i.field;
  i.position = *file_;
  while (!p.empty()) {
    const auto cut = p.find_last_of(".[");
    p = cut == std::string::npos ? std::string() : p.substr(0, cut);
    const auto t = origins.find(p);
    if (t != origins.end()) {
      i.position = t->second.position;
      break;
    }
  }
  return ConfigError(std::move(i));
}

ConfigReader ConfigReader::Table(std::string_view key) {
  auto t = OptTable(key);
  if (!t) {
    throw ConfigError(Where() + "missing table [" + Path(key) + "]");
  }
  return std::move(*t);
}

std::optional<ConfigReader> ConfigReader::OptTable(std::string_view key) {
  const toml::node* n = Get(key);
  if (n == nullptr) return std::nullopt;
  if (!n->is_table()) Fail(key, NodeText(*n), "a table, got " + TypeName(*n));
  ConfigReader r(src_, n->as_table(), Path(key));
  r.file_ = file_;
  return r;
}

std::vector<std::string> ConfigReader::Keys() const {
  // toml++ keeps a table's keys sorted; put them back in file order by source position.
  std::vector<std::pair<toml::source_position, std::string>> found;
  for (const auto& [k, v] : *table_) found.emplace_back(k.source().begin, std::string(k.str()));
  std::stable_sort(found.begin(), found.end(), [](const auto& a, const auto& b) {
    return a.first.line != b.first.line ? a.first.line < b.first.line : a.first.column < b.first.column;
  });
  std::vector<std::string> keys;
  for (auto& f : found) keys.push_back(std::move(f.second));
  return keys;
}

std::vector<ConfigReader> ConfigReader::TableArray(std::string_view key) {
  std::vector<ConfigReader> out;
  const toml::node* n = Get(key);
  if (n == nullptr) return out;
  const toml::array* a = n->as_array();
  if (a == nullptr) Fail(key, NodeText(*n), "an array of tables, got " + TypeName(*n));
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& e = *a->get(i);
    const std::string p = Path(key) + "[" + std::to_string(i) + "]";
    src_->origins[p] = {Pos(*file_, e.source()), p, false};
    if (!e.is_table()) {
      throw ConfigError(Loc(*file_, e.source()) + p + " = " + NodeText(e) +
                        ": expected a table, got " + TypeName(e));
    }
    ConfigReader r(src_, e.as_table(), p);
    r.file_ = file_;
    out.push_back(std::move(r));
  }
  return out;
}

double ConfigReader::Number(std::string_view key) {
  if (!Has(key)) throw ConfigError(Where() + "missing field " + Path(key) + ": expected a number");
  return Number(key, 0.0);
}

double ConfigReader::Number(std::string_view key, double fallback) {
  const toml::node* n = Get(key);
  if (n == nullptr) return fallback;
  if (const auto* i = n->as_integer()) return static_cast<double>(i->get());
  if (const auto* f = n->as_floating_point()) return f->get();
  Fail(key, NodeText(*n), "a number, got " + TypeName(*n));
}

double ConfigReader::Number(std::string_view key, const Range& range) {
  if (!Has(key)) {
    throw ConfigError(Where() + "missing field " + Path(key) + ": expected " + NumberIn(range));
  }
  return Number(key, 0.0, range);
}

double ConfigReader::Number(std::string_view key, double fallback, const Range& range) {
  const toml::node* n = Get(key);
  if (n == nullptr) return fallback;
  double v = 0.0;
  if (const auto* i = n->as_integer()) {
    v = static_cast<double>(i->get());
  } else if (const auto* f = n->as_floating_point()) {
    v = f->get();
  } else {
    Fail(key, NodeText(*n), NumberIn(range) + ", got " + TypeName(*n));
  }
  if (!range.Contains(v)) Fail(key, FormatNumber(v), NumberIn(range));
  return v;
}

std::int64_t ConfigReader::Integer(std::string_view key, std::int64_t fallback) {
  const toml::node* n = Get(key);
  if (n == nullptr) return fallback;
  const auto* i = n->as_integer();
  if (i == nullptr) Fail(key, NodeText(*n), "an integer, got " + TypeName(*n));
  return i->get();
}

std::int64_t ConfigReader::Integer(std::string_view key, std::int64_t fallback,
                                   std::int64_t lo, std::int64_t hi) {
  const toml::node* n = Get(key);
  if (n == nullptr) return fallback;
  const std::string expected =
      "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  const auto* i = n->as_integer();
  if (i == nullptr) Fail(key, NodeText(*n), expected + ", got " + TypeName(*n));
  if (i->get() < lo || i->get() > hi) Fail(key, std::to_string(i->get()), expected);
  return i->get();
}

bool ConfigReader::Bool(std::string_view key, bool fallback) {
  const toml::node* n = Get(key);
  if (n == nullptr) return fallback;
  const auto* b = n->as_boolean();
  if (b == nullptr) Fail(key, NodeText(*n), "true or false, got " + TypeName(*n));
  return b->get();
}

std::string ConfigReader::String(std::string_view key) {
  if (!Has(key)) throw ConfigError(Where() + "missing field " + Path(key) + ": expected a string");
  return String(key, "");
}

std::string ConfigReader::String(std::string_view key, std::string fallback) {
  const toml::node* n = Get(key);
  if (n == nullptr) return fallback;
  const auto* s = n->as_string();
  if (s == nullptr) Fail(key, NodeText(*n), "a string, got " + TypeName(*n));
  return s->get();
}

std::string ConfigReader::Choice(std::string_view key, std::string fallback,
                                 const std::vector<std::string>& choices) {
  const std::string v = String(key, std::move(fallback));
  for (const auto& c : choices) {
    if (v == c) return v;
  }
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "\"" : ", \"") + c + "\"";
  Fail(key, "\"" + v + "\"", "one of " + list);
}

std::optional<std::vector<double>> ConfigReader::Numbers(std::string_view key) {
  const toml::node* n = Get(key);
  if (n == nullptr) return std::nullopt;
  const toml::array* a = n->as_array();
  if (a == nullptr) Fail(key, NodeText(*n), "an array of numbers, got " + TypeName(*n));
  std::vector<double> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& e = *a->get(i);
    if (!e.is_number()) {
      throw ConfigError(Loc(*file_, e.source()) + Path(key) + "[" + std::to_string(i) + "] = " + NodeText(e) +
                        ": expected a number, got " + TypeName(e));
    }
    out.push_back(*e.value<double>());
  }
  return out;
}

std::vector<std::string> ConfigReader::Strings(std::string_view key) {
  std::vector<std::string> out;
  const toml::node* n = Get(key);
  if (n == nullptr) return out;
  const toml::array* a = n->as_array();
  if (a == nullptr) Fail(key, NodeText(*n), "an array of strings, got " + TypeName(*n));
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& e = *a->get(i);
    const std::string p = Path(key) + "[" + std::to_string(i) + "]";
    src_->origins[p] = {Pos(*file_, e.source()), p, false};
    if (!e.is_string()) {
      throw ConfigError(Loc(*file_, e.source()) + p + " = " + NodeText(e) + ": expected a string, got " + TypeName(e));
    }
    out.push_back(*e.value<std::string>());
  }
  return out;
}

std::optional<double> ConfigReader::OptAngle(std::string_view base, const Range& range_rad) {
  const std::string deg = std::string(base) + "_deg";
  const std::string rad = std::string(base) + "_rad";
  if (Has(deg) && Has(rad)) {
    Fail(deg, NodeText(*table_->get(deg)),
         "only one of " + Path(deg) + " and " + Path(rad) + ", got both");
  }
  constexpr double kDeg = std::numbers::pi / 180.0;
  if (Has(deg)) {
    src_->origins[Path(rad)] = {Position(deg), Path(deg), true};
    const Range r{range_rad.lo / kDeg, range_rad.hi / kDeg, range_rad.lo_open,
                  range_rad.hi_open};
    return Number(deg, 0.0, r) * kDeg;
  }
  if (Has(rad)) return Number(rad, 0.0, range_rad);
  return std::nullopt;
}

double ConfigReader::Angle(std::string_view base, double fallback_rad, const Range& range_rad) {
  return OptAngle(base, range_rad).value_or(fallback_rad);
}

double ConfigReader::Angle(std::string_view base, const Range& range_rad) {
  auto v = OptAngle(base, range_rad);
  if (!v) {
    throw ConfigError(Where() + "missing field " + Path(std::string(base) + "_deg") + " (or " +
                      std::string(base) + "_rad): expected an angle " +
                      DescribeRange(range_rad, "rad"));
  }
  return *v;
}

double ConfigReader::Angle(std::string_view base, double fallback_rad) {
  return OptAngle(base, Range{-Range::kInf, Range::kInf, true, true}).value_or(fallback_rad);
}

double ConfigReader::Angle(std::string_view base) {
  auto v = OptAngle(base, Range{-Range::kInf, Range::kInf, true, true});
  if (!v) {
    throw ConfigError(Where() + "missing field " + Path(std::string(base) + "_deg") + " (or " +
                      std::string(base) + "_rad): expected an angle");
  }
  return *v;
}

void ConfigReader::Finish() const {
  for (const auto& [k, v] : *table_) {
    if (read_.count(std::string(k.str())) == 0) {
      // Every getter marks its key read whether present or not, so read_ is exactly the
      // set of fields this table accepts.
      std::string accepted;
      for (const auto& r : read_) accepted += (accepted.empty() ? "" : ", ") + r;
      throw ConfigError(Loc(*file_, k.source()) + "unknown field " + Path(k.str()) +
                        ": expected one of the fields of [" +
                        (path_.empty() ? std::string("top level") : path_) + "]: " + accepted);
    }
  }
}

}  // namespace tricert
