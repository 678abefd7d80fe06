#pragma once
// Steady-state stop (key steady.tolerance): every steady.interval (soft stops) the relative
// change of the velocity field per unit time since the last check,
//   ||u(t) - u(t_prev)|| / ((t - t_prev) ||u(t)||),  volume-weighted L2 norms,
// and the run ends at the first check below the tolerance (series `steady_residual`).
#include <vector>

#include "observers/observer.hpp"

namespace mlsale {

// Relative change of the velocity field per unit time, volume-weighted L2 norms (p's volumes).
template <int Dim>
Real steady_residual(const ParticleSet<Dim>& p, const Eigen::Matrix<Real, Dim, Eigen::Dynamic>& u,
                     const Eigen::Matrix<Real, Dim, Eigen::Dynamic>& u_prev, Real dt);

template <int Dim>
class SteadyState : public Observer<Dim> {
 public:
  SteadyState(Real tolerance, Real interval) : tolerance_(tolerance), interval_(interval) {}
  Real next_time() const override { return clock_.next(); }
  void start(const RunView<Dim>& v) override;
  void observe(const RunView<Dim>& v) override;
  bool stop_run() const override { return steady_; }
  void write_results(const RunView<Dim>& end, RunOutputs& out) override;

  Real tolerance() const { return tolerance_; }
  bool steady() const { return steady_; }
  bool checked() const { return !history_.empty(); }
  Real last_residual() const { return history_.empty() ? 0.0 : history_.back()[1]; }

 private:
  Real tolerance_, interval_;
  CheckClock clock_{0, 0};
  Real t_prev_ = 0;
  Eigen::Matrix<Real, Dim, Eigen::Dynamic> u_prev_;
  std::vector<std::vector<double>> history_;  // t, residual
  bool steady_ = false;
};

}  // namespace mlsale
