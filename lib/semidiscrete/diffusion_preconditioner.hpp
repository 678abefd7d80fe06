#pragma once
// DiffusionPreconditioner: for Krylov solves of (I - gamma J) z = r, J = d f_I / d y, one scalar
// one-ring matrix S = diag(V rho) - gamma K (the two-point part of the compact viscous flux of
// Eq. 15 plus the wall penalty, with mu), factored (CHOLMOD Cholesky, or KLU when S is not
// positive definite) once per setup and applied to every momentum component and to the energy;
// mass rows are the identity. diffusion_preconditioner.cpp, docs/viscous.md.
#include <memory>
#include <vector>

#include "linalg/csr_matrix.hpp"
#include "linalg/sparse_cholesky.hpp"
#include "linalg/sparse_lu.hpp"
#include "semidiscrete/term_context.hpp"

namespace mlsale {

template <int Dim>
class DiffusionPreconditioner {
 public:
  static constexpr int nvar = Dim + 2;

  // Builds and factors S at y (the geometry of c is that of y).
  void setup(const TermContext<Dim>& c, const Real* y, Real gamma);
  // z = P^{-1} r over the whole state (positions and volumes: the identity).
  void solve(const StateLayout<Dim>& L, const Real* r, Real* z);

  // Scalar matrix of the last setup, and its factor: nonzeros (0 before any setup) and kind.
  const CsrMatrix& matrix() const { return prec_; }
  long factor_nnz() const;
  const char* factorisation() const { return use_lu_ ? "LU (KLU)" : "Cholesky (CHOLMOD)"; }

 private:
  void build_pattern(const TermContext<Dim>& c);
  bool keeps(const TermContext<Dim>& c, Index i, Index j, Real r) const;  // pruned pair

  CsrMatrix prec_;           // scalar preconditioner matrix (n x n)
  std::vector<Index> diag_;  // position of each row's diagonal in prec_
  std::vector<Real> mass_;   // V_i rho_i of the last setup
  std::vector<Real> rhs_;    // nvar - 1 right-hand sides, column-major
  std::unique_ptr<SparseCholesky> chol_;
  std::unique_ptr<SparseLu> lu_;  // when S is not positive definite
  bool use_lu_ = false;
  long neighbor_builds_ = -1;  // neighbour build the pattern of prec_ belongs to
};

}  // namespace mlsale
