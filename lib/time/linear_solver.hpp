#pragma once
// The linear solver of ArkStepper's Newton iteration on I - gamma J, J = d f_I / d y:
//   direct:  KLU (AMD ordering) on the assembled Jacobian, behind a thin wrapper that times
//            ARKODE's setups;
//   gmres:   SPGMR with a left preconditioner, either KLU factors of I - gamma J (the
//            assembled Jacobian) or the system's own diffusion preconditioner
//            (OdeSystem::preconditioner_setup/solve), with J v by ARKODE's difference quotient,
//            our partial one (implicit_unknowns() < size()), or the assembled Jacobian.
// Also the linear-solver setup policy (how often I - gamma J is refactored), whose defaults are
// resolved in resolve_setup_policy and nowhere else.
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include <cstdint>
#include <ostream>
#include <vector>

#include "time/integrator.hpp"
#include "time/sundials_holders.hpp"

namespace mlsale::stepping {

class ArkodeStepper;

// What integrator.linear_solver, preconditioner and jtimes resolve to for one IMEX run.
struct LinearSolverChoice {
  bool gmres = false;
  bool own_prec = false;  // gmres with the system's preconditioner
  bool need_J = false;    // the assembled Jacobian is used (direct, jacobian prec, assembled J v)
  double auto_lu_per_row = 0;  // the estimate linear_solver = auto decided on (0: none made)
};

// Resolves the "auto" values of set.linear_solver and set.preconditioner in place and checks
// the combination against the system. ConfigError on an unknown or inconsistent choice.
LinearSolverChoice choose_linear_solver(const OdeSystem& sys, IntegratorSettings& set);

// The linear-solver setup policy handed to ARKStep. A setup refactors I - gamma J; the
// Jacobian itself is re-evaluated only every max_steps_between_jac steps or on failure.
struct SetupPolicy {
  int lsetup_frequency = 0;        // steps between setups
  long max_steps_between_jac = 0;  // steps between Jacobian evaluations
  Real delta_gamma_max = 0;        // relative gamma change forcing a setup
  Real newton_conv_coef = 0;       // > 0: set; 0: ARKODE's own (0.1), left unset
  // The system's own preconditioner without a given lsetup_frequency: the frequency follows
  // the measured setup and step times (NewtonLinearSolver::adapt_setup_frequency).
  bool adaptive_frequency = false;
};
// The one place the IntegratorSettings zeros ("the default") become values.
SetupPolicy resolve_setup_policy(const IntegratorSettings& set, const LinearSolverChoice& c);

class NewtonLinearSolver {
 public:
  // Makes no SUNDIALS call; attach() does.
  NewtonLinearSolver(ArkodeStepper& stepper, const LinearSolverChoice& choice);
  ~NewtonLinearSolver();
  NewtonLinearSolver(const NewtonLinearSolver&) = delete;
  NewtonLinearSolver& operator=(const NewtonLinearSolver&) = delete;

  // Reads the Jacobian pattern, builds the solvers, hands them to the ARKStep memory and sets
  // the setup policy (after ARKStepSetNonlinearSolver).
  void attach(void* arkode_mem, N_Vector y, SUNContext ctx);
  // On a changed Jacobian pattern (a neighbour rebuild): re-reads it and redoes KLU's symbolic
  // analysis; true when it did, and ARKODE must then be reset to forget its saved Jacobian.
  bool refresh_pattern();
  // After an ARKODE reset: the saved Jacobian is stale.
  void forget_jacobian() { have_J_ = false; }
  // After each accepted step: the adaptive setup frequency of the system's own preconditioner.
  void adapt_setup_frequency();

  void add_stats(IntegratorStats& s) const;
  void describe(std::ostream& o) const;
  const SetupPolicy& policy() const { return policy_; }
  bool gmres() const { return choice_.gmres; }
  // The gamma of the matrix the current factorisation / preconditioner was built with.
  Real setup_gamma() const { return setup_gamma_; }
  // The timed KLU wrapper's report of one setup by ARKODE.
  void record_factorisation(double seconds);

 private:
  void load_pattern();
  void evaluate_jacobian(Real t, const Real* y);
  void write_pattern(SUNMatrix M) const;
  void reinit_linear_algebra();
  void attach_gmres(void* mem, N_Vector y, SUNContext ctx);
  void attach_direct(void* mem, SUNContext ctx);
  void apply_setup_policy(void* mem);

  // SUNDIALS callbacks; user_data is the ArkodeStepper, which leads to this solver.
  static NewtonLinearSolver& from(void* user_data);
  static int jacobian_cb(realtype t, N_Vector y, N_Vector, SUNMatrix Jac, void* data, N_Vector,
                         N_Vector, N_Vector);
  static int prec_setup_cb(realtype t, N_Vector y, N_Vector, booleantype jok, booleantype* jcur,
                           realtype gamma, void* data);
  static int prec_solve_cb(realtype, N_Vector, N_Vector, N_Vector r, N_Vector z, realtype, realtype,
                           int, void* data);
  static int own_prec_setup_cb(realtype t, N_Vector y, N_Vector, booleantype, booleantype* jcur,
                               realtype gamma, void* data);
  static int own_prec_solve_cb(realtype, N_Vector, N_Vector, N_Vector r, N_Vector z, realtype,
                               realtype, int, void* data);
  static int jtimes_partial_cb(N_Vector v, N_Vector Jv, realtype t, N_Vector y, N_Vector fy,
                               void* data, N_Vector tmp);
  static int jtimes_cb(N_Vector v, N_Vector Jv, realtype t, N_Vector y, N_Vector, void* data,
                       N_Vector);

  ArkodeStepper& stepper_;
  OdeSystem& sys_;
  const IntegratorSettings& set_;
  LinearSolverChoice choice_;
  SetupPolicy policy_;
  Index n_ = 0;
  void* mem_ = nullptr;  // the ARKStep memory attached to

  // Destroyed in reverse: ARKODE's solver (the wrapper or SPGMR) before the KLU it wraps.
  MatrixPtr A_;    // direct: ARKODE's I - gamma J; gmres: our preconditioner P
  SolverPtr klu_;  // KLU on A (direct solve or preconditioner)
  SolverPtr ls_;   // what ARKODE sees: timed KLU wrapper, or SPGMR

  // Jacobian of f_I in the system's CSR form, and where each row's diagonal sits.
  CsrMatrix J_;
  std::vector<Index> diag_pos_;
  bool have_J_ = false;
  std::uint64_t pattern_version_ = 0;
  Real setup_gamma_ = 0;

  // Counters ARKODE does not keep.
  long own_jac_evals_ = 0;     // gmres: Jacobian evaluations of the preconditioner or J v
  long jtimes_rhs_evals_ = 0;  // f_I evaluations of jtimes_partial_cb
  long own_setups_ = 0;        // setups of the system's own preconditioner
  long pattern_resets_ = 0;
  double factor_seconds_ = 0;
  double prec_solve_seconds_ = 0;
  int lsetup_frequency_ = 0;  // the value ARKODE has now
};

}  // namespace mlsale::stepping
