#pragma once
// method = explicit: ERKStep on f_E, or on f_E + f_I when the system has an implicit part (the
// explicit baseline of an IMEX run). No matrix, no linear or nonlinear solver.
#include <string>
#include <vector>

#include "time/arkode_stepper.hpp"

namespace mlsale::stepping {

class ErkStepper final : public ArkodeStepper {
 public:
  // ConfigError on an unknown table or order.
  ErkStepper(OdeSystem& sys, Real t0, std::vector<Real> y0, const IntegratorSettings& set);
  ~ErkStepper() override { release_memory(); }

  // f_E + f_I into ydot (the right-hand side of an explicit run on an implicit system).
  void rhs_sum(Real t, const Real* y, Real* ydot);

 private:
  bool starts_at_step_cap() const override { return false; }
  void add_stats(IntegratorStats& s) const override;
  void describe_tables(std::ostream& o) const override;

  std::string table_;
  bool explicit_sum_ = false;  // the system has an implicit part: ERK on f_E + f_I
  std::vector<Real> tmp_;      // f_I scratch of rhs_sum
};

}  // namespace mlsale::stepping
