#pragma once
// Sparse LU factorisation of a CsrMatrix with KLU (SuiteSparse), AMD ordering, behind a pimpl:
// no SuiteSparse header leaks out of this module. Used where a system factors a matrix of its
// own (the diffusion preconditioner); ARKODE's direct solves go through SUNDIALS' KLU wrapper.
#include <memory>

#include "linalg/csr_matrix.hpp"

namespace mlsale {

class SparseLu {
 public:
  SparseLu();
  ~SparseLu();
  SparseLu(const SparseLu&) = delete;
  SparseLu& operator=(const SparseLu&) = delete;

  // Numeric factorisation of A. The symbolic analysis (AMD ordering) is redone only when A's
  // pattern differs from the one analysed last (compared by size and nnz: callers keep the
  // pattern fixed between neighbour rebuilds and call reset_pattern() when it changes).
  // Throws NumericalError when KLU reports a singular or failed factorisation.
  void factor(const CsrMatrix& A);
  // Symbolic analysis only (AMD ordering), as factor() does it; values are not read.
  void analyse(const CsrMatrix& A);
  // AMD's estimate of the nonzeros in L + U, from the last analysis (0 before any).
  double estimated_lu_nnz() const;
  // Forget the symbolic analysis (the next factor() analyses again).
  void reset_pattern();
  // Solves A x = b in place for nrhs right-hand sides stored one after another (column-major,
  // leading dimension A.rows).
  void solve(Real* b, int nrhs = 1) const;

  bool factored() const;
  // Nonzeros in L + U of the last factorisation (fill = lu_nnz / nnz(A)).
  long lu_nnz() const;
  double analyse_seconds() const;  // totals over the object's life
  double factor_seconds() const;
  double solve_seconds() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mlsale
