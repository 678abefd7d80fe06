#pragma once
// DiffusiveTerm: the diffusive part of Eq. 15, the implicit part of the IMEX split (Eq. 1's
// viscous stress and heat flux D, with F = F_w - D),
//   d(V_i U_i)/dt += sum_j [D_ij - D_i] . A_ij   (flux = g_minus_fi)   or   sum_j D_ij . A_ij,
// plus the viscous wall flux at the no-slip quadrature points (Eq. 13's boundary integral with
// D), its exact Jacobian on the two-ring pattern, and the explicit viscous stable step.
//   diffusive_term.cpp      right-hand side and stable step
//   diffusive_jacobian.cpp  pattern, exact Jacobian, LU-size estimate
// The diffusion preconditioner's matrix is DiffusionPreconditioner's (diffusion_preconditioner).
#include <memory>

#include "linalg/csr_matrix.hpp"
#include "semidiscrete/term_context.hpp"

namespace mlsale {

namespace detail {
template <int Dim>
struct DiffusivePairTable;  // diffusive_term_batch.hpp
}

template <int Dim>
class DiffusiveTerm {
 public:
  static constexpr int nvar = Dim + 2;
  static constexpr int nw = Dim + 1;  // w = (u, T)
  using State = Eigen::Matrix<Real, nvar, 1>;

  // The geometry of the (fixed) cloud: the weights of phi_i in grad w_i for the Jacobian.
  DiffusiveTerm(const Geometry<Dim>& geom, Index n);

  // Test hook: false sends the pair sum through the per-pair loop instead of the pair table and
  // its batched kernel (tests/test_diffusive_batch.cpp compares the two bit for bit).
  static inline bool batched_kernels = true;

  // w = (u, T) of every particle from the V U block of y, and grad w (Eq. 97).
  void prepare(const TermContext<Dim>& c, const Real* y);
  // Pair and wall sums of D into the V U block of ydot (after prepare).
  void add(const TermContext<Dim>& c, Real* ydot) const;

  // Explicit viscous limit min_i viscous_dt_coefficient * dx_i^2 / nu_eff,i, with nu_eff the
  // largest diffusivity of the system (longitudinal (4/3 + mu_v/mu) nu, thermal gamma nu / Pr).
  Real stable_dt(const TermContext<Dim>& c, const Real* y) const;
  // The same limit of particle i alone (+inf where its temperature is not positive).
  Real particle_stable_dt(const TermContext<Dim>& c, const Real* y, Index i) const;
  // dt * lambda_max of the MLS diffusion operator, lambda_max = nu_eff / (C dx^2), with the
  // margin of an ERK stability interval ~2: power iteration gave lambda_max ~ 5.5 nu_eff/dx^2
  // on a 10x10 lattice, compact flux, h = 1.3 dx (tests/test_viscous_jacobian.cpp).
  static constexpr Real viscous_dt_coefficient = 0.35;

  // Pattern of d D / d y, built on first use (an explicit run never pays for it).
  const CsrMatrix& pattern(const TermContext<Dim>& c) const;
  // AMD's estimate of nnz(L + U) of KLU factors of the Jacobian, from the scalar two-ring graph.
  double estimated_direct_lu_nnz(const TermContext<Dim>& c) const;
  // The exact Jacobian at y into J (given J's pattern is pattern(c); else J is reset to it).
  void jacobian(const TermContext<Dim>& c, const Real* y, CsrMatrix& J);
  long pattern_builds() const { return pattern_builds_; }

 private:
  void add_pairs(const TermContext<Dim>& c, Real* ydot) const;
  void add_walls(const TermContext<Dim>& c, Real* ydot) const;
  void add_wall_jacobian(const TermContext<Dim>& c, const Real* y, CsrMatrix& J) const;
  // Two-ring of the neighbour graph plus wall couplings, one row per particle.
  void build_ring(const TermContext<Dim>& c) const;

  Eigen::Matrix<Real, Dim, Eigen::Dynamic> self_coef_;   // -sum_{j != i} g_ij: weight of phi_i
  Eigen::Matrix<Real, nw, Eigen::Dynamic> wv_;           // (u, T) per particle
  Eigen::Matrix<Real, nw * Dim, Eigen::Dynamic> wgrad_;  // d w_v / d x_a at (v Dim + a)
  // add_pairs work arrays: D(w_i, grad w_i) per particle, and D_ij . A_ij per pair (filled for
  // j > i only; the pair (j, i) reads it with the opposite sign)
  mutable Eigen::Matrix<Real, nvar * Dim, Eigen::Dynamic> dflux_;
  mutable Eigen::Matrix<Real, nvar, Eigen::Dynamic> pair_dflux_;
  // The pair table of the batched pair sum (diffusive_term_batch.hpp), built on first use and
  // rebuilt after each geometry update. shared_ptr: its type is complete only there.
  mutable std::shared_ptr<detail::DiffusivePairTable<Dim>> table_;

  mutable CsrMatrix ring_;  // scalar two-ring pattern (n x n), empty until first needed
  mutable CsrMatrix pattern_;
  mutable bool pattern_ready_ = false;
  mutable double lu_estimate_ = -1;  // estimated_direct_lu_nnz of the ring (-1: none yet)
  mutable long pattern_builds_ = 0;
};

}  // namespace mlsale
