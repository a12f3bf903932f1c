#include "verify/integrators.h"

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_version.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cstring>
#include <sstream>

#include "common/errors.h"

namespace tricert::verify {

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

/// What both SUNDIALS wrappers share: the context, the vector, the RHS trampoline and the
/// captured error message.
class SundialsBase : public Integrator {
 protected:
  SundialsBase(OdeRhs& rhs, int n, const double* y0) : rhs_(rhs), n_(n) {
    if (SUNContext_Create(nullptr, &ctx_) != 0) throw SimulationError("SUNContext_Create failed");
    y_ = N_VNew_Serial(n, ctx_);
    if (y_ == nullptr) throw SimulationError("N_VNew_Serial failed");
    N_VEnableFusedOps_Serial(y_, SUNTRUE);
    std::memcpy(N_VGetArrayPointer(y_), y0, sizeof(double) * n);
  }
  ~SundialsBase() override {
    if (y_) N_VDestroy(y_);
    if (ctx_) SUNContext_Free(&ctx_);
  }
  static int Rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* self) {
    auto* me = static_cast<SundialsBase*>(self);
    (me->rhs_)(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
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
    if (!last_error_.empty()) os << ": " << last_error_;
    throw SimulationError(os.str());
  }
  void Check(int flag, const char* what) const {
    if (flag < 0) Fail(what, flag, 0.0);
  }

  OdeRhs& rhs_;
  int n_;
  SUNContext ctx_{nullptr};
  N_Vector y_{nullptr};
  std::string last_error_;
};

class Cvode final : public SundialsBase {
 public:
  Cvode(OdeRhs& rhs, int n, double t0, const double* y0, const std::string& method,
        const IntegratorOptions& opt)
      : SundialsBase(rhs, n, y0), method_(method) {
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
  void AdvanceTo(double tout, double* y, bool stop) override {
    if (stop) Check(CVodeSetStopTime(mem_, tout), "CVodeSetStopTime");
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
      : SundialsBase(rhs, n, y0), table_(table) {
    const ARKODE_ERKTableID id = TableId(table);
    mem_ = ERKStepCreate(&Rhs, t0, y_, ctx_);
    if (mem_ == nullptr) throw SimulationError("ERKStepCreate failed");
    Check(ERKStepSetErrHandlerFn(mem_, &OnError, this), "ERKStepSetErrHandlerFn");
    Check(ERKStepSetUserData(mem_, this), "ERKStepSetUserData");
    Check(ERKStepSStolerances(mem_, opt.rtol, opt.atol), "ERKStepSStolerances");
    Check(ERKStepSetTableNum(mem_, id), "ERKStepSetTableNum");
    Check(ERKStepSetMaxNumSteps(mem_, opt.max_steps), "ERKStepSetMaxNumSteps");
  }
  ~ArkodeErk() override { ERKStepFree(&mem_); }
  void Restart(double t, const double* y) override {
    // Start the next interval with the last accepted step instead of a fresh estimate:
    // the dynamics are continuous across the jump except for the held input.
    sunrealtype h = 0;
    if (ERKStepGetLastStep(mem_, &h) == 0 && h > 0) ERKStepSetInitStep(mem_, h);
    std::memcpy(N_VGetArrayPointer(y_), y, sizeof(double) * n_);
    Check(ERKStepReset(mem_, t, y_), "ERKStepReset");
    restarts_ += 1;
  }
  void AdvanceTo(double tout, double* y, bool stop) override {
    if (stop) Check(ERKStepSetStopTime(mem_, tout), "ERKStepSetStopTime");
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
  std::string table_;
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

}  // namespace tricert::verify
