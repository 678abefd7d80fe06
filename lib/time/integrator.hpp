#pragma once
// Time integration of an OdeSystem with ARKODE (SUNDIALS 6.4): ERKStep for explicit runs,
// ARKStep (additive ERK/DIRK pairs) for IMEX runs with KLU or preconditioned GMRES.
// Integrator is a facade over one stepper (lib/time/stepper.hpp, which also says where new
// steppers go); SUNDIALS stays behind it: only the private files of lib/time include it.
#include <csignal>
#include <memory>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "ode/ode_system.hpp"
#include "time/integrator_settings.hpp"

namespace mlsale {

struct IntegratorStats {
  long steps = 0;               // accepted steps
  long step_attempts = 0;       // accepted + rejected
  long error_test_fails = 0;    // steps rejected by the local error test
  long rhs_explicit_evals = 0;  // f_E evaluations (explicit: f_E + f_I evaluations)
  long rhs_implicit_evals = 0;  // f_I evaluations, including Newton and difference quotients
  long newton_iters = 0;
  long newton_conv_fails = 0;
  long linear_iters = 0;   // GMRES iterations
  long linear_setups = 0;  // calls of the linear-solver setup (KLU numeric refactorisation)
  long jac_evals = 0;      // OdeSystem::jacobian_implicit calls
  long prec_evals = 0;     // gmres: preconditioner setups that re-evaluated the Jacobian
  long prec_solves = 0;
  long pattern_resets = 0;  // KLU symbolic re-analyses + ARKODE resets on a pattern change
  long resets = 0;          // all ARKODE resets (pattern change, after_step, reset())
  double last_dt = 0;
  double max_dt = 0;        // largest accepted step
  double wall_seconds = 0;  // inside advance_to
  long jacobian_nnz = 0;
  // nnz of the matrix KLU's current symbolic analysis was made for; equals jacobian_nnz unless
  // a pattern change failed to trigger a new analysis (0 before the first factorisation).
  long analysed_nnz = 0;
  // KLU analysis + numeric factorisation (direct, or the Jacobian preconditioner), or the whole
  // setup of the system's own preconditioner (assembly and factorisation).
  double factor_seconds = 0;
  double prec_solve_seconds = 0;  // gmres: time applying the preconditioner
};

// Where a steady-state solve (method = steady) stands: its residual history and why it stopped.
// Residuals are L2 norms over particles of each equation (the system's residual_components()),
// scaled by the RMS of that equation's unknowns at the initial state, relative to the largest
// such scaled norm of any equation so far; `residual` is the largest of them.
struct SteadyReport {
  enum class Outcome { running, converged, stalled, failed };
  Outcome outcome = Outcome::running;
  std::string reason;  // why it stopped (stalled, failed), empty while running or converged
  long iterations = 0;
  Real cfl = 0;                     // CFL of the next iteration
  Real residual = 1;                // max over equations of the relative residual
  std::vector<Real> residuals;      // per equation, relative
  std::vector<Real> max_residuals;  // per equation, the absolute L2 norm relative 1 stands for
  // |sum_i R_i,0| / sum_i |R_i,0| of the last iterate: near 1 when the first equation's residual
  // is a net source (a closed domain whose discrete operator does not conserve it).
  Real first_equation_imbalance = 0;
  // One row per iteration: iteration, wall seconds, CFL, residual, per-equation relative
  // residuals, GMRES iterations of that iteration's Newton solve.
  std::vector<std::vector<double>> history;
  bool done() const { return outcome != Outcome::running; }
};

// What integrator.linear_solver = auto resolves to for an IMEX run of sys: direct (KLU on the
// exact Jacobian) while AMD estimates its factors small, gmres otherwise. When the estimate was
// computed, *lu_per_row receives it (nnz(L + U) per unknown), else 0.
LinearSolverKind auto_linear_solver(const OdeSystem& sys, const IntegratorSettings& settings,
                                    double* lu_per_row = nullptr);

class Integrator {
 public:
  // Throws ConfigError on inconsistent settings (imex on a system without implicit part,
  // unknown table or solver name, bad tolerances).
  Integrator(OdeSystem& sys, Real t0, std::vector<Real> y0, const IntegratorSettings& settings);
  ~Integrator();
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  // Integrates to exactly tout (tout is a stop time; no interpolation past it). After every
  // internal step: OdeSystem::check_state, then OdeSystem::after_step; a true return or a new
  // pattern_version resets ARKODE at the current (t, y). Throws NumericalError on failure.
  Real advance_to(Real tout);
  // Steps until t >= soft without cutting a step to land on it (a progress or check point, where
  // a cut step would shrink the next one and force an IMEX refactorisation); steps are cut only
  // to land exactly on hard >= soft (an output time, t_end). Returns the time reached.
  Real advance_until(Real soft, Real hard);

  // While *flag is non-zero, advance_to returns after the step in progress (possibly before
  // tout); the state is then that of the last accepted step. nullptr (the default): never.
  // Meant for an async-signal-safe flag set by a SIGINT/SIGTERM handler.
  void set_stop_flag(const volatile std::sig_atomic_t* flag);

  const std::vector<Real>& state() const;
  Real time() const;
  IntegratorStats stats() const;

  // Restarts the integration from (t, y) (y has size() entries); re-reads the Jacobian pattern.
  void reset(Real t, const Real* y);

  // One line naming method, tables, tolerances, step mode and linear solver, for run output.
  std::string describe() const;

  // method = steady: the solve's report (nullptr for the time-marching methods). There
  // advance_until makes one pseudo-time iteration per call (none once done()), time() stays
  // at t0 and state() is the last accepted iterate.
  const SteadyReport* steady_report() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace mlsale
