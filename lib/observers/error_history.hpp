#pragma once
// Error norms against an exact solution, and their history at the output times (series
// `errors`, one report line per output time).
#include <ostream>
#include <vector>

#include "observers/snapshots.hpp"

namespace mlsale {

struct ErrorNorms {
  Real l1 = 0, l2 = 0, linf = 0;
};

struct FlowErrors {
  ErrorNorms density, velocity, pressure;
};

// Volume-weighted norms (L1, L2 normalised by the total volume) of the primitive-variable
// errors against the exact solution at time t.
template <int Dim>
FlowErrors flow_errors(const ParticleSet<Dim>& p, const IdealGas& gas,
                       const ExactSolution<Dim>& exact, Real t);

template <int Dim>
class ErrorHistory : public Observer<Dim> {
 public:
  ErrorHistory(ExactSolution<Dim> exact, const IdealGas& gas, Real interval, std::ostream& report)
      : exact_(std::move(exact)), gas_(gas), interval_(interval), report_(report) {}
  // The output times (those of Snapshots).
  Real next_time() const override { return clock_.next(); }
  bool hard_stop() const override { return true; }
  void start(const RunView<Dim>& v) override { clock_ = OutputClock(v.t, interval_, v.t_end); }
  void observe(const RunView<Dim>& v) override;
  void write_results(const RunView<Dim>& end, RunOutputs& out) override;
  // Rows: t, density L1, density L2, velocity L2, pressure L2.
  const std::vector<std::vector<double>>& history() const { return history_; }

 private:
  ExactSolution<Dim> exact_;
  IdealGas gas_;
  Real interval_;
  std::ostream& report_;
  OutputClock clock_{0, 0, 0};
  std::vector<std::vector<double>> history_;
};

}  // namespace mlsale
