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
void DistributedOperator<Dim>::load_into(const Real* y, std::vector<Real>& local) const {
  const std::vector<Index>& owned = dec_.owned();
  for (std::size_t k = 0; k < owned.size(); ++k)
    std::copy(y + k * nvar, y + (k + 1) * nvar, local.begin() + owned[k] * nvar);
  const double c0 = cpu_seconds();
  dec_.exchange(local.data(), nvar);
  communication_seconds_ += cpu_seconds() - c0;
  ++exchanges_;
}

template <int Dim>
void DistributedOperator<Dim>::store_owned(const std::vector<Real>& local, Real* out) const {
  const std::vector<Index>& owned = dec_.owned();
  for (std::size_t k = 0; k < owned.size(); ++k)
    std::copy(local.begin() + owned[k] * nvar, local.begin() + (owned[k] + 1) * nvar,
              out + k * nvar);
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
  store_owned(dot_, ydot);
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
void DistributedOperator<Dim>::extract_owned_block() {
  const CsrMatrix& S = local_.preconditioner_matrix();
  const std::vector<Index>& owned = dec_.owned();
  std::vector<Index> row_of(static_cast<std::size_t>(S.rows), -1);  // local -> owned index
  for (std::size_t k = 0; k < owned.size(); ++k) row_of[owned[k]] = static_cast<Index>(k);
  const auto n = static_cast<Index>(owned.size());
  const bool same_pattern = block_.rows == n && !block_.val.empty();
  if (!same_pattern) {
    // Owned local indices ascend, so each kept row stays sorted in the owned numbering.
    block_ = csr_pattern(n, n, [&](Index k, std::vector<Index>& out) {
      const Index i = owned[static_cast<std::size_t>(k)];
      for (Index a = S.row_ptr[i]; a < S.row_ptr[i + 1]; ++a)
        if (const Index m = row_of[S.col[a]]; m >= 0) out.push_back(m);
    });
    if (chol_) chol_->reset_pattern();
    if (lu_) lu_->reset_pattern();
  }
  Index at = 0;
  for (Index k = 0; k < n; ++k) {
    const Index i = owned[static_cast<std::size_t>(k)];
    for (Index a = S.row_ptr[i]; a < S.row_ptr[i + 1]; ++a)
      if (row_of[S.col[a]] >= 0) block_.val[at++] = S.val[a];
  }
  if (at != block_.nnz())
    throw Error("DistributedOperator: the preconditioner's pattern changed on a fixed cloud");
}

template <int Dim>
void DistributedOperator<Dim>::preconditioner_setup(Real t, const Real* y, Real gamma) {
  load(y);  // S reads V rho (and, for Sutherland's law, temperatures) of the halo too
  collectively([&] {
    local_.preconditioner_setup(t, state_.data(), gamma);
    if (prec_kind_ == Preconditioner::schwarz) return;  // the local factor is the preconditioner
    extract_owned_block();
    const std::vector<Index>& owned = dec_.owned();
    mass_.resize(owned.size());
    for (std::size_t k = 0; k < owned.size(); ++k) mass_[k] = y[k * nvar];
    // As DiffusionPreconditioner::setup: Cholesky while S_oo is positive definite (a principal
    // block of the serial S, so it is wherever S is), KLU from the first failure on.
    if (!lu_) {
      if (!chol_) chol_ = std::make_unique<SparseCholesky>();
      try {
        chol_->factor(block_);
        return;
      } catch (const NumericalError&) {
        chol_.reset();
      }
      lu_ = std::make_unique<SparseLu>();
    }
    lu_->factor(block_);
  });
}

template <int Dim>
void DistributedOperator<Dim>::preconditioner_solve(const Real* r, Real* z) {
  if (prec_kind_ == Preconditioner::schwarz) {
    // The residual's halo entries from their owners, the local solve, the owned rows kept
    // (own buffers: state_'s halo must keep the last state for check_state).
    r_local_.resize(state_.size());
    z_local_.resize(state_.size());
    load_into(r, r_local_);
    local_.preconditioner_solve(r_local_.data(), z_local_.data());
    store_owned(z_local_, z);
    return;
  }
  if (!(chol_ && chol_->factored()) && !(lu_ && lu_->factored()))
    throw Error("preconditioner_solve called before preconditioner_setup");
  const std::size_t n = mass_.size();
  constexpr int nrhs = nvar - 1;
  rhs_.resize(n * nrhs);
  for (std::size_t k = 0; k < n; ++k)
    for (int v = 1; v < nvar; ++v) rhs_[(v - 1) * n + k] = r[k * nvar + v];
  if (chol_)
    chol_->solve(rhs_.data(), nrhs);
  else
    lu_->solve(rhs_.data(), nrhs);
  // Mass rows have no diffusive flux (the identity); the others z = D S_oo^{-1} r.
  for (std::size_t k = 0; k < n; ++k) {
    z[k * nvar] = r[k * nvar];
    for (int v = 1; v < nvar; ++v) z[k * nvar + v] = mass_[k] * rhs_[(v - 1) * n + k];
  }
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
  store_owned(local_state, y.data());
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
