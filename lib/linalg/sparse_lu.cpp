#include "linalg/sparse_lu.hpp"

#include <klu.h>

#include <string>
#include <vector>

#include "core/errors.hpp"
#include "core/timer.hpp"

namespace mlsale {

// KLU factors A in compressed-column form; a CSR matrix is the CSC form of its transpose, so
// KLU factors A^T and solves use klu_tsolve (A x = b is A^T^T x = b).
struct SparseLu::Impl {
  klu_common common{};
  klu_symbolic* symbolic = nullptr;
  klu_numeric* numeric = nullptr;
  Index n = 0, nnz = 0;
  std::vector<int> ptr, idx;  // KLU's int interface
  double t_analyse = 0, t_factor = 0;
  mutable double t_solve = 0;

  Impl() {
    klu_defaults(&common);
    common.ordering = 0;  // AMD: half the fill of COLAMD on our matrices
  }
  ~Impl() { release(); }
  void release_numeric() {
    if (numeric) klu_free_numeric(&numeric, &common);
  }
  void release() {
    release_numeric();
    if (symbolic) klu_free_symbolic(&symbolic, &common);
    n = nnz = 0;
  }
  [[noreturn]] void fail(const char* what) const {
    std::string why = common.status == KLU_SINGULAR ? "singular matrix"
                      : common.status == KLU_OUT_OF_MEMORY
                          ? "out of memory"
                          : "status " + std::to_string(common.status);
    throw NumericalError(std::string("sparse LU (KLU) ") + what + " failed: " + why +
                         " (n = " + std::to_string(n) + ", nnz = " + std::to_string(nnz) + ")");
  }
};

SparseLu::SparseLu() : impl_(std::make_unique<Impl>()) {}
SparseLu::~SparseLu() = default;

void SparseLu::reset_pattern() { impl_->release(); }

void SparseLu::analyse(const CsrMatrix& A) {
  Impl& d = *impl_;
  if (A.rows != A.cols || A.rows <= 0) throw Error("SparseLu: matrix must be square and non-empty");
  if (!d.symbolic || d.n != A.rows || d.nnz != A.nnz()) {
    d.release();
    d.n = A.rows;
    d.nnz = A.nnz();
    d.ptr.assign(A.row_ptr.begin(), A.row_ptr.end());
    d.idx.assign(A.col.begin(), A.col.end());
    Timer timer;
    d.symbolic = klu_analyze(static_cast<int>(d.n), d.ptr.data(), d.idx.data(), &d.common);
    d.t_analyse += timer.seconds();
    if (!d.symbolic) d.fail("analysis");
  }
}

double SparseLu::estimated_lu_nnz() const {
  const Impl& d = *impl_;
  return d.symbolic ? d.symbolic->lnz + d.symbolic->unz + d.symbolic->nzoff : 0;
}

void SparseLu::factor(const CsrMatrix& A) {
  Impl& d = *impl_;
  analyse(A);
  // The values array is not modified by KLU; the int interface wants a non-const pointer.
  double* val = const_cast<double*>(A.val.data());
  Timer timer;
  if (d.numeric) {
    // Same pattern: refactor reuses the pivot order of the first factorisation; a pivot that
    // has gone bad is caught by the reciprocal pivot growth check below.
    // A pivot order gone bad shows as a tiny diagonal of U: then factor afresh (SUNDIALS'
    // KLU module uses the same test, with uround^(2/3)).
    const bool ok = klu_refactor(d.ptr.data(), d.idx.data(), val, d.symbolic, d.numeric, &d.common);
    if (!ok || !klu_rcond(d.symbolic, d.numeric, &d.common) || d.common.rcond < 4e-11)
      d.release_numeric();
  }
  if (!d.numeric) {
    d.numeric = klu_factor(d.ptr.data(), d.idx.data(), val, d.symbolic, &d.common);
    if (!d.numeric || d.common.status == KLU_SINGULAR) {
      d.release_numeric();
      d.fail("factorisation");
    }
  }
  d.t_factor += timer.seconds();
}

void SparseLu::solve(Real* b, int nrhs) const {
  const Impl& d = *impl_;
  if (!d.numeric) throw Error("SparseLu::solve called before factor");
  Timer timer;
  auto& common = const_cast<klu_common&>(d.common);
  if (!klu_tsolve(d.symbolic, d.numeric, static_cast<int>(d.n), nrhs, b, &common)) d.fail("solve");
  d.t_solve += timer.seconds();
}

bool SparseLu::factored() const { return impl_->numeric != nullptr; }
long SparseLu::lu_nnz() const {
  const Impl& d = *impl_;
  return d.numeric ? static_cast<long>(d.numeric->lnz) + d.numeric->unz + d.symbolic->nzoff : 0;
}
double SparseLu::analyse_seconds() const { return impl_->t_analyse; }
double SparseLu::factor_seconds() const { return impl_->t_factor; }
double SparseLu::solve_seconds() const { return impl_->t_solve; }

}  // namespace mlsale
