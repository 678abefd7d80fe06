#pragma once
// Conservation monitor: the drift of the totals of the conserved variables over the run,
// |total(t) - total(t0)| / max(|total(t0)|, |mass(t0)|) per variable (the mass scales the
// variables whose total starts at zero, such as momentum at rest). Periodic and closed scenes
// conserve to round-off (Eq. 15 is antisymmetric in i, j); walls and far fields do not.
#include <algorithm>
#include <cmath>
#include <vector>

#include "observers/observer.hpp"

namespace mlsale {

template <int Dim>
class ConservationMonitor : public Observer<Dim> {
 public:
  void start(const RunView<Dim>& v) override { totals0_ = v.op().totals(v.state().data()); }
  void observe(const RunView<Dim>&) override {}
  void finish(const RunView<Dim>& v) override {
    const auto totals1 = v.op().totals(v.state().data());
    drift_.clear();
    for (int k = 0; k < Euler<Dim>::nvar; ++k) {
      const Real scale = std::max(std::abs(totals0_[k]), std::abs(totals0_[0]));
      drift_.push_back(std::abs(totals1[k] - totals0_[k]) / scale);
    }
  }
  // Mass, momentum..., energy; set by finish().
  const std::vector<Real>& drift() const { return drift_; }

 private:
  typename Euler<Dim>::State totals0_;
  std::vector<Real> drift_;
};

}  // namespace mlsale
