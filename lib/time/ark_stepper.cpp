#include "time/ark_stepper.hpp"

#include <arkode/arkode_arkstep.h>
#include <sunnonlinsol/sunnonlinsol_newton.h>

#include <algorithm>
#include <cmath>
#include <ostream>

namespace mlsale::stepping {
namespace {

const StepFunctions kArkStepFunctions = {
    "ARKStep",
    ARKStepSetUserData,
    ARKStepSetErrHandlerFn,
    ARKStepSStolerances,
    ARKStepSetFixedStep,
    ARKStepSetInitStep,
    ARKStepSetStabilityFn,
    ARKStepSetCFLFraction,
    ARKStepSetMaxStep,
    ARKStepSetStopTime,
    ARKStepReset,
    ARKStepEvolve,
    ARKStepGetNumSteps,
    ARKStepGetNumStepAttempts,
    ARKStepGetNumErrTestFails,
    ARKStepGetLastStep,
    ARKStepGetCurrentStep,
    ARKStepGetCurrentTime,
    ARKStepGetReturnFlagName,
    ARKStepFree,
};

int rhs_implicit_cb(realtype t, N_Vector y, N_Vector ydot, void* data) {
  auto* d = static_cast<ArkodeStepper*>(data);
  return d->guarded(
      [&] { d->system().rhs_implicit(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot)); });
}

int newton_conv_test_cb(SUNNonlinearSolver nls, N_Vector, N_Vector del, realtype tol, N_Vector ewt,
                        void* data) {
  return static_cast<ArkStepper*>(data)->newton_conv_test(nls, del, tol, ewt);
}

}  // namespace

ArkStepper::ArkStepper(OdeSystem& sys, Real t0, std::vector<Real> y0, const IntegratorSettings& set)
    : ArkodeStepper(sys, t0, std::move(y0), set, kArkStepFunctions) {
  if (!sys.has_implicit())
    throw ConfigError(
        "integrator.method = imex, but the system has no implicit part "
        "(no viscosity or heat conduction): use method = explicit");
  tables_ = imex_tables(set_);
  ls_ = std::make_unique<NewtonLinearSolver>(*this, choose_linear_solver(sys, set_));

  N_Vector y = state_vector();
  adopt_memory(ARKStepCreate(rhs_explicit_cb, rhs_implicit_cb, t_, y, context()), "ARKStepCreate");
  configure_common();
  set_tables();
  configure_newton(y);
  ls_->attach(memory(), y, context());
  void* m = memory();
  // Stage predictor and stage f_I. Measured on Taylor-Green, Re 1, 64^2, rtol 1e-4, GMRES +
  // (pruned) diffusion preconditioner, 10 steps, A/B on an idle core: the variable-order
  // predictor (2) instead of the trivial one, and f_I(z_i) deduced from the Newton solution
  // instead of evaluated once more (exact to the Newton tolerance), together take f_I
  // evaluations 164 -> 114, Newton iterations 36 -> 34, GMRES iterations 85 -> 67 and CPU
  // 1.00 -> 0.87 s; the velocity error moved 3.7515e-3 -> 3.7528e-3. With jitter 0.3:
  // 1.67 -> 1.51 s.
  check_flag(ARKStepSetPredictorMethod(m, 2), "ARKStepSetPredictorMethod");
  check_flag(ARKStepSetDeduceImplicitRhs(m, SUNTRUE), "ARKStepSetDeduceImplicitRhs");
  if (const Real coef = ls_->policy().newton_conv_coef; coef > 0)
    check_flag(ARKStepSetNonlinConvCoef(m, coef), "ARKStepSetNonlinConvCoef");
}

// The ARKODE memory goes before the Newton and linear solvers attached to it.
ArkStepper::~ArkStepper() { release_memory(); }

void ArkStepper::set_tables() {
  if (is_gkc21(tables_)) {
    auto [bi, be] = gkc21_tables();  // ARKODE copies them
    check_flag(ARKStepSetTables(memory(), 2, 1, bi.get(), be.get()), "ARKStepSetTables");
  } else {
    check_flag(ARKStepSetTableName(memory(), tables_.dirk, tables_.erk), "ARKStepSetTableName");
  }
}

void ArkStepper::configure_newton(N_Vector y) {
  nls_.reset(SUNNonlinSol_Newton(y, context()));
  if (!nls_) throw NumericalError("SUNNonlinSol_Newton failed");
  check_flag(ARKStepSetNonlinearSolver(memory(), nls_.get()), "ARKStepSetNonlinearSolver");
  // Replaces the test ARKStepSetNonlinearSolver installed; ARKODE does not set it again.
  if (SUNNonlinSolSetConvTestFn(nls_.get(), newton_conv_test_cb, this) != 0)
    throw NumericalError("SUNNonlinSolSetConvTestFn failed");
}

// ARKODE's own test carries the convergence-rate estimate from one stage (and step) into the
// next. After a fast first solve (a linear f_I converges in one iteration) that estimate is
// tiny, and every later stage solved with a stale-gamma factorisation was accepted after a
// single inaccurate iteration: with setups every 20 steps, ARK436 at rtol 1e-6 gave 1e-5
// errors and ARK548 2e-4 on the heat test, against 1e-7 with a setup every step. So the
// estimate is kept only while the matrix is the one it was measured with (same gamma), and
// restarts at 1 otherwise; the cost is an extra, cheap iteration (f_I and a solve, no
// factorisation). Otherwise this is ARKODE's test (crdown 0.3, rdiv 2.3).
int ArkStepper::newton_conv_test(SUNNonlinearSolver nls, N_Vector del, realtype tol, N_Vector ewt) {
  const Real delnrm = N_VWrmsNorm(del, ewt);
  int m = 0;
  if (SUNNonlinSolGetCurIter(nls, &m) != 0) return -1;
  if (m == 0) {
    // The first iteration has no previous delta in this solve: keep the carried rate (as
    // ARKODE does), unless a direct solve uses a factorisation made for another gamma. GMRES
    // applies the current gamma exactly; only its preconditioner is stale.
    if (!ls_->gmres()) {
      realtype g = ls_->setup_gamma();
      ARKStepGetCurrentGamma(memory(), &g);
      if (std::abs(g - ls_->setup_gamma()) > 1e-12 * std::abs(g)) crate_ = 1;
    }
  } else {
    crate_ = std::max(0.3 * crate_, delnrm / delp_);
  }
  const Real dcon = std::min<Real>(crate_, 1) * delnrm / tol;
  if (dcon <= 1) return SUN_NLS_SUCCESS;
  if (m >= 1 && delnrm > 2.3 * delp_) return SUN_NLS_CONV_RECVR;
  delp_ = delnrm;
  return SUN_NLS_CONTINUE;
}

void ArkStepper::add_stats(IntegratorStats& s) const {
  void* m = memory();
  long nfe = 0, nfi = 0, nfels = 0;
  ARKStepGetNumRhsEvals(m, &nfe, &nfi);
  ARKStepGetNumLinRhsEvals(m, &nfels);
  s.rhs_explicit_evals = nfe;
  s.rhs_implicit_evals = nfi + nfels;
  ARKStepGetNumNonlinSolvIters(m, &s.newton_iters);
  ARKStepGetNumNonlinSolvConvFails(m, &s.newton_conv_fails);
  ls_->add_stats(s);
}

void ArkStepper::describe_tables(std::ostream& o) const {
  o << " tables=" << tables_.erk << "+" << tables_.dirk;
}

}  // namespace mlsale::stepping
