#pragma once
/// @file
/// SUNDIALS integrators behind one small interface (doc 02 s3): CVODE (BDF with a dense
/// Newton solver, or Adams with fixed-point iteration) for the continuous mode, ARKODE's
/// explicit Runge-Kutta (ERKStep) for the sampled-data mode, which restarts at every
/// sample instant. A failure throws SimulationError with SUNDIALS' own message and the time.

#include <chrono>
#include <memory>
#include <optional>
#include <string>

namespace tricert::sim {

/// y' = f(t, y) on plain arrays: the one right-hand side that every integrator (and the
/// Boost.Odeint peer in bench/) calls.
class OdeRhs {
 public:
  virtual ~OdeRhs() = default;
  virtual void operator()(double t, const double* y, double* ydot) = 0;
};

struct IntegratorStats {
  long steps{0};
  long rhs_evals{0};
  long error_test_failures{0};
  long solver_failures{0};  ///< nonlinear (CVODE) convergence failures
  long restarts{0};
  void Add(const IntegratorStats& o);
};

struct IntegratorOptions {
  double rtol{1e-8};
  double atol{1e-10};
  long max_steps{100000};  ///< per AdvanceTo call
  /// Wall-clock deadline: past it the right-hand side reports a failure (checked every 256
  /// evaluations), so that no integration runs unbounded (IntegrationConfig::max_wall_s).
  std::optional<std::chrono::steady_clock::time_point> deadline;
  /// Use the project's serial vector kernels (integrators.cc) instead of the library's:
  /// same arithmetic in the same order, so bit-identical results, 2-4x faster flights with
  /// Debian's unoptimised libsundials. Off only to test that identity.
  bool optimized_vector_kernels{true};
  /// ARKODE ERK: the caller asks for y at instants it may step past (tout < tstop), so the
  /// interpolant must be accurate between steps (Hermite). false: every AdvanceTo ends at
  /// its tstop (the sampled-data mode), where the cheapest interpolant serves.
  bool dense_output{true};
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  /// Starts afresh at (t, y), as after a jump of a held input: no history crosses it.
  virtual void Restart(double t, const double* y) = 0;
  /// Advances to tout and returns y(tout) in y. The integrator never steps past tstop
  /// (>= tout; the next jump of the right-hand side, HUGE_VAL for none); short of it, it may
  /// step past tout and interpolate.
  virtual void AdvanceTo(double tout, double* y, double tstop) = 0;
  /// Counters since construction (across restarts).
  virtual IntegratorStats stats() const = 0;
  virtual std::string name() const = 0;
};

/// CVODE; method "bdf" or "adams".
std::unique_ptr<Integrator> MakeCvode(OdeRhs& rhs, int n, double t0, const double* y0,
                                      const std::string& method, const IntegratorOptions& opt);

/// ARKODE ERKStep with the named embedded table: "dormand_prince" (7-4-5, default),
/// "bogacki_shampine" (4-2-3), "cash_karp" (6-4-5), "fehlberg" (6-4-5), "verner" (8-5-6).
std::unique_ptr<Integrator> MakeArkodeErk(OdeRhs& rhs, int n, double t0, const double* y0,
                                          const std::string& table, const IntegratorOptions& opt);

/// SUNDIALS' version string, for provenance.
std::string SundialsVersion();

}  // namespace tricert::sim
