#pragma once
// method = imex: ARKStep with f_E explicit and f_I implicit (an additive ERK/DIRK pair), its
// stage equations solved by Newton with our convergence test and a NewtonLinearSolver.
#include <memory>
#include <vector>

#include "time/arkode_stepper.hpp"
#include "time/butcher_tables.hpp"
#include "time/linear_solver.hpp"

namespace mlsale::stepping {

class ArkStepper final : public ArkodeStepper {
 public:
  // ConfigError on a system without implicit part, an unknown table pair, or an inconsistent
  // linear-solver choice.
  ArkStepper(OdeSystem& sys, Real t0, std::vector<Real> y0, const IntegratorSettings& set);
  ~ArkStepper() override;

  NewtonLinearSolver* linear_solver() override { return ls_.get(); }
  // The Newton convergence test (see ark_stepper.cpp); a SUNNonlinSolConvTestFn's job.
  int newton_conv_test(SUNNonlinearSolver nls, N_Vector del, realtype tol, N_Vector ewt);

 private:
  bool starts_at_step_cap() const override { return true; }
  void on_step_accepted() override { ls_->adapt_setup_frequency(); }
  bool refresh_pattern() override { return ls_->refresh_pattern(); }
  // A reset starts the Newton history afresh too: a restart from this point has no carried
  // convergence rate, so the uninterrupted run must not keep one either (with a fixed step and
  // tight tolerances the carried crate_ left a restart 2e-10 (pressure) from the uninterrupted
  // run, serial and MPI alike).
  void on_reset() override {
    ls_->forget_jacobian();
    crate_ = 1;
    delp_ = 0;
  }
  void add_stats(IntegratorStats& s) const override;
  void describe_tables(std::ostream& o) const override;
  void describe_solver(std::ostream& o) const override { ls_->describe(o); }
  void set_tables();
  void configure_newton(N_Vector y);

  ImexPair tables_{};
  std::unique_ptr<NewtonLinearSolver> ls_;
  NonlinPtr nls_;  // Newton, with our convergence test
  // Newton convergence-rate estimate of newton_conv_test and its last update norm.
  Real crate_ = 1;
  Real delp_ = 0;
};

}  // namespace mlsale::stepping
