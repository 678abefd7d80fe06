#include "linalg/sparse_cholesky.hpp"

#include <cholmod.h>

#include <algorithm>
#include <string>

#include "core/errors.hpp"
#include "core/timer.hpp"

namespace mlsale {

// A CSR matrix is the CSC form of its transpose; for a symmetric matrix that is the matrix
// itself, so the CSR arrays are handed to CHOLMOD as CSC with stype = 1 (upper triangle used).
struct SparseCholesky::Impl {
  cholmod_common common{};
  // Simplicial or supernodal LL' factor. With the reference BLAS the supernodal factorisation
  // paid only for dense fronts, and the pruned preconditioner (9 nonzeros a row on lattices)
  // had none worth it: simplicial against supernodal, factor and solve seconds:
  //   10^4 rows: 0.045 / 0.104-0.18 factor, 0.94e-3 / 1.39e-3 solve;
  //   10^5 rows: 0.69 / 1.74 factor, 1.59e-2 / 2.78e-2 solve.
  // With OpenBLAS the large fronts of big clouds pay (CholeskyKind::automatic and
  // docs/performance.md for the crossover).
  CholeskyKind kind;
  cholmod_factor* L = nullptr;
  cholmod_sparse A{};
  Index n = 0, nnz = 0;
  std::vector<int> ptr, idx;
  std::vector<double> val;
  double t_analyse = 0, t_factor = 0;
  bool ok = false;

  explicit Impl(CholeskyKind k) : kind(k) {
    cholmod_start(&common);
    common.print = 0;
    common.error_handler = nullptr;  // failures are read from common.status
    common.supernodal = CHOLMOD_SIMPLICIAL;
    common.final_ll = 1;  // keep LL' (the solve is the same either way)
  }
  ~Impl() {
    release();
    cholmod_finish(&common);
  }
  void release() {
    if (L) cholmod_free_factor(&L, &common);
    n = nnz = 0;
    ok = false;
  }
  [[noreturn]] void fail(const char* what) const {
    std::string why = common.status == CHOLMOD_NOT_POSDEF ? "matrix not positive definite"
                      : common.status == CHOLMOD_OUT_OF_MEMORY
                          ? "out of memory"
                          : "status " + std::to_string(common.status);
    throw NumericalError(std::string("sparse Cholesky (CHOLMOD) ") + what + " failed: " + why +
                         " (n = " + std::to_string(n) + ", nnz = " + std::to_string(nnz) + ")");
  }
  void wrap(const CsrMatrix& M) {
    A = cholmod_sparse{};
    A.nrow = A.ncol = static_cast<size_t>(M.rows);
    A.nzmax = static_cast<size_t>(M.nnz());
    A.p = ptr.data();
    A.i = idx.data();
    A.x = val.data();
    A.stype = 1;
    A.itype = CHOLMOD_INT;
    A.xtype = CHOLMOD_REAL;
    A.dtype = CHOLMOD_DOUBLE;
    A.sorted = 1;
    A.packed = 1;
  }
};

SparseCholesky::SparseCholesky(CholeskyKind kind) : impl_(std::make_unique<Impl>(kind)) {}
SparseCholesky::~SparseCholesky() = default;

void SparseCholesky::reset_pattern() { impl_->release(); }

void SparseCholesky::factor(const CsrMatrix& M) {
  Impl& d = *impl_;
  if (M.rows != M.cols || M.rows <= 0)
    throw Error("SparseCholesky::factor: matrix must be square and non-empty");
  const bool new_pattern = !d.L || d.n != M.rows || d.nnz != M.nnz();
  if (new_pattern) {
    d.release();
    d.n = M.rows;
    d.nnz = M.nnz();
    d.ptr.assign(M.row_ptr.begin(), M.row_ptr.end());
    d.idx.assign(M.col.begin(), M.col.end());
  }
  d.val.assign(M.val.begin(), M.val.end());
  d.wrap(M);
  if (new_pattern) {
    d.common.supernodal = supernodal_for(d.kind, M.rows) ? CHOLMOD_SUPERNODAL : CHOLMOD_SIMPLICIAL;
    Timer timer;
    d.L = cholmod_analyze(&d.A, &d.common);
    d.t_analyse += timer.seconds();
    if (!d.L) d.fail("analysis");
  }
  Timer timer;
  const int r = cholmod_factorize(&d.A, d.L, &d.common);
  d.ok = r && d.common.status == CHOLMOD_OK;
  if (!d.ok) d.fail("factorisation");
  d.t_factor += timer.seconds();
}

void SparseCholesky::solve(Real* b, int nrhs) const {
  const Impl& d = *impl_;
  if (!d.ok) throw Error("SparseCholesky::solve called without a valid factorisation");
  auto& common = const_cast<cholmod_common&>(d.common);
  cholmod_dense B{};
  B.nrow = static_cast<size_t>(d.n);
  B.ncol = static_cast<size_t>(nrhs);
  B.nzmax = B.nrow * B.ncol;
  B.d = B.nrow;
  B.x = b;
  B.xtype = CHOLMOD_REAL;
  B.dtype = CHOLMOD_DOUBLE;
  cholmod_dense* X = cholmod_solve(CHOLMOD_A, d.L, &B, &common);
  if (!X) d.fail("solve");
  std::copy_n(static_cast<const double*>(X->x), B.nzmax, b);
  cholmod_free_dense(&X, &common);
}

bool SparseCholesky::factored() const { return impl_->ok; }
long SparseCholesky::factor_nnz() const {
  const Impl& d = *impl_;
  if (!d.L) return 0;
  if (d.L->is_super) return static_cast<long>(d.L->xsize);
  return static_cast<long>(d.L->nzmax);
}
bool SparseCholesky::supernodal() const { return impl_->L && impl_->L->is_super; }
double SparseCholesky::analyse_seconds() const { return impl_->t_analyse; }
double SparseCholesky::factor_seconds() const { return impl_->t_factor; }

}  // namespace mlsale
