#pragma once
/// @file
/// The tricert command line, split into parsing (every flag checked, nothing run) and
/// execution, so that the parser can be fuzzed on its own (fuzz/) and a bad number is
/// refused before any work starts.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "firmware/firmware_check.h"
#include "firmware/numerics.h"
#include "sim/simulate.h"
#include "tools/tricert/optbench_job.h"
#include "tools/tricert/tune_job.h"
#include "verify/check_flight.h"
#include "verify/cascade_certificate.h"
#include "verify/prove.h"

namespace tricert::cli {

/// A parsed command line.
struct Invocation {
  std::string command;  ///< simulate | check-gains | compare | trim | prove | run | montecarlo | replay | falsify | numerics | firmware-check | report | optbench | tune | certify
  std::string file, gains, mode, out;
  std::optional<std::uint64_t> seed;
  verify::CheckOptions check;
  double window_start_s{-1e308};  ///< compare --from (default: the whole flight)
  std::vector<double> airspeeds{15.0, 18.0, 22.0, 25.0};
  verify::ProveRequest prove;
  std::string arithmetic;  ///< prove --arithmetic: "" | float32 | q15_16
  std::vector<std::string> files;
  bool strict{false};
  unsigned jobs{0};  ///< run --jobs: flights at once (0: the machine's hardware threads)
  std::size_t max_memory_bytes{sim::kDefaultMaxMemoryBytes};  ///< --max-memory
  unsigned threads{0};        ///< montecarlo --threads (0: the machine's hardware threads)
  bool resume{false};         ///< montecarlo --resume
  std::uint64_t run_index{0}; ///< replay --run
  std::uint64_t budget{0};    ///< falsify --budget
  firmware::FirmwareCheckOptions firmware;  ///< firmware-check's flags
  std::uint64_t samples{firmware::NumericsOptions{}.samples};  ///< numerics --samples
  std::string from;           ///< report --from: a result.json to render again
  OptbenchArgs optbench;      ///< optbench's flags (tools/tricert/optbench_job.h)
  TuneArgs tune;              ///< tune's flags (tools/tricert/tune_job.h)
  verify::CertifyRequest certify;  ///< certify's flags (verify/cascade_certificate.h)
};

/// --help, --version or a usage error: what to print and the exit code (0 or 2).
class UsageExit : public std::runtime_error {
 public:
  UsageExit(int code, std::string text, bool to_stderr)
      : std::runtime_error(text), code_(code), to_stderr_(to_stderr) {}
  int code() const { return code_; }
  bool to_stderr() const { return to_stderr_; }

 private:
  int code_;
  bool to_stderr_;
};

/// Parses and checks every flag (numbers through the same rules as the scenario fields:
/// finite, in range, integer width). Throws UsageExit, or ConfigError for a bad value.
Invocation Parse(const std::vector<std::string>& args);

/// Runs a parsed command; returns the exit code (verify::ExitCode for checked flights).
/// Throws what the libraries throw (ConfigError, IoError, SimulationError, InterruptedError).
int Execute(const Invocation& invocation);

/// Parse, Execute, and the mapping of errors to messages and exit codes.
int Main(int argc, char** argv);

}  // namespace tricert::cli
