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

namespace mlsale {

struct IntegratorSettings {
  // "explicit": ERKStep on f_E + f_I. "imex": ARKStep, f_E explicit, f_I implicit.
  std::string method = "explicit";
  // explicit: 2 Heun-Euler, 3 Bogacki-Shampine, 4 Zonneveld, 5 Dormand-Prince.
  // imex: 2 GKC21 (Giraldo-Kelly-Constantinescu ARK2), 3 ARK324L2SA, 4 ARK436L2SA, 5 ARK548L2SA.
  int order = 4;
  // Optional ARKODE table name overriding order. explicit: one ERK name, e.g.
  // "ARKODE_BOGACKI_SHAMPINE_4_2_3". imex: "<ERK name>+<DIRK name>", or the family stem
  // "ARKODE_ARK324L2SA" / "ARKODE_ARK436L2SA" / "ARKODE_ARK548L2SA" / "ARKODE_ARK437L2SA" /
  // "ARKODE_ARK548L2SAb". Unknown names are a ConfigError.
  std::string table;
  Real rtol = 1e-6;
  Real atol = 1e-9;
  Real fixed_dt = 0;    // 0: adaptive; > 0: fixed steps (the last one shortened to land on tout)
  Real initial_dt = 0;  // 0: imex, cfl x the explicit stable step; explicit, ARKODE's estimate
  long max_steps = 10000000;  // total over the Integrator's life, not per advance_to
  // "direct": KLU (AMD ordering) on I - gamma J. "gmres": SPGMR with a left preconditioner,
  // refreshed only at linear-solver setups. "auto": direct while AMD's estimate of the factors
  // stays small (linear_solver.cpp, auto_linear_solver), gmres with the diffusion
  // preconditioner otherwise.
  std::string linear_solver = "auto";
  // gmres only. "jacobian": KLU factors of I - gamma J (the assembled Jacobian). "diffusion":
  // the system's own cheap preconditioner (OdeSystem::preconditioner_setup/solve); with
  // jtimes = "dq" no Jacobian is ever assembled. "auto": diffusion when the system has one.
  std::string preconditioner = "auto";
  // gmres only. "dq": ARKODE's difference quotient of f_I (one f_I per product, current y).
  // "assembled": J v with the CSR Jacobian of the last Jacobian evaluation.
  std::string jtimes = "dq";
  int krylov_dim = 20;  // gmres only: maximum Krylov subspace dimension
  // Linear-solver setup policy (0 = the default given here). A setup refactors I - gamma J;
  // the Jacobian itself is re-evaluated only every max_steps_between_jac steps or on failure.
  int lsetup_frequency = 0;       // steps between setups (ARKODE default 20)
  int max_steps_between_jac = 0;  // steps between Jacobian evaluations (ARKODE default 50)
  Real delta_gamma_max = 0;       // relative gamma change forcing a setup (default 0.2)
  Real newton_conv_coef = 0;      // Newton tolerance as a fraction of the local error
                                  // tolerance (0 = ARKODE's 0.1)
  Real cfl_safety = 1;            // the step cap is cfl_safety * OdeSystem::explicit_stable_dt
};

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

// What integrator.linear_solver = "auto" resolves to for an IMEX run of sys: "direct" (KLU on
// the exact Jacobian) while AMD estimates its factors small, "gmres" otherwise. When the
// estimate was computed, *lu_per_row receives it (nnz(L + U) per unknown), else 0.
std::string auto_linear_solver(const OdeSystem& sys, const IntegratorSettings& settings,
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

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace mlsale
