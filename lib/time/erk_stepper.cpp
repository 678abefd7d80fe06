#include "time/erk_stepper.hpp"

#include <arkode/arkode_erkstep.h>

#include <ostream>

#include "time/butcher_tables.hpp"

namespace mlsale::stepping {
namespace {

const StepFunctions kErkStepFunctions = {
    "ERKStep",
    ERKStepSetUserData,
    ERKStepSetErrHandlerFn,
    ERKStepSStolerances,
    ERKStepSetFixedStep,
    ERKStepSetInitStep,
    ERKStepSetStabilityFn,
    ERKStepSetCFLFraction,
    ERKStepSetMaxStep,
    ERKStepSetStopTime,
    ERKStepReset,
    ERKStepEvolve,
    ERKStepGetNumSteps,
    ERKStepGetNumStepAttempts,
    ERKStepGetNumErrTestFails,
    ERKStepGetLastStep,
    ERKStepGetCurrentStep,
    ERKStepGetCurrentTime,
    ERKStepGetReturnFlagName,
    ERKStepFree,
};

// method = explicit on a system with an implicit part: one ERK right-hand side f_E + f_I.
int rhs_sum_cb(realtype t, N_Vector y, N_Vector ydot, void* data) {
  auto* d = static_cast<ArkodeStepper*>(data);
  return d->guarded([&] {
    static_cast<ErkStepper*>(d)->rhs_sum(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  });
}

}  // namespace

ErkStepper::ErkStepper(OdeSystem& sys, Real t0, std::vector<Real> y0, const IntegratorSettings& set)
    : ArkodeStepper(sys, t0, std::move(y0), set, kErkStepFunctions) {
  table_ = explicit_table(set_);
  explicit_sum_ = sys.has_implicit();
  if (explicit_sum_) tmp_.assign(size(), 0.0);

  N_Vector y = state_vector();
  adopt_memory(ERKStepCreate(explicit_sum_ ? rhs_sum_cb : rhs_explicit_cb, t_, y, context()),
               "ERKStepCreate");
  configure_common();
  check_flag(ERKStepSetTableName(memory(), table_.c_str()), "ERKStepSetTableName");
}

void ErkStepper::rhs_sum(Real t, const Real* y, Real* ydot) {
  system().rhs_explicit(t, y, ydot);
  system().rhs_implicit(t, y, tmp_.data());
  for (Index i = 0; i < size(); ++i) ydot[i] += tmp_[i];
}

void ErkStepper::add_stats(IntegratorStats& s) const {
  long nfe = 0;
  ERKStepGetNumRhsEvals(memory(), &nfe);
  s.rhs_explicit_evals = nfe;
  s.rhs_implicit_evals = explicit_sum_ ? nfe : 0;
}

void ErkStepper::describe_tables(std::ostream& o) const {
  o << " table=" << table_ << (explicit_sum_ ? " rhs=f_E+f_I" : " rhs=f_E");
}

}  // namespace mlsale::stepping
