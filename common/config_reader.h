#pragma once
/// @file
/// Typed, range-checked reading of TOML configuration files (toml++).
///
/// Every error names the file, the line and column, the dotted field, the value found and
/// what was expected (doc 00, Drake SimulatorConfig; PX4 @min/@max), for example
///   scenarios/x.toml:41:9: gains.BS.attitude.tau_s = -0.5: expected a number in (0, inf)
/// Unknown keys are errors too (a misspelt gain must not silently keep its default):
/// each reader remembers which keys were read, and Finish() rejects the others.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace toml {
inline namespace v3 {
class table;
class node;
}  // namespace v3
}  // namespace toml

namespace tricert {

/// An accepted interval of real values, printed in messages as "(0, inf)", "[0, 1]", ...
struct Range {
  double lo{-1e308};
  double hi{1e308};
  bool lo_open{true};
  bool hi_open{true};

  static Range Any() { return {}; }
  static Range Positive() { return {0.0, 1e308, true, true}; }
  static Range NonNegative() { return {0.0, 1e308, false, true}; }
  static Range Open(double lo, double hi) { return {lo, hi, true, true}; }
  static Range Closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range LeftOpen(double lo, double hi) { return {lo, hi, true, false}; }

  bool Contains(double v) const;
  std::string ToString() const;
};

/// Formats a double the way messages and reports print it (shortest round-trip form).
std::string FormatNumber(double v);
/// Formats a measured value for a sentence: `digits` significant digits ("3.79", "144.7").
std::string FormatMeasured(double v, int digits = 4);

class ConfigReader {
 public:
  /// Parses `path`; a syntax error becomes a ConfigError with the file, line and column.
  static ConfigReader ParseFile(const std::filesystem::path& path);
  /// Parses TOML text (tests); `name` stands for the file name in messages.
  static ConfigReader ParseString(std::string_view text, std::string name);

  ConfigReader(const ConfigReader&) = delete;
  ConfigReader& operator=(const ConfigReader&) = delete;
  ConfigReader(ConfigReader&&) noexcept;
  ~ConfigReader();

  /// True if the key is present (does not mark it read).
  bool Has(std::string_view key) const;

  /// A required or optional sub-table.
  ConfigReader Table(std::string_view key);
  std::optional<ConfigReader> OptTable(std::string_view key);
  /// The keys of this table, in file order (for tables of named entries such as gain sets).
  std::vector<std::string> Keys() const;
  /// An array of tables (`[[x]]` or `x = [{...}, {...}]`); empty if absent.
  std::vector<ConfigReader> TableArray(std::string_view key);

  double Number(std::string_view key, const Range& range);
  double Number(std::string_view key, double fallback, const Range& range);
  std::int64_t Integer(std::string_view key, std::int64_t fallback, std::int64_t lo,
                       std::int64_t hi);
  bool Bool(std::string_view key, bool fallback);
  std::string String(std::string_view key);
  std::string String(std::string_view key, std::string fallback);
  /// A string that must be one of `choices`.
  std::string Choice(std::string_view key, std::string fallback,
                     const std::vector<std::string>& choices);
  /// An angle given as `<base>_deg` or `<base>_rad` (not both), returned in radians;
  /// `range_rad` is checked after conversion and printed in the unit the file used.
  double Angle(std::string_view base, double fallback_rad, const Range& range_rad);
  double Angle(std::string_view base, const Range& range_rad);

  /// Throws for the first key of this table that no call above has read.
  void Finish() const;

  /// "file:line:col: " of the given key (or of this table when empty), for messages.
  std::string Where(std::string_view key = {}) const;
  /// The dotted path of a key of this table ("gains.IAOBS.attitude.tau_s").
  std::string Path(std::string_view key) const;
  const std::string& file() const { return *file_; }

 private:
  struct Source;
  ConfigReader(std::shared_ptr<Source> src, const toml::table* table, std::string path);
  const toml::node* Get(std::string_view key);
  [[noreturn]] void Fail(std::string_view key, const std::string& value,
                         const std::string& expected) const;
  std::optional<double> OptAngle(std::string_view base, const Range& range_rad);

  std::shared_ptr<Source> src_;
  std::shared_ptr<std::string> file_;
  const toml::table* table_;
  std::string path_;
  std::set<std::string> read_;
};

}  // namespace tricert
