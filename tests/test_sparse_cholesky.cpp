// SparseCholesky's two factorisations: simplicial and supernodal (dense fronts through the
// BLAS) give the same solve to round-off on a diffusion-like matrix, the automatic kind picks
// by size, and a refactorisation of the same pattern keeps the chosen kind.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "linalg/sparse_cholesky.hpp"

using namespace mlsale;

namespace {

// I + c K on an m x m periodic lattice with 9-point couplings (the pattern of the pruned
// diffusion preconditioner) and random positive weights: symmetric positive definite.
CsrMatrix lattice_matrix(Index m, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<Real> u(0.5, 1.5);
  const Index n = m * m;
  std::vector<std::vector<std::pair<Index, Real>>> rows(static_cast<std::size_t>(n));
  for (Index a = 0; a < m; ++a)
    for (Index b = 0; b < m; ++b) {
      const Index i = a * m + b;
      for (int da = -1; da <= 1; ++da)
        for (int db = -1; db <= 1; ++db) {
          const Index j = ((a + da + m) % m) * m + (b + db + m) % m;
          if (j <= i) continue;
          const Real w = 3.0 * u(rng);
          rows[i].push_back({j, -w});
          rows[j].push_back({i, -w});
          rows[i].push_back({i, w});
          rows[j].push_back({j, w});
        }
      rows[i].push_back({i, 1.0});
    }
  CsrMatrix A;
  A.rows = A.cols = n;
  A.row_ptr.assign(1, 0);
  for (auto& r : rows) {
    std::sort(r.begin(), r.end(), [](auto& x, auto& y) { return x.first < y.first; });
    for (std::size_t k = 0; k < r.size(); ++k) {
      if (!A.col.empty() && static_cast<Index>(A.col.size()) > A.row_ptr.back() &&
          A.col.back() == r[k].first)
        A.val.back() += r[k].second;
      else {
        A.col.push_back(r[k].first);
        A.val.push_back(r[k].second);
      }
    }
    A.row_ptr.push_back(static_cast<Index>(A.col.size()));
  }
  return A;
}

}  // namespace

TEST_CASE("sparse Cholesky: supernodal and simplicial solves agree to round-off", "[linalg]") {
  const CsrMatrix A = lattice_matrix(70, 4);  // 4900 rows, fronts of ~140 at the top separator
  std::mt19937 rng(9);
  std::uniform_real_distribution<Real> u(-1, 1);
  const int nrhs = 3;
  std::vector<Real> b(static_cast<std::size_t>(nrhs * A.rows));
  for (Real& v : b) v = u(rng);
  SparseCholesky simp(CholeskyKind::simplicial), super(CholeskyKind::supernodal);
  simp.factor(A);
  super.factor(A);
  CHECK_FALSE(simp.supernodal());
  CHECK(super.supernodal());
  std::vector<Real> xs = b, xp = b;
  simp.solve(xs.data(), nrhs);
  super.solve(xp.data(), nrhs);
  Real diff = 0, scale = 0;
  for (std::size_t k = 0; k < xs.size(); ++k) {
    diff = std::max(diff, std::abs(xs[k] - xp[k]));
    scale = std::max(scale, std::abs(xs[k]));
  }
  CHECK(scale > 0);
  CHECK(diff <= 1e-13 * scale);
  // and both solve A x = b: residual of the supernodal solve
  Real res = 0, bmax = 0;
  for (int r = 0; r < nrhs; ++r)
    for (Index i = 0; i < A.rows; ++i) {
      Real s = 0;
      for (Index k = A.row_ptr[i]; k < A.row_ptr[i + 1]; ++k)
        s += A.val[k] * xp[r * A.rows + A.col[k]];
      res = std::max(res, std::abs(s - b[r * A.rows + i]));
      bmax = std::max(bmax, std::abs(b[r * A.rows + i]));
    }
  CHECK(res <= 1e-12 * bmax);
}

TEST_CASE("sparse Cholesky: the automatic kind picks by size and keeps it", "[linalg]") {
  const Index m = SparseCholesky::supernodal_min_rows;
  CHECK_FALSE(SparseCholesky::supernodal_for(CholeskyKind::automatic, m - 1));
  CHECK(SparseCholesky::supernodal_for(CholeskyKind::automatic, m));
  CHECK(SparseCholesky::supernodal_for(CholeskyKind::supernodal, 10));
  CHECK_FALSE(SparseCholesky::supernodal_for(CholeskyKind::simplicial, 10 * m));
  SparseCholesky small, super(CholeskyKind::supernodal);
  CsrMatrix A = lattice_matrix(20, 1);
  small.factor(A);
  super.factor(A);
  CHECK_FALSE(small.supernodal());
  for (Real& v : A.val) v *= 2;  // same pattern: numeric refactorisation only
  super.factor(A);
  CHECK(super.supernodal());
}
