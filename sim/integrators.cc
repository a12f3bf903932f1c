#include "sim/integrators.h"

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_version.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cmath>
#include <cstring>
#include <sstream>

#include "common/errors.h"

namespace tricert::sim {

void IntegratorStats::Add(const IntegratorStats& o) {
  steps += o.steps;
  rhs_evals += o.rhs_evals;
  error_test_failures += o.error_test_failures;
  solver_failures += o.solver_failures;
  restarts += o.restarts;
}

std::string SundialsVersion() {
  char buf[64] = {0};
  SUNDIALSGetVersion(buf, sizeof buf);
  return buf;
}

namespace {

// ---------------------------------------------------------------------------------------------
// Serial vector kernels compiled with the project's flags.
//
// Debian 12's libsundials (6.4.1+dfsg1-3) is built without optimisation: its serial N_Vector
// kernels keep loop counters and pointers on the stack (`objdump -d libsundials_cvode.so`,
// N_VConst_Serial), and in the 12 s Case 1 flight they took about half of an ARKODE ERKStep
// run (perf: N_VLinearCombination_Serial alone 32%). With the kernels below a Case 1 flight
// takes 2.8 instead of 6.5 ms with ARKODE, 5.7 instead of 9.1 ms with CVODE BDF and 2.3
// instead of 6.1 ms with CVODE Adams (medians of 5). The integrators reach every vector
// operation through the function table of the vector they were given, which their internal
// clones copy, so replacing the table entries of our template vector replaces them
// everywhere. Each kernel below does exactly the arithmetic of SUNDIALS' serial kernel, in
// the same order and with the same special cases, so results are bit-identical
// (-ffp-contract=off rules out FMA; no reduction is reordered): only the speed changes.
// Operations not listed keep SUNDIALS' implementation.
namespace fastvec {

inline sunindextype Len(N_Vector v) { return NV_LENGTH_S(v); }
inline sunrealtype* Data(N_Vector v) { return NV_DATA_S(v); }

void Axpy(sunrealtype a, N_Vector x, N_Vector y) {  // y <- a x + y
  const sunindextype n = Len(x);
  const sunrealtype* xd = Data(x);
  sunrealtype* yd = Data(y);
  if (a == 1.0) {
    for (sunindextype i = 0; i < n; ++i) yd[i] += xd[i];
  } else if (a == -1.0) {
    for (sunindextype i = 0; i < n; ++i) yd[i] -= xd[i];
  } else {
    for (sunindextype i = 0; i < n; ++i) yd[i] += a * xd[i];
  }
}

/// z = a x + b y with the special cases of N_VLinearSum_Serial (they round differently).
void LinearSum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z) {
  if (b == 1.0 && z == y) return Axpy(a, x, y);
  if (a == 1.0 && z == x) return Axpy(b, y, x);
  const sunindextype n = Len(x);
  const sunrealtype *xd = Data(x), *yd = Data(y);
  sunrealtype* zd = Data(z);
  if (a == 1.0 && b == 1.0) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] + yd[i];
  } else if (a == 1.0 && b == -1.0) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] - yd[i];
  } else if (a == -1.0 && b == 1.0) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = yd[i] - xd[i];
  } else if (a == 1.0 || b == 1.0) {  // c v1 + v2
    const bool ta = a == 1.0;
    const sunrealtype c = ta ? b : a;
    const sunrealtype *v1 = ta ? yd : xd, *v2 = ta ? xd : yd;
    for (sunindextype i = 0; i < n; ++i) zd[i] = (c * v1[i]) + v2[i];
  } else if (a == -1.0 || b == -1.0) {  // c v1 - v2
    const bool ta = a == -1.0;
    const sunrealtype c = ta ? b : a;
    const sunrealtype *v1 = ta ? yd : xd, *v2 = ta ? xd : yd;
    for (sunindextype i = 0; i < n; ++i) zd[i] = (c * v1[i]) - v2[i];
  } else if (a == b) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] + yd[i]);
  } else if (a == -b) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] - yd[i]);
  } else {
    for (sunindextype i = 0; i < n; ++i) zd[i] = (a * xd[i]) + (b * yd[i]);
  }
}

void Const(sunrealtype c, N_Vector z) {
  const sunindextype n = Len(z);
  sunrealtype* zd = Data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = c;
}

void Prod(N_Vector x, N_Vector y, N_Vector z) {
  const sunindextype n = Len(x);
  const sunrealtype *xd = Data(x), *yd = Data(y);
  sunrealtype* zd = Data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] * yd[i];
}

void Div(N_Vector x, N_Vector y, N_Vector z) {
  const sunindextype n = Len(x);
  const sunrealtype *xd = Data(x), *yd = Data(y);
  sunrealtype* zd = Data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] / yd[i];
}

void Scale(sunrealtype c, N_Vector x, N_Vector z) {
  const sunindextype n = Len(x);
  const sunrealtype* xd = Data(x);
  sunrealtype* zd = Data(z);
  if (z == x) {
    for (sunindextype i = 0; i < n; ++i) zd[i] *= c;
  } else if (c == 1.0) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i];
  } else if (c == -1.0) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = -xd[i];
  } else {
    for (sunindextype i = 0; i < n; ++i) zd[i] = c * xd[i];
  }
}

void Abs(N_Vector x, N_Vector z) {
  const sunindextype n = Len(x);
  const sunrealtype* xd = Data(x);
  sunrealtype* zd = Data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = std::fabs(xd[i]);
}

void Inv(N_Vector x, N_Vector z) {
  const sunindextype n = Len(x);
  const sunrealtype* xd = Data(x);
  sunrealtype* zd = Data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = 1.0 / xd[i];
}

void AddConst(N_Vector x, sunrealtype b, N_Vector z) {
  const sunindextype n = Len(x);
  const sunrealtype* xd = Data(x);
  sunrealtype* zd = Data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] + b;
}

sunrealtype DotProd(N_Vector x, N_Vector y) {
  const sunindextype n = Len(x);
  const sunrealtype *xd = Data(x), *yd = Data(y);
  sunrealtype sum = 0.0;
  for (sunindextype i = 0; i < n; ++i) sum += xd[i] * yd[i];
  return sum;
}

sunrealtype MaxNorm(N_Vector x) {
  const sunindextype n = Len(x);
  const sunrealtype* xd = Data(x);
  sunrealtype m = 0.0;
  for (sunindextype i = 0; i < n; ++i) {
    if (std::fabs(xd[i]) > m) m = std::fabs(xd[i]);
  }
  return m;
}

sunrealtype WSqrSum(N_Vector x, N_Vector w) {
  const sunindextype n = Len(x);
  const sunrealtype *xd = Data(x), *wd = Data(w);
  sunrealtype sum = 0.0;
  for (sunindextype i = 0; i < n; ++i) {
    const sunrealtype p = xd[i] * wd[i];
    sum += p * p;
  }
  return sum;
}

sunrealtype WrmsNorm(N_Vector x, N_Vector w) {
  const sunrealtype m = WSqrSum(x, w) / static_cast<sunrealtype>(Len(x));
  return m <= 0.0 ? 0.0 : std::sqrt(m);
}

/// z = sum c[i] X[i] in the order of N_VLinearCombination_Serial: per element, c[0] X[0]
/// (or z itself when X[0] == z) first, then + c[i] X[i] for i = 1, 2, ... in turn. Adding up
/// to four terms per pass over z keeps that order (so the same rounding) and cuts the loads
/// and stores of z. It is the largest vector cost of an ERK step (the stage and solution
/// combinations of up to 8 vectors): four per pass took a Case 1 ARKODE flight from 1.50 to
/// 1.44 ms (best of 300).
int LinearCombination(int nvec, sunrealtype* c, N_Vector* X, N_Vector z) {
  if (nvec < 1) return -1;
  if (nvec == 1) return Scale(c[0], X[0], z), 0;
  if (nvec == 2) return LinearSum(c[0], X[0], c[1], X[1], z), 0;
  const sunindextype n = Len(z);
  sunrealtype* zd = Data(z);
  if (X[0] != z) {
    const sunrealtype* x0 = Data(X[0]);
    for (sunindextype j = 0; j < n; ++j) zd[j] = c[0] * x0[j];
  } else if (c[0] != 1.0) {
    for (sunindextype j = 0; j < n; ++j) zd[j] *= c[0];
  }
  bool aliased = false;  // z among X[1..]: then strictly one vector at a time, as SUNDIALS
  for (int i = 1; i < nvec; ++i) aliased = aliased || X[i] == z;
  int i = 1;
  if (!aliased) {
    for (; i + 3 < nvec; i += 4) {
      const sunrealtype *__restrict a = Data(X[i]), *__restrict b = Data(X[i + 1]),
                        *__restrict e = Data(X[i + 2]), *__restrict f = Data(X[i + 3]);
      sunrealtype* __restrict zr = zd;
      const sunrealtype ca = c[i], cb = c[i + 1], ce = c[i + 2], cf = c[i + 3];
      for (sunindextype j = 0; j < n; ++j) zr[j] = (((zr[j] + ca * a[j]) + cb * b[j]) + ce * e[j]) + cf * f[j];
    }
  }
  for (; i < nvec; ++i) {
    const sunrealtype* x = Data(X[i]);
    const sunrealtype ci = c[i];
    for (sunindextype j = 0; j < n; ++j) zd[j] += ci * x[j];
  }
  return 0;
}

/// Z[i] = a[i] x + Y[i].
int ScaleAddMulti(int nvec, sunrealtype* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
  if (nvec < 1) return -1;
  if (nvec == 1) return LinearSum(a[0], x, 1.0, Y[0], Z[0]), 0;
  const sunindextype n = Len(x);
  const sunrealtype* xd = Data(x);
  for (int i = 0; i < nvec; ++i) {
    const sunrealtype* yd = Data(Y[i]);
    sunrealtype* zd = Data(Z[i]);
    if (Y == Z) {
      for (sunindextype j = 0; j < n; ++j) zd[j] += a[i] * xd[j];
    } else {
      for (sunindextype j = 0; j < n; ++j) zd[j] = a[i] * xd[j] + yd[j];
    }
  }
  return 0;
}

int ScaleVectorArray(int nvec, sunrealtype* c, N_Vector* X, N_Vector* Z) {
  if (nvec < 1) return -1;
  if (nvec == 1) return Scale(c[0], X[0], Z[0]), 0;
  const sunindextype n = Len(Z[0]);
  for (int i = 0; i < nvec; ++i) {
    const sunrealtype* xd = Data(X[i]);
    sunrealtype* zd = Data(Z[i]);
    if (X == Z) {
      for (sunindextype j = 0; j < n; ++j) zd[j] *= c[i];
    } else {
      for (sunindextype j = 0; j < n; ++j) zd[j] = c[i] * xd[j];
    }
  }
  return 0;
}

int ConstVectorArray(int nvec, sunrealtype c, N_Vector* Z) {
  if (nvec < 1) return -1;
  for (int i = 0; i < nvec; ++i) Const(c, Z[i]);
  return 0;
}

/// Points v's operation table (copied by every clone the integrators make) at the kernels
/// above. v must be a serial vector with its fused operations enabled.
void Install(N_Vector v) {
  N_Vector_Ops o = v->ops;
  o->nvlinearsum = LinearSum;
  o->nvconst = Const;
  o->nvprod = Prod;
  o->nvdiv = Div;
  o->nvscale = Scale;
  o->nvabs = Abs;
  o->nvinv = Inv;
  o->nvaddconst = AddConst;
  o->nvdotprod = o->nvdotprodlocal = DotProd;
  o->nvmaxnorm = o->nvmaxnormlocal = MaxNorm;
  o->nvwrmsnorm = WrmsNorm;
  o->nvwsqrsumlocal = WSqrSum;
  o->nvlinearcombination = LinearCombination;
  o->nvscaleaddmulti = ScaleAddMulti;
  o->nvscalevectorarray = ScaleVectorArray;
  o->nvconstvectorarray = ConstVectorArray;
}

}  // namespace fastvec

/// What both SUNDIALS wrappers share: the context, the vector, the RHS trampoline and the
/// captured error message.
class SundialsBase : public Integrator {
 protected:
  SundialsBase(OdeRhs& rhs, int n, const double* y0, const IntegratorOptions& opt)
      : rhs_(rhs), n_(n), deadline_(opt.deadline) {
    const bool fast_kernels = opt.optimized_vector_kernels;
    if (SUNContext_Create(nullptr, &ctx_) != 0) throw SimulationError("SUNContext_Create failed");
    y_ = N_VNew_Serial(n, ctx_);
    if (y_ == nullptr) throw SimulationError("N_VNew_Serial failed");
    N_VEnableFusedOps_Serial(y_, SUNTRUE);
    if (fast_kernels) fastvec::Install(y_);
    std::memcpy(N_VGetArrayPointer(y_), y0, sizeof(double) * n);
  }
  ~SundialsBase() override {
    if (y_) N_VDestroy(y_);
    if (ctx_) SUNContext_Free(&ctx_);
  }
  static int Rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* self) {
    auto* me = static_cast<SundialsBase*>(self);
    // NV_DATA_S, not N_VGetArrayPointer: every vector here is serial (clones of y_), and the
    // generic call goes through two unoptimised library functions (2% of an ERK flight).
    // Past the deadline every call fails, not only the one that found it: SUNDIALS 6.4's
    // fixed-point solver (CVODE Adams) reports a failed evaluation as a convergence failure,
    // which CVODE retries with a smaller step, so a single failure would be stepped around
    // (the 1 ms limit of a 50 ms Adams flight let it finish).
    if (me->deadline_hit_) return -1;
    if (me->deadline_ && (++me->calls_ & 255u) == 0 && std::chrono::steady_clock::now() > *me->deadline_) {
      me->deadline_hit_ = true;
      return -1;  // unrecoverable: the integrator stops and reports it
    }
    (me->rhs_)(t, NV_DATA_S(y), NV_DATA_S(ydot));
    return 0;
  }
  static void OnError(int code, const char* module, const char* function, char* msg, void* self) {
    auto* me = static_cast<SundialsBase*>(self);
    std::ostringstream os;
    os << module << " " << function << " (" << code << "): " << msg;
    me->last_error_ = os.str();
  }
  [[noreturn]] void Fail(const char* what, int flag, double t) const {
    std::ostringstream os;
    os << what << " failed at t = " << t << " s with flag " << flag;
    if (deadline_hit_) os << ": the wall-clock limit of the flight (integration.max_wall_s) was reached";
    if (!last_error_.empty()) os << ": " << last_error_;
    throw SimulationError(os.str());
  }
  void Check(int flag, const char* what) const {
    if (flag < 0) Fail(what, flag, 0.0);
  }

  OdeRhs& rhs_;
  int n_;
  std::optional<std::chrono::steady_clock::time_point> deadline_;
  unsigned calls_{0};
  bool deadline_hit_{false};
  SUNContext ctx_{nullptr};
  N_Vector y_{nullptr};
  std::string last_error_;
  double tstop_{HUGE_VAL};  ///< the stop time in force
};

class Cvode final : public SundialsBase {
 public:
  Cvode(OdeRhs& rhs, int n, double t0, const double* y0, const std::string& method,
        const IntegratorOptions& opt)
      : SundialsBase(rhs, n, y0, opt), method_(method) {
    const bool bdf = method == "bdf";
    if (!bdf && method != "adams") throw SimulationError("unknown CVODE method \"" + method + "\": expected \"bdf\" or \"adams\"");
    mem_ = CVodeCreate(bdf ? CV_BDF : CV_ADAMS, ctx_);
    if (mem_ == nullptr) throw SimulationError("CVodeCreate failed");
    Check(CVodeSetErrHandlerFn(mem_, &OnError, this), "CVodeSetErrHandlerFn");
    Check(CVodeInit(mem_, &Rhs, t0, y_), "CVodeInit");
    Check(CVodeSetUserData(mem_, this), "CVodeSetUserData");
    Check(CVodeSStolerances(mem_, opt.rtol, opt.atol), "CVodeSStolerances");
    Check(CVodeSetMaxNumSteps(mem_, opt.max_steps), "CVodeSetMaxNumSteps");
    if (bdf) {
      A_ = SUNDenseMatrix(n, n, ctx_);
      ls_ = SUNLinSol_Dense(y_, A_, ctx_);
      Check(CVodeSetLinearSolver(mem_, ls_, A_), "CVodeSetLinearSolver");
    } else {
      nls_ = SUNNonlinSol_FixedPoint(y_, 0, ctx_);
      Check(CVodeSetNonlinearSolver(mem_, nls_), "CVodeSetNonlinearSolver");
    }
  }
  ~Cvode() override {
    CVodeFree(&mem_);
    if (ls_) SUNLinSolFree(ls_);
    if (A_) SUNMatDestroy(A_);
    if (nls_) SUNNonlinSolFree(nls_);
  }
  void Restart(double t, const double* y) override {
    banked_ = stats();  // CVodeReInit resets the counters: bank them first
    banked_.restarts += 1;
    std::memcpy(N_VGetArrayPointer(y_), y, sizeof(double) * n_);
    Check(CVodeReInit(mem_, t, y_), "CVodeReInit");
  }
  void AdvanceTo(double tout, double* y, double tstop) override {
    // SUNDIALS 6.4 keeps a stop time until it is replaced (there is no ClearStopTime yet),
    // so it is set on every call that changes it, HUGE_VAL standing for none.
    if (tstop != tstop_) Check(CVodeSetStopTime(mem_, tstop), "CVodeSetStopTime");
    tstop_ = tstop;
    sunrealtype tret = 0;
    last_error_.clear();
    const int flag = CVode(mem_, tout, y_, &tret, CV_NORMAL);
    if (flag < 0) Fail("CVODE", flag, tret);
    std::memcpy(y, N_VGetArrayPointer(y_), sizeof(double) * n_);
  }
  IntegratorStats stats() const override {
    IntegratorStats s = banked_;
    long v = 0;
    CVodeGetNumSteps(mem_, &v), s.steps += v;
    CVodeGetNumRhsEvals(mem_, &v), s.rhs_evals += v;
    // BDF's dense Jacobian is built by difference quotients: those calls count too.
    if (ls_ != nullptr && CVodeGetNumLinRhsEvals(mem_, &v) == 0) s.rhs_evals += v;
    CVodeGetNumErrTestFails(mem_, &v), s.error_test_failures += v;
    CVodeGetNumNonlinSolvConvFails(mem_, &v), s.solver_failures += v;
    return s;
  }
  std::string name() const override { return "CVODE " + method_; }

 private:
  std::string method_;
  void* mem_{nullptr};
  SUNMatrix A_{nullptr};
  SUNLinearSolver ls_{nullptr};
  SUNNonlinearSolver nls_{nullptr};
  IntegratorStats banked_;
};

ARKODE_ERKTableID TableId(const std::string& name) {
  if (name == "dormand_prince") return ARKODE_DORMAND_PRINCE_7_4_5;
  if (name == "bogacki_shampine") return ARKODE_BOGACKI_SHAMPINE_4_2_3;
  if (name == "cash_karp") return ARKODE_CASH_KARP_6_4_5;
  if (name == "fehlberg") return ARKODE_FEHLBERG_6_4_5;
  if (name == "verner") return ARKODE_VERNER_8_5_6;
  throw SimulationError("unknown ARKODE ERK table \"" + name +
                        "\": expected dormand_prince, bogacki_shampine, cash_karp, fehlberg or verner");
}

class ArkodeErk final : public SundialsBase {
 public:
  ArkodeErk(OdeRhs& rhs, int n, double t0, const double* y0, const std::string& table,
            const IntegratorOptions& opt)
      : SundialsBase(rhs, n, y0, opt), table_(table), rtol_(opt.rtol), atol_(opt.atol) {
    const ARKODE_ERKTableID id = TableId(table);
    mem_ = ERKStepCreate(&Rhs, t0, y_, ctx_);
    if (mem_ == nullptr) throw SimulationError("ERKStepCreate failed");
    Check(ERKStepSetErrHandlerFn(mem_, &OnError, this), "ERKStepSetErrHandlerFn");
    Check(ERKStepSetUserData(mem_, this), "ERKStepSetUserData");
    Check(ERKStepSStolerances(mem_, opt.rtol, opt.atol), "ERKStepSStolerances");
    Check(ERKStepSetTableNum(mem_, id), "ERKStepSetTableNum");
    Check(ERKStepSetMaxNumSteps(mem_, opt.max_steps), "ERKStepSetMaxNumSteps");
    // Without dense output (the sampled-data mode): Lagrange, not the default Hermite
    // interpolant. Simulate always stops at the sample instant, where ERKStep still
    // "interpolates" over the last few ulps to tstop; Hermite needs f at the new point for
    // that, one RHS call per sample that the restart then discards. Case 1: 9650 -> 8450
    // RHS calls, 1.48 -> 1.44 ms per flight, trajectory identical. With dense output (the
    // continuous mode, which steps past samples and interpolates there) the default
    // Hermite interpolant of the method's order.
    //
    // Degree 0 (issue 10): at the stop time ERKStep "interpolates" over those few ulps of
    // time (tstop - t <= 4 u h) between the last two solutions; the constant interpolant
    // returns the last solution itself, which differs from the linear one by |y'| 4 u h,
    // below the last bit of y here, and saves per restart the zeroing of 5 history vectors
    // (N_VConstVectorArray) and per stop the basis and combination (arkGetDky, LBasis).
    if (!opt.dense_output) {
      Check(ERKStepSetInterpolantType(mem_, ARK_INTERP_LAGRANGE), "ERKStepSetInterpolantType");
      Check(ERKStepSetInterpolantDegree(mem_, 0), "ERKStepSetInterpolantDegree");
    }
    // The error weights in one pass (issue 10): ARKODE's arkEwtSetSS makes four calls into
    // the library's unoptimised generic vector layer (N_VAbs, N_VScale, N_VAddConst, N_VInv)
    // at every step and restart; ErrorWeights does the same arithmetic in the same order.
    if (opt.optimized_vector_kernels) Check(ERKStepWFtolerances(mem_, &ErrorWeights), "ERKStepWFtolerances");
  }
  ~ArkodeErk() override { ERKStepFree(&mem_); }
  void Restart(double t, const double* y) override {
    // Start the next interval with the step the controller proposed last instead of a fresh
    // estimate: the dynamics are continuous across the jump except for the held input. Not
    // ERKStepGetLastStep: the last step of an interval is the one cut short to land on the
    // stop time, and carrying it made every 10 ms interval of Case 1 take two steps
    // (6.45 + 3.55 ms, alternating: 2407 steps, 16844 RHS calls) where one passes the error
    // test (1208 steps, 9650 RHS calls; max state error vs rtol 1e-12 from 6e-13 to 7e-12,
    // still far inside rtol 1e-8; summaries change by < 1.1e-11 relative).
    sunrealtype h = 0;
    if (ERKStepGetCurrentStep(mem_, &h) == 0 && h > 0) ERKStepSetInitStep(mem_, h);
    std::memcpy(N_VGetArrayPointer(y_), y, sizeof(double) * n_);
    Check(ERKStepReset(mem_, t, y_), "ERKStepReset");
    tstop_ = std::nan("");  // the reset cleared ARKODE's stop time: AdvanceTo sets it again
    restarts_ += 1;
  }
  void AdvanceTo(double tout, double* y, double tstop) override {
    if (tstop != tstop_) Check(ERKStepSetStopTime(mem_, tstop), "ERKStepSetStopTime");
    tstop_ = tstop;
    sunrealtype tret = 0;
    last_error_.clear();
    const int flag = ERKStepEvolve(mem_, tout, y_, &tret, ARK_NORMAL);
    if (flag < 0) Fail("ARKODE ERKStep", flag, tret);
    std::memcpy(y, N_VGetArrayPointer(y_), sizeof(double) * n_);
  }
  IntegratorStats stats() const override {
    IntegratorStats s;
    long v = 0;
    ERKStepGetNumSteps(mem_, &v), s.steps = v;
    ERKStepGetNumRhsEvals(mem_, &v), s.rhs_evals = v;
    ERKStepGetNumErrTestFails(mem_, &v), s.error_test_failures = v;
    s.restarts = restarts_;
    return s;
  }
  std::string name() const override { return "ARKODE ERK " + table_; }

 private:
  /// ewt_i = 1 / (rtol |y_i| + atol), exactly arkEwtSetSS's (fabs, times rtol, plus atol,
  /// reciprocal; no contraction); like it, -1 only when atol = 0 leaves a weight <= 0.
  static int ErrorWeights(N_Vector y, N_Vector w, void* self) {
    const auto* me = static_cast<const ArkodeErk*>(self);
    const sunindextype n = NV_LENGTH_S(y);
    const sunrealtype* yd = NV_DATA_S(y);
    sunrealtype* wd = NV_DATA_S(w);
    for (sunindextype i = 0; i < n; ++i) {
      const sunrealtype d = me->rtol_ * std::fabs(yd[i]) + me->atol_;
      if (me->atol_ == 0.0 && d <= 0.0) return -1;
      wd[i] = 1.0 / d;
    }
    return 0;
  }

  std::string table_;
  double rtol_{0}, atol_{0};
  void* mem_{nullptr};
  long restarts_{0};
};

}  // namespace

std::unique_ptr<Integrator> MakeCvode(OdeRhs& rhs, int n, double t0, const double* y0,
                                      const std::string& method, const IntegratorOptions& opt) {
  return std::make_unique<Cvode>(rhs, n, t0, y0, method, opt);
}

std::unique_ptr<Integrator> MakeArkodeErk(OdeRhs& rhs, int n, double t0, const double* y0,
                                          const std::string& table, const IntegratorOptions& opt) {
  return std::make_unique<ArkodeErk>(rhs, n, t0, y0, table, opt);
}

}  // namespace tricert::sim
