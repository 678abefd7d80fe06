#pragma once
// Write access to the steady Jacobian P (SemiDiscreteOperator::steady_jacobian): a matrix of
// nvar x nvar blocks over a scalar particle pattern (the "ring": row i lists the particles m whose
// unknowns R_i depends on, sorted). Every unknown row of particle i holds the same columns, the
// blocks of its ring in order, so entry (V U)_i,v / (V U)_m,u sits at
// row_ptr[conserved(i, v)] + slot(i, m) nvar + u. Internal to lib/semidiscrete.
#include "core/errors.hpp"
#include "linalg/csr_matrix.hpp"
#include "semidiscrete/state_layout.hpp"

namespace mlsale {

template <int Dim>
struct BlockJacobian {
  static constexpr int nvar = Dim + 2;
  using Block = Eigen::Matrix<Real, nvar, nvar>;

  const CsrMatrix& ring;  // n x n particle pattern
  CsrMatrix& J;           // (n nvar) x (n nvar), the ring's blocks
  StateLayout<Dim> layout;

  // Position of particle m in row i of the ring, or -1 when the ring has no such block.
  Index slot(Index i, Index m) const {
    const Index s = ring.find(i, m);
    return s < 0 ? -1 : s - ring.row_ptr[i];
  }
  // J(i, m) += B at a known slot (no search; safe inside parallel loops over rows i).
  void add_at(Index i, Index s, const Block& B) {
    for (int v = 0; v < nvar; ++v) {
      Real* row = J.val.data() + J.row_ptr[layout.conserved(i, v)] + s * nvar;
      for (int u = 0; u < nvar; ++u) row[u] += B(v, u);
    }
  }
  // J(i, m) += B; throws when the pattern misses the block (a bug in the pattern's build).
  void add(Index i, Index m, const Block& B) {
    const Index s = slot(i, m);
    if (s < 0)
      throw Error("steady Jacobian: no block (" + std::to_string(i) + ", " + std::to_string(m) +
                  ") in the pattern");
    add_at(i, s, B);
  }
};

// d q / d U of the primitive variables q = (rho, u, p) with respect to the conserved variables
// U = (rho, rho u, rho E) of an ideal gas: the chain rule from the fluxes' primitive inputs to the
// ODE state (U_i = y_i / V_i).
template <int Dim>
Eigen::Matrix<Real, Dim + 2, Dim + 2> primitive_jacobian(const Eigen::Matrix<Real, Dim + 2, 1>& q,
                                                         Real gamma) {
  constexpr int nvar = Dim + 2;
  Eigen::Matrix<Real, nvar, nvar> M = Eigen::Matrix<Real, nvar, nvar>::Zero();
  const Real rho = q[0];
  const Real g1 = gamma - 1.0;
  M(0, 0) = 1;
  Real u2 = 0;
  for (int a = 0; a < Dim; ++a) {
    const Real u = q[1 + a];
    u2 += u * u;
    M(1 + a, 0) = -u / rho;
    M(1 + a, 1 + a) = 1 / rho;
    M(nvar - 1, 1 + a) = -g1 * u;
  }
  M(nvar - 1, 0) = 0.5 * g1 * u2;
  M(nvar - 1, nvar - 1) = g1;
  return M;
}

}  // namespace mlsale
