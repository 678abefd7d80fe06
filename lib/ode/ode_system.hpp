#pragma once
// The contract between a semidiscretization and the time integrator (module `ode`, below both:
// lib/semidiscrete implements it, lib/time integrates it). lib/time is the only code that sees
// SUNDIALS; everything else sees this interface.
#include <cstdint>
#include <limits>
#include <vector>

#include "core/types.hpp"
#include "linalg/csr_matrix.hpp"

namespace mlsale {

// y' = f_E(t, y) + f_I(t, y). f_E is treated explicitly (advective fluxes, sources, particle
// motion), f_I implicitly (viscous and heat fluxes) with its exact sparse Jacobian.
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;

  virtual Index size() const = 0;

  // Distributed systems (lib/parallel, MPI): size() is this rank's part of the state,
  // global_size() the whole state over all ranks, and mpi_communicator() the address of the
  // MPI_Comm the integrator's vectors live on (NVECTOR_PARALLEL). nullptr: a serial system.
  virtual Index global_size() const { return size(); }
  virtual const void* mpi_communicator() const { return nullptr; }

  virtual void rhs_explicit(Real t, const Real* y, Real* ydot) = 0;

  // A system without an implicit part is integrated by ERKStep: no Jacobian, no linear solver.
  virtual bool has_implicit() const { return false; }
  virtual void rhs_implicit(Real t, const Real* y, Real* ydot);

  // Whether jacobian_pattern() and jacobian_implicit() are available. Without them an implicit
  // system runs with GMRES, its own preconditioner and difference-quotient J v only.
  virtual bool has_jacobian() const { return has_implicit(); }
  // f_I depends on all of y, but Newton only iterates on the first implicit_unknowns() entries:
  // the others (positions and volumes of a moving cloud) have f_I = 0, so their stage values are
  // explicit and fixed after the first Newton correction. J v then perturbs the first entries
  // only, which keeps the geometry of the stage (lib/time/linear_solver.cpp, jtimes_partial_cb).
  virtual Index implicit_unknowns() const { return size(); }

  // Pattern of d f_I / d y. pattern_version() changes whenever the pattern changes (neighbour
  // rebuild), which makes the integrator redo KLU's symbolic analysis and reset ARKStep.
  virtual const CsrMatrix& jacobian_pattern() const;
  virtual std::uint64_t pattern_version() const { return 0; }
  // Writes d f_I / d y at (t, y) into J, whose pattern equals jacobian_pattern().
  virtual void jacobian_implicit(Real t, const Real* y, CsrMatrix& J);
  // AMD's estimate of nnz(L + U) for KLU factors of I - gamma d f_I/d y (linear_solver = auto).
  // The default analyses jacobian_pattern(); a system may estimate it more cheaply.
  virtual double estimated_direct_lu_nnz() const;

  // Optional preconditioner for Krylov solves of (I - gamma d f_I/d y) z = r that the system
  // builds and factors itself from something much cheaper than the Jacobian (the diffusion
  // preconditioner of the flow operator). setup is called when the integrator refreshes the
  // preconditioner (rarely: gamma may have moved since); solve applies P^{-1}.
  virtual bool has_preconditioner() const { return false; }
  virtual void preconditioner_setup(Real t, const Real* y, Real gamma);
  virtual void preconditioner_solve(const Real* r, Real* z);

  // Largest stable step of the explicitly treated part (advective/acoustic CFL, plus the viscous
  // limit when the diffusive part is integrated explicitly). +inf means no limit.
  virtual Real explicit_stable_dt(Real t, const Real* y) const {
    return std::numeric_limits<Real>::infinity();
  }

  // Called after every accepted step; may move data the state does not hold (neighbour lists).
  // Returns true when the integrator must be reset (state or pattern changed).
  virtual bool after_step(Real t, Real* y) { return false; }

  // Throws NumericalError naming the cause, time and particle when y is unphysical.
  virtual void check_state(Real t, const Real* y) const {}

  // Steady states (integrator.method = steady, lib/time/steady_stepper.cpp) solve
  // R(y) = f_E(y) + f_I(y) = 0 by pseudo-transient Newton-Krylov: J v by differences of R, the
  // preconditioner from KLU factors of diag(1/dtau) - P, P an approximate Jacobian of R.
  // Whether steady_jacobian() and local_time_steps() are available (fixed clouds only).
  virtual bool has_steady_jacobian() const { return false; }
  // Pattern of P (diagonal always present), fixed for the life of the system.
  virtual const CsrMatrix& steady_jacobian_pattern() const;
  // P at y into J (pattern steady_jacobian_pattern()): the exact Jacobian of the first-order
  // (unreconstructed) advective and boundary fluxes plus the exact d f_I / d y.
  virtual void steady_jacobian(const Real* y, CsrMatrix& J);
  // Local pseudo-time step of every unknown at CFL 1 (the smaller of the particle's advective
  // and viscous limits), into dtau[0 .. size()).
  virtual void local_time_steps(const Real* y, Real* dtau) const;
  // Projects an update dy of y onto what the steady problem holds fixed (a closed domain: its
  // total mass, which R = 0 alone does not determine). The default holds nothing.
  virtual void project_update(const Real* y, Real* dy) const {}
  // Unknowns per particle (equations of the residual history, particle-major state): the steady
  // stepper reports the residual of each component separately.
  virtual int residual_components() const { return 1; }
};

}  // namespace mlsale
