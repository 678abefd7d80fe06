#include "parallel/distributed_operator.hpp"

#include <algorithm>
#include <string>

#include "core/errors.hpp"
#include "core/timer.hpp"
#include "parallel/communicator.hpp"

namespace mlsale::parallel {

template <int Dim>
Decomposition decompose(const SemiDiscreteOperator<Dim>& op, const ParticleSet<Dim>& cloud,
                        int layers) {
  const NeighborList<Dim>& nl = op.geometry().neighbors();
  const Real cell = nl.kappa() * cloud.h.maxCoeff() + nl.skin();
  std::vector<int> owner = morton_owners(morton_keys(nl.box(), cloud.x, cell), world_size());
  return Decomposition(std::move(owner), nl.offsets(), nl.indices(), layers, world_rank(),
                       world_size());
}

template <int Dim>
ParticleSet<Dim> local_cloud(const ParticleSet<Dim>& cloud, const Decomposition& dec) {
  const std::vector<Index>& g = dec.local_to_global();
  const auto n = static_cast<Index>(g.size());
  ParticleSet<Dim> p(n);
  const bool ratio = cloud.h_ratio.size() == cloud.size();
  if (ratio) p.h_ratio.resize(n);
  for (Index l = 0; l < n; ++l) {
    const Index i = g[static_cast<std::size_t>(l)];
    p.x.col(l) = cloud.x.col(i);
    p.volume[l] = cloud.volume[i];
    p.h[l] = cloud.h[i];
    p.U.col(l) = cloud.U.col(i);
    p.kind[static_cast<std::size_t>(l)] = cloud.kind[static_cast<std::size_t>(i)];
    if (ratio) p.h_ratio[l] = cloud.h_ratio[i];
  }
  return p;
}

template <int Dim>
Boundary<Dim> local_boundary(const Boundary<Dim>& boundary, const Geometry<Dim>& whole,
                             const Decomposition& dec) {
  Boundary<Dim> b;
  b.conditions = boundary.conditions;
  const std::vector<Index>& g = dec.local_to_global();
  auto is_local = [&](Index i) { return std::binary_search(g.begin(), g.end(), i); };
  for (Index q = 0; q < boundary.size(); ++q) {
    bool complete = true;
    for (Index a = whole.bq_begin(q); a < whole.bq_end(q) && complete; ++a)
      complete = is_local(whole.bq_particle(a));
    if (!complete) continue;
    const auto k = static_cast<std::size_t>(q);
    b.point.push_back(boundary.point[k]);
    b.normal.push_back(boundary.normal[k]);
    b.weight.push_back(boundary.weight[k]);
    b.condition.push_back(boundary.condition[k]);
    b.h.push_back(boundary.h[k]);
    if (!boundary.velocity.empty()) b.velocity.push_back(boundary.velocity[k]);
  }
  return b;
}

template <int Dim>
DistributedOperator<Dim>::DistributedOperator(SemiDiscreteOperator<Dim>& local,
                                              const Decomposition& dec)
    : local_(local), dec_(dec) {
  if (local.moving())
    throw ConfigError(
        "MPI runs need a fixed cloud in this version (scheme.transport = eulerian): moving clouds "
        "would repartition at neighbour rebuilds (issue 21)");
  if (local.particles() != dec.local_size())
    throw Error("DistributedOperator: the local operator's cloud is not the decomposition's");
  state_ = local.initial_state();
  dot_.assign(state_.size(), 0.0);
}

template <int Dim>
const void* DistributedOperator<Dim>::mpi_communicator() const {
  return world_communicator();
}

template <int Dim>
void DistributedOperator<Dim>::load(const Real* y) const {
  const std::vector<Index>& owned = dec_.owned();
  for (std::size_t k = 0; k < owned.size(); ++k)
    std::copy(y + k * nvar, y + (k + 1) * nvar, state_.begin() + owned[k] * nvar);
  const double c0 = cpu_seconds();
  dec_.exchange(state_.data(), nvar);
  communication_seconds_ += cpu_seconds() - c0;
  ++exchanges_;
}

template <int Dim>
template <class F>
void DistributedOperator<Dim>::collectively(F&& f) const {
  int failed = 0;
  std::string message;
  const double c0 = cpu_seconds();
  try {
    f();
  } catch (const NumericalError& e) {
    failed = 1;
    message = e.what();
  }
  const double c1 = cpu_seconds();
  compute_seconds_ += c1 - c0;
  failed = global_max(failed);
  communication_seconds_ += cpu_seconds() - c1;
  if (failed > 0)
    throw NumericalError(!message.empty() ? message
                                          : std::string("a numerical failure on another MPI rank"));
}

template <int Dim>
template <class F>
void DistributedOperator<Dim>::evaluate(const Real* y, Real* ydot, F&& f) {
  load(y);
  collectively([&] { f(state_.data(), dot_.data()); });
  const std::vector<Index>& owned = dec_.owned();
  for (std::size_t k = 0; k < owned.size(); ++k)
    std::copy(dot_.begin() + owned[k] * nvar, dot_.begin() + (owned[k] + 1) * nvar,
              ydot + k * nvar);
}

template <int Dim>
void DistributedOperator<Dim>::rhs_explicit(Real t, const Real* y, Real* ydot) {
  evaluate(y, ydot, [&](const Real* u, Real* du) { local_.rhs_explicit(t, u, du); });
}

template <int Dim>
void DistributedOperator<Dim>::rhs_implicit(Real t, const Real* y, Real* ydot) {
  evaluate(y, ydot, [&](const Real* u, Real* du) { local_.rhs_implicit(t, u, du); });
}

template <int Dim>
Real DistributedOperator<Dim>::explicit_stable_dt(Real t, const Real* y) const {
  load(y);
  const Real dt = local_.explicit_stable_dt(t, state_.data());
  const double c0 = cpu_seconds();
  const Real global = global_min(dt);
  communication_seconds_ += cpu_seconds() - c0;
  return global;
}

template <int Dim>
void DistributedOperator<Dim>::check_state(Real t, const Real* y) const {
  // Halo entries hold the last exchange's values (admissible then); only owned ones are new.
  const std::vector<Index>& owned = dec_.owned();
  for (std::size_t k = 0; k < owned.size(); ++k)
    std::copy(y + k * nvar, y + (k + 1) * nvar, state_.begin() + owned[k] * nvar);
  collectively([&] { local_.check_state(t, state_.data()); });
}

template <int Dim>
std::vector<Real> DistributedOperator<Dim>::owned_part(const std::vector<Real>& local_state) const {
  std::vector<Real> y(static_cast<std::size_t>(size()));
  const std::vector<Index>& owned = dec_.owned();
  for (std::size_t k = 0; k < owned.size(); ++k)
    std::copy(local_state.begin() + owned[k] * nvar, local_state.begin() + (owned[k] + 1) * nvar,
              y.begin() + k * nvar);
  return y;
}

#define MLSALE_INSTANTIATE(D)                                                                      \
  template class DistributedOperator<D>;                                                           \
  template Decomposition decompose<D>(const SemiDiscreteOperator<D>&, const ParticleSet<D>&, int); \
  template ParticleSet<D> local_cloud<D>(const ParticleSet<D>&, const Decomposition&);             \
  template Boundary<D> local_boundary<D>(const Boundary<D>&, const Geometry<D>&,                   \
                                         const Decomposition&);
MLSALE_INSTANTIATE(2)
MLSALE_INSTANTIATE(3)
#undef MLSALE_INSTANTIATE

}  // namespace mlsale::parallel
