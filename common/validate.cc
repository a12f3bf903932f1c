#include "common/validate.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace tricert {

std::string FormatNumber(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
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

namespace {

/// An end of a range: "pi/2" for a radian bound that is a simple multiple of pi.
std::string End(double v, std::string_view unit) {
  if (unit == "rad" && v != 0.0 && std::isfinite(v)) {
    for (int k : {1, 2, 3, 4, 6, 8, 12, 18, 36}) {
      const double n = v * k / std::numbers::pi;
      const double r = std::round(n);
      if (r != 0.0 && std::abs(n - r) < 1e-9 * std::max(1.0, std::abs(n))) {
        const long long i = static_cast<long long>(r);
        std::string s = i == 1 ? "pi" : i == -1 ? "-pi" : std::to_string(i) + " pi";
        return k == 1 ? s : s + "/" + std::to_string(k);
      }
    }
  }
  return FormatNumber(v);
}

std::string WithUnit(std::string s, std::string_view unit) {
  return unit.empty() ? s : s + " " + std::string(unit);
}

std::string Compose(const ConfigErrorInfo& i, bool with_position) {
  std::string m;
  if (with_position && !i.position.empty()) m = i.position + ": ";
  return m + i.field + " = " + WithUnit(i.value, i.unit) + ": expected " + i.expected;
}

}  // namespace

std::string DescribeRange(const Range& r, std::string_view unit) {
  const bool lo = std::isfinite(r.lo), hi = std::isfinite(r.hi);
  if (!lo && !hi) return "finite";
  if (!hi) return WithUnit((r.lo_open ? "> " : ">= ") + End(r.lo, unit), unit);
  if (!lo) return WithUnit((r.hi_open ? "< " : "<= ") + End(r.hi, unit), unit);
  return WithUnit(std::string(r.lo_open ? "(" : "[") + End(r.lo, unit) + ", " + End(r.hi, unit) +
                      (r.hi_open ? ")" : "]"),
                  unit);
}

std::string ExpectedValue(const Range& r, std::string_view unit, std::string_view bound_by) {
  const bool lo = std::isfinite(r.lo), hi = std::isfinite(r.hi);
  std::string s = !lo && !hi ? "a finite value"
                  : lo && hi ? "a value in " + DescribeRange(r, unit)
                             : "a value " + DescribeRange(r, unit);
  if (!bound_by.empty()) s += " (bound: " + std::string(bound_by) + ")";
  return s;
}

std::string JoinPath(std::string_view where, std::string_view field) {
  if (where.empty()) return std::string(field);
  if (field.empty()) return std::string(where);
  return std::string(where) + "." + std::string(field);
}

ConfigError::ConfigError(const std::string& message)
    : std::runtime_error(message), info_(std::make_shared<ConfigErrorInfo>()) {}

ConfigError::ConfigError(ConfigErrorInfo info)
    : std::runtime_error(Compose(info, true)),
      info_(std::make_shared<ConfigErrorInfo>(std::move(info))) {}

std::string ConfigError::WithoutPosition() const {
  return info_->field.empty() ? std::string(what()) : Compose(*info_, false);
}

void Check(std::string_view where, std::string_view field, double value, const Range& range,
           std::string_view unit, std::string_view bound_by) {
  if (range.Contains(value)) return;
  ConfigErrorInfo i;
  i.field = JoinPath(where, field);
  i.value = FormatNumber(value);
  i.unit = std::string(unit);
  i.expected = ExpectedValue(range, unit, bound_by);
  i.number = value;
  i.range = range;
  i.bound_by = std::string(bound_by);
  throw ConfigError(std::move(i));
}

void CheckInteger(std::string_view where, std::string_view field, std::int64_t value,
                  std::int64_t lo, std::int64_t hi) {
  if (value >= lo && value <= hi) return;
  FailField(where, field, std::to_string(value),
            "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

void CheckChoice(std::string_view where, std::string_view field, std::string_view value,
                 std::initializer_list<std::string_view> choices) {
  std::string list;
  for (const auto c : choices) {
    if (c == value) return;
    list += (list.empty() ? "\"" : ", \"") + std::string(c) + "\"";
  }
  FailField(where, field, "\"" + std::string(value) + "\"", "one of " + list);
}

void FailField(std::string_view where, std::string_view field, std::string value_text,
               std::string expected) {
  ConfigErrorInfo i;
  i.field = JoinPath(where, field);
  i.value = std::move(value_text);
  i.expected = std::move(expected);
  throw ConfigError(std::move(i));
}

void ThrowIssue(const ConfigIssue& issue, std::string_view where) {
  Check(where, issue.field, issue.value, issue.range, issue.unit,
        issue.bound_by == nullptr ? std::string_view{} : std::string_view(issue.bound_by));
  // A range that contains the value is no issue; report it rather than return silently.
  FailField(where, issue.field, FormatNumber(issue.value), "a valid value");
}

}  // namespace tricert
