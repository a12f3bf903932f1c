#pragma once
/// @file
/// Host-side error types (doc 00: host code throws "expected ..., got ..." messages; the
/// controller step never throws and returns a status word instead).

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "common/range.h"

namespace tricert {

/// What a ConfigError says, as data (common/validate.h builds it): callers and tests read
/// these fields instead of parsing the message.
struct ConfigErrorInfo {
  std::string field;     ///< dotted path of the field, "gains.IAOBS.roll.tau_s"
  std::string value;     ///< the value as printed, "-0.1" or "\"IAOBSX\""
  std::string unit;      ///< unit of value and range, "s", "rad", "" when dimensionless
  std::string expected;  ///< what was accepted, "a value in (0, 2) s"
  /// "file:line:column" (or "file") of the value, added by the TOML reader; "" for a
  /// config built in C++.
  std::string position;
  std::optional<double> number;  ///< the value, when it is a number
  std::optional<Range> range;    ///< the accepted range, when it is one
  std::string bound_by;          ///< the field a bound of the range comes from, if any
};

/// A configuration value is missing, malformed or out of range. what() is the readable
/// message "[position: ]field = value[ unit]: expected ..."; info() holds the same as data
/// (its field is empty for the few messages that are not about one field).
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(const std::string& message);
  explicit ConfigError(ConfigErrorInfo info);

  const ConfigErrorInfo& info() const noexcept { return *info_; }
  /// The message without the position ("field = value: expected ...").
  std::string WithoutPosition() const;

 private:
  std::shared_ptr<const ConfigErrorInfo> info_;  // shared: exceptions copy without throwing
};

/// An integration or simulation failed (a SUNDIALS error, with its own message and the time).
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The command was interrupted (SIGINT, SIGTERM): nothing half-done was written.
class InterruptedError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A file could not be read or written.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace tricert
