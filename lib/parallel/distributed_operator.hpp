#pragma once
// DistributedOperator: the flow operator on this rank's owned particles as an OdeSystem whose
// state is the owned part of the global state (issue 21; docs/scaling.md). It holds a
// SemiDiscreteOperator on the local cloud (owned + halo, decomposition.hpp) and, before each
// evaluation, copies the owned state into the local state and the halo values from their
// owners (Decomposition::exchange, MPI_Alltoallv); the owned rows of the local result are the
// serial ones bit for bit (same neighbour rows, same order of sums). Halo rows are computed
// and dropped (the cost of the first version: no pair loop restricted to owned particles).
// Collective everywhere: every rank calls every method in the same order (ARKODE does: its
// norms reduce over the ranks, and so does explicit_stable_dt). A NumericalError on one rank
// is raised on every rank, so all cut the step or all stop.
// Fixed (Eulerian) clouds and explicit integration only in this first version.
#include <vector>

#include "parallel/decomposition.hpp"
#include "semidiscrete/operator.hpp"

namespace mlsale::parallel {

// The decomposition of a fixed cloud by the Morton order of the cells of op's neighbour list
// (cells of the largest pair radius) with `layers` halo layers over op's neighbour graph.
// op is the operator on the whole cloud. Collective.
template <int Dim>
Decomposition decompose(const SemiDiscreteOperator<Dim>& op, const ParticleSet<Dim>& cloud,
                        int layers);

// The particles of dec.local_to_global(), in that (ascending global) order.
template <int Dim>
ParticleSet<Dim> local_cloud(const ParticleSet<Dim>& cloud, const Decomposition& dec);

// The boundary quadrature points of `boundary` whose whole MLS support (in `whole`, the
// geometry of the whole cloud) is local, in their order: every point that touches an owned
// particle is one of them when the halo is deep enough (a support spans two radii, the halo
// three), so each owned particle gets the serial boundary terms; points that touch only the
// halo may be dropped. A point thus follows the particles it belongs to.
template <int Dim>
Boundary<Dim> local_boundary(const Boundary<Dim>& boundary, const Geometry<Dim>& whole,
                             const Decomposition& dec);

template <int Dim>
class DistributedOperator : public OdeSystem {
 public:
  static constexpr int nvar = Dim + 2;

  // local: built on the cloud of dec.local_to_global(), with the scheme, diffusion treatment
  // and split of the run. ConfigError for a moving cloud.
  DistributedOperator(SemiDiscreteOperator<Dim>& local, const Decomposition& dec);

  Index size() const override { return dec_.owned_size() * nvar; }
  Index global_size() const override { return dec_.global_size() * nvar; }
  const void* mpi_communicator() const override;

  void rhs_explicit(Real t, const Real* y, Real* ydot) override;
  bool has_implicit() const override { return local_.has_implicit(); }
  void rhs_implicit(Real t, const Real* y, Real* ydot) override;
  // No assembled Jacobian or preconditioner on MPI yet (IMEX is refused by the driver).
  bool has_jacobian() const override { return false; }
  // min over ranks of the local cloud's limit (per-particle limits, exact copies on the halo:
  // the serial minimum bit for bit).
  Real explicit_stable_dt(Real t, const Real* y) const override;
  void check_state(Real t, const Real* y) const override;

  // The owned part of a local state (e.g. local.initial_state()).
  std::vector<Real> owned_part(const std::vector<Real>& local_state) const;
  const Decomposition& decomposition() const { return dec_; }
  long exchanges() const { return exchanges_; }
  // CPU seconds of this rank (one thread) in the local operator (compute, halo rows included)
  // and in the halo exchanges and reductions (communication: MPI polls while it waits for a
  // slower rank, so waiting counts too). CPU, not wall: the machine may be shared.
  double compute_seconds() const { return compute_seconds_; }
  double communication_seconds() const { return communication_seconds_; }

 private:
  // Owned entries of y into state_, then the halo exchange.
  void load(const Real* y) const;
  // load(y), f(local state, local result) collectively, the owned rows of the result to ydot.
  template <class F>
  void evaluate(const Real* y, Real* ydot, F&& f);
  // Runs f; a NumericalError on any rank becomes one on every rank.
  template <class F>
  void collectively(F&& f) const;

  SemiDiscreteOperator<Dim>& local_;
  const Decomposition& dec_;
  mutable std::vector<Real> state_, dot_;
  mutable long exchanges_ = 0;
  mutable double compute_seconds_ = 0, communication_seconds_ = 0;
};

}  // namespace mlsale::parallel
