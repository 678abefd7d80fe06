#pragma once
// What the two ARKODE steppers (ErkStepper, ArkStepper) share: the state and its N_Vector,
// tolerances, fixed or first step, the step cap of the stability function, stop times, the
// step loop, statistics, resets and failure reports. ARKStep and ERKStep have the same
// options under different prefixes (SUNDIALS 6.4 has no common ARKode* API), so each stepper
// hands this base a StepFunctions table of its prefix and every such call is written once.
//
// No C++ exception crosses a SUNDIALS callback: guarded() catches it, stores it, and the
// stepper rethrows it after the ARKODE call returns.
#include <arkode/arkode.h>

#include <csignal>
#include <exception>
#include <ostream>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "time/stepper.hpp"
#include "time/sundials_holders.hpp"

namespace mlsale::stepping {

class NewtonLinearSolver;

// The ARKStep / ERKStep functions with one signature for both prefixes.
struct StepFunctions {
  const char* prefix;  // "ARKStep" or "ERKStep", for error messages
  int (*set_user_data)(void*, void*);
  int (*set_err_handler_fn)(void*, ARKErrHandlerFn, void*);
  int (*ss_tolerances)(void*, realtype, realtype);
  int (*set_fixed_step)(void*, realtype);
  int (*set_init_step)(void*, realtype);
  int (*set_stability_fn)(void*, ARKExpStabFn, void*);
  int (*set_cfl_fraction)(void*, realtype);
  int (*set_max_step)(void*, realtype);
  int (*set_stop_time)(void*, realtype);
  int (*reset)(void*, realtype, N_Vector);
  int (*evolve)(void*, realtype, N_Vector, realtype*, int);
  int (*get_num_steps)(void*, long*);
  int (*get_num_step_attempts)(void*, long*);
  int (*get_num_err_test_fails)(void*, long*);
  int (*get_last_step)(void*, realtype*);
  int (*get_current_step)(void*, realtype*);
  int (*get_current_time)(void*, realtype*);
  char* (*get_return_flag_name)(long);
  void (*free)(void**);
};

// Consecutive NumericalErrors from the system that are reported to ARKODE as recoverable
// (step cut) before we report them as unrecoverable and stop.
constexpr int kMaxRecoverableFailures = 8;

// "%.9g", for messages and describe().
std::string fmt(double x);

// Throws ConfigError naming the call when ARKODE rejects an option.
void check_flag(int flag, const std::string& call);

class ArkodeStepper : public Stepper {
 public:
  ~ArkodeStepper() override;
  ArkodeStepper(const ArkodeStepper&) = delete;
  ArkodeStepper& operator=(const ArkodeStepper&) = delete;

  Real advance_until(Real soft, Real hard) override;
  void set_stop_flag(const volatile std::sig_atomic_t* flag) override { stop_flag_ = flag; }
  const std::vector<Real>& state() const override { return y_; }
  Real time() const override { return t_; }
  IntegratorStats stats() const override;
  void reset(Real t, const Real* y) override;
  std::string describe() const override;

  // ---- for the SUNDIALS callbacks, whose user_data is the ArkodeStepper ----
  OdeSystem& system() const { return sys_; }
  const IntegratorSettings& settings() const { return set_; }
  Index size() const { return n_; }
  void* memory() const { return mem_; }
  long num_steps() const;
  double step_seconds() const { return step_seconds_; }
  // The largest value over the ranks of a distributed system (MPI_Allreduce), the value itself
  // for a serial one. Collective: a decision taken from a rank's own measurements (timings)
  // must be the same on every rank, or the ranks' ARKODE calls (and exchanges) part ways.
  double agreed_max(double value) const;
  // The implicit steppers' linear solver (its callbacks reach it through user_data).
  virtual NewtonLinearSolver* linear_solver() { return nullptr; }
  // Runs f for a callback and returns its SUNDIALS flag: 0, 1 (recoverable: ARKODE cuts the
  // step) for a NumericalError of the system, -1 for anything else, stored for rethrowing.
  template <class F>
  int guarded(F&& f) {
    try {
      f();
      return 0;
    } catch (const NumericalError& e) {
      // A cut step may avoid the unphysical state; give ARKODE a few tries.
      system_message_ = e.what();
      ++consecutive_failures_;
      return consecutive_failures_ > kMaxRecoverableFailures ? -1 : 1;
    } catch (...) {
      pending_ = std::current_exception();
      return -1;
    }
  }
  // An error text for the NumericalError of a failing step (ARKODE's, or a solver's).
  void set_arkode_message(std::string text) { ark_message_ = std::move(text); }

 protected:
  // Stores the state; makes no SUNDIALS call but creating the context.
  ArkodeStepper(OdeSystem& sys, Real t0, std::vector<Real> y0, const IntegratorSettings& set,
                const StepFunctions& fns);

  // The steps of a stepper's constructor, in this order: state_vector(), create the ARKODE
  // memory with it and adopt_memory(), configure_common(), then the stepper's own options.
  N_Vector state_vector();
  SUNContext context() const { return context_.ctx; }
  void adopt_memory(void* mem, const char* create_call);
  void configure_common();
  // Frees the ARKODE memory; a stepper calls it in its destructor, before the solvers
  // attached to the memory go.
  void release_memory();

  // ---- what the steppers add ----
  // Whether a run without initial_dt starts at the step cap (else at ARKODE's estimate).
  virtual bool starts_at_step_cap() const = 0;
  // After each accepted step, before the system's check_state and after_step.
  virtual void on_step_accepted() {}
  // After the system's after_step and in reset(): re-reads a changed Jacobian pattern; true
  // when ARKODE must then be reset.
  virtual bool refresh_pattern() { return false; }
  // After every ARKODE reset.
  virtual void on_reset() {}
  // The counters beyond steps, attempts and error-test failures.
  virtual void add_stats(IntegratorStats& s) const = 0;
  // describe(): the tables after "method=", and the solver part at the end.
  virtual void describe_tables(std::ostream& o) const = 0;
  virtual void describe_solver(std::ostream&) const {}

  IntegratorSettings set_;  // linear_solver and preconditioner resolved from "auto"
  Real t_ = 0;
  std::vector<Real> y_;  // the state; the N_Vector wraps its storage (never resized)

 private:
  void after_step();
  void do_reset();
  [[noreturn]] void fail(int flag);
  void rethrow_pending();

  OdeSystem& sys_;
  const StepFunctions& fns_;
  Index n_ = 0;
  const volatile std::sig_atomic_t* stop_flag_ = nullptr;

  // Declaration order is destruction order reversed: the context goes last.
  ContextHolder context_;
  VectorPtr y_nv_;
  void* mem_ = nullptr;

  // Callback failure state.
  std::exception_ptr pending_;
  std::string system_message_;  // last NumericalError text from the system in this step
  std::string ark_message_;     // last error text ARKODE (or a linear solver) reported
  int consecutive_failures_ = 0;

  // Counters ARKODE does not keep.
  long resets_ = 0;
  double max_dt_ = 0;
  double wall_seconds_ = 0;
  double step_seconds_ = 0;  // inside *StepEvolve
  bool first_step_capped_ = false;
};

// f_E, the explicit right-hand side of both steppers (user_data: the ArkodeStepper).
int rhs_explicit_cb(realtype t, N_Vector y, N_Vector ydot, void* data);

}  // namespace mlsale::stepping
