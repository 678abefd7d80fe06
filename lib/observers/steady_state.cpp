#include "observers/steady_state.hpp"

#include <cmath>

#include "io/snapshot.hpp"

namespace mlsale {

namespace {

template <int Dim>
Eigen::Matrix<Real, Dim, Eigen::Dynamic> velocity_field(const ParticleSet<Dim>& p) {
  Eigen::Matrix<Real, Dim, Eigen::Dynamic> u(Dim, p.size());
  for (Index i = 0; i < p.size(); ++i) u.col(i) = p.U.col(i).template segment<Dim>(1) / p.U(0, i);
  return u;
}

}  // namespace

template <int Dim>
Real steady_residual(const ParticleSet<Dim>& p, const Eigen::Matrix<Real, Dim, Eigen::Dynamic>& u,
                     const Eigen::Matrix<Real, Dim, Eigen::Dynamic>& u_prev, Real dt) {
  Real du = 0, un = 0;
  for (Index i = 0; i < p.size(); ++i) {
    du += p.volume[i] * (u.col(i) - u_prev.col(i)).squaredNorm();
    un += p.volume[i] * u.col(i).squaredNorm();
  }
  if (!(un > 0)) return du > 0 ? std::numeric_limits<Real>::infinity() : 0;
  return std::sqrt(du / un) / dt;
}

template <int Dim>
void SteadyState<Dim>::start(const RunView<Dim>& v) {
  clock_ = CheckClock(v.t, interval_);
  t_prev_ = v.t;
  u_prev_ = velocity_field(v.particles());
}

template <int Dim>
void SteadyState<Dim>::observe(const RunView<Dim>& v) {
  if (!clock_.due(v.t)) return;
  const ParticleSet<Dim>& now = v.particles();
  Eigen::Matrix<Real, Dim, Eigen::Dynamic> u = velocity_field(now);
  const Real r = steady_residual(now, u, u_prev_, v.t - t_prev_);
  history_.push_back({v.t, r});
  u_prev_ = std::move(u);
  t_prev_ = v.t;
  clock_.fired(v.t);
  steady_ = r < tolerance_;
}

template <int Dim>
void SteadyState<Dim>::write_results(const RunView<Dim>&, RunOutputs& out) {
  if (out.writer && !history_.empty())
    out.writer->write_series("steady_residual", {"time", "velocity_change_per_time"}, history_);
}

template Real steady_residual<2>(const ParticleSet<2>&,
                                 const Eigen::Matrix<Real, 2, Eigen::Dynamic>&,
                                 const Eigen::Matrix<Real, 2, Eigen::Dynamic>&, Real);
template class SteadyState<2>;
template Real steady_residual<3>(const ParticleSet<3>&,
                                 const Eigen::Matrix<Real, 3, Eigen::Dynamic>&,
                                 const Eigen::Matrix<Real, 3, Eigen::Dynamic>&, Real);
template class SteadyState<3>;

}  // namespace mlsale
