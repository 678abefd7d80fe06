#pragma once
// Linearly consistent antisymmetric areas (scheme.area = consistent, docs/schemes.md).
//
// The areas of Eq. 81 are antisymmetric, so the pair sum is conservative, but on irregular clouds
// they miss the linear-consistency condition of the flux divergence with [G_ij - F_i] (Eq. 15),
//   sum_j A_ij (x_j - x_i)^T = 2 V_i I,
// because their V_j grad N_i(x_j) half is a nodal quadrature of an integral over a support of a
// few spacings; the defect stays O(1) under refinement at fixed h/dx (docs/verification.md). In
// the spirit of Chiu, Wang, Hu & Jameson (J. Comput. Phys. 231, 2012), who build antisymmetric
// meshless coefficients satisfying consistency conditions through one global least-squares
// problem, the MLS areas get the smallest antisymmetric change delta_ij = -delta_ji (in the sum
// of |delta_ij|^2 over pairs with a nonzero area) that makes the first moment exact on every row
// without a boundary term (consistent), or on every row with its boundary moment included
// (consistent_walls, Geometry::update). The Lagrange conditions give
//   delta_ij = 1/2 (L_i + L_j)(x_j - x_i),
// with one Dim x Dim multiplier L_i per constrained row (zero elsewhere), solving a symmetric
// positive definite sparse system: block-Jacobi conjugate gradients, matrix-free on the neighbour
// graph, started from zero at every solve (so a restart repeats the bits).
//
// consistent_walls_closed also closes the wall rows (below). consistent_closed closes every row
// and makes every first moment exact. Summed over the rows, with antisymmetric areas and
// sum_i N_i(x_q) = 1, the two conditions give the discrete divergence theorem
//   sum_q w_q n_q x_q^T + 1/2 sum_(wrapping pairs) A_ij s_ij^T = (sum_i V_i) I,
// s_ij the period a pair wraps by. In a periodic direction the wrapping pairs' areas are
// unknowns of the correction and carry that column; in a walled one it is a condition on the
// data: exact for volumes that tile the domain and a quadrature exact for linear functions on
// straight walls (the box clouds, the cylinder's rings), approximate otherwise; the same holds
// for quadratic functions, with the MLS interpolation error at the wall points in it. The system
// is singular: the multipliers of any quadratic f in the walled coordinates, L_i = 1/2 grad
// f(x_i), l_i = f(x_i), change no area. So the first-moment targets get the smallest shift in the
// span of those modes that makes the right-hand side orthogonal to them (area_correction.cpp,
// make_compatible); CG then converges on the singular but consistent system.
#include <vector>

#include "neighbors/neighbor_list.hpp"
#include "particles/boundary.hpp"

namespace mlsale {

struct AreaCorrectionStats {
  int iterations = 0;  // CG iterations of the last solve
  // max over constrained rows of |2 V_i I - sum_j A_ij r_ij^T - 2 B_i| / V_i (Frobenius norm;
  // B_i the boundary moment, zero unless given), before and after the correction
  double defect_before = 0;
  double defect_after = 0;
  double max_relative_change = 0;  // max_k |delta_k| / max_k |A_k|
  long components = 0;       // closed areas: connected components of the pair graph (1 when whole)
  long reversed_before = 0;  // stored pairs with A_ij . (x_j - x_i) < 0, before and after
  long reversed_after = 0;
  long solves = 0;
  // consistent_closed: max_i,ab |D_i,ab| of the shift of the first-moment targets,
  // sum_j A_ij r_ij^T + 2 B_i = 2 V_i (I + D_i), that makes both moments compatible (the
  // discrete divergence theorem's defect for linear and quadratic functions; 0 up to round-off
  // on the box lattices, area_correction.cpp)
  double compatibility = 0;
  // consistent_conservative (close_rows): rows closed by the second pass, and the largest
  // zeroth-moment defect |sum_j A_ij + B_i| / V_i^((Dim - 1) / Dim) among them before and after.
  long closed_rows = 0;
  double closure_before = 0;
  double closure_after = 0;
  // consistent_walls_conservative: the share of the band's right-hand side (largest entry) in
  // the null space of its system, which no change can meet and which is left out
  double incompatible = 0;
};

template <int Dim>
class AreaCorrection {
 public:
  // Corrects area (one column per stored pair of nl, antisymmetric on entry) in place.
  // constrained[i] = 0 leaves row i's moment free (rows with boundary terms). Throws
  // GeometryError when the system cannot be solved to the tolerance (a degenerate cloud).
  // boundary_moment (Dim * Dim rows, column-major, one column per particle; may be empty): the
  // first moment sum_q w_q N_i(x_q) n_q (x_q - x_i)^T of row i's boundary term.
  // closed (may be empty): rows whose zeroth moment must close as well,
  // sum_j A_ij + boundary_sum_i = 0 (scheme.area = consistent_walls_closed: the wall rows). Each
  // such row gets a vector multiplier l_i beside L_i, delta_ij = 1/2 ((L_i + L_j) r_ij + l_i -
  // l_j).
  void apply(const NeighborList<Dim>& nl, const Box<Dim>& box,
             const Eigen::Matrix<Real, Dim, Eigen::Dynamic>& x, const Eigen::VectorXd& volume,
             const std::vector<char>& constrained,
             const Eigen::Matrix<Real, Dim * Dim, Eigen::Dynamic>& boundary_moment,
             Eigen::Matrix<Real, Dim, Eigen::Dynamic>& area, const std::vector<char>& closed = {},
             const Eigen::Matrix<Real, Dim, Eigen::Dynamic>& boundary_sum = {});
  // scheme.area = consistent_conservative, after apply: closes every row flagged in `rows`
  // (sum_j A_ij + boundary_sum_i = 0), keeping the first moment of those also `constrained`,
  // with changes on the pairs between two flagged rows only (area_correction.cpp). Adds to the
  // statistics of the apply before it.
  void close_rows(const NeighborList<Dim>& nl, const Box<Dim>& box,
                  const Eigen::Matrix<Real, Dim, Eigen::Dynamic>& x, const Eigen::VectorXd& volume,
                  const std::vector<char>& constrained, const std::vector<char>& rows,
                  const Eigen::Matrix<Real, Dim, Eigen::Dynamic>& boundary_sum,
                  Eigen::Matrix<Real, Dim, Eigen::Dynamic>& area);
  const AreaCorrectionStats& stats() const { return stats_; }

  static constexpr int nm = Dim * Dim;         // multipliers per row: vec(L_i)
  static constexpr double tolerance = 1e-12;   // CG: residual / right-hand side
  static constexpr int max_iterations = 5000;  // consistent_closed at 80 across: see docs
  // close_rows: the iterations grow about 2.2x per doubling of a lattice cavity's resolution
  // (66, 1865, 6987 and 15474 at 16^2, 64^2, 96^2, 128^2; docs/schemes.md)
  static constexpr int close_rows_max_iterations = 50000;

 private:
  using Mat = Eigen::Matrix<Real, Dim, Dim>;
  using Multipliers = Eigen::Matrix<Real, nm, Eigen::Dynamic>;
  using Field = Eigen::Matrix<Real, Dim, Eigen::Dynamic>;
  // First moments sum_j delta_ij r_ij^T of the correction that the multipliers lam define.
  void apply_operator(const Multipliers& lam, Multipliers& out) const;
  // The same with the closure: rows 0..nm-1 of lam hold vec(L_i), rows nm.. hold l_i, and out
  // gets the first moments and the zeroth moments sum_j delta_ij of the closed rows.
  void apply_operator_closed(const Eigen::MatrixXd& lam, Eigen::MatrixXd& out) const;
  Vec<Dim> pair_delta(const Eigen::MatrixXd& lam, Index i, Index j, Index k) const;

  // The steps of apply, in order.
  struct Scan {          // what assemble finds on the uncorrected areas
    double defect = 0;   // largest first-moment defect of the constrained rows
    double zdefect = 0;  // largest zeroth-moment defect of the closed rows
    Real amax = 0;       // max_k |A_k|
  };
  Scan assemble(const Box<Dim>& box, const Field& x, const Eigen::VectorXd& volume,
                const Multipliers& boundary_moment, const Field& area, const Field& boundary_sum,
                bool closing, Eigen::MatrixXd& b, Eigen::MatrixXd& block_inv);
  void solve_multipliers(const Eigen::MatrixXd& b, const Eigen::MatrixXd& block_inv, bool closing,
                         const Scan& scan, Eigen::MatrixXd& lam);
  void apply_multipliers(const Eigen::VectorXd& volume, const Multipliers& boundary_moment,
                         const Field& boundary_sum, bool solved, const Eigen::MatrixXd& lam,
                         Real amax, Field& area);

  const NeighborList<Dim>* nl_ = nullptr;
  std::vector<char> on_;
  std::vector<char> closed_;
  // consistent_closed (every row constrained and closed): the targets' matrix M and the
  // projection of the null directions out of b.
  void make_compatible(const Box<Dim>& box, const Field& x, const Eigen::VectorXd& volume,
                       Eigen::MatrixXd& b);
  Multipliers target_shift_;  // D_i per row (consistent_closed), empty otherwise
  std::vector<char> live_;    // pair k has a nonzero area (and j != i)
  std::vector<char> active_;  // live and changed by the solve (close_rows: both rows flagged)
  std::vector<char> rows_;    // close_rows' flagged rows; empty in apply
  Eigen::Matrix<Real, Dim, Eigen::Dynamic> r_;  // x_j - x_i per stored pair
  AreaCorrectionStats stats_;
};

// Closed areas (scheme.area = closed): the smallest antisymmetric change that makes every row's
// zeroth moment close with its boundary term, sum_j A_ij + sum_q w_q N_i(x_q) n_q = 0, the
// discrete form of the closed surface of a control volume (FVPM's exact areas have it by
// construction, Quinlan et al. 2014). Then sum_j F_i . A_ij adds nothing to row i, so G_ij - F_i
// and G_ij coincide and the scheme conserves mass, momentum and energy exactly; on moving clouds
// the Eq. 20 volumes keep their total (the sum of dV_i/dt is -sum_i w_i . sum_j A_ij). The
// Lagrange conditions give delta_ij = l_i - l_j, one vector l_i per row, from the graph
// Laplacian system sum_j (l_i - l_j) = -(sum_j A_ij + B_i): singular (constants) but consistent,
// since the A_ij sum to zero by antisymmetry and the boundary terms over a closed boundary;
// Jacobi-preconditioned conjugate gradients, started from zero at every solve.
// Stats: defect = max_i |sum_j A_ij + B_i| / V_i^((Dim - 1) / Dim); no reversed-pair counts.
template <int Dim>
class AreaClosure {
 public:
  // boundary_sum (Dim rows, one column per particle; may be empty): B_i = sum_q w_q N_i(x_q) n_q.
  void apply(const NeighborList<Dim>& nl, const Eigen::VectorXd& volume,
             const Eigen::Matrix<Real, Dim, Eigen::Dynamic>& boundary_sum,
             Eigen::Matrix<Real, Dim, Eigen::Dynamic>& area);
  const AreaCorrectionStats& stats() const { return stats_; }

  static constexpr double tolerance = 1e-12;  // CG: residual / right-hand side
  static constexpr int max_iterations = 5000;

 private:
  using Field = Eigen::Matrix<Real, Dim, Eigen::Dynamic>;
  void laplacian(const Field& l, Field& out) const;

  // The steps of apply, in order.
  struct Scan {         // what assemble finds on the uncorrected areas
    double defect = 0;  // largest zeroth-moment defect
    Real amax = 0;      // max_k |A_k|
  };
  Scan assemble(const Eigen::VectorXd& volume, const Field& boundary_sum, const Field& area,
                Field& b, Eigen::VectorXd& degree);
  void project_components(Field& b);
  void solve_multipliers(const Field& b, const Eigen::VectorXd& degree, double defect, Field& lam);
  void apply_multipliers(const Eigen::VectorXd& volume, const Field& boundary_sum, bool solved,
                         const Field& lam, Real amax, Field& area);

  const NeighborList<Dim>* nl_ = nullptr;
  std::vector<char> live_;
  AreaCorrectionStats stats_;
};

// Consistent and conservative wall rows for the diffusive sum (scheme.viscous_area =
// consistent_walls_conservative, docs/viscous.md). With G_ij - F_i and the wall term
// sum_q w_q beta_iq (D_b - D_i) . n_q, summed over the rows the diffusive update is
//   sum_q w_q D_b . n_q (sum_i beta_iq) - sum_i D_i . c_i,  c_i = sum_j A_ij + sum_q w_q beta_iq
//   n_q,
// and for a linear flux row i is exact when its first moment, with the wall term, is 2 V_i I.
// So consistency (first moment) and conservation (c_i = 0 and sum_i beta_iq = 1) are linear
// conditions on the areas AND on the weights beta_iq that spread the wall flux to the rows.
// consistent_walls_closed asked the areas alone to meet both on the wall rows: the wall rows'
// first moments need O(1) changes that the closure then has to undo through the areas of the
// next rows (42 % of the largest area, and those rows open). Here the spreading weights, which
// start at the MLS N_i(x_q) of Eq. 13, are unknowns too: the smallest change of (delta_ij,
// w_q (beta_iq - N_i(x_q))) in the sum of squares that closes every row of the wall band (the
// rows in a no-slip point's support and one layer of neighbours), makes the first moments of
// the band exact (wall term included) and keeps sum_i beta_iq = 1 at every no-slip point.
// Rows off the band keep their areas bit for bit. Start: consistent_conservative's areas (every
// row closed with N, first moments exact off the walls). Summed over a connected part of the band
// the conditions are the discrete divergence theorem for linear functions (exact on the box
// lattices); where a cloud misses it (jittered, or the cylinder's free far-field rows) the part of
// the first-moment targets in the null space of the band system is left out, a shift of the
// moment targets only, so that closures and sum_i beta_iq = 1 stay exact (area_correction.cpp).
// One sparse LDL^T of C C^T (shifted by 1e-10 of its largest diagonal, refined against the
// unshifted one) per fixed cloud.
template <int Dim>
class WallSpreadCorrection {
 public:
  using Field = Eigen::Matrix<Real, Dim, Eigen::Dynamic>;
  // area: consistent_conservative's, corrected in place (antisymmetric on entry and exit).
  // spread: one entry per boundary support entry (bq_offsets/bq_index order), N_i(x_q) on entry,
  // beta_iq on exit (changed at no-slip points only). constrained: rows whose first moment
  // `consistent` made exact (kept exact if they are in the band).
  void apply(const NeighborList<Dim>& nl, const Box<Dim>& box, const Field& x,
             const Eigen::VectorXd& volume, const Boundary<Dim>& boundary,
             const std::vector<Index>& bq_offsets, const std::vector<Index>& bq_index,
             const std::vector<char>& constrained, Field& area, std::vector<Real>& spread);
  // Statistics: defect_before/after the first moments of the band's constrained rows (as
  // AreaCorrection's), closure_before/after the largest |c_i| / V_i^((Dim-1)/Dim) of the band,
  // closed_rows the band's rows, max_relative_change of the areas, compatibility the largest
  // |beta_iq - N_i(x_q)|, iterations the refinement steps.
  const AreaCorrectionStats& stats() const { return stats_; }
  static constexpr int refinements = 4;

 private:
  AreaCorrectionStats stats_;
};

}  // namespace mlsale
