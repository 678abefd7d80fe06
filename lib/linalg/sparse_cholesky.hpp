#pragma once
// Sparse Cholesky factorisation A = L L^T of a symmetric positive definite CsrMatrix with
// CHOLMOD (SuiteSparse), fill-reducing ordering chosen by CHOLMOD (AMD, and METIS nested
// dissection when AMD fills badly). Only the upper triangle of A is read. Simplicial (column by
// column) or supernodal (dense fronts through the BLAS: OpenBLAS where installed, see ./mlsale);
// automatic picks by size, from bench/bench_implicit (docs/performance.md). Behind a pimpl like
// SparseLu.
#include <memory>

#include "linalg/csr_matrix.hpp"

namespace mlsale {

enum class CholeskyKind { automatic, simplicial, supernodal };

class SparseCholesky {
 public:
  // automatic: supernodal from supernodal_min_rows rows on, simplicial below.
  explicit SparseCholesky(CholeskyKind kind = CholeskyKind::automatic);
  // Crossover on the diffusion preconditioner's matrix (9 nonzeros a row on 2D lattices) with
  // OpenBLAS, one thread, CPU seconds (bench_implicit, docs/performance.md): the supernodal
  // factor is 1.5x faster at 10^5 rows but its solves 1.4x slower, which the ~50 preconditioner
  // solves of a setup outweigh; at 3.2 10^5 it factors 4.7x faster (1.2 against 5.5 s), at
  // 9.5 10^5 5.6x (5.0 against 28 s), its solves still 1.4-1.5x slower.
  static constexpr long supernodal_min_rows = 150000;
  // Whether a factor of that kind and size is supernodal.
  static bool supernodal_for(CholeskyKind kind, Index rows) {
    return kind == CholeskyKind::supernodal ||
           (kind == CholeskyKind::automatic && rows >= supernodal_min_rows);
  }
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
  bool supernodal() const;  // of the current factor (the kind chosen at the last analysis)
  double analyse_seconds() const;
  double factor_seconds() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mlsale
