#pragma once
// SteadySolve: the observer of a steady-state solve (integrator.method = steady, docs/steady.md).
// The stepper makes one pseudo-time iteration per stop; this observer ends the run when the
// solve is done (converged, stalled; a failure throws), prints a progress line every
// output.progress_seconds with the residual of each equation, and writes the residual history
// (series `steady_residual_history`) and the outcome (summary: steady, steady_outcome,
// steady_iterations, steady_residual, steady_reason).
#include <string>

#include "core/timer.hpp"
#include "observers/observer.hpp"

namespace mlsale {

// "mass", "momentum_x", ..., "energy": the equations of a Dim-dimensional flow.
template <int Dim>
std::vector<std::string> equation_names();

const char* to_string(SteadyReport::Outcome o);

template <int Dim>
class SteadySolve : public Observer<Dim> {
 public:
  SteadySolve(std::string driver, Real progress_seconds, Real tolerance)
      : driver_(std::move(driver)), seconds_(progress_seconds), tolerance_(tolerance) {}
  void start(const RunView<Dim>& v) override;
  void observe(const RunView<Dim>& v) override;
  bool stop_run() const override { return done_; }
  void finish(const RunView<Dim>& v) override;
  void write_results(const RunView<Dim>& end, RunOutputs& out) override;

  bool converged() const { return report_.outcome == SteadyReport::Outcome::converged; }
  const SteadyReport& report() const { return report_; }

 private:
  void line(const SteadyReport& r, const IntegratorStats& st) const;
  std::string driver_;
  Real seconds_, tolerance_;
  Timer wall_;
  double last_line_ = 0;
  bool done_ = false;
  SteadyReport report_;  // copied at finish
};

}  // namespace mlsale
