#pragma once
/// @file
/// Typed reading of TOML configuration files (toml++).
///
/// The reader checks what is the file's business: syntax, types, names (unknown keys are
/// errors: a misspelt gain must not silently keep its default; each reader remembers which
/// keys were read, and Finish() rejects the others), required fields and both _deg and
/// _rad given. Ranges are the config structs' Validate() (common/validate.h); the reader
/// records where every value came from, and Locate() adds the file:line:column of the
/// field a ConfigError names (doc 00: "the TOML reader only adds file:line:column"), e.g.
///   scenarios/x.toml:41:9: gains.BS.attitude.tau_s = -0.5 s: expected a value > 0 s
/// The range-checked getters (Number(key, range), ...) remain for small files without a
/// config struct of their own.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "common/errors.h"
#include "common/range.h"
#include "common/validate.h"

namespace toml {
inline namespace v3 {
class table;
class node;
}  // namespace v3
}  // namespace toml

namespace tricert {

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

  /// A number (integer or float) of any value, range checked later by a Validate().
  double Number(std::string_view key);
  double Number(std::string_view key, double fallback);
  double Number(std::string_view key, const Range& range);
  double Number(std::string_view key, double fallback, const Range& range);
  std::int64_t Integer(std::string_view key, std::int64_t fallback);
  std::int64_t Integer(std::string_view key, std::int64_t fallback, std::int64_t lo,
                       std::int64_t hi);
  bool Bool(std::string_view key, bool fallback);
  std::string String(std::string_view key);
  std::string String(std::string_view key, std::string fallback);
  /// A string that must be one of `choices`.
  std::string Choice(std::string_view key, std::string fallback,
                     const std::vector<std::string>& choices);
  /// An array of numbers (integers or floats) of any length, range checked later by a
  /// Validate(); nullopt when absent. A non-array, or an element that is not a number, is
  /// an error naming "<key>[i]" with the element's position.
  std::optional<std::vector<double>> Numbers(std::string_view key);
  /// An array of strings; empty when absent (same errors as Numbers).
  std::vector<std::string> Strings(std::string_view key);
  /// An angle given as `<base>_deg` or `<base>_rad` (not both), returned in radians;
  /// `range_rad` is checked after conversion and printed in the unit the file used.
  double Angle(std::string_view base, double fallback_rad, const Range& range_rad);
  double Angle(std::string_view base, const Range& range_rad);
  /// Same without a range (checked later by a Validate(), which names the field
  /// "<base>_rad"; Locate() reports it in the unit the file used).
  double Angle(std::string_view base, double fallback_rad);
  double Angle(std::string_view base);

  /// The key's raw node (marked read; nullptr when absent), for values no getter above
  /// reads (a Monte-Carlo list of numbers and strings). Position() still locates it.
  const toml::node* Node(std::string_view key) { return Get(key); }

  /// Throws for the first key of this table that no call above has read.
  void Finish() const;

  /// "file:line:col: " of the given key (or of this table when empty), for messages.
  std::string Where(std::string_view key = {}) const;
  /// "file:line:col" of the key's value (or of this table when empty or absent).
  std::string Position(std::string_view key = {}) const;
  /// The dotted path of a key of this table ("gains.IAOBS.attitude.tau_s").
  std::string Path(std::string_view key) const;
  const std::string& file() const { return *file_; }

  /// Declares that the config field `field_path` got its value from the file's
  /// `file_path` (a gain set's [attitude] default that fills the roll channel, say), so
  /// that Locate() reports the key the user wrote.
  void Alias(const std::string& field_path, const std::string& file_path);
  /// `error` with the position of the field it names: the value's file:line:column when the
  /// file gave the field (under its own name, through Alias(), or as <base>_deg for a
  /// <base>_rad field: then the field, value and range are given in degrees), else that of
  /// the nearest enclosing table the file has, else just the file. An error that has a
  /// position or names no field is returned as it is.
  ConfigError Locate(const ConfigError& error) const;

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
