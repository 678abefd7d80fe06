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
// IMEX (ARKStep) runs matrix-free: f_I through the same exchange, J v by ARKODE's difference
// quotient of f_I, and the diffusion preconditioner distributed (restricted additive Schwarz over
// the halo, or block-Jacobi; preconditioner_setup below).
// Fixed (Eulerian) clouds only.
#include <memory>
#include <vector>

#include "linalg/csr_matrix.hpp"
#include "linalg/sparse_cholesky.hpp"
#include "linalg/sparse_lu.hpp"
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
  // No assembled Jacobian on MPI (its two-ring rows would need a distributed matrix): IMEX
  // runs GMRES with J v by differences of f_I and the preconditioner below.
  bool has_jacobian() const override { return false; }
  // The diffusion preconditioner (DiffusionPreconditioner, Eq. 15's two-point part), z = D
  // S^{-1} r with S = D - gamma K, distributed. The local operator builds S on the local cloud
  // through its public interface; its owned rows are the serial rows of S (the same pairs,
  // scales and wall couplings: every owned row and its layer-1 neighbours have their whole
  // support locally). Two ways to use it (set_preconditioner):
  //   schwarz (default): restricted additive Schwarz with the halo as overlap. The local
  //     operator's own factor of the whole local S is applied to the residual, whose halo
  //     entries are exchanged from their owners first, and the owned rows are kept. One halo
  //     exchange per GMRES iteration; the couplings across the cut stay in the preconditioner.
  //   block_jacobi: this rank keeps the owned rows and owned columns of S, S_oo, drops the
  //     halo columns (the couplings to other ranks' particles) and factors S_oo itself
  //     (CHOLMOD, KLU when S_oo is not positive definite). No communication in the solve, but
  //     the cut's couplings are left to GMRES: on Taylor-Green 64^2, Re 1, GMRES iterations per
  //     Newton iteration went 2.24 (serial) -> 7.39 at 2 ranks, against 2.82 with Schwarz
  //     (docs/scaling.md).
  // At one rank both are the serial preconditioner.
  enum class Preconditioner { block_jacobi, schwarz };
  void set_preconditioner(Preconditioner p) { prec_kind_ = p; }
  Preconditioner preconditioner() const { return prec_kind_; }
  bool has_preconditioner() const override { return local_.has_preconditioner(); }
  void preconditioner_setup(Real t, const Real* y, Real gamma) override;
  void preconditioner_solve(const Real* r, Real* z) override;
  // Nonzeros of this rank's block S_oo and of the local S it came from (0 before a setup).
  Index preconditioner_block_nnz() const { return block_.nnz(); }
  Index preconditioner_local_nnz() const { return local_.preconditioner_matrix().nnz(); }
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
  // Owned entries of y (owned order) into a local vector, then the halo exchange.
  void load_into(const Real* y, std::vector<Real>& local) const;
  void load(const Real* y) const { load_into(y, state_); }
  // The owned rows of a local vector into out (owned order).
  void store_owned(const std::vector<Real>& local, Real* out) const;
  // load(y), f(local state, local result) collectively, the owned rows of the result to ydot.
  template <class F>
  void evaluate(const Real* y, Real* ydot, F&& f);
  // Runs f; a NumericalError on any rank becomes one on every rank.
  template <class F>
  void collectively(F&& f) const;

  // The owned block of the local operator's scalar preconditioner matrix into block_.
  void extract_owned_block();

  SemiDiscreteOperator<Dim>& local_;
  const Decomposition& dec_;
  // Block-Jacobi preconditioner: S_oo, its factor, D = V rho of the owned particles.
  CsrMatrix block_;
  std::unique_ptr<SparseCholesky> chol_;
  std::unique_ptr<SparseLu> lu_;  // once S_oo was found not positive definite
  std::vector<Real> mass_, rhs_;
  std::vector<Real> r_local_, z_local_;  // Schwarz: residual and correction on the local cloud
  Preconditioner prec_kind_ = Preconditioner::schwarz;
  mutable std::vector<Real> state_, dot_;
  mutable long exchanges_ = 0;
  mutable double compute_seconds_ = 0, communication_seconds_ = 0;
};

}  // namespace mlsale::parallel
