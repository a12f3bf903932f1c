#include "common/config_reader.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cmath>
#include <numbers>
#include <sstream>
#include <toml++/toml.h>

#include "common/errors.h"

namespace tricert {

bool Range::Contains(double v) const {
  if (!std::isfinite(v)) return false;
  const bool lo_ok = lo_open ? v > lo : v >= lo;
  const bool hi_ok = hi_open ? v < hi : v <= hi;
  return lo_ok && hi_ok;
}

std::string FormatNumber(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::abs(v) >= 1e300) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string FormatMeasured(double v, int digits) {
  if (!std::isfinite(v)) return FormatNumber(v);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string Range::ToString() const {
  return std::string(lo_open ? "(" : "[") + FormatNumber(lo) + ", " + FormatNumber(hi) +
         (hi_open ? ")" : "]");
}

struct ConfigReader::Source {
  toml::table root;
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

std::string Loc(const std::string& file, const toml::source_region& r) {
  std::ostringstream os;
  os << file;
  if (r.begin.line > 0) os << ':' << r.begin.line << ':' << r.begin.column;
  os << ": ";
  return os.str();
}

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

std::string ConfigReader::Where(std::string_view key) const {
  const toml::node* n = key.empty() ? table_ : table_->get(key);
  if (n == nullptr) n = table_;
  return Loc(*file_, n->source());
}

void ConfigReader::Fail(std::string_view key, const std::string& value,
                        const std::string& expected) const {
  throw ConfigError(Where(key) + Path(key) + " = " + value + ": expected " + expected);
}

const toml::node* ConfigReader::Get(std::string_view key) {
  read_.insert(std::string(key));
  return table_->get(key);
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

double ConfigReader::Number(std::string_view key, const Range& range) {
  if (!Has(key)) {
    throw ConfigError(Where() + "missing field " + Path(key) + ": expected a number in " +
                      range.ToString());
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
    Fail(key, NodeText(*n), "a number in " + range.ToString() + ", got " + TypeName(*n));
  }
  if (!range.Contains(v)) Fail(key, FormatNumber(v), "a number in " + range.ToString());
  return v;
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

std::optional<double> ConfigReader::OptAngle(std::string_view base, const Range& range_rad) {
  const std::string deg = std::string(base) + "_deg";
  const std::string rad = std::string(base) + "_rad";
  if (Has(deg) && Has(rad)) {
    Fail(deg, NodeText(*table_->get(deg)),
         "only one of " + Path(deg) + " and " + Path(rad) + ", got both");
  }
  constexpr double kDeg = std::numbers::pi / 180.0;
  if (Has(deg)) {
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
                      std::string(base) + "_rad): expected an angle in " +
                      range_rad.ToString() + " rad");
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
