#pragma once
// Sparse Cholesky factorisation A = L L^T of a symmetric positive definite CsrMatrix with
// CHOLMOD (SuiteSparse): simplicial, fill-reducing ordering chosen by CHOLMOD (AMD, and METIS
// nested dissection when AMD fills badly). Only the upper triangle of A is read. Behind a pimpl
// like SparseLu; measured against it in bench/bench_implicit.cpp (docs/performance.md).
#include <memory>

#include "linalg/csr_matrix.hpp"

namespace mlsale {

class SparseCholesky {
 public:
  SparseCholesky();
  ~SparseCholesky();
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  // Numeric factorisation; the symbolic analysis (ordering, elimination tree) is redone only when
  // the pattern's size or nnz changed, or after reset_pattern(). Throws NumericalError when A
  // is not positive definite (the factor is then unusable).
  void factor(const CsrMatrix& A);
  void reset_pattern();
  // Solves A x = b in place for nrhs right-hand sides (column-major, leading dimension rows).
  void solve(Real* b, int nrhs = 1) const;

  bool factored() const;
  long factor_nnz() const;  // nonzeros in L
  double analyse_seconds() const;
  double factor_seconds() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mlsale
