#pragma once
// SteadyStepper (method = steady): R(y) = f_E(y) + f_I(y) = 0 for the same discrete operator
// as time marching, by pseudo-transient continuation (docs/steady.md). Iteration k solves the
// backward-Euler step in pseudo-time with local steps,
//   (diag(1/dtau) - dR/dy) dy = R(y_k),   dtau_i = CFL_k * OdeSystem::local_time_steps,
// by one Newton step: SPGMR (SUNDIALS) on difference quotients of the full R, right-
// preconditioned by KLU factors (SparseLu) of diag(1/dtau) - P, with P the system's approximate
// Jacobian (the exact Jacobian of the first-order advective and boundary fluxes plus the exact
// viscous one). The CFL follows switched evolution relaxation (Mulder & van Leer 1985),
//   CFL_{k+1} = CFL_k * clamp((r_{k-1} / r_k)^beta, cfl_cut, cfl_growth),   capped at cfl_max,
// so the step grows without bound as the residual falls and the iteration becomes Newton's
// method. An iteration whose update is unphysical (the system's check_state or R throws a
// NumericalError) or blows up a residual is rejected: CFL *= cfl_cut, refactor, retry.
// M keeps P's strong particle blocks only (steady.drop_tolerance). P and its factors are
// refreshed only when the CFL moved by more than refactor_ratio since
// the last factorisation, or GMRES did not converge.
#include <exception>
#include <memory>

#include "linalg/sparse_lu.hpp"
#include "time/stepper.hpp"
#include "time/sundials_holders.hpp"

namespace mlsale::stepping {

class SteadyStepper : public Stepper {
 public:
  // ConfigError when the system has no steady Jacobian (a moving cloud) or implicit unknowns
  // other than all of y.
  SteadyStepper(OdeSystem& sys, Real t0, std::vector<Real> y0, const IntegratorSettings& set);
  ~SteadyStepper() override;

  // One pseudo-time iteration (the first call also evaluates the initial residual); nothing
  // once the report says done. soft and hard are ignored: pseudo-time is not time.
  Real advance_until(Real soft, Real hard) override;
  void set_stop_flag(const volatile std::sig_atomic_t* flag) override { stop_flag_ = flag; }
  const std::vector<Real>& state() const override { return y_; }
  Real time() const override { return t_; }
  IntegratorStats stats() const override;
  void reset(Real t, const Real* y) override;
  std::string describe() const override;
  const SteadyReport* steady_report() const override { return &report_; }

  // ---- for the SUNDIALS callbacks, whose data is the SteadyStepper ----
  // z = (diag(1/dtau) - dR/dy) v by a forward difference of R around y_.
  void apply_operator(const Real* v, Real* z);
  void apply_preconditioner(const Real* r, Real* z);
  void store_failure(std::exception_ptr e) { pending_ = e; }

 private:
  void residual(const Real* y, Real* r);
  // Per-equation L2 norms of r.
  std::vector<Real> norms(const std::vector<Real>& r) const;
  void record(double gmres_iterations, double seconds);
  // The pieces of advance_until: the initial residual, one trial update, the CFL law and stop
  // tests after an accepted one, the relative residuals of the report.
  void start(double seconds);
  int trial();
  void after_accepted(Real r_now, bool gmres_converged);
  Real update_residuals(const std::vector<Real>& r);
  void refactor();
  void build_compact_pattern();
  // Newton solve of iteration k into dy_; returns the GMRES flag.
  int solve_newton();
  void update_scales();

  OdeSystem& sys_;
  IntegratorSettings set_;
  Real t_ = 0;
  Index n_ = 0;
  int ncomp_ = 1;
  std::vector<Real> y_, r_, dy_, trial_, r_trial_, work_y_, work_r_;
  std::vector<Real> dtau_unit_, inv_dtau_;  // local steps at CFL 1; 1 / dtau of this iteration
  std::vector<Real> weight_;                // 1 / scale of every unknown (GMRES norms, dq)
  Real dq_scale_ = 1;                       // ||y||_weight for the difference quotient
  std::vector<Real> eq_weight_;  // per equation: weight_ at the initial state (residual units)
  Real reference_ = 0;           // largest scaled residual norm of any equation so far
  SteadyReport report_;
  Real last_r_ = 1;  // the SER residual of the last accepted iterate
  Real cfl_ = 0;
  Real best_residual_ = 2;  // stall detection: last residual that halved the best before
  long best_iteration_ = 0;
  Real factored_cfl_ = 0;
  bool need_factor_ = true;
  int consecutive_failures_ = 0;
  const volatile std::sig_atomic_t* stop_flag_ = nullptr;

  // P's pattern and the matrix factored: diag(1/dtau) - P, with the diagonal's positions.
  CsrMatrix P_, M_;
  std::vector<Index> diag_;    // of M_
  std::vector<Index> from_p_;  // M_'s entries in P_ (-1: explicit zero)
  SparseLu lu_;

  // Counters.
  long rhs_evals_ = 0, linear_iters_ = 0, factorisations_ = 0, jac_evals_ = 0, rejected_ = 0;
  long prec_solves_ = 0;
  double wall_seconds_ = 0, factor_seconds_ = 0, prec_seconds_ = 0, jac_seconds_ = 0;

  // Declaration order is destruction order reversed: the context goes last.
  ContextHolder context_;
  VectorPtr x_nv_, b_nv_, w_nv_;
  std::exception_ptr pending_;  // from a SUNDIALS callback
  SolverPtr gmres_;
  long last_gmres_ = 0;
};

}  // namespace mlsale::stepping
