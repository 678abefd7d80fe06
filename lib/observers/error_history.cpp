#include "observers/error_history.hpp"

#include <cmath>
#include <cstdio>

namespace mlsale {

template <int Dim>
FlowErrors flow_errors(const ParticleSet<Dim>& p, const IdealGas& gas,
                       const ExactSolution<Dim>& exact, Real t) {
  using Model = Euler<Dim>;
  FlowErrors e;
  Real vol = 0;
  for (Index i = 0; i < p.size(); ++i) {
    const auto q = Model::to_primitive(typename Model::State(p.U.col(i)), gas);
    const auto qe = exact(p.x.col(i), t);
    const Real V = p.volume[i];
    const Real er = std::abs(q[0] - qe[0]);
    const Real eu = (q.template segment<Dim>(1) - qe.template segment<Dim>(1)).norm();
    const Real ep = std::abs(q[Dim + 1] - qe[Dim + 1]);
    for (auto [norm, err] :
         {std::pair<ErrorNorms*, Real>{&e.density, er}, {&e.velocity, eu}, {&e.pressure, ep}}) {
      norm->l1 += V * err;
      norm->l2 += V * err * err;
      norm->linf = std::max(norm->linf, err);
    }
    vol += V;
  }
  for (ErrorNorms* n : {&e.density, &e.velocity, &e.pressure}) {
    n->l1 /= vol;
    n->l2 = std::sqrt(n->l2 / vol);
  }
  return e;
}

template <int Dim>
void ErrorHistory<Dim>::observe(const RunView<Dim>& v) {
  if (clock_.at_output(v.t)) {
    const FlowErrors e = flow_errors<Dim>(v.particles(), gas_, exact_, v.t);
    history_.push_back({v.t, e.density.l1, e.density.l2, e.velocity.l2, e.pressure.l2});
    char line[160];
    std::snprintf(line, sizeof line,
                  "t = %-10.4g density L2 %.4e  velocity L2 %.4e  pressure L2 %.4e\n", v.t,
                  e.density.l2, e.velocity.l2, e.pressure.l2);
    report_ << line;
  }
  clock_.advance(v.t);
}

template <int Dim>
void ErrorHistory<Dim>::write_results(const RunView<Dim>&, RunOutputs& out) {
  if (out.writer && !history_.empty())
    out.writer->write_series(
        "errors", {"time", "density_l1", "density_l2", "velocity_l2", "pressure_l2"}, history_);
}

template FlowErrors flow_errors<2>(const ParticleSet<2>&, const IdealGas&, const ExactSolution<2>&,
                                   Real);
template class ErrorHistory<2>;
template FlowErrors flow_errors<3>(const ParticleSet<3>&, const IdealGas&, const ExactSolution<3>&,
                                   Real);
template class ErrorHistory<3>;

}  // namespace mlsale
