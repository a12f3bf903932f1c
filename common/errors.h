#pragma once
/// @file
/// Host-side error types (doc 00: host code throws "expected ..., got ..." messages; the
/// controller step never throws and returns a status word instead).

#include <stdexcept>
#include <string>

namespace tricert {

/// A configuration value is missing, malformed or out of range. The message names the file,
/// line and column (when known), the field, the value and what was expected.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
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
