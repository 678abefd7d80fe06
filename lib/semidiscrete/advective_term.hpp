#pragma once
// AdvectiveTerm: the advective part of Eq. 15, pair Riemann fluxes between reconstructed states,
//   d(V_i U_i)/dt -= sum_j [G_ij - F_i] . A_ij   (flux = g_minus_fi)   or   sum_j G_ij . A_ij,
// with the MLS reconstruction of the primitive variables (Eq. 97/98), the limiter, the low-Mach
// fix, and the advective/acoustic stable step. advective_term.cpp; the Jacobian of its first-order
// pair fluxes (the steady preconditioner's): advective_jacobian.cpp.
#include <cstdint>
#include <vector>

#include "riemann/low_mach.hpp"
#include "riemann/riemann.hpp"
#include "semidiscrete/block_jacobian.hpp"
#include "semidiscrete/motion_term.hpp"
#include "semidiscrete/term_context.hpp"

namespace mlsale {

template <int Dim>
class AdvectiveTerm {
 public:
  static constexpr int nvar = Dim + 2;
  using Model = Euler<Dim>;
  using State = typename Model::State;
  using Prim = Eigen::Matrix<Real, nvar, 1>;

  AdvectiveTerm(const SchemeSettings& s, Index n);

  // Test hook: false sends every pair through the per-pair code instead of the batched kernel
  // (tests/test_advective_batch.cpp compares the two bit for bit).
  static inline bool batched_kernels = true;

  // Gradients, Hessians (quadratic reconstruction) and limiter factors of c.prim.
  void reconstruct(const TermContext<Dim>& c);
  // The pair sum of Eq. 15 into the V U block of ydot; interface velocities from motion.
  void add(const TermContext<Dim>& c, const MotionTerm<Dim>& motion, Real* ydot) const;
  // Advective/acoustic limit V_i^(1/d) / (|u - w| + c), minimised over particles.
  Real stable_dt(const TermContext<Dim>& c, const Real* y) const;
  // The same limit of particle i alone (+inf where its state is not admissible: check_state
  // reports that); stable_dt is its minimum over particles.
  Real particle_stable_dt(const TermContext<Dim>& c, const Real* y, Index i) const;

  // The Riemann flux G(q_L, q_R, n, w) of one face between primitive interface states, with the
  // low-Mach correction when asked for: what the pair sum of Eq. 15 integrates.
  State face_flux(Prim qL, Prim qR, const Vec<Dim>& n, const Vec<Dim>& w, const IdealGas& gas,
                  bool low_mach) const {
    if (low_mach) thornber_correct<Dim>(qL, qR, gas);  // riemann/low_mach.hpp
    return numerical_flux<Dim>(riemann_, Model::to_conserved(qL, gas), Model::to_conserved(qR, gas),
                               n, w, gas);
  }
  // Adds to P the Jacobian with respect to y of the first-order pair sum of Eq. 15 (q_L = q_i,
  // q_R = q_j, no limiter), on a fixed cloud, at the primitive variables c.prim.
  // advective_jacobian.cpp.
  void add_jacobian(const TermContext<Dim>& c, BlockJacobian<Dim>& P) const;

  // q_a + phi_a (grad q_a . s + 1/2 s^T H_a s): the reconstruction of particle a's primitive
  // variables at the offset s from x_a (docs/riemann.md), from the last reconstruct().
  Prim extrapolate(const TermContext<Dim>& c, Index a, const Vec<Dim>& s) const;
  // The face states q_L, q_R of pair (i, j) at the midpoint (half = (x_j - x_i) / 2) that add()
  // uses: extrapolated, bounded by GIZMO's pairwise stage under limiter = gizmo, first order
  // where not admissible. The acoustic split's pair fluxes read theirs through it
  // (acoustic_term.cpp).
  void face_states(const TermContext<Dim>& c, Index i, Index j, const Vec<Dim>& half, Prim& qL,
                   Prim& qR) const;

  // The one-sided flux pass (antisymmetric areas) over a table of the interacting pairs,
  // i < j with A_ij != 0 in row order, built from the geometry once per Geometry::update (once
  // per run on a fixed cloud): what the pass would otherwise recompute per pair and evaluation.
  struct PairTable {
    const void* geom = nullptr;  // the Geometry and its update count the table was built from
    long version = -1;
    std::vector<std::int32_t> i, j;
    std::vector<Real> anorm;  // |A_ij|
    // Per pair (rows; each component contiguous over the pairs, as the batched kernel loads
    // them): A_ij / |A_ij| and (x_j - x_i)/2, minimum image.
    Eigen::Matrix<Real, Eigen::Dynamic, Dim> n, half;
    // Row i's interacting pairs, in the order of its neighbour row: 2 p + 1 where i is the
    // pair's first particle (the row subtracts the stored flux), 2 p where it is the second
    // (32 bits: fewer than 2^30 pairs, checked when the table is built).
    std::vector<Index> row_begin;
    std::vector<std::int32_t> row_entry;
    // F_i's area sum_j A_ij (g_minus_fi) as norm and direction, per row.
    std::vector<Real> asum_norm;
    Eigen::Matrix<Real, Dim, Eigen::Dynamic> asum_dir;
  };
  // The table of c's geometry, rebuilt where the geometry has been updated since the last call.
  // The acoustic split's pair sums run over it too (acoustic_term.cpp).
  const PairTable& pair_table(const TermContext<Dim>& c) const {
    update_pair_table(c);
    return table_;
  }

 private:
  void update_pair_table(const TermContext<Dim>& c) const;
  // limiter = gizmo: the cell-wise factors of particle i from its neighbourhood's extrema.
  Prim gizmo_cell_factors(const TermContext<Dim>& c, Index i, const Prim& qmin,
                          const Prim& qmax) const;

  RiemannSolver riemann_;
  Eigen::Matrix<Real, nvar * Dim, Eigen::Dynamic> grad_;  // d q_v / d x_a at (v + nvar a)
  Eigen::Matrix<Real, nvar * Dim*(Dim + 1) / 2, Eigen::Dynamic> hess_;
  Eigen::Matrix<Real, nvar, Eigen::Dynamic> phi_;  // limiter factors
  // |A_ij| G_ij of table pairs [begin, end): batched kernels where they apply, per pair otherwise.
  void table_fluxes(const TermContext<Dim>& c, const MotionTerm<Dim>& motion, Index begin,
                    Index end) const;
  mutable PairTable table_;
  // |A_ij| G_ij per table pair (rows; each variable contiguous over the pairs)
  mutable Eigen::Matrix<Real, Eigen::Dynamic, nvar> pair_aflux_;
  // add_jacobian's work arrays: |A_ij| dG_ij/dy_i and |A_ij| dG_ij/dy_j per face (column-major
  // blocks), the face number of each pair (i, j > i; -1 otherwise), and dq_m/dy_m per particle
  mutable Eigen::Matrix<Real, 2 * nvar * nvar, Eigen::Dynamic> pair_dflux_;
  mutable std::vector<Index> jac_face_;
  mutable Eigen::Matrix<Real, nvar * nvar, Eigen::Dynamic> jac_chain_;
};

}  // namespace mlsale
